"""Events: the scenario's refusals, a condition trigger's step, a rope that parts (ordered or by its load)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import decktow
from decktow.errors import ScenarioError
from decktow.model.compile import compile_model
from decktow.model.events import schedule_for
from decktow.physics import system as SYS
from decktow.physics import winch as W
from decktow.simulate import run_kernel, simulate


def _events(*tables: str) -> str:
    return "events=[" + ", ".join("{" + t + "}" for t in tables) + "]"


def _refusal(overrides: list[str]) -> str:
    with pytest.raises((ScenarioError, ValueError)) as err:
        decktow.load_scenario("three-winch", ['duration="20 s"', *overrides])
    return str(err.value)


@pytest.mark.parametrize(
    ("table", "expected"),
    [
        ('name="e", element="winches.back", action="break", at="5 s"', "events.e.element = 'winches.back'"),
        ('name="e", element="winches.front", action="stop", at="5 s"', "events.e.action = 'stop'"),
        ('name="e", element="winches.front", action="break"', "events.e: the rule is one trigger"),
        ('name="e", element="winches.front", action="break", at="5 s", deceleration="1 m/s^2"', "a stop only"),
        ('name="e", element="winches.front", action="break", at="25 s"', "events.e.at = 25 s: the rule is at <"),
        ('name="e", element="winches.front", action="break", when="rope_pull.front > 1 kN"', "rope_pull.front"),
        ('name="e", element="winches.front", action="break", when="rope_tension.back > 1 kN"', "an element of"),
        ('name="e", element="winches.front", action="break", when="rope_tension.front > 1 m"', "units of N"),
        ('name="e", element="winches.front", action="break", when="rope_tension.front = 1 kN"', "<output>.<element>"),
        ('name="e", element="winches.front", action="break", when="__import__(os) > 1"', "<output>.<element>"),
    ],
)
def test_a_bad_event_is_refused_naming_the_key_value_and_rule(table, expected):
    assert expected in _refusal([_events(table)])


def test_event_names_are_unique():
    t = 'name="e", element="winches.front", action="break", at="5 s"'
    assert "names must be unique" in _refusal([_events(t, t)])


def test_a_condition_fires_at_the_first_step_it_holds():
    """Against a run without events recorded at every step: the event's step is the first one whose
    front tension passes 5 kN, and the run before it is the same to the bit."""
    base = ['duration="14 s"', 'output_step="4 ms"']
    ref = simulate(decktow.load_scenario("three-winch", base))
    tension = ref.data["rope_tension"].sel(winch="front").values
    first = int(np.argmax(tension > 5e3))
    assert 0 < first < tension.size - 1
    when = 'name="snap", element="winches.front", action="break", when="rope_tension.front > 5 kN"'
    run = simulate(decktow.load_scenario("three-winch", [*base, _events(when)]))
    (event,) = run.summary["events"]
    assert event["time_s"] == pytest.approx(ref.data.time.values[first], abs=1e-12)
    assert event["trigger"] == "when rope_tension.front > 5 kN"
    got = run.data["rope_tension"].values
    assert np.array_equal(got[:first], ref.data["rope_tension"].values[:first])
    assert np.all(got[first:, 0] == 0.0)  # parted from that step on
    intact = run.data["rope_intact"].sel(winch="front").values
    assert intact[first - 1] == 1 and np.all(intact[first:] == 0)


def test_a_rope_parts_at_its_breaking_load_and_the_verdict_says_when():
    sc = decktow.load_scenario("three-winch", ['duration="25 s"', 'winches.front.rope.breaking_load="8 kN"'])
    r = simulate(sc)
    assert r.complete  # the run goes on after the break
    (event,) = r.summary["events"]
    assert event["trigger"] == "breaking_load" and event["element"] == "winches.front"
    assert event["tension_N"] >= 8e3 and event["breaking_load_N"] == 8e3
    (v,) = [v for v in r.summary["verdict"]["violations"] if v["criterion"] == "rope_breaking_load"]
    assert v["element"] == "front" and v["time_s"] == event["time_s"] and v["limit"] == 8e3
    assert r.summary["verdict"]["safe"] is False
    t = r.data.time.values
    assert np.all(r.data["rope_tension"].sel(winch="front").values[t >= event["time_s"]] == 0.0)
    assert r.data.attrs["events"]


def test_after_a_rope_parts_the_momentum_changes_only_by_the_other_forces():
    """Level calm deck, wind off: after the front rope parts at 14 s, the rate of the aircraft's and its
    wheels' momentum equals the other ropes' and the tires' forces with weight, to round-off; the parted
    rope pulls nothing (its recorded tension is zero, and the balance is rebuilt without it)."""
    from validation.test_momentum_balance import momentum_balance

    calm = [f"ship.{d}.amplitude=0" for d in ("roll", "pitch", "heave")] + ["wind.speed=0"]
    parts = _events('name="p", element="winches.front", action="break", at="14 s"')
    sc = decktow.load_scenario("three-winch", ['duration="20 s"', *calm, parts])
    model = compile_model(sc)
    sched = schedule_for(model)
    rec, rec_state, ns, status, _, _ = run_kernel(model, events=sched)
    assert status == SYS.STATUS_OK and sched.log[0]["time_s"] == pytest.approx(14.0)
    parted = dataclasses.replace(model, arrays=sched.arrays)
    assert parted.arrays.winch_f[0, W.WF_INTACT] == 0.0
    for i in (ns - 200, ns - 26):  # after the break
        t = i * model.dt * model.stride
        assert t > 14.0 and rec.winch[i, 0, W.WO_TENSION] == 0.0
        dP, _, f_scale, _ = momentum_balance(parted, t, rec_state[i].copy())
        assert np.abs(dP).max() < 1e-9 * f_scale
    assert rec.winch[int(13.0 / (model.dt * model.stride)), 0, W.WO_TENSION] > 0.0  # it pulled before


def test_the_mujoco_check_models_timed_events_and_refuses_conditions_by_name():
    from decktow.validation.mujoco import mjcf

    sc = decktow.load_scenario(
        "three-winch",
        ['duration="20 s"', _events('name="p", element="winches.front", action="break", at="15 s"')],
    )
    assert mjcf.unmodelled(sc) == []
    when = 'name="p", element="winches.front", action="break", when="rope_tension.front > 30 kN"'
    sc = decktow.load_scenario("three-winch", ['duration="20 s"', _events(when)])
    (line,) = mjcf.unmodelled(sc)
    assert line.startswith("events.p.when = ") and "only events at a given time" in line


def test_decktow_run_with_a_rope_break_says_what_happened_and_when(tmp_path, monkeypatch):
    import json

    from cli_helpers import invoke

    parts = _events('name="front_parts", element="winches.front", action="break", at="15 s"')
    res = invoke(
        ["run", "three-winch", "--set", 'duration="20 s"', "--set", parts, "--no-figures", "-o", "out"],
        tmp_path,
        monkeypatch,
    )
    assert res.exit_code == 0, res.output
    row = next(line for line in res.output.splitlines() if "event front_parts" in line)
    assert "winches.front" in row and "rope parted at 15.00 s" in row
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["events"] == [
        {"name": "front_parts", "element": "winches.front", "action": "break", "trigger": "at 15 s", "time_s": 15.0}
    ]
    import xarray as xr

    with xr.open_dataset(tmp_path / "out" / "results.nc") as ds:
        assert json.loads(ds.attrs["events"]) == summary["events"]
        assert int(ds["rope_intact"].sel(winch="front").isel(time=-1)) == 0


def test_decktow_run_refuses_a_bad_event_with_exit_2(tmp_path, monkeypatch):
    from cli_helpers import flat, invoke

    bad = _events('name="e", element="winches.front", action="break", when="rope_tension.rear > 1 kN"')
    res = invoke(["run", "three-winch", "--set", bad, "-o", "out"], tmp_path, monkeypatch)
    assert res.exit_code == 2
    assert "events.e.when = 'rope_tension.rear > 1 kN': the rule is an element of rope_tension" in flat(res.output)
    assert not (tmp_path / "out").exists()


def test_a_run_without_events_has_no_event_outputs():
    r = simulate(decktow.load_scenario("three-winch", ['duration="11 s"']))
    assert "events" not in r.summary and "events" not in r.data.attrs and "rope_intact" not in r.data
