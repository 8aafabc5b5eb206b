"""Tie-down events: a chain hooked on while the ship rolls, released, broken, or parting at its rated load."""

from __future__ import annotations

import numpy as np
import pytest

import decktow
from decktow.scenario.schema import Scenario
from decktow.simulate import simulate

T_ATTACH = 10.0


def secured(events: list[dict], duration: float = 16.0, unhooked: tuple = (), every_step: bool = True, **chain):
    """The secured helicopter on its rolling deck (sea state 4); the chains in ``unhooked`` without a
    pretension (hooked on by an event); ``chain``: keys set on every chain."""
    sc = decktow.load_scenario("secured-helicopter", [f'duration="{duration} s"'])
    d = sc.model_dump()
    for c in d["tie_downs"]:
        c.update(chain)
        if c["name"] in unhooked:
            c["pretension"] = None
    d["events"] = events
    if every_step:
        d["output_step"] = d["time_step"]
    return Scenario.model_validate(d)


def test_a_chain_attached_at_t_carries_nothing_before_t_and_its_pretension_then():
    """Before its attach the chain carries exactly nothing (and is flagged unhooked); at the attach step its
    unstretched length is the fittings' distance then less P / k, so its tension is P + c dl/dt there."""
    pre = 3000.0
    ev = {"name": "hook", "element": "tie_downs.front_left", "action": "attach", "at": T_ATTACH, "pretension": pre}
    r = simulate(secured([ev], unhooked=("front_left",)))
    assert r.complete
    ds = r.data.sel(tie_down="front_left")
    t, tension, length = ds.time.values, ds["tie_down_tension"].values, ds["tie_down_length"].values
    i = int(np.searchsorted(t, T_ATTACH - 1e-9))
    assert t[i] == pytest.approx(T_ATTACH)
    assert np.all(tension[:i] == 0.0) and np.ptp(length[:i]) > 1e-3  # the ship rolls: the fittings move
    attached = ds["tie_down_attached"].values
    assert np.all(attached[:i] == 0) and np.all(attached[i:] == 1)
    (event,) = r.summary["events"]
    assert event["time_s"] == pytest.approx(T_ATTACH) and event["pretension_N"] == pre
    assert event["length_m"] == pytest.approx(length[i], abs=1e-9)
    c = r.scenario.tie_downs[0]
    rate = (length[i + 1] - length[i - 1]) / (t[i + 1] - t[i - 1])
    expected = pre + c.damping * rate
    print(f"tension at the attach {tension[i]:.2f} N, P + c dl/dt = {expected:.2f} N")
    assert tension[i] == pytest.approx(expected, rel=1e-3)
    assert tension[-1] > 0.0  # it holds the aircraft from then on


def test_a_chain_released_carries_nothing_from_then_and_a_hooked_chain_can_be_re_tensioned():
    events = [
        {"name": "off", "element": "tie_downs.rear_left", "action": "release", "at": 6.0},
        {"name": "on", "element": "tie_downs.rear_left", "action": "attach", "at": 9.0, "pretension": 8000.0},
        {"name": "snap", "element": "tie_downs.rear_right", "action": "break", "at": 7.0},
        {"name": "again", "element": "tie_downs.rear_right", "action": "attach", "at": 8.0},
    ]
    r = simulate(secured(events, duration=12.0, every_step=False))
    ds = r.data
    t = ds.time.values
    left, right = (ds["tie_down_tension"].sel(tie_down=n).values for n in ("rear_left", "rear_right"))
    assert left[t < 6.0].max() > 4000.0 and np.all(left[(t >= 6.0) & (t < 9.0)] == 0.0)
    assert left[t >= 9.0][0] == pytest.approx(8000.0, rel=0.2)  # hooked on again at 8 kN (plus its damper's part)
    assert np.all(right[t >= 7.0] == 0.0)  # a broken chain is not hooked on again
    flags = ds["tie_down_attached"].sel(tie_down="rear_right").values
    assert np.all(flags[t < 7.0] == 1) and np.all(flags[t >= 7.0] == 0)
    log = {e["name"]: e for e in r.summary["events"]}
    assert log["again"]["note"] == "not applied: the element has broken"
    assert [e["name"] for e in r.summary["events"]] == ["off", "snap", "again", "on"]


def test_a_chain_parts_at_its_rated_load_at_the_first_step_it_reaches_it():
    rated = 6000.0
    ref = simulate(secured([], duration=12.0, rated_load=rated, pretension=4500.0))
    tension = ref.data["tie_down_tension"].values
    over = np.argwhere(tension >= rated)
    assert over.size
    first, k = over[np.argmin(over[:, 0])]
    name = ref.data.tie_down.values[k]
    run = simulate(secured([], duration=12.0, rated_load=rated, pretension=4500.0, break_at_rated=True))
    broke = [e for e in run.summary["events"] if e["trigger"] == "rated_load"]
    assert broke[0]["element"] == f"tie_downs.{name}"
    assert broke[0]["time_s"] == pytest.approx(ref.data.time.values[first], abs=1e-12)
    assert broke[0]["tension_N"] >= rated and broke[0]["rated_load_N"] == rated
    got = run.data["tie_down_tension"].values
    assert np.array_equal(got[:first], tension[:first]) and np.all(got[first:, k] == 0.0)
    v = [v for v in run.summary["verdict"]["violations"] if v["criterion"] == "tie_down_breaking_load"]
    assert v[0]["element"] == name and v[0]["time_s"] == broke[0]["time_s"] and v[0]["limit"] == rated


@pytest.mark.parametrize(
    ("events", "unhooked", "expected"),
    [
        ([], ("front_left",), "tie_downs.front_left: give pretension or slack_length (one of them), or attach"),
        ([{"name": "a", "element": "tie_downs.front_left", "action": "attach", "at": 5.0, "tension": 1.0}], (),
         "events.a.tension = 1 N: the rule is a key of a set only (winches)"),
        ([{"name": "a", "element": "tie_downs.front_left", "action": "stop", "at": 5.0}], (),
         "events.a.action = 'stop': the rule is one of ['attach', 'release', 'break'] for tie_downs"),
        ([{"name": "a", "element": "tie_downs.front_left", "action": "break", "at": 5.0, "pretension": 1.0}], (),
         "events.a.pretension = 1 N: the rule is a key of an attach only (tie_downs)"),
    ],
)  # fmt: skip
def test_a_bad_tie_down_event_is_refused(events, unhooked, expected):
    with pytest.raises(ValueError) as err:
        secured(events, unhooked=unhooked)
    assert expected in str(err.value)


def test_the_mujoco_check_refuses_automatic_breaks_by_name():
    from decktow.validation.mujoco import mjcf

    lines = mjcf.unmodelled(secured([], break_at_rated=True))
    first = "tie_downs.front_left.break_at_rated = "
    assert any(line.startswith(first) and "chain parting at its rated load is an event on" in line for line in lines)
    rod = decktow.load_scenario("rod-traction", ['tow_bars.tow_bar.shear_load="20 kN"'])
    (line,) = mjcf.unmodelled(rod)
    assert "shear_load" in line and "the check models only events at a given time" in line
