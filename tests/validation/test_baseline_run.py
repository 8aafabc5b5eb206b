"""The shipped three-winch baseline (winch paper section 3) as a whole: it runs to the end with
finite outputs, and the front rope takes up the pull when traction starts (Fig. 12: ~0 N during
the self-balance stage, a surge to tens of kN at its end)."""

from __future__ import annotations

import numpy as np
import pytest

import decktow


@pytest.fixture(scope="module")
def baseline():
    return decktow.simulate("three-winch")


def test_baseline_runs_to_the_end(baseline):
    ds = baseline.data
    assert baseline.complete, baseline.message
    assert baseline.message == "complete"
    assert ds.attrs["complete"] == 1
    sc = baseline.scenario
    assert float(ds.time[-1]) == pytest.approx(sc.duration, abs=sc.output_step)
    for name, var in ds.data_vars.items():
        assert np.isfinite(var.values.astype(float)).all(), name


def test_front_rope_slack_before_traction_and_loaded_after(baseline):
    ds = baseline.data
    ts = ds.attrs["traction_start_s"]
    assert ts == pytest.approx(baseline.scenario.traction_start)
    front = ds.rope_tension.sel(winch="front")
    t = ds.time.values
    # ropes start taut at zero tension
    assert float(front.isel(time=0)) == pytest.approx(0.0, abs=1e-6)
    before = front.values[t < ts]
    after = front.values[(t >= ts) & (t <= ts + 2.0)]
    print(f"front rope: max before traction {before.max():.1f} N, max within 2 s after {after.max():.1f} N")
    assert np.abs(before).max() < 1_000.0  # ship motion only: measured ~300 N
    assert after.max() > 10_000.0  # measured ~41 kN at 0.1 s after the start
    # the winch is braked before the start: its drum does not turn
    assert np.abs(ds.drum_speed.sel(winch="front").values[t < ts]).max() == 0.0
    assert ds.drum_speed.sel(winch="front").values[t > ts + 1.0].max() > 0.5


def test_baseline_moves_the_aircraft_along_the_path(baseline):
    """Section 3 (Fig. 14a): the CG travels ~46 m in x during the traction stage."""
    ds = baseline.data
    x = ds.cg_position.sel(axis="x")
    ts = ds.attrs["traction_start_s"]
    assert abs(float(x.sel(time=ts, method="nearest"))) < 0.1
    assert 30.0 < float(x.isel(time=-1)) < 60.0
    assert not ds.off_ground.values.any()


def test_winches_hold_their_set_points(baseline):
    """Section 3.1: the rear winches pay out at F1 = F2 = 9000 N (tension mode); the front winch
    reels in at the collecting-rope speed 5 km/h (PI speed mode, Eq. 24: e = y_s - y -> 0)."""
    ds = baseline.data
    sc = baseline.scenario
    ts = ds.attrs["traction_start_s"]
    late = ds.sel(time=slice(ts + 10.0, None))
    for w in sc.winches:
        if w.control.mode == "tension":
            mean = float(late.rope_tension.sel(winch=w.name).mean())
            print(f"{w.name}: mean tension {mean:.1f} N, set point {w.control.tension:.1f} N")  # measured 9000.4
            assert mean == pytest.approx(w.control.tension, rel=0.01)
        else:
            speed = float(late.drum_speed.sel(winch=w.name).mean())
            print(f"{w.name}: mean reel-in speed {speed:.4f} m/s, set point {w.control.speed:.4f} m/s")  # 1.3752
            assert speed == pytest.approx(w.control.speed, rel=0.03)
    assert not ds.capstan_slip.values.any()  # 80 kN holding capacity above every tension
