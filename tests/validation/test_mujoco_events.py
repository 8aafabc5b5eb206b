"""decktow against MuJoCo on scenarios with timed events: the twin applies each action itself
(validation/mujoco/events.py) at the step decktow applies it, and the two runs agree within the check's own
targets (1 % on every extreme, 2 % normalised RMS on every history) and, tighter, within AGREEMENT on every
extreme and history (measured: 1.0e-8 or less on every case, docs/validation.md "Events"); each action the
twin models, left out (a no-op), makes the check's own comparison fail.

Each case runs 5 s (8 s for the tractor) at the scenario's time step, about a second of MuJoCo each; the
rope break is also compared at a quarter step over a longer run (slow).
"""

from __future__ import annotations

import importlib
import json

import numpy as np
import pytest
from typer.testing import CliRunner

import decktow
from decktow.cli import app
from decktow.scenario.schema import Scenario
from decktow.validation import mujoco as check
from decktow.validation.mujoco import comparison
from decktow.validation.mujoco import events as mjevents
from mujoco_rows import check_rows

T_BREAK = 3.0
ROPE_BREAK = [
    "traction_start=1 s",
    f'events=[{{name="front_parts", element="winches.front", action="break", at="{T_BREAK} s"}}]',
]
BAR_BREAK = ['events=[{name="bar_breaks", element="tow_bars.tow_bar", action="break", at="4 s"}]']
CHAINS_OFF = [
    'events=[{name="chain_off", element="tie_downs.front_left", action="release", at="2 s"}, '
    '{name="chain_parts", element="tie_downs.rear_right", action="break", at="3 s"}]'
]
# the winch baseline with a gust (at 1.501 s: applied at the step boundary after it, 1.504 s), a tension drum
# braked then pulling again, a drum let run free, a new reel-in speed, the speed drum braked (its PID held)
# and under its controller again, and a main wheel braked for half a second
WINCH_ACTIONS = [
    "traction_start=1 s",
    'events=[{name="gust", element="wind", action="gust", speed="15 m/s", rise="0.5 s", duration="2 s", '
    'at="1.501 s"}, '
    '{name="rear_1_holds", element="winches.rear_1", action="brake", at="2 s"}, '
    '{name="front_slower", element="winches.front", action="set", speed="0.8 m/s", at="2.5 s"}, '
    '{name="rear_2_free", element="winches.rear_2", action="release", at="3 s"}, '
    '{name="rear_1_pulls", element="winches.rear_1", action="set", tension="12 kN", at="3.5 s"}, '
    '{name="front_holds", element="winches.front", action="brake", at="3.8 s"}, '
    '{name="gear_2_brake", element="aircraft.gears.gear_2", action="brake", at="4 s"}, '
    '{name="gear_2_off", element="aircraft.gears.gear_2", action="release", at="4.5 s"}, '
    '{name="front_on", element="winches.front", action="set", speed="1 m/s", at="4.6 s"}]',
]
# the secured helicopter: a chain off and a nose-wheel brake set at t = 0 (on the start state), the chain
# hooked on again at 2 kN between two steps (at 1.0013 s: from 1.004 s), a main-wheel brake let go
PARKED_ACTIONS = [
    'events=[{name="off", element="tie_downs.front_left", action="release", at="0 s"}, '
    '{name="nose_brake", element="aircraft.gears.gear_1", action="brake", at="0 s"}, '
    '{name="on", element="tie_downs.front_left", action="attach", pretension="2 kN", at="1.0013 s"}, '
    '{name="main_free", element="aircraft.gears.gear_2", action="release", at="2 s"}]'
]
# the rod baseline: a step gust from astern, an emergency stop at 1 m/s^2, then on again at 0.8 m/s
TRACTOR_ACTIONS = [
    'events=[{name="step_gust", element="wind", action="gust", speed="10 m/s", shape="step", duration="1 s", '
    'direction="0 deg", at="2.5 s"}, '
    '{name="stop", element="tractors.tractor", action="stop", deceleration="1 m/s**2", at="3.3 s"}, '
    '{name="again", element="tractors.tractor", action="set", speed="0.8 m/s", at="5.5 s"}]',
]


#: the largest relative difference accepted on any extreme or history: the cases measure 1.0e-8 at most (the
#: helicopter's gear force range with events at the start and between steps), so a hundredfold margin
AGREEMENT = 1e-6


def _same_events(runs, sc, logged=None):
    """MuJoCo applied every event (``logged``: how many decktow logs, default all), at the time decktow's log
    gives it, and left out those decktow leaves out (an event on a broken element)."""
    log = decktow.simulate(sc).summary["events"]  # decktow's log of the same run
    assert len(log) == (len(sc.events) if logged is None else logged)
    applied = json.loads(runs["mujoco"].attrs["events"])

    def key(e):
        return e["name"], e["action"], e["time_s"], e.get("note")

    assert [key(e) for e in applied] == [key(e) for e in log]


def _compare(name, overrides, duration, fine=False):
    sc = comparison._with_duration(decktow.load_scenario(name, overrides), duration)
    assert check.unmodelled(sc) == []
    runs = {}
    rows = check.compare(sc, fine=fine, _runs=runs)
    return sc, rows, runs


@pytest.fixture(scope="module")
def _mujoco():
    return pytest.importorskip("mujoco", reason="the MuJoCo check needs `pip install '.[validation]'` (package mujoco)")


def test_a_rope_that_parts_at_a_time_agrees_and_carries_nothing_after(_mujoco):
    sc, rows, runs = _compare("three-winch", ROPE_BREAK, 5.0)
    check_rows(rows, AGREEMENT)
    _same_events(runs, sc)
    for side in ("decktow", "mujoco"):
        ds = runs[side]
        t, front = ds.time.values, ds.rope_tension.sel(winch="front").values
        assert front[t < T_BREAK].max() > 20e3, side  # it carried the pull until it parted
        assert np.all(front[t >= T_BREAK - 1e-9] == 0.0), side  # exactly nothing from the break's step on
        assert ds.rope_tension.sel(winch="rear_1").values[-1] > 1e3  # the others still pull
    np.testing.assert_allclose(runs["mujoco"].cg_position.values, runs["decktow"].cg_position.values, atol=1e-8)


def test_an_event_on_a_parted_rope_is_left_out_on_both_sides(_mujoco):
    """A set point and a second break after the rope parted: decktow logs the set as not applied and the second
    break not at all; the twin does the same, and nothing changes after the break."""
    overrides = ROPE_BREAK[:1] + [
        'events=[{name="front_parts", element="winches.front", action="break", at="2.5 s"}, '
        '{name="front_slower", element="winches.front", action="set", speed="0.8 m/s", at="3 s"}, '
        '{name="front_again", element="winches.front", action="break", at="3.5 s"}]'
    ]
    sc, rows, runs = _compare("three-winch", overrides, 5.0)
    check_rows(rows, AGREEMENT)
    _same_events(runs, sc, logged=2)
    applied = json.loads(runs["mujoco"].attrs["events"])
    assert applied[1]["note"] == "not applied: the element has broken"
    t = runs["mujoco"].time.values
    assert np.all(runs["mujoco"].rope_tension.sel(winch="front").values[t >= 2.5 - 1e-9] == 0.0)


def test_a_tow_bar_that_breaks_agrees_and_carries_nothing_after(_mujoco):
    sc, rows, runs = _compare("rod-traction", BAR_BREAK, 5.0)
    check_rows(rows, AGREEMENT)
    _same_events(runs, sc)
    for side in ("decktow", "mujoco"):
        ds = runs[side]
        t, axial = ds.time.values, ds.towbar_force.sel(component="axial").values
        assert np.abs(axial[t < 4.0]).max() > 3e3, side
        assert np.all(ds.towbar_force.values[t >= 4.0 - 1e-9] == 0.0), side


def test_chains_released_and_broken_agree(_mujoco):
    sc, rows, runs = _compare("secured-helicopter", CHAINS_OFF, 5.0)
    check_rows(rows, AGREEMENT)
    _same_events(runs, sc)
    for side in ("decktow", "mujoco"):
        ds, t = runs[side], runs[side].time.values
        for chain, at in (("front_left", 2.0), ("rear_right", 3.0)):
            tension = ds.tie_down_tension.sel(tie_down=chain).values
            assert tension[t < at].max() > 4e3 and np.all(tension[t >= at - 1e-9] == 0.0), (side, chain)


def test_a_chain_hooked_on_later_agrees(_mujoco):
    """A chain without a length, hooked on at 2.5 s at 2 kN: nothing before, its pretension from then (the
    twin takes the fittings' distance at the attach from MuJoCo's own state)."""
    d = decktow.load_scenario("secured-helicopter", ['duration="5 s"']).model_dump()
    next(c for c in d["tie_downs"] if c["name"] == "front_left")["pretension"] = None
    d["events"] = [
        {"name": "hook", "element": "tie_downs.front_left", "action": "attach", "at": 2.5, "pretension": 2000.0}
    ]
    sc = Scenario.model_validate(d)
    assert check.unmodelled(sc) == []
    runs = {}
    rows = check.compare(sc, fine=False, _runs=runs)
    check_rows(rows, AGREEMENT)
    assert [(e["name"], e["time_s"]) for e in json.loads(runs["mujoco"].attrs["events"])] == [("hook", 2.5)]
    for side in ("decktow", "mujoco"):
        ds, t = runs[side], runs[side].time.values
        tension = ds.tie_down_tension.sel(tie_down="front_left").values
        assert np.all(tension[t < 2.5 - 1e-9] == 0.0) and tension[t >= 2.5 - 1e-9][0] > 1e3, side
    np.testing.assert_allclose(
        runs["mujoco"].tie_down_tension.values, runs["decktow"].tie_down_tension.values, rtol=1e-7, atol=1e-3
    )


def test_winch_brakes_releases_set_points_a_gust_and_a_parking_brake_agree(_mujoco):
    sc, rows, runs = _compare("three-winch", WINCH_ACTIONS, 5.0)
    check_rows(rows, AGREEMENT)
    _same_events(runs, sc)
    ds = runs["decktow"]
    t = ds.time.values
    held = (t >= 2.0) & (t < 3.5)
    assert ds.rope_tension.sel(winch="rear_1").values[held].max() > 20e3  # the held drum takes the pull
    assert ds.drum_speed.sel(winch="rear_1").values[held].max() == 0.0
    assert np.abs(ds.drum_speed.sel(winch="rear_2").values[t > 3.2]).max() > 0.1  # free: it runs out
    assert ds.drum_speed.sel(winch="front").values[(t >= 3.8) & (t < 4.6)].max() == 0.0
    log = {e["name"]: e["time_s"] for e in decktow.simulate(sc).summary["events"]}
    assert log["gust"] == pytest.approx(1.504, abs=1e-12)


def test_events_at_the_start_and_between_steps_agree(_mujoco):
    sc, rows, runs = _compare("secured-helicopter", PARKED_ACTIONS, 3.0)
    check_rows(rows, AGREEMENT)
    _same_events(runs, sc)
    for side in ("decktow", "mujoco"):
        ds, t = runs[side], runs[side].time.values
        chain = ds.tie_down_tension.sel(tie_down="front_left").values
        assert np.all(chain[t < 1.004 - 1e-9] == 0.0) and chain[t >= 1.004 - 1e-9].max() > 1e3, side


@pytest.mark.slow
def test_a_tractor_stop_its_restart_and_a_step_gust_agree(_mujoco):
    sc, rows, runs = _compare("rod-traction", TRACTOR_ACTIONS, 8.0)
    check_rows(rows, AGREEMENT)
    _same_events(runs, sc)
    ds = runs["decktow"]
    t, setpoint = ds.time.values, ds.tractor_speed_setpoint.sel(drive="tractor").values
    assert setpoint[(t > 4.4) & (t < 5.5)].max() == 0.0 and setpoint[-1] == pytest.approx(0.8)


# every action the twin models, each in a case where leaving it out changes the run
LEFT_OUT = [
    ("three-winch", ROPE_BREAK, 5.0, ("winches", "break")),
    ("three-winch", WINCH_ACTIONS, 5.0, ("winches", "brake")),
    ("three-winch", WINCH_ACTIONS, 5.0, ("winches", "release")),
    ("three-winch", WINCH_ACTIONS, 5.0, ("winches", "set")),  # a new reel-in speed and a new pull
    ("three-winch", WINCH_ACTIONS, 5.0, ("aircraft.gears", "brake")),
    ("three-winch", WINCH_ACTIONS, 5.0, ("aircraft.gears", "release")),
    ("three-winch", WINCH_ACTIONS, 5.0, ("wind", "gust")),  # 1-cosine
    ("rod-traction", TRACTOR_ACTIONS, 8.0, ("wind", "gust")),  # step
    ("rod-traction", TRACTOR_ACTIONS, 8.0, ("tractors", "stop")),
    ("rod-traction", TRACTOR_ACTIONS, 8.0, ("tractors", "set")),
    ("rod-traction", BAR_BREAK, 5.0, ("tow_bars", "break")),
    ("secured-helicopter", CHAINS_OFF, 5.0, ("tie_downs", "release")),
    ("secured-helicopter", CHAINS_OFF, 5.0, ("tie_downs", "break")),
    ("secured-helicopter", PARKED_ACTIONS, 3.0, ("tie_downs", "attach")),
    ("secured-helicopter", PARKED_ACTIONS, 3.0, ("aircraft.gears", "brake")),  # set at t = 0
    ("secured-helicopter", PARKED_ACTIONS, 3.0, ("aircraft.gears", "release")),
]


def test_every_action_of_the_twin_is_left_out_once():
    assert {action for *_, action in LEFT_OUT} == set(mjevents._ACTIONS)


@pytest.mark.parametrize(
    "name, overrides, duration, action", LEFT_OUT, ids=[f"{a[0]}-{a[1]}-{n}" for n, _, _, a in LEFT_OUT]
)
@pytest.mark.slow
def test_the_comparison_sees_an_event_the_twin_would_leave_out(_mujoco, monkeypatch, name, overrides, duration, action):
    """Were the twin to skip the action (monkeypatched to do nothing), the check's own comparison would fail
    (not only the tighter AGREEMENT): the rows measure the event's consequences."""
    monkeypatch.setitem(mjevents._ACTIONS, action, lambda *args: None)
    sc, rows, runs = _compare(name, overrides, duration)
    assert not all(r["pass"] for r in rows)


def test_a_twin_half_a_percent_off_meets_the_targets_but_not_the_agreement(_mujoco, monkeypatch):
    """A twin whose new reel-in speeds are 0.5 % fast passes the check's own 1 % / 2 % targets: the tests'
    AGREEMENT is what catches it."""
    real = mjevents._ACTIONS["winches", "set"]

    def fast(self, label, e, t, d):
        speed = None if e.speed is None else 1.005 * e.speed
        return real(self, label, e.model_copy(update={"speed": speed}), t, d)

    monkeypatch.setitem(mjevents._ACTIONS, ("winches", "set"), fast)
    sc, rows, runs = _compare("three-winch", WINCH_ACTIONS, 5.0)
    assert all(r["pass"] for r in rows)
    with pytest.raises(AssertionError, match="> 1e-06"):
        check_rows(rows, AGREEMENT)


WHEN = 'events=[{name="front_parts", element="winches.front", action="break", when="rope_tension.front > 30 kN"}]'


def test_a_condition_trigger_is_refused_by_name_before_any_run(monkeypatch, tmp_path):
    sc = decktow.load_scenario("three-winch", [WHEN])
    (line,) = check.unmodelled(sc)
    assert line.startswith("events.front_parts.when = 'rope_tension.front > 30 kN': the MuJoCo check models only ")
    assert "events at a given time ('at')" in line and "it refuses the scenario" in line

    def no_run(*a, **k):
        raise AssertionError("a refused scenario was simulated")

    monkeypatch.setattr(importlib.import_module("decktow.simulate"), "simulate", no_run)
    result = CliRunner().invoke(
        app, ["validate", "mujoco", "three-winch", "--set", WHEN, "--out", str(tmp_path / "v")], catch_exceptions=False
    )
    if check.mujoco_available():
        assert result.exit_code == 2, result.output
        assert "events.front_parts.when" in result.output and "events at a given time" in result.output
        assert "nothing was simulated" in result.output
    assert not (tmp_path / "v").exists()


@pytest.mark.parametrize(
    "override, key",
    [
        ('winches.front.rope.breaking_load="50 kN"', "winches.front.rope.breaking_load = 50000"),
        ('tow_bars.tow_bar.shear_load="20 kN"', "tow_bars.tow_bar.shear_load = 20000"),
    ],
)
def test_an_automatic_break_is_refused_as_an_event_on_a_condition(override, key):
    name = "rod-traction" if override.startswith("tow_bars") else "three-winch"
    (line,) = check.unmodelled(decktow.load_scenario(name, [override]))
    assert line.startswith(key) and "an event on a condition; the check models only events at a given time" in line


def test_an_action_without_its_twin_is_refused_by_name(monkeypatch):
    """An action the twin has no law for (as a new one added to decktow would be) is refused, not skipped."""
    monkeypatch.delitem(mjevents._ACTIONS, ("winches", "brake"))
    sc = decktow.load_scenario(
        "three-winch", ['events=[{name="hold", element="winches.rear_1", action="brake", at="2 s"}]']
    )
    (line,) = check.unmodelled(sc)
    assert line.startswith("events.hold.action = 'brake': the MuJoCo check does not model the brake of winches")


def test_every_action_of_decktow_has_its_twin():
    from decktow.elements.event import ACTIONS

    assert set(mjevents._ACTIONS) == {(table, action) for table, actions in ACTIONS.items() for action in actions}


@pytest.mark.slow  # 20 s of the winch baseline in MuJoCo, at dt and at dt / 4
def test_a_rope_break_agrees_at_a_quarter_step_too(_mujoco):
    """The twin applies the break on its own step grid: at dt / 4 it lands on the same time (a multiple of dt)."""
    overrides = [
        "traction_start=1 s",
        'events=[{name="front_parts", element="winches.front", action="break", at="12 s"}]',
    ]
    sc, rows, runs = _compare("three-winch", overrides, 20.0, fine=True)
    check_rows(rows, AGREEMENT)
    for side in ("mujoco", "mujoco_fine"):
        assert [(e["name"], e["time_s"]) for e in json.loads(runs[side].attrs["events"])] == [("front_parts", 12.0)]
    fine = runs["mujoco_fine"]
    assert np.all(fine.rope_tension.sel(winch="front").values[fine.time.values >= 12.0 - 1e-9] == 0.0)
    assert max(r["fine_difference"] for r in rows if r["fine_difference"] is not None) < check.EXTREME_TARGET


@pytest.mark.slow
def test_the_cli_compares_a_timed_event_and_its_figures_mark_it(_mujoco, tmp_path, monkeypatch):
    figures = importlib.import_module("decktow.plots.figures")
    marked = []
    real = figures.mark_events

    def spy(ax, ds):
        real(ax, ds)
        marked.append([ln.get_xdata()[0] for ln in ax.get_lines() if ln.get_gid() == figures.EVENT_GID])

    monkeypatch.setattr(figures, "mark_events", spy)
    out = tmp_path / "v"
    args = ["validate", "mujoco", "three-winch", "--duration", "5", "--no-fine", "--out", str(out)]
    result = CliRunner().invoke(app, args + [f"--set={o}" for o in ROPE_BREAK], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert (out / "figures" / "three-winch_rope_tension_history.png").is_file()
    assert marked and all(lines == [T_BREAK] for lines in marked)  # every axes of every figure, once
