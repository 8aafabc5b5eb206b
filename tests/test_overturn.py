"""Overturning and hard points against closed forms and the capsize cases of docs/criteria.md (docs/criteria.md).

A parked helicopter on a deck rolled slowly (a 1200 s roll period: quasi-static) with stiff gears (x100:
the closed form is for a rigid body) tips about the edge from the nose tire to a main tire at the deck
roll phi with tan(phi) = d / (u_y h): d the CG's distance to the edge in the deck plane, u_y the lateral
part of the edge's unit normal, h the CG height.
"""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

from cli_helpers import invoke
from decktow.scenario.schema import Scenario
from decktow.simulate import simulate

SHORT = ['duration="3 s"', 'traction_start="1 s"']
NOSE, MAIN, H = (4.6, 0.0), (-2.0, -2.0), 2.8  # the preset geometry: gears from the CG, CG height [m]
M, MW, R = 13000.0, 150.0, 0.28  # body and wheel masses [kg], tire radius [m] (stiff tires: hardly compressed)
XS = MW * (NOSE[0] + 2 * MAIN[0]) / (M + 3 * MW)  # CG of body and wheels: 6.7 mm forward ...
HS = (M * H + 3 * MW * R) / (M + 3 * MW)  # ... and 8.4 cm lower
EX, EY = MAIN[0] - NOSE[0], MAIN[1] - NOSE[1]
D = abs((NOSE[0] - XS) * EY - NOSE[1] * EX) / math.hypot(EX, EY)  # that CG to the nose-main edge [m]
UY = abs(EX) / math.hypot(EX, EY)
TIP_DEG = math.degrees(math.atan(D / (UY * HS)))  # 27.14 deg


def _raw():
    from decktow.scenario.load import read_raw

    return copy.deepcopy(read_raw("secured-helicopter"))  # its extends resolved


def tilted(amplitude_deg, *, duration=400.0, stiff=100.0):
    raw = _raw()
    for key in ("tie_downs", "sea_state", "notes"):
        raw.pop(key, None)
    raw.update(duration=f"{duration} s", time_step="0.5 ms", output_step="100 ms")
    raw["wind"]["speed"] = "0 m/s"
    raw["ship"]["roll"] = {"amplitude": f"{amplitude_deg} deg", "period": "1200 s", "phase": "0 deg"}
    raw["ship"]["pitch"] = {"amplitude": "0 deg", "period": "10 s"}
    raw["ship"]["heave"] = {"amplitude": "0 m", "period": "10 s"}
    for g in raw["aircraft"]["gears"]:
        t = g["tire"]
        t["friction_lateral"] = t["friction_longitudinal"] = 0.9  # tips before it slides (mu = 0.5 would slide)
        g["strut_stiffness"] = f"{float(g['strut_stiffness'].split()[0]) * stiff} N/m"
        t["vertical_stiffness"] = f"{float(t['vertical_stiffness'].split()[0]) * stiff} N/m"
    return simulate(Scenario.model_validate(raw))


@pytest.mark.slow
def test_margin_crosses_zero_at_the_closed_form_tip_angle():
    r = tilted(30.0)
    ds = r.data
    angle, roll = ds.stability_angle.values[:, 0], np.abs(ds.deck_roll.values)
    onset = int(np.argmax(angle <= 0.0))
    assert angle[0] > 0.0 and onset > 0
    assert roll[onset] == pytest.approx(TIP_DEG, abs=0.5)
    assert r.status == "overturned" and not r.complete
    assert TIP_DEG <= roll[-1] <= TIP_DEG + 1.5  # the stop: the body has rotated off its tip angle


@pytest.mark.slow
@pytest.mark.parametrize("offset, expected", [(-0.5, "complete"), (0.5, "overturned")])
def test_just_below_and_above_the_tip_angle(offset, expected):
    r = tilted(TIP_DEG + offset, duration=320.0)  # roll peaks at 300 s and stays within 0.1 % for 40 s
    assert r.status == expected
    m = r.summary["min_stability_margin"]["aircraft"]
    assert (m > 0.0) if expected == "complete" else (m < 0.0)
    assert (
        r.summary["overturned"]["aircraft"] is None if expected == "complete" else r.summary["overturned"]["aircraft"]
    )


@pytest.mark.parametrize("preset", ["three-winch", "rod-traction"])
def test_baselines_complete_with_positive_margins(preset):
    s = simulate(preset).summary
    assert s["status"] == "complete" and s["complete"]
    assert all(v > 0.0 for v in s["min_stability_margin"].values())
    assert all(v is None for v in s["overturned"].values())
    assert not any(s["hard_point_strikes"].values())


def test_hard_points_change_nothing_else():
    a = simulate("three-winch", [*SHORT])
    b = simulate("three-winch", [*SHORT, "aircraft.hard_points=[]"])
    assert "hard_point_clearance" not in b.data
    for name in b.data.data_vars:
        np.testing.assert_array_equal(a.data[name].values, b.data[name].values, err_msg=name)


def test_hard_point_strike_and_deck_penetration_stop(tmp_path, monkeypatch):
    touch = 'aircraft.hard_points=[{name = "skid", position = ["-9 m", "0 m", "0.0 m"]}]'
    r = simulate("three-winch", [*SHORT, touch])
    assert r.status == "complete"
    assert r.summary["hard_point_strikes"]["aircraft.skid"][0] == 0.0  # parked touching the deck
    deep = 'aircraft.hard_points=[{name = "skid", position = ["-9 m", "0 m", "-0.1 m"]}]'
    res = invoke(
        ["run", "three-winch", "--out", str(tmp_path / "o"), "--no-figures", "--set", deep], tmp_path, monkeypatch
    )
    assert res.exit_code == 3
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["status"] == "deck_penetration" and s["complete"] is False and s["final_time_s"] == 0.0


@pytest.mark.slow
@pytest.mark.parametrize(
    "preset, override, body, window",
    [
        ("three-winch", 'ship.roll.amplitude="25 deg"', "aircraft", (15.0, 23.0)),
        ("rod-traction-ss4", 'tractors.tractor.drive.speed="1.5 m/s"', "aircraft", (45.0, 52.0)),
    ],
)
def test_issue_capsize_cases_stop_overturned_with_exit_3(preset, override, body, window, tmp_path, monkeypatch):
    res = invoke(
        ["run", preset, "--out", str(tmp_path / "o"), "--no-figures", "-q", "--set", override], tmp_path, monkeypatch
    )
    assert res.exit_code == 3
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["status"] == "overturned" and s["complete"] is False
    assert window[0] < s["overturned"][body] < window[1]
    assert s["min_stability_margin"][body] < 0.0


def test_hard_point_refusals():
    from decktow.errors import ScenarioError
    from decktow.scenario.load import load_scenario

    point = '{name = "a", position = ["0 m", "0 m", "1 m"]}'
    two = f"aircraft.hard_points=[{point}, {point}]"
    with pytest.raises(ScenarioError, match="hard_points: names must be unique"):
        load_scenario("three-winch", [two])
    neg = 'aircraft.hard_points=[{name = "a", position = ["0 m", "0 m", "1 m"], max_penetration = "-1 cm"}]'
    with pytest.raises(ScenarioError, match="max_penetration"):
        load_scenario("three-winch", [neg])
