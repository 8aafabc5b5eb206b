"""``decktow validate mujoco``: decktow against MuJoCo on the same scenarios."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from ..tables import validation_tables
from .common import EXIT_BAD_INPUT, EXIT_DIVERGED, Overwrite, _load, _open_out, _refuse, console, err_console

validate_app = typer.Typer(
    add_completion=False,
    rich_markup_mode=None,
    no_args_is_help=True,
    help="Independent checks of decktow against other codes.",
)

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


@validate_app.command("mujoco", short_help="Compare decktow with MuJoCo on the same scenarios.")
def validate_mujoco(
    ctx: typer.Context,
    scenarios: Annotated[
        list[str] | None,
        typer.Argument(metavar="SCENARIO", help="presets or TOML files  [default: three-winch rod-traction]"),
    ] = None,
    out: Annotated[Path, typer.Option("--out", "-o", metavar="FOLDER", help="output folder")] = Path(
        "decktow-validation"
    ),
    duration: Annotated[
        float | None,
        typer.Option(metavar="SECONDS", help="simulated time in s  [default: each scenario's]"),
    ] = None,
    set_: Annotated[
        list[str] | None, typer.Option("--set", metavar="KEY=VALUE", help="override for every scenario, as for run")
    ] = None,
    fine: Annotated[bool, typer.Option(help="also run MuJoCo at time_step/4 (its own discretisation error)")] = True,
    figures: Annotated[bool, typer.Option(help="write the overlay figures")] = True,
    overwrite: Overwrite = False,
):
    """Build each scenario in MuJoCo, run it and decktow, write validation.csv + figures/ into --out.

    Exit 0: every row within its target (1 % on extremes, 2 % normalised RMS on histories); 1: a row
    fails; 2: mujoco is not installed, or a scenario / option was refused.
    """
    from ..validation.mujoco import mujoco_available, validate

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
            _load(s, list(set_ or []) + _duration_overrides(sc, duration), warn=False)
            for s, sc in zip(names, loaded, strict=True)
        ]
    folder = _open_out(ctx, out, overwrite, "validate mujoco", ["validation.csv"])
    t0 = time.perf_counter()
    from ..errors import ScenarioError
    from ..io import recording

    try:
        with recording(folder):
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
