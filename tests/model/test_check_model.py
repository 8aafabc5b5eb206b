"""check_model: compile_model's checks without the model (a study's up-front check of its cases).

It must refuse exactly what compile_model refuses, with the same messages, and check the time step
against the same stiff modes (computed from the same initial states: the ones it leaves out, the paths'
u, are read by no mode).
"""

from __future__ import annotations

import numpy as np
import pytest

from decktow.model import compile as C
from decktow.model.elements import BLOCKS, Build
from decktow.scenario.load import ScenarioError, load_scenario, preset_names


def _full_modes(sc):
    """The stiff modes from compile_model's own steps: every block compiled, every initial state."""
    build = Build(sc)
    for blk in BLOCKS:
        blk.compile(build)
    y0 = np.zeros(len(build.state_names))
    for blk in BLOCKS:
        if hasattr(blk, "initial"):
            blk.initial(build, y0)
    return [m for blk in BLOCKS if hasattr(blk, "modes") for m in blk.modes(build, y0)], build


def _outcome(fn, sc):
    try:
        fn(sc)
    except ScenarioError as exc:
        return exc.messages
    return []


ACCEPTED = [(p, []) for p in preset_names()] + [
    ("three-winch", ['ship.roll.amplitude="9 deg"', 'ship.roll.period="7 s"', 'ship.roll.phase="40 deg"']),
    ("three-winch", ['initial_state="touching"', 'ship.pitch.amplitude="3 deg"']),
    ("rod-traction", ["sea_state=4", 'tractors.tractor.mass="9000 kg"']),
    ("secured-helicopter", ['tie_downs.front_left.pretension="8 kN"', "sea_state=5"]),
]


@pytest.mark.parametrize(("preset", "overrides"), ACCEPTED)
def test_check_model_checks_the_same_modes_as_compile_model(preset, overrides):
    sc = load_scenario(preset, overrides)
    modes, build = _full_modes(sc)
    assert C.check_model(sc) == modes
    C.compile_model(sc)  # accepted by both
    if preset.startswith("rod"):  # a path's initial u (left out by check_model) is set and read by no mode
        assert build.names["path"] and "path" in C.block_kinds_skipped_by_check_model()


REFUSED = [
    ("three-winch", ['time_step="10 ms"', 'output_step="20 ms"']),  # RK4 on a tire mode
    ("three-winch", ['winches.front.rope.axial_stiffness="2.23e9 N"']),  # RK4 on a rope at its free length
    ("secured-helicopter", ['tie_downs.front_left.stiffness="5e9 N/m"']),  # RK4 on a chain
    ("rod-traction", ['tow_bars.tow_bar.stiffness="1e11 N/m"']),  # RK4 on the tow bar
    ("three-winch", ['duration="1e9 s"', 'output_step="20 ms"']),  # passes the checks (budget is elsewhere)
]


@pytest.mark.parametrize(("preset", "overrides"), REFUSED)
def test_check_model_refuses_as_compile_model(preset, overrides):
    sc = load_scenario(preset, overrides)
    assert _outcome(C.check_model, sc) == _outcome(C.compile_model, sc)


def test_some_refusals_are_refusals():
    """The refusal cases above do refuse (so the comparison is not of two empty lists only)."""
    refused = [_outcome(C.check_model, load_scenario(p, o)) for p, o in REFUSED]
    assert sum(1 for m in refused if m and "RK4" in m[0]) >= 3


def test_a_placement_refusal_is_the_same(monkeypatch):
    """The placement's refusal (the body cannot sit on its gears) comes from check_model too."""
    from decktow.model.elements import body as BODY

    sc = load_scenario("three-winch", ['initial_state="touching"'])  # placed by iteration (static: at once)
    # a solver that never moves the body: the placement's iteration does not converge
    monkeypatch.setattr(BODY.np.linalg, "lstsq", lambda P, r, rcond=None: (np.zeros(P.shape[1]), None, None, None))
    msgs = _outcome(C.check_model, sc)
    assert msgs and "cannot place the body" in msgs[0]
    assert msgs == _outcome(C.compile_model, sc)
