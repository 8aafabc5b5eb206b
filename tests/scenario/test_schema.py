"""Tests of decktow.scenario.schema: SI conversion and refusal of non-physical scenarios."""

from __future__ import annotations

import copy
import math
import tomllib
from importlib import resources

import pytest
from pydantic import ValidationError

from decktow.scenario.schema import Scenario


@pytest.fixture(scope="module")
def preset_raw() -> dict:
    text = (resources.files("decktow.scenario.presets") / "three-winch.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)


@pytest.fixture
def raw(preset_raw) -> dict:
    return copy.deepcopy(preset_raw)


def _winch(raw, name):
    return next(w for w in raw["winches"] if w["name"] == name)


def test_preset_validates_to_si(raw):
    sc = Scenario.model_validate(raw)
    assert sc.aircraft.mass == 13000.0
    assert sc.aircraft.inertia == pytest.approx([18000.0, 32666.7, 50666.7])
    assert sc.ship.roll.amplitude == pytest.approx(math.radians(5.0), rel=1e-12)
    assert sc.ship.heave.period == 15.0
    assert sc.time_step == pytest.approx(0.004, rel=1e-12)
    assert sc.output_step == pytest.approx(0.020, rel=1e-12)
    front = next(w for w in sc.winches if w.name == "front")
    assert front.control.speed == pytest.approx(5.0 / 3.6, rel=1e-12)
    assert front.control.max_force == 60000.0
    assert front.capstan.wrap_angle == pytest.approx(4.0 * math.pi, rel=1e-12)
    assert sc.aircraft.gears[0].strut_stiffness == 8.8e5
    assert [g.name for g in sc.aircraft.gears] == ["gear_1", "gear_2", "gear_3"]
    assert sc.path.control_points[2] == [30.0, -10.0]


def _remove_gear_3(r):
    r["aircraft"]["gears"].pop()


def _one_control_point(r):
    r["path"]["control_points"] = [["0 m", "0 m"]]


def _coincident_winch(r):
    # the front traction point starts at CG (0, 0) + (4.6, 0) in deck x, y, 1.0 m above the deck
    _winch(r, "front")["deck_point"] = ["4.6 m", "0 m", "1.0 m"]


def _close_winch(r):
    _winch(r, "rear_2")["deck_point"] = ["-1.95 m", "-1.95 m", "1.3 m"]  # 0.3 m from the traction point


REFUSED = {
    "negative mass": lambda r: r["aircraft"].__setitem__("mass", "-13000 kg"),
    "zero mass": lambda r: r["aircraft"].__setitem__("mass", 0),
    "negative wheel mass": lambda r: r["aircraft"]["gears"][1].__setitem__("wheel_mass", "-1 kg"),
    "zero period": lambda r: r["ship"]["roll"].__setitem__("period", "0 s"),
    "negative period": lambda r: r["ship"]["heave"].__setitem__("period", -15),
    "one control point": _one_control_point,
    "fewer than 3 gears": _remove_gear_3,
    "deck_point at traction point": _coincident_winch,
    "deck_point 0.3 m from traction point": _close_winch,
    "unknown top-level key": lambda r: r.__setitem__("durration", "45 s"),
    "unknown nested key": lambda r: r["wind"].__setitem__("sped", 3),
    "unknown key in a winch": lambda r: _winch(r, "rear_1")["rope"].__setitem__("stiffness", "1e7 N"),
    "roll amplitude 50 deg": lambda r: r["ship"]["roll"].__setitem__("amplitude", "50 deg"),
    "negative heave amplitude": lambda r: r["ship"]["heave"].__setitem__("amplitude", "-0.2 m"),
    "output_step not a multiple": lambda r: r.__setitem__("output_step", "30 ms"),
    "output_step below time_step": lambda r: r.__setitem__("output_step", "2 ms"),
    "steer_gear not a gear": lambda r: r["path"].__setitem__("steer_gear", "gear_9"),
    "wrong dimension": lambda r: r["ship"]["pitch"].__setitem__("amplitude", "5 kg"),
    "boolean for a number": lambda r: r["aircraft"]["gears"][0]["tire"].__setitem__("friction_lateral", True),
    "traction_start after duration": lambda r: r.__setitem__("traction_start", "50 s"),
    "time_step above 50 ms": lambda r: (r.__setitem__("time_step", "100 ms"), r.__setitem__("output_step", "200 ms")),
    "tire radius above CG height": lambda r: r["aircraft"]["gears"][0]["tire"].__setitem__("radius", "3 m"),
    "inertia violates triangle inequality": lambda r: r["aircraft"].__setitem__("inertia", [1000, 1000, 5000]),
    "inertia of 2 values": lambda r: r["aircraft"].__setitem__("inertia", [1000, 1000]),
    "duplicate gear names": lambda r: r["aircraft"]["gears"][2].__setitem__("name", "gear_2"),
    "duplicate winch names": lambda r: _winch(r, "rear_2").__setitem__("name", "rear_1"),
    "unknown winch mode": lambda r: _winch(r, "front")["control"].__setitem__("mode", "torque"),
    "speed mode without gains": lambda r: _winch(r, "front")["control"].update(kp=0, ki=0),
    "tension above max_force": lambda r: _winch(r, "rear_1")["control"].__setitem__("tension", "70 kN"),
    "winch on an unknown body": lambda r: _winch(r, "front").__setitem__("body", "tractor"),
    "unknown initial_state": lambda r: r.__setitem__("initial_state", "flying"),
    "friction above 5": lambda r: r["aircraft"]["gears"][0]["tire"].__setitem__("friction_lateral", 6),
}


@pytest.mark.parametrize("change", REFUSED.values(), ids=REFUSED.keys())
def test_refused(raw, change):
    Scenario.model_validate(raw)  # the unchanged preset is valid
    change(raw)
    with pytest.raises(ValidationError):
        Scenario.model_validate(raw)


def test_error_location_names_the_field(raw):
    raw["aircraft"]["mass"] = "-5 kg"
    with pytest.raises(ValidationError) as info:
        Scenario.model_validate(raw)
    errors = info.value.errors()
    assert len(errors) == 1
    assert errors[0]["loc"] == ("aircraft", "mass")


def test_output_step_multiple_within_rounding_accepted(raw):
    raw["time_step"] = "2.5 ms"
    raw["output_step"] = "20 ms"  # 8 steps
    sc = Scenario.model_validate(raw)
    assert sc.output_step / sc.time_step == pytest.approx(8.0)


def test_roll_amplitude_45_deg_accepted(raw):
    raw["ship"]["roll"]["amplitude"] = "45 deg"
    sc = Scenario.model_validate(raw)
    assert sc.ship.roll.amplitude == pytest.approx(math.pi / 4)


def test_fourth_winch_is_one_more_table(raw):
    extra = copy.deepcopy(_winch(raw, "rear_1"))
    extra["name"] = "side"
    extra["deck_point"] = ["0 m", "30 m", "0 m"]
    raw["winches"].append(extra)
    sc = Scenario.model_validate(raw)
    assert [w.name for w in sc.winches] == ["front", "rear_1", "rear_2", "side"]


def test_defaults_filled(raw):
    del raw["wind"]
    del raw["ship"]["roll"]["phase"]
    sc = Scenario.model_validate(raw)
    assert sc.wind.speed == 0.0
    assert sc.wind.law == "winch-paper"
    assert sc.ship.roll.phase == 0.0


def test_deck_outline_optional_in_si_and_round_trips(raw):
    assert Scenario.model_validate(raw).ship.deck_outline is None  # no preset gives one (docs/assumptions.md)
    raw["ship"]["deck_outline"] = [["-25 m", "-18 m"], ["95 m", "-18 m"], ["95 m", "18 m"], ["-82 ft", 18]]
    sc = Scenario.model_validate(raw)
    assert sc.ship.deck_outline == [[-25.0, -18.0], [95.0, -18.0], [95.0, 18.0], [pytest.approx(-24.9936), 18.0]]
    from decktow.scenario.load import load_scenario
    from decktow.scenario.totoml import to_toml

    text = to_toml(sc)
    assert "deck_outline = [[-25.0, -18.0]" in text
    again = load_scenario("three-winch", [f"ship.deck_outline={sc.ship.deck_outline!r}"])
    assert again.ship.deck_outline == sc.ship.deck_outline


@pytest.mark.parametrize(
    "outline, message",
    [
        ([[0, 0], [10, 0]], "at least 3"),
        ([[0, 0], [10, 0], [10, "5 s"]], "convertible to m"),
        ([[0, 0], [10, 0], [math.nan, 5]], "not a finite number"),
        ([[0, 0], [10, 0], [math.inf, 5]], "not a finite number"),
        ([[0, 0], [10, 0, 0], [10, 5]], "list of 2 values"),
        ([[0, 0], [5, 5], [10, 10]], "enclose no area"),
        ([[1, 1], [1, 1], [1, 1]], "enclose no area"),
        ([[0, 0], [10, 0], [2000, 5]], "farther than 1000 m"),
    ],
)
def test_deck_outline_refused_naming_key_value_and_rule(raw, outline, message):
    from decktow.errors import ScenarioError
    from decktow.scenario.load import load_scenario

    with pytest.raises(ScenarioError) as info:
        load_scenario("three-winch", [f"ship.deck_outline={_toml(outline)}"])
    text = str(info.value)
    assert "ship.deck_outline" in text and message in text, text


def test_a_deck_outline_of_more_corners_than_a_zone_is_refused_before_its_edges_are_checked(monkeypatch):
    """More than MAX_VERTICES corners (the zones' limit) are refused by count, naming the key, the count and
    the rule, without the O(n^2) edge check (which takes seconds at a few thousand corners)."""
    from decktow.elements import geometry
    from decktow.elements.deck_surface import MAX_VERTICES
    from decktow.errors import ScenarioError
    from decktow.scenario.load import load_scenario

    def no_check(points):
        raise AssertionError("the edges of a refused outline were checked")

    monkeypatch.setattr(geometry, "_crossing", no_check)
    outline = [[0.01 * k, 0.0] for k in range(MAX_VERTICES)] + [[5.0, 5.0]]
    with pytest.raises(ScenarioError) as info:
        load_scenario("three-winch", [f"ship.deck_outline={_toml(outline)}"])
    text = str(info.value)
    assert "ship.deck_outline = [[0.0, 0.0], [0.01, 0.0]" in text, text
    assert f": the rule is at most {MAX_VERTICES} corners (it has {MAX_VERTICES + 1})" in text, text
    monkeypatch.undo()
    circle = [
        [30 * math.cos(a), 30 * math.sin(a)] for a in (2 * math.pi * k / MAX_VERTICES for k in range(MAX_VERTICES))
    ]
    assert len(load_scenario("three-winch", [f"ship.deck_outline={_toml(circle)}"]).ship.deck_outline) == MAX_VERTICES


def _toml(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if isinstance(value, str):
        return f'"{value}"'
    return repr(float(value))  # nan, inf: TOML floats
