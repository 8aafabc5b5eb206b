"""``decktow run``: one scenario simulated with a progress bar and Ctrl-C, its files written into --out."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from ..tables import _summary_table, fatigue_table
from .common import (
    EXIT_BAD_INPUT,
    EXIT_DIVERGED,
    EXIT_INTERRUPTED,
    EXIT_OVERTURNED,
    Overwrite,
    _load,
    _open_out,
    _print_report,
    _print_warnings,
    _record_command,
    _refuse,
    _write_failed,
    console,
    err_console,
)
from .progress import kernel_progress

PROGRESS_AFTER_S = 1.0  # a run's progress bar appears once its kernel has run this long


def _check_budget(sc, max_memory: str | None, max_steps: str | None):
    """The model's numeric checks and the run's work and memory budget, before anything is written;
    returns the compiled model (the run uses it: compiled once)."""
    from ..errors import ScenarioError
    from ..model.compile import compile_model
    from ..simulate import check_budget

    try:  # the RK4 stability of the step, then the budget: refused before any step is taken
        model = compile_model(sc)
        check_budget(model, max_memory, max_steps)
    except ScenarioError as exc:
        raise _refuse(exc) from None
    return model


def _kernel_progress(sc, quiet: bool):
    """The run's progress bar of simulated time (:func:`.progress.kernel_progress`) on this module's console."""
    return kernel_progress(console, sc.duration, quiet, PROGRESS_AFTER_S)


def _interrupted(what: str) -> typer.Exit:
    err_console.print(f"[bold red]interrupted:[/] {what}")
    return typer.Exit(EXIT_INTERRUPTED)


def _simulate(model, quiet: bool, max_memory: str | None, max_steps: str | None, folder):
    """simulate with progress and Ctrl-C: an interrupted run returns its partial Result; Ctrl-C before
    the first step (numba compiling or loading the kernel) or after the kernel, while the Dataset is
    built, ends with exit 130, nothing written (an --out folder made for the run removed again)."""
    from ..errors import ScenarioError
    from ..simulate import simulate

    try:
        with _kernel_progress(model.scenario, quiet) as progress:
            return simulate(model, progress=progress, interruptible=True, max_memory=max_memory, max_steps=max_steps)
    except ScenarioError as exc:
        folder.discard_if_empty()
        raise _refuse(exc) from None
    except KeyboardInterrupt:
        folder.discard_if_empty()
        raise _interrupted(
            "before any result was written (before the first step, or while building them); nothing was written"
        ) from None


def _check_dpi(dpi: float | None) -> None:
    """--dpi refused (exit 2) before anything runs unless a resolution in the figures' range."""
    if dpi is not None and not (math.isfinite(dpi) and 50 <= dpi <= 600):  # decktow.plots.figures.DPI_RANGE
        err_console.print(f"[bold red]error:[/] --dpi = {dpi:g}: the rule is a resolution from 50 to 600 dpi.")
        raise typer.Exit(EXIT_BAD_INPUT)


def _write_run(result, folder, figures: bool, report: bool, dpi: float | None = None) -> dict:
    """Write the run's files into --out, recorded in its manifest (earlier files not written again are
    removed). Exit 1 when they cannot be written (no summary.json then, the manifest says incomplete),
    2 when one would replace a file decktow did not write, 130 on Ctrl-C (the files written until then
    stay)."""
    from ..io import OutFolderError, recording
    from ..plots.names import figure_renderers

    try:
        with recording(folder):  # the report too, under the same lock and manifest
            paths = result.to_files(folder, figures=figures, figure_workers=figure_renderers(), dpi=dpi)
            if report:
                from ..report import write_report

                paths["report"] = write_report(folder.path)
        return paths
    except OutFolderError as exc:
        raise _refuse(exc, "a file in the output folder was refused; it was not touched") from None
    except OSError as exc:
        raise _write_failed(folder.path, exc) from None
    except KeyboardInterrupt:
        raise _interrupted(
            f"while writing into {escape(str(folder.path))}; the files written until then stay"
        ) from None


def _kernel_speed(result) -> str:
    """How fast the kernel's steps ran (without compiling or loading it); the time numba spent compiling it
    named only when it compiled in this process (a kernel loaded from numba's cache is not)."""
    run_s = result.wall_time_s - result.kernel_load_s
    speed = f"{result.scenario.duration / run_s:,.0f}x real time" if run_s > 0 else "no step"
    if result.kernel_compiled:
        return f"{result.kernel_load_s:.1f} s of it compiling the numba kernel, cached for the next runs; {speed}"
    return speed


def _exit_code(result) -> int:
    """The exit code of an incomplete run (docs/reference/exit-codes.md)."""
    if result.status == "interrupted":
        return EXIT_INTERRUPTED
    from ..result import SAFETY_STOPS

    return EXIT_OVERTURNED if result.status in SAFETY_STOPS else EXIT_DIVERGED


def run(
    ctx: typer.Context,
    scenario: Annotated[str, typer.Argument(metavar="SCENARIO", help="preset name or TOML file")] = "three-winch",
    out: Annotated[Path, typer.Option("--out", "-o", metavar="FOLDER", help="output folder")] = Path("decktow-out"),
    set_: Annotated[
        list[str] | None, typer.Option("--set", metavar="KEY=VALUE", help='override: ship.roll.amplitude="9.1 deg"')
    ] = None,
    figures: Annotated[bool, typer.Option(help="write figures/*.png")] = True,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar, no summary table")] = False,
    overwrite: Overwrite = False,
    max_memory: Annotated[
        str | None,
        typer.Option(
            metavar="SIZE",
            help="memory limit: a size (8 GB) or a share of the available memory (80%)  [default: 50%]",
        ),
    ] = None,
    max_steps: Annotated[
        str | None, typer.Option(metavar="N", help="limit on the RK4 steps of the run  [default: 1e8]")
    ] = None,
    report: Annotated[bool, typer.Option("--report", help="also write report.html (one offline page)")] = False,
    dpi: Annotated[
        float | None, typer.Option(metavar="DPI", help="resolution of figures/*.png, 50 to 600  [default: 100]")
    ] = None,
):
    """Simulate a scenario and write results.nc, summary.json, scenario.toml and figures/ into --out."""
    _record_command(ctx)
    _check_dpi(dpi)
    sc = _load(scenario, set_)
    model = _check_budget(sc, max_memory, max_steps)
    from ..result import run_files

    folder = _open_out(ctx, out, overwrite, "run", run_files(figures), report)
    t0 = time.perf_counter()
    if not quiet:
        console.print(f"simulating [bold]{sc.name}[/] ({sc.duration:g} s at dt = {sc.time_step * 1e3:g} ms) ...")
    result = _simulate(model, quiet, max_memory, max_steps, folder)
    paths = _write_run(result, folder, figures, report, dpi)
    wall = time.perf_counter() - t0
    if not quiet:
        console.print(_summary_table(result.summary))
        if (ft := fatigue_table(result.summary)) is not None:
            console.print(ft)
        for caveat in result.summary.get("verdict", {}).get("caveats", []):
            console.print(f"[bold]caveat:[/] {escape(caveat)}", soft_wrap=True)
        console.print(f"kernel {result.wall_time_s:.3f} s ({_kernel_speed(result)}); total {wall:.2f} s")
        console.print(
            f"wrote {paths['results']}, {paths['summary'].name}, {paths['scenario'].name}"
            + (", figures/" if figures else "")
        )
    _print_warnings(result.summary.get("warnings", []))
    if report and not quiet:
        _print_report(paths["report"])
    if not result.complete:
        err_console.print(
            f"[bold red]incomplete:[/] {escape(result.message)}; results up to that time were written "
            "with complete: false"
        )
        raise typer.Exit(_exit_code(result))
