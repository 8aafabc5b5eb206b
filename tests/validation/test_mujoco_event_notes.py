"""decktow and its MuJoCo twin log the same events, notes included: a second tractor stop is logged by both as
not applied, and an event due at the final step is applied by both before the last sample."""

from __future__ import annotations

import json

import numpy as np
import pytest

import decktow
from decktow.validation import mujoco as check
from decktow.validation.mujoco import comparison


@pytest.fixture(scope="module")
def _mujoco():
    return pytest.importorskip("mujoco", reason="the MuJoCo check needs `pip install '.[validation]'` (package mujoco)")


def _runs(name, overrides, duration):
    sc = comparison._with_duration(decktow.load_scenario(name, overrides), duration)
    assert check.unmodelled(sc) == []
    runs = {}
    rows = check.compare(sc, fine=False, _runs=runs)
    assert rows and all(r["pass"] for r in rows), [r for r in rows if not r["pass"]]
    return sc, runs


def _logs(sc, runs):
    """The two logs, each entry's name, action, time and note."""

    def key(e):
        return e["name"], e["action"], e["time_s"], e.get("note")

    decktow_log = decktow.simulate(sc).summary["events"]
    assert json.loads(runs["decktow"].attrs["events"]) == decktow_log
    return [key(e) for e in decktow_log], [key(e) for e in json.loads(runs["mujoco"].attrs["events"])]


def test_a_second_tractor_stop_is_logged_alike_not_applied(_mujoco):
    stops = (
        'events=[{name="estop", element="tractors.tractor", action="stop", deceleration="1 m/s**2", at="3 s"}, '
        '{name="again", element="tractors.tractor", action="stop", deceleration="2 m/s**2", at="3.5 s"}]'
    )
    sc, runs = _runs("rod-traction", [stops], 5.0)
    ours, twin = _logs(sc, runs)
    assert (
        ours
        == twin
        == [
            ("estop", "stop", 3.0, None),
            ("again", "stop", 3.5, "not applied: the tractor is stopping already"),
        ]
    )
    # the first stop's ramp goes on, at 1 m/s^2, not 2 (the twin's rows above agree with it)
    ds = runs["decktow"]
    t, setpoint = ds.time.values, ds.tractor_speed_setpoint.sel(drive="tractor").values
    v0 = setpoint[np.searchsorted(t, 3.0 - 1e-9) - 1]
    at = np.searchsorted(t, 3.6 - 1e-9)
    assert setpoint[at] == pytest.approx(v0 - 1.0 * (t[at] - 3.0), abs=1e-9)


def test_an_event_at_the_final_step_is_applied_alike(_mujoco):
    part = 'events=[{name="front_parts", element="winches.front", action="break", at="4.999 s"}]'
    sc, runs = _runs("three-winch", ["traction_start=1 s", part], 5.0)
    ours, twin = _logs(sc, runs)
    assert ours == twin == [("front_parts", "break", 5.0, None)]
    for side in ("decktow", "mujoco"):
        front = runs[side].rope_tension.sel(winch="front").values
        assert front[-2] > 1e3 and front[-1] == 0.0, side
