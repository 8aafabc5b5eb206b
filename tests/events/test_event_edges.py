"""Events at the edges: a name an automatic break has, an event at the final step, events that were logged but
not applied (they did nothing: left out of every place that says what happened), a manoeuvre without a turn."""

from __future__ import annotations

import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

import decktow
from conftest_data import make_dataset
from decktow.analysis.arrays import run_events, run_manoeuvres
from decktow.analysis.tidy import summary_records
from decktow.errors import ScenarioError
from decktow.model.events import fired
from decktow.operability.realisation import criteria_of
from decktow.plots import figures as F
from decktow.report.animation import animation_data
from decktow.simulate import simulate
from decktow.tables import _event_rows

BREAKING = 'winches.front.rope.breaking_load="30 kN"'


def _events(*tables: str) -> str:
    return "events=[" + ", ".join("{" + t + "}" for t in tables) + "]"


@pytest.mark.parametrize(
    ("preset", "override", "name", "what"),
    [
        ("three-winch", BREAKING, "front_rope_parts", "winches.front's rope breaking load"),
        ("rod-traction", 'tow_bars.tow_bar.shear_load="20 kN"', "tow_bar_shear_pin_breaks", "shear load"),
        ("secured-helicopter", "tie_downs.front_left.break_at_rated=true", "front_left_parts", "rated load"),
    ],
)
def test_an_event_named_like_an_automatic_break_is_refused(preset, override, name, what):
    element = {"three-winch": "winches.rear_1", "rod-traction": "tractors.tractor"}.get(preset, "wind")
    action = {"winches.rear_1": 'action="brake"', "tractors.tractor": 'action="stop"'}.get(
        element, 'action="gust", speed="5 m/s", duration="1 s"'
    )
    event = _events(f'name="{name}", element="{element}", {action}, at="1 s"')
    with pytest.raises(ScenarioError) as err:
        decktow.load_scenario(preset, [override, event])
    assert f"events.{name}.name = '{name}': the rule is a name no automatic break has (" in str(err.value)
    assert what in str(err.value)
    # without the automatic break, the name is free
    assert decktow.load_scenario(preset, [event]).events[0].name == name


def test_decktow_run_refuses_an_automatic_break_s_name_with_exit_2(tmp_path, monkeypatch):
    from cli_helpers import flat, invoke

    event = _events('name="front_rope_parts", element="winches.rear_1", action="brake", at="11 s"')
    res = invoke(["run", "three-winch", "--set", BREAKING, "--set", event, "-o", "out"], tmp_path, monkeypatch)
    assert res.exit_code == 2, res.output
    assert "events.front_rope_parts.name = 'front_rope_parts': the rule is a name no automatic break has" in flat(
        res.output
    )
    assert not (tmp_path / "out").exists()


def test_the_break_criteria_come_from_the_automatic_breaks_whatever_the_event_names():
    """criteria_of lists each automatic break's criterion from the break itself: an event sharing its name (as
    a scenario built without the load's check could hold) does not replace it."""
    sc = decktow.load_scenario("three-winch", [BREAKING])
    assert criteria_of(sc)[-3:] == ["rope_breaking_load", "overturning", "any"]
    clash = decktow.load_scenario(
        "three-winch", [_events('name="front_rope_parts", element="winches.rear_1", action="brake", at="11 s"')]
    ).events
    both = sc.model_copy(update={"events": clash})  # no re-validation: the name check is bypassed
    assert criteria_of(both)[-3:] == ["rope_breaking_load", "overturning", "any"]


# --- an event at the final step ------------------------------------------------------------------------


def _last_step(at: str):
    base = ['duration="5 s"', "traction_start=1 s"]  # the final step is always a sample (duration: n output steps)
    ref = simulate(decktow.load_scenario("three-winch", base))
    ev = _events(f'name="front_parts", element="winches.front", action="break", at="{at}"')
    return ref, simulate(decktow.load_scenario("three-winch", [*base, ev]))


@pytest.mark.parametrize("at", ["4.999 s", "4.997 s"])
def test_an_event_due_at_the_final_step_is_applied_and_shown_by_the_last_sample(at):
    """As at every other step: applied before the step's outputs, so the last sample shows the rope parted;
    every sample before it is the run without the event, to the bit."""
    ref, run = _last_step(at)
    assert run.summary["events"] == [
        {"name": "front_parts", "element": "winches.front", "action": "break", "trigger": f"at {at}", "time_s": 5.0}
    ]
    before = ref.data.rope_tension.sel(winch="front").values
    after = run.data.rope_tension.sel(winch="front").values
    assert before[-1] > 1e3 and after[-1] == 0.0
    np.testing.assert_array_equal(after[:-1], before[:-1])
    assert int(run.data.rope_intact.sel(winch="front").values[-1]) == 0
    assert run.data.rope_intact.sel(winch="front").values[:-1].min() == 1
    np.testing.assert_array_equal(run.data.cg_position.values, ref.data.cg_position.values)  # nothing moved yet


# --- events logged but not applied -----------------------------------------------------------------------

NOT_APPLIED = [
    {"name": "front_parts", "element": "winches.front", "action": "break", "trigger": "at 2.5 s", "time_s": 2.5},
    {"name": "front_slower", "element": "winches.front", "action": "set", "trigger": "at 3 s", "time_s": 3.0}
    | {"note": "not applied: the element has broken"},
]


@pytest.fixture(scope="module")
def broken_then_set():
    ev = _events(
        'name="front_parts", element="winches.front", action="break", at="2.5 s"',
        'name="front_slower", element="winches.front", action="set", speed="0.8 m/s", at="3 s"',
    )
    return simulate(decktow.load_scenario("three-winch", ['duration="5 s"', "traction_start=1 s", ev]))


def test_an_event_not_applied_has_no_tidy_row_and_is_not_marked(broken_then_set):
    run = broken_then_set
    log = run.summary["events"]
    assert [e.get("note") for e in log] == [None, "not applied: the element has broken"]
    rows = [r for r in summary_records(run.summary) if r["quantity"] == "event_time"]
    assert [(r["element"], r["component"], r["value"]) for r in rows] == [("front_parts", "break", 2.5)]
    assert rows == [r for r in decktow.read_summary(run.summary).to_dict("records") if r["quantity"] == "event_time"]
    assert [e["name"] for e in run_events(run.data)] == ["front_parts"] == list(fired(log))
    fig, ax = plt.subplots()
    F.time_series(ax, run.data, "rope_tension")
    assert [float(ln.get_xdata()[0]) for ln in ax.get_lines() if ln.get_gid() == F.EVENT_GID] == [2.5]
    assert not [t for t in ax.texts if "front_slower" in t.get_text()]
    assert not [t for t in ax.get_legend().get_texts() if "front_slower" in t.get_text()]
    plt.close(fig)
    # the command's table still lists it, saying it was not applied
    rows = {name: value for name, _, value in _event_rows(run.summary)}
    assert rows["event front_slower (the element has broken)"] == "not applied at 3.00 s"
    assert rows["event front_parts"].startswith("rope parted")


def test_the_animation_leaves_out_events_not_applied():
    ds = make_dataset(n=400).copy()
    ds.attrs["events"] = json.dumps(NOT_APPLIED)
    data = animation_data(ds, decktow.load_scenario("three-winch"))
    assert [e["name"] for e in data["events"]] == ["front_parts"]
    rod = decktow.load_scenario("rod-traction")
    stops = [
        {"name": "estop", "element": "tractors.tractor", "action": "stop", "trigger": "at 3 s", "time_s": 3.0},
        {"name": "again", "element": "tractors.tractor", "action": "stop", "trigger": "at 3.5 s", "time_s": 3.5}
        | {"note": "not applied: the tractor is stopping already"},
    ]
    rds = make_dataset(n=400, drop=("rope_tension",))
    rds = rds.assign_coords(tractor=["tractor"]).assign(
        tractor_position=(("time", "tractor", "axis"), np.zeros((400, 1, 3))),
        tractor_euler_angles=(("time", "tractor", "axis"), np.zeros((400, 1, 3))),
    )
    rds.attrs["events"] = json.dumps(stops)
    data = animation_data(rds, rod)
    assert [e["name"] for e in data["events"]] == ["estop"]
    assert [e["label"] for e in data["events"]] == ["estop: stop at 3.00 s"]


def test_a_second_tractor_stop_is_logged_not_applied_and_left_out():
    stops = _events(
        'name="estop", element="tractors.tractor", action="stop", at="3 s"',
        'name="again", element="tractors.tractor", action="stop", deceleration="2 m/s**2", at="3.5 s"',
    )
    run = simulate(decktow.load_scenario("rod-traction", ['duration="4 s"', stops]))
    first, second = run.summary["events"]
    assert "note" not in first and second["note"] == "not applied: the tractor is stopping already"
    assert list(fired(run.summary["events"])) == ["estop"]
    assert [e["name"] for e in run_events(run.data)] == ["estop"]
    assert [r["element"] for r in summary_records(run.summary) if r["quantity"] == "event_time"] == ["estop"]


def test_a_yaw_rate_of_zero_is_no_turn_to_starboard():
    ds = make_dataset(n=50).copy()
    ds.attrs.update(manoeuvre="steady turn", manoeuvre_start_s=0.1, manoeuvre_ramp_s=0.0)
    ds.attrs.update(manoeuvre_yaw_rate_deg_s=0.0, manoeuvre_heel_deg=2.0)
    (m,) = run_manoeuvres(ds)
    assert m["what"] == "no turn (yaw rate 0 deg/s), heel 2 deg" and "starboard" not in m["label"]
    ds.attrs.update(manoeuvre_yaw_rate_deg_s=-1.5)
    assert run_manoeuvres(ds)[0]["what"] == "turn to starboard at 1.5 deg/s, heel 2 deg"


def test_the_operability_report_says_which_events_are_not_counted():
    from decktow.operability.report import event_notes

    (note,) = event_notes([])
    assert "not counted as fired" in note and "had broken before" in note and "stopping already" in note
