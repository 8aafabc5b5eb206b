"""Input rules beyond one value's unit: --set syntax, angle ranges, signed speeds, the deck outline's
shape, keys a law does not use (warnings), and a child file's ship motion over its parent's."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from cli_helpers import flat, invoke
from decktow.errors import ScenarioError
from decktow.scenario.load import load_scenario
from decktow.scenario.rules import polygon_crossing, unused_keys
from decktow.scenario.sea_states import sea_state_motion
from decktow.scenario.totoml import to_toml


def _refused(source, overrides) -> str:
    with pytest.raises(ScenarioError) as info:
        load_scenario(source, overrides)
    return "\n".join(info.value.messages)


# --- --set syntax ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("assignment", "rule"),
    [
        ("duration==5", "one = between the key and its value"),
        ("duration= =5", "one = between the key and its value"),
        ("ship..roll.amplitude=1 deg", "empty part"),
        (".duration=5", "empty part"),
        ("duration.=5", "empty part"),
        ("=5", "empty part"),
        ("duration=", "no value after ="),
        ("duration", "the rule is key=value"),
    ],
)
def test_set_syntax_is_checked_strictly(assignment, rule):
    text = _refused("three-winch", [assignment])
    assert repr(assignment) in text and rule in text


def test_set_values_may_hold_an_equals_sign_inside():
    sc = load_scenario("three-winch", ['description="a = b"', 'ship.roll={amplitude="2 deg", period="9 s"}'])
    assert sc.description == "a = b" and sc.ship.roll.amplitude == pytest.approx(math.radians(2))


def test_set_syntax_refusal_exits_2_from_the_cli(tmp_path, monkeypatch):
    result = invoke(["show", "three-winch", "--set", "duration==5"], tmp_path, monkeypatch)
    assert result.exit_code == 2 and "one = between the key and its value" in flat(result.stderr)


# --- angles and speeds ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "key",
    ["aircraft.initial_heading", "wind.direction", "ship.roll.phase", "ship.heave.phase"],
)
def test_directions_and_phases_beyond_one_turn_are_refused(key):
    text = _refused("three-winch", [f'{key}="1e300 deg"'])
    assert key in text and "within -360 deg .. 360 deg" in text
    assert _refused("three-winch", [f'{key}="-361 deg"'])
    sc = load_scenario("three-winch", [f'{key}="-360 deg"'])  # one turn either way is accepted, as given
    assert sc is not None


def test_sea_heading_and_tractor_heading_follow_the_same_rule():
    assert "within -360 deg .. 360 deg" in _refused("three-winch-irregular", ['sea.heading="400 deg"'])
    assert "within -360 deg .. 360 deg" in _refused("rod-traction", ['tractors.tractor.initial_heading="7 rad"'])


def test_a_capstan_wrap_angle_of_more_than_ten_turns_is_refused():
    text = _refused("three-winch", ['winches.front.capstan.wrap_angle="1e300 deg"'])
    assert "winches.front.capstan.wrap_angle" in text and "at most 10 turns" in text
    assert load_scenario("three-winch", ['winches.front.capstan.wrap_angle="3600 deg"'])


@pytest.mark.parametrize("speed", ["-100 m/s", "-1 km/h", "37 km/h"])
def test_a_tractor_speed_set_point_is_forward_and_bounded(speed):
    text = _refused("rod-traction", [f'tractors.tractor.drive.speed="{speed}"'])
    assert "tractors.tractor.drive.speed" in text and "the rule is 0 km/h .. 36 km/h" in text


def test_a_winch_reel_in_speed_is_not_negative():
    text = _refused("three-winch", ['winches.front.control.speed="-1 m/s"'])
    assert "winches.front.control.speed" in text and "the rule is >= 0 m/s" in text


# --- the deck outline -----------------------------------------------------------------------------


def _outline(points) -> str:
    return "ship.deck_outline=[" + ", ".join(f'["{x} m", "{y} m"]' for x, y in points) + "]"


@pytest.mark.parametrize(
    ("points", "names"),
    [
        ([(0, 0), (10, 10), (10, 0), (0, 10)], "edge 1 (points 1-2) and edge 3 (points 3-4) cross"),  # a bow tie
        ([(0, 0), (20, 0), (20, 10), (5, -5), (0, 10)], "edge 1 (points 1-2) and edge 3 (points 3-4) cross"),
        ([(0, 0), (20, 0), (10, 0), (10, 10)], "edge 1 (points 1-2) and edge 2 (points 2-3) cross or touch"),  # folds
        ([(0, 0), (20, 0), (20, 0), (0, 10)], "points 2 and 3 coincide"),
        ([(0, 0), (20, 0), (20, 20), (10, 0), (0, 20)], "edge 1 (points 1-2) and edge 3 (points 3-4)"),  # touches
    ],
)
def test_a_deck_outline_must_be_a_simple_polygon(points, names):
    text = _refused("three-winch", [_outline(points)])
    assert "ship.deck_outline" in text and names in text and "the rule is a simple polygon" in text


def test_simple_outlines_are_accepted():
    for points in ([(0, 0), (20, 0), (20, 10), (0, 10)], [(0, 0), (20, 0), (10, 5), (20, 10), (0, 10)]):
        assert load_scenario("three-winch", [_outline(points)]).ship.deck_outline is not None
    circle = [(math.cos(a), math.sin(a)) for a in (2 * math.pi * k / 500 for k in range(500))]
    assert polygon_crossing(circle) is None
    assert polygon_crossing(circle[:250] + circle[:249:-1]) is not None  # the second half reversed: it crosses


@pytest.mark.slow
def test_a_deck_surface_zone_and_the_deck_outline_judge_the_edges_alike():
    """The zones' rule (no edges that cross, touch or fold back) is the deck outline's, and exact: over
    polygons with many touching and collinear corners, a zone's edges are refused exactly where an oracle in
    rational arithmetic refuses them, and the outline likewise, the oracle's pair named in the zone's
    message (a fold between neighbours, else a crossing)."""
    import random

    from decktow.elements.deck_surface import polygon_problem
    from polygon_oracle import oracle

    rng = random.Random(7)
    judged = {"fold": 0, "cross": 0, "simple": 0}
    for _ in range(4000):
        step = rng.choice([(1.0, 1.0), (0.1, 0.7)])  # whole metres, or decimals not exact in binary
        pts = [[rng.randint(-3, 3) * step[0], rng.randint(-3, 3) * step[1]] for _ in range(rng.randint(3, 8))]
        problem = polygon_problem(pts)
        if problem is not None and not problem.startswith("a simple polygon"):
            continue  # a repeated corner or no area: refused before the edges are looked at
        crossing = oracle(pts)
        assert polygon_crossing(pts) == crossing, pts
        if crossing is None:
            assert problem is None, pts
            judged["simple"] += 1
            continue
        i, j = crossing
        fold = j == i + 1 or (i == 0 and j == len(pts) - 1)
        kind = "fold back along each other" if fold else "cross or touch"
        assert problem == f"a simple polygon: edges {i + 1} and {j + 1} {kind}", pts
        judged["fold" if fold else "cross"] += 1
    assert min(judged.values()) > 50, judged  # each kind of answer seen


# --- keys the chosen law does not use -------------------------------------------------------------


def test_drag_coefficient_with_the_winch_paper_law_warns_naming_the_law(tmp_path):
    f = tmp_path / "law.toml"
    f.write_text('extends = "rod-traction"\n[wind]\nlaw = "winch-paper"\n', encoding="utf-8")
    warnings = unused_keys(load_scenario(f))
    assert any(w.startswith('aircraft.drag_coefficient is not used by wind.law = "winch-paper"') for w in warnings)
    assert any(w.startswith("tractors.tractor.drag_coefficient") for w in warnings)
    assert any(w.startswith("wind.air_density") for w in warnings)
    assert unused_keys(load_scenario("rod-traction")) == []  # the drag law uses them
    for preset in ("three-winch", "secured-helicopter", "three-winch-irregular", "rod-traction-irregular"):
        assert unused_keys(load_scenario(preset)) == [], preset  # a default is no key the user gave


def test_other_laws_and_modes_warn_about_their_unused_keys():
    warnings = unused_keys(load_scenario("three-winch", ['winches.rear_1.control.kp="1 N*s/m"']))
    assert warnings == [
        'winches.rear_1.control.kp is not used by control.mode = "tension": only mode = "speed" uses it'
    ]
    warnings = unused_keys(load_scenario("three-winch-irregular", ['sea.spectrum="pierson-moskowitz"']))
    assert warnings == [
        'sea.gamma is not used by sea.spectrum = "pierson-moskowitz": only spectrum = "jonswap" uses it'
    ]


def test_a_ship_rao_without_an_irregular_sea_warns(tmp_path):
    warnings = unused_keys(load_scenario("three-winch", ['ship.rao="supply"']))
    assert warnings == [
        "ship.rao is not used by the papers' harmonic motion (sea_state, ship.roll/pitch/heave): only an irregular "
        "sea (a [sea] spectrum) uses it"
    ]
    assert unused_keys(load_scenario("three-winch-irregular", ['ship.rao="s175"'])) == []


def test_unused_key_warnings_reach_show_and_run_on_stderr_without_changing_the_exit_code(tmp_path, monkeypatch):
    args = ["--set", 'aircraft.drag_coefficient="0.9"']
    result = invoke(["show", "three-winch", *args], tmp_path, monkeypatch)
    assert result.exit_code == 0
    assert 'warning: aircraft.drag_coefficient is not used by wind.law = "winch-paper"' in flat(result.stderr)
    assert "warning" not in result.stdout
    short = ["--set", 'duration="0.2 s"', "--set", 'traction_start="0.1 s"', "--set", 'output_step="20 ms"']
    result = invoke(["run", "three-winch", "--out", "out", "--no-figures", "-q", *args, *short], tmp_path, monkeypatch)
    assert result.exit_code == 0
    assert 'warning: aircraft.drag_coefficient is not used by wind.law = "winch-paper"' in flat(result.stderr)


# --- a child file's ship motion ------------------------------------------------------------------


def _child(tmp_path, text: str) -> Path:
    f = tmp_path / "child.toml"
    f.write_text('extends = "secured-helicopter"\n' + text, encoding="utf-8")
    return f


def test_a_childs_roll_table_over_a_parents_sea_state_changes_that_roll(tmp_path):
    # before: refused ("conflicts with sea_state"), although a [sea] table replaced the parent's motion
    sc = load_scenario(_child(tmp_path, '[ship.roll]\namplitude = "3 deg"\nperiod = "9 s"\n'))
    level = sea_state_motion(4)
    assert sc.sea_state is None
    assert sc.ship.roll.amplitude == pytest.approx(math.radians(3)) and sc.ship.roll.period == 9.0
    assert (sc.ship.pitch.amplitude, sc.ship.pitch.period) == level["pitch"]  # the rest of sea state 4 stays
    assert (sc.ship.heave.amplitude, sc.ship.heave.period) == level["heave"]
    assert "sea_state = 4 of 'secured-helicopter'" in sc.notes["ship.pitch.amplitude"]
    assert load_scenario_from_text(tmp_path, to_toml(sc)) == sc


def test_a_childs_partial_roll_table_keeps_the_sea_states_period(tmp_path):
    sc = load_scenario(_child(tmp_path, '[ship.roll]\namplitude = "3 deg"\n'))
    assert sc.ship.roll.period == sea_state_motion(4)["roll"][1]


def test_a_childs_sea_state_over_explicit_tables_replaces_their_amplitudes_and_periods(tmp_path):
    f = tmp_path / "ss.toml"
    f.write_text('extends = "three-winch"\nsea_state = 2\n', encoding="utf-8")
    sc = load_scenario(f)
    assert sc.sea_state == 2 and (sc.ship.roll.amplitude, sc.ship.roll.period) == sea_state_motion(2)["roll"]


def test_a_childs_sea_over_a_harmonic_parent_still_replaces_it(tmp_path):
    sc = load_scenario(_child(tmp_path, '[ship]\nrao = "supply"\n[sea]\nhs = "2 m"\ntp = "8 s"\n'))
    assert sc.sea is not None and sc.sea_state is None and sc.ship.roll is None


def load_scenario_from_text(folder: Path, text: str):
    f = folder / "written.toml"
    f.write_text(text, encoding="utf-8")
    return load_scenario(f)
