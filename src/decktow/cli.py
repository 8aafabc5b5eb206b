"""Command line: ``decktow run | presets | show | study | studies | validate mujoco``.

Exit codes: 0 success; 1 the run stopped early (diverged; partial results written, flagged
``complete: false``) or its files could not be written; 2 the input was refused (nothing simulated,
nothing written); 3 the run stopped on a safety event: a body overturned or a hard point went through
the deck (status ``overturned`` / ``deck_penetration``; results up to then written, ``complete: false``).
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .tables import (  # noqa: F401 (the summary helpers' old home: importable from here)
    _declared_rows,
    _fmt_intervals,
    _fmt_limit_value,
    _summary_table,
    _verdict_rows,
    comparison_table,
    validation_tables,
)

app = typer.Typer(
    add_completion=False,
    pretty_exceptions_show_locals=False,
    no_args_is_help=False,
    help="decktow: shipboard aircraft traction on a moving deck. `decktow run` simulates the winch paper's baseline.",
)
console = Console(highlight=False)
err_console = Console(stderr=True, highlight=False)

EXIT_DIVERGED = 1
EXIT_BAD_INPUT = 2
EXIT_OVERTURNED = 3  # also a hard point through the deck (deck_penetration)


def _print_version(value: bool) -> None:
    if value:
        from . import __version__

        console.print(f"decktow {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_print_version, is_eager=True, help="Print decktow's version and exit."),
    ] = False,
) -> None:
    pass  # the app's options only; its help text is the Typer's


def _refuse(exc, what: str = "the scenario was refused; nothing was simulated or written") -> typer.Exit:
    err_console.print(f"[bold red]error:[/] {what}.")
    for line in exc.messages:
        err_console.print(f"  {escape(line)}", soft_wrap=True)
    return typer.Exit(EXIT_BAD_INPUT)


def _load(scenario: str, overrides: list[str] | None):
    from .scenario.load import ScenarioError, load_scenario

    try:
        return load_scenario(scenario, overrides or [])
    except ScenarioError as exc:
        raise _refuse(exc) from None


@app.command()
def run(
    scenario: Annotated[str, typer.Argument(help="preset name or TOML file")] = "three-winch",
    out: Annotated[Path, typer.Option("--out", "-o", help="output folder")] = Path("decktow-out"),
    set_: Annotated[list[str] | None, typer.Option("--set", help='override: ship.roll.amplitude="9.1 deg"')] = None,
    figures: Annotated[bool, typer.Option(help="write figures/*.png")] = True,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no summary table")] = False,
    report: Annotated[bool, typer.Option("--report", help="also write report.html (one offline page)")] = False,
):
    """Simulate a scenario and write results.nc, summary.json, scenario.toml and figures/ into --out."""
    sc = _load(scenario, set_)
    from .scenario.load import ScenarioError
    from .simulate import simulate

    if out.exists() and not out.is_dir():
        err_console.print(
            f"[bold red]error:[/] --out {escape(str(out))}: exists and is not a folder; nothing was "
            "simulated or written."
        )
        raise typer.Exit(EXIT_BAD_INPUT)

    t0 = time.perf_counter()
    if not quiet:
        console.print(f"simulating [bold]{sc.name}[/] ({sc.duration:g} s at dt = {sc.time_step * 1e3:g} ms) ...")
    try:  # the model compiler's numeric checks (RK4 stability of the step) refuse before any step is taken
        result = simulate(sc)
    except ScenarioError as exc:
        raise _refuse(exc) from None
    try:
        paths = result.to_files(out, figures=figures, figure_workers=min(2, os.cpu_count() or 1))
    except OSError as exc:
        err_console.print(f"[bold red]error:[/] cannot write the results into {escape(str(out))}: {escape(str(exc))}")
        raise typer.Exit(EXIT_DIVERGED) from None
    wall = time.perf_counter() - t0
    if not quiet:
        console.print(_summary_table(result.summary))
        if result.kernel_first_call and result.wall_time_s > 1.0:
            speed = "most of it compiling the numba kernel, cached for the next runs"
        else:
            speed = f"{sc.duration / result.wall_time_s:,.0f}x real time"
        console.print(f"kernel {result.wall_time_s:.3f} s ({speed}); total {wall:.2f} s")
        console.print(
            f"wrote {paths['results']}, {paths['summary'].name}, {paths['scenario'].name}"
            + (", figures/" if figures else "")
        )
    if report:
        _write_report(out, quiet)
    if not result.complete:
        err_console.print(
            f"[bold red]incomplete:[/] {escape(result.message)}; results up to that time were written "
            "with complete: false"
        )
        raise typer.Exit(EXIT_OVERTURNED if result.status in ("overturned", "deck_penetration") else EXIT_DIVERGED)


def _print_listing(kind: str, descriptions: dict[str, str]) -> None:
    """A two-column table: built-in name and its description."""
    table = Table(show_header=True)
    table.add_column(kind, no_wrap=True)
    table.add_column("description")  # prose: wraps between words
    for name, desc in descriptions.items():
        table.add_row(name, desc)
    console.print(table)


@app.command()
def presets():
    """List the built-in scenarios."""
    from .scenario.load import preset_descriptions

    _print_listing("preset", preset_descriptions())


@app.command()
def show(
    scenario: Annotated[str, typer.Argument(help="preset name or TOML file")] = "three-winch",
    set_: Annotated[list[str] | None, typer.Option("--set", help="override, as for run")] = None,
):
    """Print the fully resolved scenario as TOML, with units and the source/assumption notes."""
    from .scenario.load import to_toml

    sc = _load(scenario, set_)
    sys.stdout.write(to_toml(sc))


@app.command()
def study(
    name: Annotated[str, typer.Argument(help="built-in study name (see `decktow studies`) or a study TOML file")],
    out: Annotated[Path | None, typer.Option("--out", "-o", help="output folder [./decktow-study-NAME]")] = None,
    workers: Annotated[int | None, typer.Option("--workers", "-j", help="local worker processes [all cores]")] = None,
    scheduler: Annotated[str | None, typer.Option(help="address of a dask.distributed scheduler")] = None,
    resume: Annotated[bool, typer.Option(help="finish a study: run only the cases without a result")] = False,
    set_: Annotated[list[str] | None, typer.Option("--set", help="override for every case, as for run")] = None,
    figures: Annotated[bool, typer.Option(help="write the comparison figures")] = True,
    timeseries: Annotated[
        bool,
        typer.Option(
            help="write each case's results/<case>.nc; --no-timeseries keeps "
            "only the summaries (faster for large sweeps, no figures)"
        ),
    ] = True,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar, no table")] = False,
    report: Annotated[
        bool, typer.Option("--report", help="also write report.html and reports/<case>.html (offline pages)")
    ] = False,
):
    """Run a parameter study: every case checked first, then run in parallel, each result saved as it ends."""
    from .scenario.load import ScenarioError
    from .studies import StudyError, load_study, run_study
    from .studies.compare import study_figures, write_paper_comparison

    try:
        st = load_study(name, set_ or [])
    except ScenarioError as exc:
        raise _refuse(exc, "the study was refused; no case was run") from None
    out = out or Path(f"decktow-study-{st.name}")
    if out.exists() and not out.is_dir():
        err_console.print(f"[bold red]error:[/] --out {escape(str(out))}: exists and is not a folder.")
        raise typer.Exit(EXIT_BAD_INPUT)
    if workers is not None and workers < 1:
        err_console.print(f"[bold red]error:[/] --workers = {workers}: the rule is >= 1.")
        raise typer.Exit(EXIT_BAD_INPUT)

    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    bar = (
        None
        if quiet
        else Progress(
            TextColumn(f"study {st.name}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("cases"),
            TimeElapsedColumn(),
            TextColumn("eta"),
            TimeRemainingColumn(),
            console=console,
            transient=False,
            auto_refresh=False,
        )
    )  # no refresh thread: workers are forked
    task = None

    def progress(done, total, case):
        nonlocal task
        if bar is None:
            return
        if task is None:
            task = bar.add_task("cases", total=total, completed=done)
        else:
            bar.update(task, completed=done)
        bar.refresh()

    t0 = time.perf_counter()
    try:
        if bar is not None:
            bar.start()
        outcome = run_study(
            st, out, workers=workers, scheduler=scheduler, resume=resume, progress=progress, timeseries=timeseries
        )
    except StudyError as exc:
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    finally:
        if bar is not None:
            bar.stop()
    written = ["cases.parquet", "cases.csv", "results/"]
    if figures and timeseries:
        study_figures(st, out)
        written.append("figures/")
    elif figures and not quiet:
        console.print("no figures: they are drawn from the cases' time series (--no-timeseries)")
    rows = []
    if st.paper or st.trend:
        rows = write_paper_comparison(st, out)
        written.append("paper_comparison.csv")
    if not quiet:
        if rows:
            console.print(comparison_table(f"{st.name}: decktow against the paper", rows))
        console.print(
            f"{len(outcome['done'])} case(s) run, {len(outcome['skipped'])} already finished, "
            f"{len(outcome['failed'])} failed; {time.perf_counter() - t0:.1f} s; wrote {out}/: " + ", ".join(written)
        )
    if report:
        _write_report(out, quiet)
    if outcome["failed"]:
        for case, msg in outcome["failed"].items():
            err_console.print(f"[bold red]failed:[/] case {escape(case)}: {escape(str(msg))}")
        raise typer.Exit(EXIT_DIVERGED)


def _write_report(folder: Path, quiet: bool, case_reports: bool = True) -> Path:
    """Write folder/report.html; exit 1 when it cannot be written, 2 when the folder is no output."""
    from .report import ReportError, write_report

    try:
        path = write_report(folder, case_reports=case_reports)
    except ReportError as exc:
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as exc:
        err_console.print(f"[bold red]error:[/] cannot write the report into {escape(str(folder))}: {escape(str(exc))}")
        raise typer.Exit(EXIT_DIVERGED) from None
    if not quiet:
        console.print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB, one file, opens offline)")
    return path


@app.command("report")
def report_cmd(
    folder: Annotated[Path, typer.Argument(help="a run's --out folder or a study's folder")] = Path("decktow-out"),
    cases: Annotated[bool, typer.Option(help="for a study: also write reports/<case>.html per kept case")] = True,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="print nothing")] = False,
):
    """Write FOLDER/report.html: one self-contained page (verdict, scenario, summary, top-view animation,
    figures) that opens offline; for a study, the cases with their verdicts and the overlays."""
    _write_report(folder, quiet, case_reports=cases)


@app.command()
def studies():
    """List the built-in studies."""
    from .studies import study_descriptions

    _print_listing("study", study_descriptions())


validate_app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Independent checks of decktow against other codes."
)
app.add_typer(validate_app, name="validate")

MUJOCO_INSTALL_HINT = (
    "the MuJoCo check needs the `mujoco` python package: pip install '.[validation]' (from a "
    "checkout) or pip install 'decktow[validation]'"
)


def _duration_overrides(sc, duration: float) -> list[str]:
    """--set items for a shorter or longer comparison: the duration, and a steady_start inside it."""
    items = [f'duration="{duration!r} s"']
    if sc.steady_start is not None and sc.steady_start >= duration:  # not compared; keep it valid
        items.append(f'steady_start="{0.5 * (sc.traction_start + duration)!r} s"')
    return items


@validate_app.command("mujoco")
def validate_mujoco(
    scenarios: Annotated[
        list[str] | None, typer.Argument(help="presets or TOML files (default: three-winch rod-traction)")
    ] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="output folder")] = Path("decktow-validation"),
    duration: Annotated[float | None, typer.Option(help="simulated time in s (default: each scenario's)")] = None,
    set_: Annotated[list[str] | None, typer.Option("--set", help="override for every scenario, as for run")] = None,
    fine: Annotated[bool, typer.Option(help="also run MuJoCo at time_step/4 (its own discretisation error)")] = True,
    figures: Annotated[bool, typer.Option(help="write the overlay figures")] = True,
):
    """Build each scenario in MuJoCo, run it and decktow, write validation.csv + figures/ into --out.

    Exit 0: every row within its target (1 % on extremes, 2 % normalised RMS on histories); 1: a row
    fails; 2: mujoco is not installed, or a scenario / option was refused.
    """
    from .validation.mujoco_check import mujoco_available, validate

    if not mujoco_available():
        err_console.print(f"[bold red]error:[/] {escape(MUJOCO_INSTALL_HINT)}.")
        raise typer.Exit(EXIT_BAD_INPUT)
    names = list(scenarios or ["three-winch", "rod-traction"])
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        err_console.print(f"[bold red]error:[/] --duration = {duration:g}: the rule is a finite number of seconds > 0.")
        raise typer.Exit(EXIT_BAD_INPUT)
    loaded = [_load(s, set_) for s in names]  # refuse an unknown scenario before anything runs
    if duration is not None:  # the scenario's own rules apply to the new duration (output steps...)
        loaded = [
            _load(s, list(set_ or []) + _duration_overrides(sc, duration)) for s, sc in zip(names, loaded, strict=True)
        ]
    if out.exists() and not out.is_dir():
        err_console.print(f"[bold red]error:[/] --out {escape(str(out))}: exists and is not a folder.")
        raise typer.Exit(EXIT_BAD_INPUT)
    t0 = time.perf_counter()
    from .scenario.load import ScenarioError

    try:
        rows = validate(loaded, out, duration=None, fine=fine, figures=figures)
    except ScenarioError as exc:
        raise _refuse(exc) from None
    for table in validation_tables(rows):
        console.print(table)
    failed = [r for r in rows if not r["pass"]]
    console.print(
        f"{len(rows) - len(failed)} of {len(rows)} rows within target; {time.perf_counter() - t0:.1f} s; "
        f"wrote {out / 'validation.csv'}" + (f", {out / 'figures'}/" if figures else "")
    )
    if failed:
        raise typer.Exit(EXIT_DIVERGED)


def main():  # console-script entry point
    app()


if __name__ == "__main__":
    main()
