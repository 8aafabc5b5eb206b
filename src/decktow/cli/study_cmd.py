"""``decktow study``: a parameter study checked, run in parallel and compared, with --resume after Ctrl-C."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from ..tables import comparison_table
from .common import (
    EXIT_BAD_INPUT,
    EXIT_DIVERGED,
    EXIT_INTERRUPTED,
    Overwrite,
    Scheduler,
    Workers,
    _Counter,
    _open_out,
    _print_warnings,
    _record_command,
    _refuse,
    _write_failed,
    _write_report,
    console,
    err_console,
)


def study(
    ctx: typer.Context,
    name: Annotated[
        str, typer.Argument(metavar="NAME", help="built-in study name (see `decktow studies`) or a study TOML file")
    ],
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", metavar="FOLDER", help="output folder  [default: ./decktow-study-NAME]"),
    ] = None,
    workers: Workers = None,
    scheduler: Scheduler = None,
    scheduler_timeout: Annotated[
        float,
        typer.Option(metavar="SECONDS", help="seconds to wait for --scheduler to answer before giving up (exit 2)"),
    ] = 10.0,
    resume: Annotated[bool, typer.Option(help="finish a study: run only the cases without a result")] = False,
    set_: Annotated[
        list[str] | None, typer.Option("--set", metavar="KEY=VALUE", help="override for every case, as for run")
    ] = None,
    figures: Annotated[bool, typer.Option(help="write the comparison figures")] = True,
    timeseries: Annotated[
        bool,
        typer.Option(
            help="write each case's results/<case>.nc (without: only the summaries, faster for large sweeps, "
            "no figures)"
        ),
    ] = True,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar, no table")] = False,
    overwrite: Overwrite = False,
    max_cases: Annotated[int, typer.Option(metavar="N", help="refuse a study with more cases than this")] = 100_000,
    report: Annotated[
        bool, typer.Option("--report", help="also write report.html and reports/<case>.html (offline pages)")
    ] = False,
):
    """Run a parameter study: every case checked first, then run in parallel, each result saved as it ends.

    Exit 0 when every case ran, also when a case stopped on a safety event (status overturned or
    deck_penetration in cases.csv: a result); 1 when a case diverged or raised (status diverged, error)."""
    _record_command(ctx)
    from ..errors import ScenarioError

    if not (math.isfinite(scheduler_timeout) and scheduler_timeout > 0):
        err_console.print(f"[bold red]error:[/] --scheduler-timeout = {scheduler_timeout:g}: the rule is > 0 s.")
        raise typer.Exit(EXIT_BAD_INPUT)
    if max_cases < 1:
        err_console.print(f"[bold red]error:[/] --max-cases = {max_cases}: the rule is >= 1.")
        raise typer.Exit(EXIT_BAD_INPUT)

    try:
        st = _load_study(name, set_ or [], max_cases, quiet, workers)
    except ScenarioError as exc:
        raise _refuse(exc, "the study was refused; no case was run") from None
    except KeyboardInterrupt:
        raise _study_interrupted(name, None) from None
    _print_warnings(st.warnings)
    out = out or Path(f"decktow-study-{st.name}")
    if workers is not None and workers < 1:
        err_console.print(f"[bold red]error:[/] --workers = {workers}: the rule is >= 1.")
        raise typer.Exit(EXIT_BAD_INPUT)
    from ..studies.run import STUDY_OUTPUTS

    expect = [*STUDY_OUTPUTS, *(["figures/*.png"] if figures and timeseries else [])]
    folder = _open_out(ctx, out, overwrite, "study", expect, report)
    from ..io import recording

    with recording(folder):  # the study's files in --out's manifest (a --resume keeps its cases)
        t0 = time.perf_counter()
        outcome = _run_study(
            st,
            folder,
            name,
            out,
            quiet,
            workers=workers,
            scheduler=scheduler,
            resume=resume,
            timeseries=timeseries,
            connect_timeout=scheduler_timeout,
            figures=figures,
        )
        if figures and not timeseries and not quiet:
            console.print("no figures: they are drawn from the cases' time series (--no-timeseries)")
        if report:
            _write_report(out, quiet)
    if not quiet:
        _print_study_done(st, outcome, out, t0)
    if outcome["failed"]:  # a case diverged or raised; a safety stop is a result (exit 0)
        for case, msg in outcome["failed"].items():
            err_console.print(f"[bold red]failed:[/] case {escape(case)}: {escape(str(msg))}")
        raise typer.Exit(EXIT_DIVERGED)


def _run_study(st, folder, name: str, out: Path, quiet: bool, **options) -> dict:
    """run_study with a progress bar; its refusals, Ctrl-C and failures as the study command's messages
    and exit codes (2 refused, 130 interrupted with the command that finishes it, 1 failed)."""
    from ..io import OutFolderError
    from ..studies import StudyError, StudyFailed, StudyInterrupted, run_study

    try:
        with _Counter(f"study {st.name}", "cases", quiet=quiet) as progress:
            return run_study(st, folder, progress=progress, **options)
    except OutFolderError as exc:
        raise _refuse(exc, "a file in the output folder was refused; no case was run") from None
    except StudyError as exc:
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except (StudyInterrupted, KeyboardInterrupt) as stop:
        done = (stop.finished, stop.total) if isinstance(stop, StudyInterrupted) else (0, len(st.cases))
        raise _study_interrupted(name, out, *done) from None
    except StudyFailed as exc:
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_DIVERGED) from None
    except OSError as exc:
        raise _write_failed(out, exc) from None


def _print_study_done(st, outcome: dict, out: Path, t0: float) -> None:
    """The comparison with the paper (when the study has one) and the line of what ran and was written."""
    if outcome["comparison"]:
        console.print(comparison_table(f"{st.name}: decktow against the paper", outcome["comparison"]))
    console.print(
        f"{len(outcome['done'])} case(s) run, {len(outcome['skipped'])} already finished, "
        f"{len(outcome['stopped'])} stopped on a safety event, {len(outcome['failed'])} failed; "
        f"{time.perf_counter() - t0:.1f} s; wrote {out}/: " + ", ".join(outcome["written"])
    )
    for case, msg in outcome["stopped"].items():  # results: the summary up to the stop is in the tables
        console.print(
            f"[bold yellow]safety stop:[/] case {escape(case)}, status {escape(outcome['status'][case])}: "
            f"{escape(str(msg))}; its results up to then are in {escape(str(out))}/results/"
        )


def _load_study(name: str, overrides: list[str], max_cases: int, quiet: bool, workers: int | None):
    """load_study with its case count first and, on a terminal, a progress bar while the cases are checked."""
    from ..studies import load_study

    bar = None

    def progress(checked: int, total: int) -> None:
        nonlocal bar
        if bar is None and checked == 0 and total >= 100 and not quiet:
            console.print(f"checking {total:,} cases ...")
            bar = _Counter("checking", "cases", eta=False).__enter__()  # on a terminal; the checkers are forked
        if bar is not None:
            bar(checked, total)

    try:
        return load_study(name, overrides, max_cases=max_cases, progress=progress, workers=workers)
    finally:
        if bar is not None:
            bar.stop()


def _study_interrupted(name: str, out: Path | None, finished: int = 0, total: int | None = None) -> typer.Exit:
    """Ctrl-C: one line, how many cases finished and the command that finishes the study; exit 130."""
    if out is None or total is None:  # while the cases were validated: nothing was written
        err_console.print("interrupted while the cases were checked; nothing was run or written")
    else:
        err_console.print(
            f"interrupted: {finished} of {total} case(s) finished in {escape(str(out))}/; to run the rest: "
            f"decktow study {escape(name)} --out {escape(str(out))} --resume (with the same --set and "
            "--timeseries choice)",
            soft_wrap=True,
        )
    return typer.Exit(EXIT_INTERRUPTED)
