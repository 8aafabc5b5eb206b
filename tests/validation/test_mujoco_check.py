"""decktow against MuJoCo on the same model: a short version of ``decktow validate mujoco``.

The whole comparison (45 s winch baseline, 60 s rod baseline, plus MuJoCo at dt/4) takes a few
minutes; here 5 s of each baseline, at the scenario's time step only, with the same targets
(1 % on every extreme, 2 % normalised RMS on every history).

The winch baseline's drums are braked until ``traction_start`` = 10 s: in its first 5 s the front
rope carries only about 300 N and the CG moves by millimetres, so the comparison would be nearly
trivial. The test therefore starts the traction at 1 s (``--set traction_start="1 s"``): in 5 s the
front rope then reaches about 42 kN, the CG travels about 3.9 m and the gear and lateral tire
forces swing by 3-10 kN. The rod baseline's traction starts at 2 s: in 5 s the tow-bar force
reaches about 6 kN and the CG travels about 2.2 m, meaningful as it is.
"""

from __future__ import annotations

import csv
import importlib

import numpy as np
import pytest
from typer.testing import CliRunner

import decktow
from decktow.cli import app
from decktow.validation import mujoco as check
from decktow.validation.mujoco import comparison, mjcf, plant

WINCH_5S = ["traction_start=1 s"]
# a winch case where the nose tire side-slips and the front capstan slips (the baselines never do)
WINCH_STRESS = [
    "traction_start=1 s",
    "winches.front.capstan.tail_tension=40 N",
    "aircraft.gears.gear_1.tire.friction_lateral=0.05",
]


def _check_rows(rows):
    assert rows
    bad = [r for r in rows if not r["pass"]]
    assert not bad, "\n".join(
        f"{r['quantity']} {r['element']}: {r['decktow']:.6g} vs {r['mujoco']:.6g} "
        f"({100 * r['relative_difference']:.3g} %)"
        for r in bad
    )
    assert {r["element"] for r in rows if r["quantity"] == "run_complete"} >= {"decktow", "mujoco"}
    for r in rows:
        if r["quantity"] == "run_complete":
            assert r["mujoco"] == 1.0 and r["decktow"] == 1.0
            continue
        target = check.NRMS_TARGET if r["quantity"].endswith("_history") else check.EXTREME_TARGET
        assert r["target"] == target
        assert r["relative_difference"] <= target


@pytest.fixture(scope="module")
def _mujoco():
    return pytest.importorskip("mujoco", reason="the MuJoCo check needs `pip install '.[validation]'` (package mujoco)")


def test_mujoco_behaves_as_the_check_assumes(_mujoco):
    checks = check.mujoco_self_check()
    assert all(checks.values()), checks


def test_mjcf_maps_elements(_mujoco):
    sc = decktow.load_scenario("rod-traction")
    xml = check.build_mjcf(sc)
    m = _mujoco.MjModel.from_xml_string(xml)
    assert m.nbody == 1 + 1 + 2 + 7  # world, deck, aircraft + tractor, 7 wheels
    assert m.njnt == 2 + 7 and m.ntendon == 1
    assert m.na == 7 * 3 + 3 + 2  # tire deflections and spin; drive; path
    assert m.ngeom > 0 and not m.geom_contype.any() and not m.geom_conaffinity.any()
    assert m.opt.gravity[2] == pytest.approx(-9.80665)
    sc = decktow.load_scenario("secured-helicopter")
    m = _mujoco.MjModel.from_xml_string(check.build_mjcf(sc))
    assert m.nsite == 4 and m.ntendon == 0  # a site per chain fitting; chains are forces, not tendons


@pytest.mark.slow  # runs the scenario in MuJoCo
@pytest.mark.parametrize("name, overrides", [("three-winch", WINCH_5S), ("rod-traction", [])])
def test_five_seconds_agree(_mujoco, name, overrides):
    sc = decktow.load_scenario(name, overrides)
    runs = {}
    rows = check.compare(sc, duration=5.0, fine=False, _runs=runs)
    _check_rows(rows)
    # the compared window is not trivial
    extremes = {(r["quantity"], r["element"]): r["decktow"] for r in rows}
    if name == "three-winch":
        assert extremes[("max_rope_tension", "front")] > 20e3
        assert extremes[("cg_displacement", "x")] > 2.0
    else:
        assert extremes[("max_abs_towbar_axial_force", "axial")] > 3e3
        assert extremes[("cg_displacement", "x")] > 1.0
    assert min(v for (q, _), v in extremes.items() if q == "gear_force_range") > 100.0
    assert runs["mujoco"].attrs["complete"] == 1


@pytest.mark.slow  # runs the scenario in MuJoCo
@pytest.mark.parametrize(
    "name, overrides, duration, flags",
    [
        ("three-winch", WINCH_STRESS, 5.0, ("sideslip", "capstan_slip")),
        ("rod-traction-ss4", [], 48.0, ("sideslip", "off_ground")),  # the first lift-off comes at 46.4 s
    ],
)
def test_sliding_slipping_and_lift_off_agree(_mujoco, name, overrides, duration, flags):
    """The stick-slip switch, capstan slip and contact loss, compared over runs in which they happen."""
    sc = decktow.load_scenario(name, overrides)
    runs = {}
    rows = check.compare(sc, duration=duration, fine=False, _runs=runs)
    for flag in flags:  # the events really happen in the compared window
        assert int(runs["decktow"][flag].sum()) > 0, flag
    _check_rows(rows)


@pytest.mark.slow  # runs the scenario in MuJoCo
def test_secured_helicopter_agrees(_mujoco):
    """Tie-down chains (tension only, deck fittings on the moving deck, l0 from the pretension) and
    parking brakes, over 15 s of sea state 4 in which every chain goes slack and taut again."""
    sc = decktow.load_scenario("secured-helicopter")
    runs = {}
    rows = check.compare(sc, duration=15.0, fine=False, _runs=runs)
    _check_rows(rows)
    chains = [c.name for c in sc.tie_downs]
    extremes = {(r["quantity"], r["element"]): r["decktow"] for r in rows}
    for c in chains:
        assert extremes[("max_tie_down_tension", c)] > 20e3  # from 4.5 kN pretension
        assert ("tie_down_tension_history", c) in extremes
    for tire in ("tire_2", "tire_3"):  # the braked main wheels hold the aircraft fore and aft
        assert extremes[("longitudinal_tire_force_range", tire)] > 1e3
    assert ("longitudinal_tire_force_range", "tire_1") not in extremes  # the nose wheel rolls free
    slack = runs["decktow"].tie_down_slack.sum("time")
    assert (slack > 0).all() and (slack < runs["decktow"].sizes["time"]).all()
    assert (runs["mujoco"].tie_down_slack.sum("time").values == slack.values).all()


@pytest.mark.slow  # runs the scenario in MuJoCo
def test_chocked_helicopter_agrees(_mujoco):
    """Wheel chocks (compression only, fixed to the moving deck, placed by decktow at t = 0) with the chains
    and brakes, over 15 s of sea state 4 in which every chock takes load and lets go again."""
    sc = decktow.load_scenario("chocked-helicopter")
    runs = {}
    rows = check.compare(sc, duration=15.0, fine=False, _runs=runs)
    _check_rows(rows)
    extremes = {(r["quantity"], r["element"]): r["decktow"] for r in rows}
    for c in sc.chocks:
        assert extremes[("max_chock_force", c.name)] > 1e3
        assert ("chock_force_history", c.name) in extremes
        loaded = runs["decktow"]["chock_force_resultant"].sel(chock=c.name).values > 0
        assert loaded.any() and not loaded.all()
    assert (runs["mujoco"]["chock_ride_over"].values == runs["decktow"]["chock_ride_over"].values).all()
    np.testing.assert_allclose(
        runs["mujoco"]["chock_force"].values, runs["decktow"]["chock_force"].values, rtol=1e-6, atol=1e-3
    )


def test_every_modelled_element_has_its_twin():
    """A schema class the check declares modelled is an element with its MuJoCo twin in plant.py (or a
    declared non-element): declaring a new element modelled without a twin would compare it without its
    forces."""
    assert set(mjcf.modelled()) == set(plant.TWINS) | plant.NOT_ELEMENTS
    assert not set(plant.TWINS) & plant.NOT_ELEMENTS
    for twin in set(plant.TWINS.values()):
        assert callable(getattr(twin, "stage", None)), twin


def test_an_element_twin_declares_its_table_and_what_it_models():
    """An element twin (plant.ElementTwin) names its scenario list and the fields it reads; the check's
    table of what it models is the hand-written one plus theirs."""
    table = mjcf.modelled()
    assert plant.ELEMENT_TWINS and plant.TieDownTwin in plant.ELEMENT_TWINS
    for twin in plant.ELEMENT_TWINS:
        assert twin.TABLE in twin.MODELLED["Scenario"], twin
        for cls, fields in twin.MODELLED.items():
            assert fields <= table[cls], (twin, cls)
        assert twin.TABLE not in mjcf._MODELLED["Scenario"], twin  # declared once, by the twin


def test_every_preset_is_modelled():
    for name in decktow.scenario.load.preset_names():
        assert check.unmodelled(decktow.load_scenario(name)) == [], name


@pytest.mark.parametrize(
    "name, patch, expected",
    [
        ("secured-helicopter", ("Scenario", "tie_downs"), ["tie_downs = [front_left, front_right"]),
        ("secured-helicopter", ("Gear", "brake"), ["aircraft.gears.gear_2.brake", "aircraft.gears.gear_3.brake"]),
        ("three-winch", ("WinchControl", "mode", {"tension"}), ["winches.front.control.mode = 'speed'"]),
    ],
)
def test_an_element_the_check_does_not_model_is_refused(monkeypatch, tmp_path, name, patch, expected):
    """The check refuses, naming the element, rather than leave it out of the comparison: here with the
    element taken out of the check's table of what it models (as a new schema element would be)."""
    from decktow.errors import ScenarioError

    if len(patch) == 2:  # the field taken out of what the check models (a twin's declaration included)
        table = mjcf.modelled()
        table[patch[0]] = table[patch[0]] - {patch[1]}
        monkeypatch.setattr(mjcf, "modelled", lambda: table)
    else:
        monkeypatch.setitem(mjcf._MODELLED_VALUES, patch[:2], patch[2])
    sc = decktow.load_scenario(name)

    def no_run(*a, **k):
        raise AssertionError("a refused scenario was simulated")

    monkeypatch.setattr(importlib.import_module("decktow.simulate"), "simulate", no_run)
    for call in (
        lambda: check.compare(sc),
        lambda: check.build_mjcf(sc),
        lambda: check.validate(["rod-traction", name], out_dir=tmp_path / "v"),
    ):
        with pytest.raises(ScenarioError) as info:
            call()
        text = "\n".join(info.value.messages)
        for e in expected:
            assert e in text
        assert "MuJoCo check" in text
    assert not (tmp_path / "v").exists()
    result = CliRunner().invoke(app, ["validate", "mujoco", name, "--out", str(tmp_path / "c")], catch_exceptions=False)
    if check.mujoco_available():
        assert result.exit_code == 2, result.output
        assert expected[0] in result.output and "nothing was simulated" in result.output
    assert not (tmp_path / "c").exists()


# the nose tire starts in a zone of lateral friction 0.05 and leaves it after about 1 m (it side-slips in
# it); the main tires start in a wet-steel zone, gear_2's in a factor zone over it (the last one wins),
# and leave them
ZONES_5S = [
    "traction_start=1 s",
    'deck_surfaces=[{name="slick", polygon=[[3, -1], [5.6, -1], [5.6, 1], [3, 1]], friction_longitudinal=0.5, '
    'friction_lateral=0.05}, {name="plate", polygon=[[-4, -4], [0, -4], [0, 4], [-4, 4]], surface="wet-steel"}, '
    '{name="half", polygon=[[-3, 1], [-1, 1], [-2, 3.5]], friction_factor=0.5}]',
]


@pytest.mark.slow  # runs the scenario in MuJoCo
def test_deck_surfaces_agree(_mujoco):
    """Deck surface zones: the twin looks each tire's friction up at its contact point again (a winding
    number, laws.zone_friction); the nose tire side-slips in its zone: the comparison's rows agree."""
    sc = decktow.load_scenario("three-winch", ZONES_5S)
    assert check.unmodelled(sc) == []
    runs = {}
    rows = check.compare(sc, duration=5.0, fine=False, _runs=runs)
    _check_rows(rows)
    ds = runs["decktow"]
    zone = ds["tire_surface"].values
    assert zone[0].tolist() == [0, 2, 1]  # the nose in slick, gear_2 in half (over plate), gear_3 in plate
    assert zone[-1].tolist() == [-1, -1, -1]  # every tire left its zone in the 5 s
    slid = ds["sideslip"].sel(tire="tire_1").values == 1
    assert slid[zone[:, 0] == 0].sum() > 10  # the nose side-slips in its zone (its own friction is 0.5)


def test_a_zone_the_check_does_not_model_is_refused(monkeypatch):
    """Were the twin not to read the zones, the check would refuse them by name, not leave them out."""
    table = mjcf.modelled()
    table["Scenario"] = table["Scenario"] - {"deck_surfaces"}
    monkeypatch.setattr(mjcf, "modelled", lambda: table)
    sc = decktow.load_scenario("three-winch", ZONES_5S)
    (line,) = check.unmodelled(sc)
    assert line.startswith("deck_surfaces = [slick, plate, half]: the MuJoCo check does not model Scenario.")


@pytest.mark.slow  # runs the scenario in MuJoCo
def test_a_run_that_stops_early_fails_the_comparison(_mujoco, monkeypatch):
    real = comparison.run_mujoco

    def stopped(sc, duration=None, time_step=None):
        ds = real(sc, duration, time_step)
        ds = ds.isel(time=slice(0, ds.sizes["time"] // 2))
        ds.attrs["complete"] = 0
        return ds

    monkeypatch.setattr(comparison, "run_mujoco", stopped)
    rows = check.compare(decktow.load_scenario("rod-traction"), duration=3.0, fine=False)
    failed = [r for r in rows if not r["pass"]]
    assert [(r["quantity"], r["element"]) for r in failed] == [("run_complete", "mujoco")]


def test_duration_keeps_the_scenario_rules(_mujoco, tmp_path):
    for bad in ("0.03", "nan", "inf", "-1"):
        result = CliRunner().invoke(
            app,
            ["validate", "mujoco", "rod-traction", "--duration", bad, "--no-fine", "--out", str(tmp_path / "v")],
            catch_exceptions=False,
        )
        assert result.exit_code == 2, (bad, result.output)
        assert "duration" in result.output
    assert not (tmp_path / "v").exists()


def test_cli_without_mujoco_exits_2(monkeypatch, tmp_path):
    monkeypatch.setattr(check, "mujoco_available", lambda: False)
    result = CliRunner().invoke(app, ["validate", "mujoco", "--out", str(tmp_path / "v")], catch_exceptions=False)
    assert result.exit_code == 2
    assert "pip install" in result.output and "validation" in result.output
    assert not (tmp_path / "v").exists()


def test_cli_unknown_scenario_exits_2(_mujoco, tmp_path):
    result = CliRunner().invoke(
        app, ["validate", "mujoco", "no-such-preset", "--out", str(tmp_path / "v")], catch_exceptions=False
    )
    assert result.exit_code == 2
    assert not (tmp_path / "v").exists()


@pytest.mark.slow  # runs the scenario in MuJoCo
def test_cli_run_writes_validation_csv(_mujoco, tmp_path):
    out = tmp_path / "v"
    result = CliRunner().invoke(
        app,
        ["validate", "mujoco", "rod-traction", "--duration", "3", "--no-fine", "--out", str(out)],
        catch_exceptions=False,
    )
    assert result.exit_code == 0, result.output
    with open(out / "validation.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0])[:8] == [
        "scenario",
        "quantity",
        "element",
        "decktow",
        "mujoco",
        "relative_difference",
        "target",
        "pass",
    ]
    assert {r["scenario"] for r in rows} == {"rod-traction"}
    assert all(r["pass"] == "True" for r in rows)
    assert (out / "figures" / "rod-traction_gear_force_history.png").is_file()
    assert not list(out.glob(".*.tmp"))


# end of travel: the front drum brakes at 81 m of free rope (from about 84.4 m), the tractor stops at
# the end of a 14 m path (it starts 4.5 m short of it)
END_OF_TRAVEL = [
    ("three-winch", ["traction_start=1 s", "winches.front.control.min_free_length=81 m"], 8.0),
    ("rod-traction", ['path.control_points=[["0 m", "0 m"], ["14 m", "0 m"]]'], 10.0),
]


@pytest.mark.slow  # runs the scenario in MuJoCo
@pytest.mark.parametrize("name, overrides, duration", END_OF_TRAVEL)
def test_end_of_travel_agrees(_mujoco, name, overrides, duration, monkeypatch):
    sc = decktow.load_scenario(name, overrides)
    runs = {}
    rows = check.compare(sc, duration=duration, fine=False, _runs=runs)
    ds = runs["decktow"]
    if name == "three-winch":  # the end of travel is reached in the compared window
        assert ds.winch_end_of_travel.sel(winch="front").values.any()
        assert ds.rope_free_length.sel(winch="front").values.min() == pytest.approx(81.0, abs=0.01)
    else:
        assert ds.path_remaining_length.values.min() < 0.0
        assert ds.tractor_speed_setpoint.values[ds.time.values > 3.0].min() == 0.0
    _check_rows(rows)
    # the comparison sees the law: without it in the check, it fails
    monkeypatch.setattr(plant, "drum_with_end_stop", lambda dacc, *args: (dacc, 0.0))
    monkeypatch.setattr(plant, "arc_length_to_end", lambda pts, u: 1e9)
    rows = check.compare(sc, duration=duration, fine=False)
    assert not all(r["pass"] for r in rows)


def test_the_brush_tire_is_modelled_and_a_tire_model_the_check_lacks_is_refused(monkeypatch):
    """The check models both tire models (plant.GearTwin: laws.friction_ellipse or brush.BrushLaw): a brush
    tire and its table are accepted. The switch stays guarded: were the brush model not among the values the
    check implements (as a new tire model would not be), it is refused naming the key, the value and the
    rule."""
    brush = decktow.load_scenario("three-winch", ['aircraft.gears.gear_2.tire.model="brush"'])
    assert check.unmodelled(brush) == []
    table = decktow.load_scenario("three-winch", ['aircraft.gears.gear_2.tire.brush.nominal_load="40 kN"'])
    assert check.unmodelled(table) == []
    monkeypatch.setitem(mjcf._MODELLED_VALUES, ("Tire", "model"), {"paper"})
    (line,) = check.unmodelled(brush)
    assert line.startswith("aircraft.gears.gear_2.tire.model = 'brush': the MuJoCo check models only ['paper']")
    assert "it refuses the scenario rather than compare something else" in line
