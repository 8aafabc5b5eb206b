"""CF-1.10: the IOOS compliance checker (cf:1.10) and cf_xarray on every kind of NetCDF file decktow writes.

The checker runs offline: without a ``standard_name_vocabulary`` attribute it uses the standard-name table it
ships with; any network request it tried would be recorded here and fail the test.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import decktow
from decktow.io import write_netcdf

pytest.importorskip("compliance_checker", reason="the test extra's compliance-checker is not installed")
cf_xarray = pytest.importorskip("cf_xarray", reason="the test extra's cf_xarray is not installed")

#: the one check the checker cannot run on label coordinates (it subtracts strings to test monotonicity); the
#: time coordinate's monotonicity is tested here instead
STRING_LABELS_CHECK = "check_coordinate_variables_strict_monotonicity"
#: the one recommendation (medium priority) the files do not follow: CF suggests element dimensions before
#: time (the output contract keeps time first, as xarray users index it)
DIMENSION_ORDER = "§2.4 Dimensions"

ZONES = (
    '[{name="wet", polygon=[[3, -2], [6, -2], [6, 2]], surface="wet-nonskid"}, '
    '{name="line", polygon=[[-3, -3], [0, -3], [0, 3], [-3, 3]], friction_factor=0.5}]'
)
RUNS = {
    "winch": ("three-winch", ['duration="2 s"', 'traction_start="1 s"']),
    "rod": ("rod-traction", ['duration="3 s"', 'traction_start="1 s"', 'steady_start="2 s"']),
    "irregular": ("three-winch-irregular", ['duration="4 s"', 'traction_start="2 s"', 'steady_start="3 s"']),
    "secured": ("secured-helicopter", ['duration="3 s"', 'steady_start="2 s"']),
    # deck surface zones: the tires' zone index and friction, the zones' coordinate
    "zones": ("three-winch", ['duration="2 s"', 'traction_start="1 s"', f"deck_surfaces={ZONES}"]),
}


@pytest.fixture
def offline(monkeypatch):
    """Record (and refuse) every network request of the checker."""
    import socket

    tried = []

    def refuse(self, address, *args, **kwargs):
        tried.append(address)
        raise OSError("network refused by the test")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    return tried


def cf_check(path) -> tuple[dict[int, list[str]], dict]:
    """The compliance checker's cf:1.10 failures {priority: [messages]} (3 = error) and its check exceptions."""
    from compliance_checker.runner import CheckSuite

    suite = CheckSuite()
    suite.load_all_available_checkers()
    ds = suite.load_dataset(str(path))
    try:
        results, exceptions = suite.run_all(ds, ["cf:1.10"], [], [])["cf:1.10"]
    finally:
        ds.close()
    failed: dict[int, list[str]] = {}
    for r in results:
        value = r.value
        ok = value if isinstance(value, bool) else value[0] == value[1]
        if not ok:
            failed.setdefault(r.weight, []).extend(f"{r.name}: {m}" for m in r.msgs)
    return failed, exceptions


def assert_cf_clean(path, offline):
    failed, exceptions = cf_check(path)
    assert failed.get(3, []) == [], "\n".join(failed[3])
    assert all(m.startswith(DIMENSION_ORDER) for m in failed.get(2, [])), failed[2]
    assert set(exceptions) <= {STRING_LABELS_CHECK}, exceptions
    assert offline == [], f"the checker tried the network: {offline}"


# the winch run in the quick loop; every run, the study and operability files with the slow tests (each check ~5 s)
@pytest.fixture(
    scope="module", params=[k if k == "winch" else pytest.param(k, marks=pytest.mark.slow) for k in sorted(RUNS)]
)
def run_file(request, tmp_path_factory):
    preset, sets = RUNS[request.param]
    result = decktow.simulate(decktow.load_scenario(preset, sets))
    path = tmp_path_factory.mktemp(request.param) / "results.nc"
    write_netcdf(result.data, path)
    return request.param, path


@pytest.mark.slow
def test_results_nc_passes_the_cf_checker(run_file, offline):
    assert_cf_clean(run_file[1], offline)


def test_cf_xarray_finds_the_time_axis_the_standard_names_and_the_units(run_file):
    from cf_xarray.units import units

    with xr.open_dataset(run_file[1], engine="h5netcdf") as ds:
        assert ds.cf.axes["T"] == ["time"]
        assert ds.cf.standard_names["time"] == ["time"]
        names = ds.cf.standard_names
        assert names["platform_roll_starboard_down"] == ["deck_roll"]
        assert names["platform_pitch_fore_down"] == ["deck_pitch"]
        assert names["platform_heave_up"] == ["deck_heave"]
        assert ds.cf["platform_roll_starboard_down"].name == "deck_roll"
        for name, v in ds.data_vars.items():
            unit = v.attrs["units"]
            assert "," not in unit and unit != "deg", (name, unit)  # one UDUNITS unit per variable
            parsed = units.Unit(unit)  # cf_xarray's UDUNITS-aware pint registry
            if name in ("deck_rotation", "ship_rotation", "euler_angles", "deck_roll", "stability_angle"):
                assert parsed == units.degree, (name, unit)
        assert units.Unit(ds["deck_translation"].attrs["units"]) == units.metre
        assert np.all(np.diff(ds["time"].values) > np.timedelta64(0, "ns"))  # strictly increasing


def test_flags_labels_and_attributes_are_cf(run_file):
    with xr.open_dataset(run_file[1], engine="h5netcdf", decode_times=False) as ds:
        flags = [n for n, v in ds.data_vars.items() if v.dtype == np.int8]
        assert flags, "no 0/1 flag"
        for name in flags:
            v = ds[name]
            assert v.attrs["flag_values"].tolist() == [0, 1] and v.attrs["flag_values"].dtype == np.int8, name
            assert len(v.attrs["flag_meanings"].split()) == 2, name
            assert set(np.unique(v.values).tolist()) <= {0, 1}, name
        for name, c in ds.coords.items():
            assert c.attrs.get("long_name"), name  # label coordinates say what they label
        assert "_FillValue" not in ds["time"].encoding and ds["time"].attrs["axis"] == "T"
        for key, value in ds.attrs.items():  # a number is stored as a number, not as text
            if key.endswith(("_m", "_s", "_deg", "_m_s")) or key in ("sea_seed", "complete", "format_version"):
                assert isinstance(value, np.number | np.ndarray | int | float), (key, value)
        assert ds.attrs["format_version"] == 4
        assert ds.attrs["Conventions"] == "CF-1.10"
        assert "decktow" in ds.attrs["source"] and ds.attrs["scenario_sha256"] in ds.attrs["history"]
        if run_file[0] == "irregular":
            assert ds.attrs["ship_spot_m"].tolist() == [-25.0, 0.0, 2.0]


STUDY = """
name = "t"
base = "three-winch-irregular"
set = { traction_start = "4 s", "sea.ramp" = "4 s", duration = "6 s" }
realisations = 2
seed = 1
acceptance = 0.05
[conditions]
"sea.hs" = ["3 m", "6 m"]
"sea.heading" = ["150 deg", "180 deg"]
"""


@pytest.fixture(scope="module")
def operability_out(tmp_path_factory):
    from decktow.operability import load_operability, run_operability

    folder = tmp_path_factory.mktemp("operability")
    (folder / "study.toml").write_text(STUDY)
    study = load_operability(folder / "study.toml")
    run_operability(study, folder / "out", workers=1, figures=False, keep_timeseries=1)
    return folder / "out"


@pytest.mark.slow
def test_envelope_nc_passes_the_cf_checker_with_headings_in_degrees(operability_out, offline):
    assert_cf_clean(operability_out / "envelope.nc", offline)
    with xr.open_dataset(operability_out / "envelope.nc", engine="h5netcdf") as env:
        assert env["sea_heading"].values.tolist() == pytest.approx([150.0, 180.0])
        assert env["sea_heading"].attrs["units"] == "degree" and env["sea_hs"].attrs["units"] == "m"
        assert env.attrs["Conventions"] == "CF-1.10" and "decktow" in env.attrs["history"]
        assert env["decision"].attrs["flag_values"].tolist() == [1, 0, -1]
        assert len(env["extreme_unit"]) == len(env["extreme"])


@pytest.mark.slow
def test_a_kept_realisation_passes_the_cf_checker(operability_out, offline):
    kept = sorted((operability_out / "timeseries").glob("*/r000000.nc"))
    assert len(kept) == 4  # one per condition
    assert_cf_clean(kept[0], offline)


@pytest.mark.slow
def test_condition_tables_name_their_units_and_give_angles_in_degrees(operability_out):
    import csv

    rows = list(csv.DictReader((operability_out / "conditions.csv").open()))
    assert list(rows[0])[:3] == ["condition", "sea_hs_m", "sea_heading_deg"]
    assert sorted({float(r["sea_heading_deg"]) for r in rows}) == pytest.approx([150.0, 180.0])
    extremes = list(csv.DictReader((operability_out / "extremes.csv").open()))
    assert {float(r["sea_heading_deg"]) for r in extremes} == {150.0, 180.0}


@pytest.mark.slow
def test_a_study_case_file_passes_the_cf_checker(tmp_path, offline):
    from decktow.studies import load_study, run_study

    (tmp_path / "s.toml").write_text(
        'name = "s"\nbase = "rod-traction"\n'
        'set = { duration = "2 s", traction_start = "1 s", steady_start = "1.5 s" }\n'
        '[[cases]]\nname = "a"\n'
    )
    run_study(load_study(str(tmp_path / "s.toml")), tmp_path / "out", workers=1, figures=False)
    (case,) = sorted((tmp_path / "out" / "results").glob("*.nc"))
    assert_cf_clean(case, offline)
