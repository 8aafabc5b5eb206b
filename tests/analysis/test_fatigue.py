"""Fatigue: rainflow counts, S-N curves, Miner damage, damage-equivalent loads, and a run's fatigue entries."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import rainflow
import xarray as xr

import decktow
from decktow.analysis.criteria import verdict
from decktow.elements import fatigue as FT
from decktow.elements import sn
from decktow.io import write_netcdf

ROD = ['duration="8 s"', 'traction_start="1 s"', 'steady_start="4 s"']


def _multiset(ranges, means, counts):
    return sorted(zip(np.round(ranges, 9).tolist(), np.round(means, 9).tolist(), counts.tolist(), strict=True))


def test_rainflow_counts_the_astm_e1049_example():
    # ASTM E1049-85 (2011) Fig. 6 / Table 4: the history -2 1 -3 5 -1 3 -4 4 -2 gives ranges 3 (0.5), 4 (1.5),
    # 6 (0.5), 8 (1.0), 9 (0.5)
    ranges, _, counts = sn.cycles(np.array([-2.0, 1, -3, 5, -1, 3, -4, 4, -2]))
    got: dict[float, float] = {}
    for r, c in zip(ranges.tolist(), counts.tolist(), strict=True):
        got[r] = got.get(r, 0.0) + c
    assert got == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}


def test_turning_points_are_the_reversals_rainflow_finds():
    rng = np.random.default_rng(3)
    for _ in range(300):
        x = np.round(rng.normal(size=int(rng.integers(2, 80))), 1)  # rounded: plateaus and repeats
        expected = [v for _, v in rainflow.reversals(x.tolist())]
        assert sn.turning_points(x).tolist() == expected, x


@pytest.fixture(scope="module")
def rod_run():
    return decktow.simulate(decktow.load_scenario("rod-traction", ROD))


def test_counts_on_decktows_own_histories_equal_the_package_on_every_sample(rod_run):
    ds, total = rod_run.data, 0
    keep = np.asarray(ds["time"].values) >= 1.0 - 1e-9
    histories = [ds["towbar_force"].sel(tow_bar="tow_bar", component=c).values for c in ("axial", "lateral")]
    histories += [ds["gear_force"].sel(gear=g).values for g in ("gear_1", "gear_2", "gear_3")]
    for x in histories:
        mine = _multiset(*sn.cycles(np.asarray(x)[keep]))
        ref = np.array([c[:3] for c in rainflow.extract_cycles(np.asarray(x)[keep].tolist())])
        assert mine == _multiset(ref[:, 0], ref[:, 1], ref[:, 2])
        total += len(mine)
    assert total > 10


def _constant_amplitude(load_range: float, n: int) -> np.ndarray:
    return np.tile([0.0, load_range], n + 1)[:-1]  # n full cycles 0 -> R -> 0 ... and the residual halves


def test_miner_damage_of_constant_amplitude_is_n_over_n_of_the_curve():
    curve = sn.CURVES["DNV-RP-C203:D-air"]
    area = 1.0e-3  # [m2]: 150 kN -> 150 MPa, above the knee (52.63 MPa at 1e7)
    ranges, _, counts = sn.cycles(_constant_amplitude(150e3, 100))
    cycles = float(counts.sum())
    n_fail = 10.0**12.164 * 150.0**-3.0
    assert sn.damage(ranges, counts, curve, 1e-6 / area) == pytest.approx(cycles / n_fail, rel=1e-12)
    assert cycles == pytest.approx(100.0)  # the ends' residual halves make up the last cycle


def test_a_two_slope_curve_meets_at_its_knee_and_takes_m2_below_it():
    curve = sn.CURVES["DNV-RP-C203:D-air"]
    knee = curve.knee_stress
    assert knee == pytest.approx(52.63, abs=0.02)  # DNV-RP-C203 Table 2-1: fatigue limit at 1e7 cycles
    above, at, below = curve.cycles_to_failure(np.array([knee * (1 + 1e-12), knee, knee * (1 - 1e-12)]))
    assert above == pytest.approx(1e7, rel=1e-9) and at == pytest.approx(1e7, rel=1e-9)
    assert below == pytest.approx(1e7, rel=1e-9)
    assert curve.cycles_to_failure(np.array([knee / 2]))[0] == pytest.approx(1e7 * 2.0**5, rel=1e-9)
    assert curve.cycles_to_failure(np.array([knee * 2]))[0] == pytest.approx(1e7 / 2.0**3, rel=1e-9)


@pytest.mark.parametrize("name", [n for n, c in sn.CURVES.items() if c.log_a2 is not None])
def test_the_catalogues_second_slopes_are_the_standards_within_its_rounding(name):
    c = sn.CURVES[name]
    assert c.log_a2_continuous == pytest.approx(c.log_a2, abs=1.5e-3)


def test_a_constant_amplitude_del_is_its_range_at_the_reference_count():
    ranges, _, counts = sn.cycles(_constant_amplitude(7.5e3, 40))
    for m in (3.0, 4.0, 5.0):
        assert sn.del_range(ranges, counts, m, float(counts.sum())) == pytest.approx(7.5e3, rel=1e-12)
    # twice the reference cycles: the range over 2^(1/m)
    assert sn.del_range(ranges, counts, 3.0, 2 * counts.sum()) == pytest.approx(7.5e3 / 2 ** (1 / 3), rel=1e-12)


@pytest.mark.parametrize("name", ["DNV-RP-C203:F-air", "DNV-OS-E301:studless-chain", "DNV-OS-E301:spiral-rope"])
def test_damage_scales_as_the_load_factor_to_the_slope(name):
    curve = sn.CURVES[name]
    rng = np.random.default_rng(5)
    ranges, counts = rng.uniform(1e5, 5e5, 300), rng.choice([0.5, 1.0], 300)  # 100-500 MPa on 1000 mm2
    d1 = sn.damage(ranges, counts, curve, 1e-3)
    d2 = sn.damage(ranges * 1.7, counts, curve, 1e-3)
    assert ranges.min() * 1e-3 > (curve.knee_stress or 0.0)  # one branch of the curve
    assert d2 / d1 == pytest.approx(1.7**curve.m1, rel=1e-10)


def test_the_thickness_correction_applies_above_the_reference_thickness_only():
    curve = sn.CURVES["DNV-RP-C203:F-air"]  # k = 0.25, t_ref = 25 mm
    assert curve.thickness_factor(0.020) == 1.0 and curve.thickness_factor(None) == 1.0
    assert curve.thickness_factor(0.050) == pytest.approx(2.0**0.25)


def test_a_rod_run_reports_the_tow_bars_damage_and_del(rod_run):
    f = rod_run.summary["fatigue"]
    axial = f["tow_bar.tow_bar.axial"]
    assert set(axial) >= {"damage", "del_range", "del_reference_cycles", "del_slope", "cycles", "max_range", "start_s"}
    assert axial["damage"] > 0.0 and axial["del_range"] > 0.0 and axial["start_s"] == 1.0
    assert axial["del_reference_cycles"] == pytest.approx(7.0)  # 1 Hz x (8 s - 1 s)
    assert axial["del_slope"] == 3.0 and axial["curve"] == "DNV-RP-C203:F-air"
    assert axial["assumed"] == ["curve", "section"]
    assert {"tow_bar.tow_bar.lateral", "gear.gear_1"} <= set(f)
    assert not any(name.startswith("gear.tractor") for name in f)  # the aircraft's struts only
    x = (
        rod_run.data["towbar_force"]
        .sel(tow_bar="tow_bar", component="axial")
        .values[rod_run.data["time"].values >= 1.0 - 1e-9]
    )
    ranges, _, counts = sn.cycles(x)
    assert axial["max_range"] == pytest.approx(ranges.max()) and axial["cycles"] == pytest.approx(counts.sum())
    expected = sn.damage(ranges, counts, sn.CURVES["DNV-RP-C203:F-air"], 1e-6 / 1.5e-3)
    assert axial["damage"] == pytest.approx(expected, rel=1e-12)
    h = rod_run.data["fatigue_cycle_histogram"].sel(fatigue_element="tow_bar.tow_bar.axial")
    assert float(h.sum()) == pytest.approx(counts.sum())


def test_results_nc_keeps_what_the_summary_reads(rod_run, tmp_path):
    write_netcdf(rod_run.data, tmp_path / "results.nc")
    with xr.open_dataset(tmp_path / "results.nc", engine="h5netcdf") as ds:
        assert decktow.analysis.summary(ds)["fatigue"] == rod_run.summary["fatigue"]
        assert ds["fatigue_range_edges"].attrs["units"] == "N"
        assert ds["fatigue_cycle_histogram"].attrs["ancillary_variables"] == "fatigue_range_edges fatigue_mean_edges"


OVERRIDES = """extends = "rod-traction"
[fatigue.tow_bar]
area = "3000 mm**2"
[fatigue.elements."tow_bar.tow_bar.lateral"]
curve = "DNV-RP-C203:W3-fc"
"""


def test_the_kind_and_element_tables_replace_the_defaults(rod_run, tmp_path):
    (tmp_path / "s.toml").write_text(OVERRIDES, encoding="utf-8")
    f = decktow.simulate(decktow.load_scenario(tmp_path / "s.toml", ROD)).summary["fatigue"]
    base = rod_run.summary["fatigue"]
    axial, lateral = f["tow_bar.tow_bar.axial"], f["tow_bar.tow_bar.lateral"]
    assert axial["damage"] == pytest.approx(base["tow_bar.tow_bar.axial"]["damage"] / 2.0**3, rel=1e-10)
    assert axial["assumed"] == ["curve"] and lateral["assumed"] == [] and lateral["curve"] == "DNV-RP-C203:W3-fc"
    assert axial["del_range"] == pytest.approx(base["tow_bar.tow_bar.axial"]["del_range"])  # loads, not stresses


def test_an_unknown_fatigue_element_is_refused(tmp_path):
    (tmp_path / "s.toml").write_text(OVERRIDES.replace("tow_bar.tow_bar.lateral", "tow_bar.bar.axial"), "utf-8")
    with pytest.raises(ValueError) as err:
        decktow.load_scenario(tmp_path / "s.toml", ROD)
    for part in ("fatigue.elements.tow_bar.bar.axial", "not a fatigue element", "tow_bar.tow_bar.axial"):
        assert part in str(err.value), str(err.value)


def test_parameters_give_the_same_damage_as_the_named_curve(rod_run):
    sets = [*ROD, "fatigue.tow_bar.m1=3", "fatigue.tow_bar.log_a1=11.855", "fatigue.tow_bar.m2=5"]
    sc = decktow.load_scenario("rod-traction", [*sets, "fatigue.tow_bar.knee_cycles=1e7"])
    got = decktow.simulate(sc).summary["fatigue"]["tow_bar.tow_bar.axial"]
    assert got["curve"] == "parameters"
    assert got["damage"] == pytest.approx(rod_run.summary["fatigue"]["tow_bar.tow_bar.axial"]["damage"], rel=1e-12)
    knee = 10 ** ((11.855 - 7) / 3)  # [MPa]
    sc = decktow.load_scenario("rod-traction", [*sets, f'fatigue.tow_bar.knee_stress="{knee} MPa"'])
    [entry] = [e for e in FT.plan(sc) if e["name"] == "tow_bar.tow_bar.axial"]
    assert entry["knee_cycles"] == pytest.approx(1e7, rel=1e-12)


def test_the_damage_limit_is_a_check_with_its_utilisation(rod_run):
    ds = rod_run.data.copy()
    damage = rod_run.summary["fatigue"]["tow_bar.tow_bar.axial"]["damage"]
    limits = json.loads(ds.attrs["limits"])
    ds.attrs["limits"] = json.dumps({**limits, "fatigue_damage_per_run": damage * 2})
    v = verdict(ds)
    [check] = [c for c in v["checks"] if c["element"] == "tow_bar.tow_bar.axial"]
    assert check["criterion"] == "fatigue_damage_per_run" and check["utilisation"] == pytest.approx(0.5)
    assert check["time_s"] is None and check["passed"]
    ds.attrs["limits"] = json.dumps({**limits, "fatigue_damage_per_run": damage / 2})
    v = verdict(ds)
    broken = [x for x in v["violations"] if x["criterion"] == "fatigue_damage_per_run"]
    assert [x["element"] for x in broken if x["element"].startswith("tow_bar")] == ["tow_bar.tow_bar.axial"]
    assert v["safe"] is False


def test_a_scenario_sets_the_damage_limit():
    sc = decktow.load_scenario("rod-traction", [*ROD, "limits.fatigue_damage_per_run=1e-30"])
    v = decktow.simulate(sc).summary["verdict"]
    assert any(x["criterion"] == "fatigue_damage_per_run" for x in v["violations"])


def test_counting_switched_off_gives_no_fatigue_entries():
    r = decktow.simulate(decktow.load_scenario("rod-traction", [*ROD, "fatigue.enabled=false"]))
    assert "fatigue" not in r.summary and "fatigue_damage" not in r.data


def test_counting_starts_at_fatigue_start(rod_run):
    r = decktow.simulate(decktow.load_scenario("rod-traction", [*ROD, 'fatigue.start="5 s"']))
    axial = r.summary["fatigue"]["tow_bar.tow_bar.axial"]
    assert axial["start_s"] == 5.0 and axial["del_reference_cycles"] == pytest.approx(3.0)
    assert axial["cycles"] < rod_run.summary["fatigue"]["tow_bar.tow_bar.axial"]["cycles"]


BAD = {
    "start after the end": ('fatigue.start="9 s"', ["fatigue.start = 9 s", "the rule is fatigue.start < duration"]),
    "unknown curve": (
        'fatigue.tow_bar.curve="X"',
        ["curve = 'X'", "the rule is a named curve", "DNV-RP-C203:<B1|B2|C|C1|C2|D|E|F|F1|F3|G|W1|W2|W3>-<air|cp|fc>"],
    ),
    "parameters incomplete": (
        "fatigue.winch.m1=3",
        ["m1 given", "the rule is m1 and log_a1 both"],
    ),
    "area and stress": ('fatigue.gear.stress_per_load="1 MPa/kN"', None),
    "negative area": ('fatigue.gear.area="-1 mm**2"', ["fatigue.gear.area = '-1 mm**2'", "the rule is > 0 mm**2"]),
}


@pytest.mark.parametrize(("setting", "parts"), BAD.values(), ids=BAD.keys())
def test_bad_fatigue_input_is_refused_before_simulating(setting, parts):
    sets = [*ROD, setting]
    if parts is None:  # the two sources of the stress together
        sets.append('fatigue.gear.area="1000 mm**2"')
        parts = ["area and stress_per_load", "the rule is one of them"]
    with pytest.raises(ValueError) as err:
        decktow.load_scenario("rod-traction", sets)
    text = str(err.value)
    for part in parts:
        assert part in text, (part, text)


def test_every_declared_default_curve_is_a_named_curve():
    from decktow.elements import BLOCKS

    decls = [f for blk in BLOCKS for f in getattr(blk, "FATIGUE", ())]
    assert {f.output for f in decls} == {
        "towbar_force",
        "rope_tension",
        "tie_down_tension",
        "chock_force_resultant",
        "gear_force",
    }
    for f in decls:
        assert f.curve in sn.CURVES and f.area > 0.0 and math.isfinite(f.area)


def test_the_histogram_bins_as_numpy_histogram2d():
    rng = np.random.default_rng(8)
    ranges, _, counts = sn.cycles(rng.normal(size=2000))
    means = rng.normal(size=ranges.size)
    h, redges, medges = sn.histogram(ranges, means, counts)
    ref, _, _ = np.histogram2d(ranges, means, bins=(redges, medges), weights=counts)
    assert np.array_equal(h, ref) and h.sum() == pytest.approx(counts.sum())


@pytest.mark.slow
def test_the_run_report_has_the_fatigue_table(rod_run):
    from decktow.report.run import run_sections

    sections = {s.id: s for s in run_sections(rod_run.data, rod_run.summary)}
    assert list(sections)[-2:] == ["fatigue", "figures"]
    body = sections["fatigue"].body
    assert "tow_bar.tow_bar.axial" in body and "DNV-RP-C203:F-air*" in body and "a default curve or section" in body
    off = decktow.simulate(decktow.load_scenario("rod-traction", [*ROD, "fatigue.enabled=false"]))
    assert "fatigue" not in {s.id for s in run_sections(off.data, off.summary)}


def test_a_studys_rows_and_the_tidy_summary_hold_the_fatigue_numbers(rod_run):
    from decktow.analysis.tidy import summary_records
    from decktow.studies.store import summary_rows

    axial = rod_run.summary["fatigue"]["tow_bar.tow_bar.axial"]
    rows = {(r["metric"], r["element"]): r for r in summary_rows("a", rod_run.summary)}
    assert rows[("fatigue_damage", "tow_bar.tow_bar.axial")]["value"] == axial["damage"]
    assert rows[("fatigue_del_range", "tow_bar.tow_bar.axial")]["unit"] == "N"
    assert ("fatigue_curve", "tow_bar.tow_bar.axial") not in rows  # text is no number
    tidy = {(r["quantity"], r["element"]): r for r in summary_records(rod_run.summary)}
    assert tidy[("fatigue_start_s", "tow_bar.tow_bar.axial")]["unit"] == "s"
    assert tidy[("fatigue_del_range", "tow_bar.tow_bar.axial")]["value"] == axial["del_range"]


@pytest.mark.parametrize("cls", ["C", "C1", "C2", "D", "E", "F", "F1", "F3", "G", "W1", "W2", "W3"])
def test_free_corrosion_is_a_third_of_the_life_in_air(cls):
    # DNV-RP-C203: the free-corrosion curves of C to W3 are the in-air first slopes over 3 (a check of the table)
    air, fc = sn.CURVES[f"DNV-RP-C203:{cls}-air"], sn.CURVES[f"DNV-RP-C203:{cls}-fc"]
    assert fc.log_a1 == pytest.approx(air.log_a1 - math.log10(3.0), abs=1.5e-3) and fc.m2 is None


def test_the_fatigue_tables_note_names_the_fatigue_table():
    """The caption's ``[fatigue]`` is text, not console markup (which would swallow it)."""
    import io

    from rich.console import Console

    from decktow.tables import fatigue_table

    entry = {"damage": 1e-6, "del_range": 1.5e4, "del_reference_cycles": 35.0, "curve": "DNV-RP-C203:D-air"}
    table = fatigue_table({"fatigue": {"tow_bar.tow_bar.axial": {**entry, "assumed": True}}})
    buf = io.StringIO()
    Console(file=buf, width=120).print(table)
    assert "set them in [fatigue]" in buf.getvalue()
