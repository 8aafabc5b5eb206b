"""What every group of the analytic set shares: the group names, the row, running decktow on a case."""

from __future__ import annotations

import dataclasses

import numpy as np

GROUP_STATIC = "Static gear loads"
GROUP_MODES = "Strut-tire natural frequencies"
GROUP_FREE = "Free rigid body"
GROUP_CAPSTAN = "Capstan ratio"
GROUPS = (GROUP_STATIC, GROUP_MODES, GROUP_FREE, GROUP_CAPSTAN)

_CALM = [
    "ship.roll.amplitude=0",
    "ship.pitch.amplitude=0",
    "ship.heave.amplitude=0",
    "ship.speed=0",
    "wind.speed=0",
]


def _row(group, quantity, element, decktow, closed_form, unit, tolerance, note="", relative_difference=None):
    decktow = float(decktow)
    closed_form = float(closed_form)
    if relative_difference is None:
        relative_difference = abs(decktow - closed_form) / abs(closed_form)
    relative_difference = float(relative_difference)
    ok = bool(np.isfinite(decktow) and np.isfinite(relative_difference) and relative_difference <= tolerance)
    return {
        "group": group,
        "quantity": quantity,
        "element": element,
        "decktow": decktow,
        "closed_form": closed_form,
        "unit": unit,
        "relative_difference": relative_difference,
        "tolerance": float(tolerance),
        "pass": ok,
        "note": note,
    }


def _run(scenario, y0=None):
    """Compile and run a scenario (optionally from another initial state); (model, Dataset)."""
    from ...model.compile import compile_model
    from ...result import build_dataset
    from ...simulate import run_kernel

    model = compile_model(scenario)
    if y0 is not None:  # frozen like compile_model's y0: the kernel's cached signature, no recompilation
        y0 = np.array(y0, dtype=float)
        y0.setflags(write=False)
        model = dataclasses.replace(model, y0=y0)
    rec, rec_state, ns, status, element, t_stop = run_kernel(model)
    if status != 0:
        raise RuntimeError(
            f"{scenario.name}: run stopped at t = {t_stop} s, status {status}, {model.element_name(element)}"
        )
    ds = build_dataset(model, scenario, rec, rec_state, ns, complete=True, message="complete")
    return model, ds


def _winch_aircraft_calm(*overrides, initial_state, duration, time_step, output_step, keep_winches=False):
    """The three-winch preset's aircraft on a motionless deck, no wind, no path (and no ropes unless
    ``keep_winches``); tests/validation/conftest.calm_scenario."""
    import decktow

    ov = _CALM + [
        f"duration={float(duration)!r}",
        f'initial_state="{initial_state}"',
        f"time_step={float(time_step)!r}",
        f"output_step={float(output_step)!r}",
        *overrides,
    ]
    if not any(o.startswith("traction_start=") for o in overrides):
        ov.append("traction_start=0")
    sc = decktow.load_scenario("three-winch", overrides=ov)
    update = {"path": None} if keep_winches else {"winches": [], "path": None}
    return sc.model_copy(update=update)
