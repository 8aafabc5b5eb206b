"""Tests of decktow.result (Dataset contract, files) on one short simulated run."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
import xarray as xr

import decktow
from decktow.io import MANIFEST_NAME
from decktow.result import Result
from decktow.scenario.load import load_scenario

SHORT = ['duration="3 s"', 'traction_start="1 s"']
G = 9.80665
WINCHES = ["front", "rear_1", "rear_2"]
GEARS = ["gear_1", "gear_2", "gear_3"]
TIRES = ["tire_1", "tire_2", "tire_3"]
DIRECTIONS = ["longitudinal", "lateral", "vertical"]
AXES = ["x", "y", "z"]
SUMMARY_KEYS = {
    "max_rope_tension_N",
    "time_of_max_rope_tension_s",
    "max_abs_lateral_tire_force_N",
    "max_abs_lateral_tire_deflection_m",
    "gear_force_range_N",
    "sideslip_intervals_s",
    "off_ground_intervals_s",
    "cg_displacement_m",
    "capstan_slip",
    "complete",
}
FIGURES = {
    "fig12_front_rope_force.png",
    "fig13a_gear_force.png",
    "fig13b_tire_vertical_force.png",
    "fig13c_tire_friction_force.png",
    "fig13d_tire_lateral_force.png",
    "fig14a_cg_displacement.png",
    "fig14b_cg_velocity.png",
    "fig14c_euler_angles.png",
    "sideslip_offground.png",
    "deck_motion.png",
}


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("three-winch", SHORT)


@pytest.fixture(scope="module")
def result(scenario) -> Result:
    return decktow.simulate(scenario)


@pytest.fixture(scope="module")
def ds(result) -> xr.Dataset:
    return result.data


@pytest.fixture(scope="module")
def written(result, tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "out"
    paths = result.to_files(out)
    return out, paths


def test_complete(result):
    assert result.complete is True
    assert result.message == "complete"
    assert result.wall_time_s > 0


def test_time_coordinate(ds):
    t = ds["time"].values
    assert t.shape == (151,)
    assert t[0] == 0.0
    assert t[-1] == pytest.approx(3.0, rel=1e-12)
    assert np.diff(t) == pytest.approx(np.full(150, 0.02), rel=1e-9)


def test_every_variable_has_units_and_long_name(ds):
    for name in list(ds.data_vars) + ["time"]:
        attrs = ds[name].attrs
        assert isinstance(attrs.get("units"), str) and attrs["units"].strip(), name
        assert isinstance(attrs.get("long_name"), str) and attrs["long_name"].strip(), name
    assert ds["time"].attrs["units"] == "seconds since 1970-01-01 00:00:00"  # CF time, from the run's start


@pytest.mark.parametrize(
    ("name", "dims", "units"),
    [
        ("rope_tension", ("time", "winch"), "N"),
        ("gear_force", ("time", "gear"), "N"),
        ("tire_force", ("time", "tire", "direction"), "N"),
        ("tire_deflection", ("time", "tire", "direction"), "m"),
        ("sideslip", ("time", "tire"), "1"),
        ("off_ground", ("time", "tire"), "1"),
        ("cg_position", ("time", "axis"), "m"),
        ("cg_velocity", ("time", "axis"), "m/s"),
        ("euler_angles", ("time", "axis"), "degree"),
        ("deck_translation", ("time", "translation"), "m"),
        ("deck_rotation", ("time", "rotation"), "degree"),
        ("ship_translation", ("time", "translation"), "m"),
        ("ship_rotation", ("time", "rotation"), "degree"),
        ("capstan_slip", ("time", "winch"), "1"),
        ("rope_free_length", ("time", "winch"), "m"),
        ("drum_speed", ("time", "winch"), "m/s"),
        ("winch_motor_force", ("time", "winch"), "N"),
        ("steer_angle", ("time", "tire"), "degree"),
        ("cg_position_inertial", ("time", "axis"), "m"),
        ("path_cross_track_error", None, "m"),
        ("steer_command", None, "degree"),
    ],
)
def test_contract_variables(ds, name, dims, units):
    assert name in ds.data_vars
    da = ds[name]
    assert da.dims[0] == "time"
    if dims is not None:
        assert da.dims == dims
    if units is not None:
        assert da.attrs["units"] == units
    assert da.sizes["time"] == 151


def test_contract_coordinates(ds):
    assert ds["winch"].values.tolist() == WINCHES
    assert ds["gear"].values.tolist() == GEARS
    assert ds["tire"].values.tolist() == TIRES
    assert ds["direction"].values.tolist() == DIRECTIONS
    assert ds["axis"].values.tolist() == AXES
    assert ds["translation"].values.tolist() == ["surge", "sway", "heave"]
    assert ds["rotation"].values.tolist() == ["roll", "pitch", "yaw"]


def test_flags_are_0_1_integers(ds):
    for name in ("sideslip", "off_ground", "capstan_slip"):
        values = ds[name].values
        assert np.issubdtype(values.dtype, np.integer), name
        assert set(np.unique(values).tolist()) <= {0, 1}, name


def test_attributes(ds):
    assert ds.attrs["traction_start_s"] == 1.0
    assert ds.attrs["complete"] == 1
    assert ds.attrs["status"] == "complete"
    assert ds.attrs["scenario_name"] == "three-winch"
    assert ds.attrs["time_step_s"] == pytest.approx(0.004)


def test_values_at_start(ds):
    first = ds.isel(time=0)
    # parked at the static loads (winch paper Table 1 geometry): nose m g 2/6.6, mains m g 4.6/13.2
    assert first["gear_force"].values == pytest.approx([13000 * G * 2 / 6.6] + [13000 * G * 4.6 / 13.2] * 2, rel=1e-3)
    vertical = first["tire_force"].sel(direction="vertical").values
    assert vertical.sum() == pytest.approx((13000 + 3 * 150) * G, rel=1e-6)
    assert first["tire_deflection"].sel(direction="vertical").values == pytest.approx(vertical / 2.8e6, rel=1e-6)
    assert first["rope_tension"].values == pytest.approx([0, 0, 0], abs=1e-6)
    assert first["deck_translation"].values == pytest.approx([0] * 3, abs=1e-12)  # zero phases
    assert first["deck_rotation"].values == pytest.approx([0] * 3, abs=1e-12)
    assert first["cg_position"].values == pytest.approx([0.0, 0.0, 2.8], abs=1e-9)
    assert first["euler_angles"].values == pytest.approx([0, 0, 0], abs=1e-9)


def test_deck_motion_follows_the_harmonics(ds):
    t = ds["time"].values
    rotation, translation = ds["deck_rotation"], ds["deck_translation"]
    assert rotation.sel(rotation="roll").values == pytest.approx(5.0 * np.sin(2 * np.pi * t / 25.0), abs=1e-9)
    assert rotation.sel(rotation="pitch").values == pytest.approx(2.0 * np.sin(2 * np.pi * t / 25.0), abs=1e-9)
    assert translation.sel(translation="heave").values == pytest.approx(0.2 * np.sin(2 * np.pi * t / 15.0), abs=1e-12)


def test_traction_pulls_forward(ds):
    # winches braked before traction_start = 1 s; afterwards the front rope pulls the aircraft ahead
    x = ds["cg_position"].sel(axis="x")
    assert abs(float(x.sel(time=0.98, method="nearest"))) < 0.02
    assert float(x.isel(time=-1)) > 0.5
    assert float(ds["rope_tension"].sel(winch="front").max()) > 1000.0


def test_summary_matches_dataset(result, ds):
    s = result.summary
    assert SUMMARY_KEYS <= set(s)
    assert s["complete"] is True
    for w in WINCHES:
        assert s["max_rope_tension_N"][w] == pytest.approx(float(ds["rope_tension"].sel(winch=w).max()))
    assert set(s["max_abs_lateral_tire_force_N"]) == set(TIRES)
    assert set(s["gear_force_range_N"]) == set(GEARS)
    assert s["cg_displacement_m"] == pytest.approx(
        (ds["cg_position"].isel(time=-1) - ds["cg_position"].isel(time=0)).values.tolist()
    )


def test_to_files_outputs(written):
    out, paths = written
    assert paths["results"] == out / "results.nc"
    assert paths["summary"] == out / "summary.json"
    assert paths["scenario"] == out / "scenario.toml"
    for key in ("results", "summary", "scenario"):
        assert paths[key].is_file() and paths[key].stat().st_size > 0
    assert {p.name for p in (out / "figures").glob("*.png")} >= FIGURES


def test_results_nc_reopens(written, ds):
    out, _ = written
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as back:
        back.load()
    np.testing.assert_array_equal(back["rope_tension"].values, ds["rope_tension"].values)
    np.testing.assert_array_equal(back["tire_force"].values, ds["tire_force"].values)
    assert back["winch"].values.tolist() == WINCHES
    assert back["direction"].values.tolist() == DIRECTIONS
    assert back["rope_tension"].attrs["units"] == "N"
    # CF time: decoded, the nominal epoch plus the seconds; with decode_times=False, the seconds
    assert back["time"].encoding["units"] == "seconds since 1970-01-01 00:00:00"
    assert (back["time"].values - np.datetime64("1970-01-01")) / np.timedelta64(1, "s") == pytest.approx(ds.time.values)
    with xr.open_dataset(out / "results.nc", engine="h5netcdf", decode_times=False) as raw:
        np.testing.assert_array_equal(raw["time"].values, ds["time"].values)
        assert "_FillValue" not in raw["time"].encoding
    assert back["gear_force"].attrs["long_name"] == ds["gear_force"].attrs["long_name"]
    assert set(np.unique(back["sideslip"].values).tolist()) <= {0, 1}
    assert int(back.attrs["complete"]) == 1
    assert float(back.attrs["traction_start_s"]) == 1.0


def test_summary_json(written, result):
    out, _ = written
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert SUMMARY_KEYS <= set(s)
    assert s["complete"] is True
    assert set(s["max_rope_tension_N"]) == set(WINCHES)
    assert set(s["sideslip_intervals_s"]) == set(TIRES)
    assert set(s["capstan_slip"]) == set(WINCHES)
    assert len(s["cg_displacement_m"]) == 3
    assert s["max_rope_tension_N"]["front"] == pytest.approx(result.summary["max_rope_tension_N"]["front"])


def test_scenario_toml_loads_back(written, scenario):
    out, _ = written
    again = load_scenario(out / "scenario.toml")
    assert again.duration == 3.0
    assert again.traction_start == 1.0
    assert again.name == scenario.name
    assert [w.name for w in again.winches] == WINCHES
    assert again.winches[0].control.speed == pytest.approx(scenario.winches[0].control.speed, rel=1e-11)


def test_no_temporary_files_left(written):
    out, _ = written
    leftovers = [
        p
        for p in out.rglob("*")
        if (p.name.startswith(".") and p.name != MANIFEST_NAME) or ".tmp" in p.name or p.name.endswith("~")
    ]
    assert not leftovers
    assert {p.name for p in out.iterdir()} == {"results.nc", "summary.json", "scenario.toml", "figures", MANIFEST_NAME}


def test_to_files_without_figures(result, tmp_path):
    paths = result.to_files(tmp_path / "nofig", figures=False)
    assert "figures" not in paths
    assert {p.name for p in (tmp_path / "nofig").iterdir()} == {
        "results.nc",
        "summary.json",
        "scenario.toml",
        MANIFEST_NAME,
    }


def test_to_files_overwrites(result, tmp_path):
    out = tmp_path / "again"
    result.to_files(out, figures=False)
    result.to_files(out, figures=False)
    assert {p.name for p in out.iterdir()} == {"results.nc", "summary.json", "scenario.toml", MANIFEST_NAME}
    assert json.loads((out / MANIFEST_NAME).read_text()) == {
        "written_by": "decktow",
        "command": "run",
        "complete": True,
        "files": ["results.nc", "scenario.toml", "summary.json"],
    }


def test_deck_series_one_unit_each(ds):
    for name, unit, standard_name, column in (
        ("deck_roll", "degree", "platform_roll_starboard_down", {"rotation": "roll"}),
        ("deck_pitch", "degree", "platform_pitch_fore_down", {"rotation": "pitch"}),
        ("deck_heave", "m", "platform_heave_up", {"translation": "heave"}),
    ):
        assert ds[name].attrs["units"] == unit and ds[name].attrs["standard_name"] == standard_name
        motion = ds["deck_rotation" if "rotation" in column else "deck_translation"]
        np.testing.assert_array_equal(ds[name].values, motion.sel(column).values)


def test_simulate_runs_a_compiled_model_as_its_scenario():
    from decktow.model.compile import compile_model

    sc = load_scenario("three-winch", ['duration="1 s"', 'traction_start="0.5 s"'])
    model = compile_model(sc)
    assert model.scenario is sc
    by_model, by_scenario = decktow.simulate(model), decktow.simulate(sc)

    def undated(summary):  # the two runs may fall in different seconds
        return {**summary, "provenance": {k: v for k, v in summary["provenance"].items() if k != "date_created"}}

    assert by_model.summary["provenance"]["date_created"] and undated(by_model.summary) == undated(by_scenario.summary)
    xr.testing.assert_identical(by_model.data.drop_attrs(), by_scenario.data.drop_attrs())
    with pytest.raises(ValueError, match="takes no overrides"):
        decktow.simulate(model, ['duration="2 s"'])


def test_decktow_run_compiles_the_model_once(tmp_path, monkeypatch):
    import decktow.model.compile as C
    from cli_helpers import invoke

    calls = []
    real = C.compile_model
    monkeypatch.setattr(C, "compile_model", lambda sc: calls.append(sc.name) or real(sc))
    monkeypatch.setattr(sys.modules["decktow.simulate"], "compile_model", C.compile_model)
    args = ["run", "--out", "o", "--no-figures", "-q", "--set", 'duration="1 s"', "--set", 'traction_start="0.5 s"']
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert calls == ["three-winch"]


def test_the_summary_of_a_reopened_file_is_the_runs_whatever_the_time_decoding(tmp_path):
    """results.nc's time is CF time (seconds since a nominal reference): xarray decodes it to datetimes by
    default; decktow.analysis.summary of the file opened either way is the run's summary, times in s."""
    import json

    import xarray as xr

    import decktow
    from decktow.analysis import summary

    res = decktow.simulate(decktow.load_scenario("three-winch", ["duration=11"]))
    res.to_files(tmp_path / "o", figures=False)
    expected = json.loads((tmp_path / "o" / "summary.json").read_text())
    expected.pop("provenance", None)
    for decode in (True, False):
        with xr.open_dataset(tmp_path / "o" / "results.nc", decode_times=decode) as ds:
            got = json.loads(json.dumps(summary(ds)))
        assert got == expected, decode
