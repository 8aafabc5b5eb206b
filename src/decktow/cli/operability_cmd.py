"""``decktow operability``: P(violation) per sea condition, the go / no-go envelope and the extremes."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from .common import (
    EXIT_BAD_INPUT,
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


def operability(
    ctx: typer.Context,
    file: Annotated[Path, typer.Argument(metavar="FILE", help="operability study TOML file (docs/operability.md)")],
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", metavar="FOLDER", help="output folder  [default: ./decktow-operability-NAME]"),
    ] = None,
    workers: Workers = None,
    scheduler: Scheduler = None,
    scheduler_timeout: Annotated[
        float, typer.Option(metavar="S", help="seconds to wait for --scheduler to answer before giving up (exit 2)")
    ] = 10.0,
    resume: Annotated[bool, typer.Option(help="continue: run only the realisations without a result")] = False,
    keep_timeseries: Annotated[
        int,
        typer.Option(
            "--keep-timeseries", metavar="N", help="write the Dataset of the first N realisations per condition"
        ),
    ] = 0,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", metavar="KEY=VALUE", help="override for every realisation, as for run"),
    ] = None,
    figures: Annotated[bool, typer.Option(help="write the figures")] = True,
    report: Annotated[
        bool, typer.Option("--report", help="also write OUT/report.html (decktow report; offline, one file)")
    ] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar, no table")] = False,
    overwrite: Overwrite = False,
    max_cases: Annotated[
        int, typer.Option(metavar="N", help="refuse more realisations than this (conditions x realisations)")
    ] = 100_000,
):
    """Operability: P(violation) per sea condition with 95 % intervals, go / no-go envelope, extremes."""
    _record_command(ctx)
    from ..errors import ScenarioError
    from ..operability import load_operability

    for opt, v, low in (
        ("--workers", workers, 1),
        ("--keep-timeseries", keep_timeseries, 0),
        ("--max-cases", max_cases, 1),
    ):
        if v is not None and v < low:  # the options first: nothing read, expanded or run
            err_console.print(f"[bold red]error:[/] {opt} = {v}: the rule is >= {low}.")
            raise typer.Exit(EXIT_BAD_INPUT)
    if not (math.isfinite(scheduler_timeout) and scheduler_timeout > 0):
        err_console.print(f"[bold red]error:[/] --scheduler-timeout = {scheduler_timeout:g}: the rule is > 0 s.")
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        st = load_operability(file, set_ or [], max_cases=max_cases)
    except ScenarioError as exc:
        raise _refuse(exc, "the operability study was refused; nothing was run") from None
    except KeyboardInterrupt:
        err_console.print("interrupted while the conditions were checked; nothing was run or written")
        raise typer.Exit(EXIT_INTERRUPTED) from None
    out = out or Path(f"decktow-operability-{st.name}")
    from ..operability.runner import OPERABILITY_FILES

    folder = _open_out(ctx, out, overwrite, "operability", OPERABILITY_FILES, report)
    t0 = time.perf_counter()
    result = _run_operability(
        st,
        folder,
        out,
        quiet,
        workers=workers,
        scheduler=scheduler,
        resume=resume,
        keep_timeseries=keep_timeseries,
        figures=figures,
        connect_timeout=scheduler_timeout,
    )
    if not quiet:
        _print_operability_done(st, result, out, t0, figures)
    _print_warnings(result.get("warnings", []))
    if report:
        _write_report(out, quiet)


def _run_operability(st, folder, out: Path, quiet: bool, **options) -> dict:
    """run_operability with a progress bar; its refusals (exit 2), a write that fails (1) and Ctrl-C (130)
    as the operability command's messages."""
    from ..io import OutFolderError
    from ..operability import OperabilityError, run_operability

    try:
        with _Counter(
            f"operability {st.name}", "realisations", quiet=quiet, rate="real.", speed_estimate_period=120.0
        ) as progress:
            return run_operability(st, folder, progress=progress, **options)
    except OutFolderError as exc:
        raise _refuse(exc, "a file in the output folder was refused; it was not touched") from None
    except OperabilityError as exc:
        folder.discard_if_empty()  # refused before anything was written (a scheduler that does not answer)
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}", soft_wrap=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as exc:  # a full disk: the finished realisations stay, --resume continues
        raise _write_failed(out, exc) from None
    except KeyboardInterrupt:
        err_console.print(f"interrupted: the finished realisations are in {escape(str(out))}/; --resume continues.")
        raise typer.Exit(EXIT_INTERRUPTED) from None


def _print_operability_done(st, result: dict, out: Path, t0: float, figures: bool) -> None:
    """P(any violation) per condition and the line of what ran and was written."""
    from ..operability.envelope import condition_rows
    from ..tables import operability_table

    rows = [r for r in condition_rows(st, result["records"]) if r["criterion"] == "any"]
    duration = st.conditions[0].scenario.duration
    table = operability_table(f"{st.name}: P(any violation) in {duration:g} s (judged, diverged)", rows)
    console.print(table)
    console.print(
        f"{result['ran']} realisation(s) run; {time.perf_counter() - t0:.1f} s; wrote {out}/: conditions.parquet, "
        "conditions.csv, realisations.parquet, extremes.csv, envelope.nc, report.md"
        + (", events.csv" if "events_csv" in result.get("paths", {}) else "")
        + (", figures/" if figures else "")
    )
