"""End of travel: a winch brakes at min_free_length; a tractor stops at its path end."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from decktow.analysis.metrics import summary
from decktow.physics.drive import end_of_path_speed
from decktow.physics.path import remaining_length
from decktow.physics.winch import end_of_travel_brake
from decktow.scenario.load import load_scenario
from decktow.simulate import simulate

QUIET = ["sea_state=0", "wind.speed=0 m/s", "duration=50 s"]
SHORT_PATH = 'path.control_points=[["0 m", "0 m"], ["30 m", "0 m"]]'


def test_brake_law_closed_form():
    f = end_of_travel_brake.py_func
    # far from the end: the drum's own acceleration
    assert f(3.0, 1.0, 50.0, 3.0, 0.5, 0.05) == (3.0, 0.0)
    # at the stopping profile v = sqrt(2 a (L0 - Lmin)) the brake commands 0 extra; above it, a deceleration
    acc, gov = f(3.0, 1.0 + 0.01, 4.0, 3.0, 0.5, 0.05)
    assert gov == 1.0 and acc == pytest.approx(-0.01 / 0.05)
    # at or below the minimum the drum is held both ways
    assert f(-7.0, -0.2, 2.9, 3.0, 0.5, 0.05) == (pytest.approx(4.0), 1.0)
    assert f(9.0, 0.0, 3.0, 3.0, 0.5, 0.05) == (0.0, 1.0)


def test_end_of_path_speed_and_remaining_length():
    pts = np.array([[0.0, 0.0], [30.0, 40.0]])  # 50 m straight
    rem = remaining_length.py_func
    assert rem(pts, 2, 0.2) == pytest.approx(40.0, rel=1e-12)
    assert rem(pts, 2, 1.1) == pytest.approx(-5.0, rel=1e-12)
    assert rem(pts, 2, -0.1) == pytest.approx(55.0, rel=1e-12)
    # a cubic: against a fine polyline
    cub = np.array([[0.0, 0.0], [20.0, 10.0], [30.0, -10.0], [60.0, 0.0]])
    u = np.linspace(0.3, 1.0, 20001)
    xy = np.array([[*_bez(cub, ui)] for ui in u])
    assert rem(cub, 4, 0.3) == pytest.approx(np.sum(np.hypot(*np.diff(xy, axis=0).T)), rel=1e-4)
    v = end_of_path_speed.py_func
    assert v(1.0, 10.0, 0.2) == 1.0
    assert v(1.0, 0.9, 0.5) == pytest.approx(math.sqrt(0.9))
    assert v(1.0, -0.3, 0.5) == 0.0
    assert v(-1.0, -0.3, 0.5) == -1.0  # a reverse set point is not limited


def _bez(p, u):
    n = len(p) - 1
    b = [math.comb(n, i) * u**i * (1 - u) ** (n - i) for i in range(n + 1)]
    return tuple(np.asarray(b) @ p)


@pytest.fixture(scope="module")
def long_winch_run():
    return simulate("three-winch", ["duration=120 s"])


def test_winch_brakes_at_min_free_length(long_winch_run):
    ds = long_winch_run.data
    lmin = load_scenario("three-winch").winches[0].control.min_free_length
    assert lmin == 3.0
    free = ds.rope_free_length.sel(winch="front").values
    assert free.min() >= lmin - 0.01  # without the brake it reeled in to 1.4 m
    assert free.min() <= lmin + 0.01  # and it does reach the end
    t = ds.time.values
    drum = ds.drum_speed.sel(winch="front").values
    assert np.abs(drum[t > 80.0]).max() < 1e-6  # held
    nose = ds.gear_force.sel(gear="gear_1").values
    assert nose.max() < 65e3  # 85-89 kN without the brake; the traction stage peaks near 50 kN
    assert ds.rope_tension.sel(winch="front").values.max() < 60e3  # below the motor's rated pull
    s = summary(ds)["winch_end_of_travel_s"]
    assert s["rear_1"] is None and s["rear_2"] is None
    assert 65.0 < s["front"] < 75.0
    flag = ds.winch_end_of_travel.sel(winch="front").values
    assert flag[t >= s["front"]].all()  # once braked it stays braked (no capstan slip here)


def test_baseline_winch_never_brakes():
    ds = simulate("three-winch").data
    assert not ds.winch_end_of_travel.values.any()
    assert summary(ds)["winch_end_of_travel_s"] == {"front": None, "rear_1": None, "rear_2": None}


@pytest.mark.parametrize("decel", [0.2, 0.1])
def test_tractor_stops_at_path_end(decel):
    ds = simulate(
        "rod-traction",
        [SHORT_PATH, *QUIET, f"tractors.tractor.drive.deceleration={decel}"],
    ).data
    t = ds.time.values
    v = ds.tractor_speed.values[:, 0]
    sp = ds.tractor_speed_setpoint.values[:, 0]
    rem = ds.path_remaining_length.values[:, 0]
    i0 = np.flatnonzero((t > 5.0) & (sp < 0.999 * sp.max()))[0]  # the set point starts to fall
    assert rem[i0] == pytest.approx(v[i0] ** 2 / (2 * decel), abs=0.05)
    i1 = i0 + np.flatnonzero(v[i0:] < 0.01)[0]  # the tractor has stopped
    assert rem[i0] - rem[i1] == pytest.approx(v[i0] ** 2 / (2 * decel), rel=0.12)
    assert rem.min() > -0.4  # past the end by less than 0.4 m
    assert np.abs(v[t > 40.0]).max() < 0.02  # settling (the speed loop creeps back within 0.3 m of the end)
    assert ds.attrs["complete"]


def test_rod_baseline_does_not_reach_its_path_end():
    ds = simulate("rod-traction").data
    assert ds.path_remaining_length.values.min() > 200.0
    sp = ds.tractor_speed_setpoint.values[ds.time.values > 2.01]
    assert np.all(sp == sp.max())  # the end-of-path limit never acts


@pytest.mark.parametrize(
    "key, value",
    [
        ("winches.front.control.min_free_length", "-1 m"),
        ("winches.front.control.min_free_length", "0 m"),
        ("winches.front.control.deceleration", "0 m/s**2"),
        ("winches.front.control.deceleration", "-0.5 m/s**2"),
    ],
)
def test_winch_refusals(key, value):
    with pytest.raises((ValidationError, ValueError)):
        load_scenario("three-winch", [f"{key}={value}"])


@pytest.mark.parametrize("value", ["0 m/s**2", "-0.2 m/s**2"])
def test_drive_deceleration_refusal(value):
    with pytest.raises((ValidationError, ValueError)):
        load_scenario("rod-traction", [f"tractors.tractor.drive.deceleration={value}"])
