"""The built-in event studies (rope-break-timing, emergency-stop) and their sweep figures."""

from __future__ import annotations

import csv
import json
from importlib import resources

import numpy as np
import pytest
import xarray as xr

import decktow
from decktow.errors import ScenarioError
from decktow.studies import load_study, run_study, study_descriptions
from decktow.studies.spec import SweepPanel
from decktow.studies.sweep import grid_value, panel_value, sweep_table

EVENT_STUDIES = {"rope-break-timing": ("three-winch", 15), "emergency-stop": ("rod-traction", 9)}


def _builtin_text(name: str) -> str:
    return (resources.files("decktow.studies.builtin") / f"{name}.toml").read_text(encoding="utf-8")


@pytest.mark.parametrize("name", sorted(EVENT_STUDIES))
def test_event_studies_are_listed_and_expand_to_one_event_per_case(name):
    base, count = EVENT_STUDIES[name]
    assert study_descriptions()[name]
    st = load_study(name)
    assert st.builtin and st.base == base and len(st.cases) == count
    assert st.sweep and all(st.grid[s.x] for s in st.sweep)
    events = [
        (c.scenario.events[0].element, c.scenario.events[0].at, c.scenario.events[0].deceleration) for c in st.cases
    ]
    assert all(len(c.scenario.events) == 1 for c in st.cases)
    assert len(set(events) | {c.scenario.tractors[0].drive.speed for c in st.cases if c.scenario.tractors}) > 1


def test_rope_break_timing_breaks_each_rope_at_each_time():
    st = load_study("rope-break-timing")
    got = {(c.scenario.events[0].element, c.scenario.events[0].at) for c in st.cases}
    assert got == {(f"winches.{w}", t) for w in ("front", "rear_1", "rear_2") for t in (12.0, 18.0, 24.0, 30.0, 36.0)}


def test_emergency_stop_grids_speeds_and_decelerations():
    st = load_study("emergency-stop")
    got = {(c.scenario.tractors[0].drive.speed, c.scenario.events[0].deceleration) for c in st.cases}
    assert got == {(v, a) for v in (0.5, 1.0, 1.5) for a in (0.5, 1.0, 2.0)}
    assert {c.scenario.events[0].at for c in st.cases} == {20.0}


@pytest.fixture(scope="module")
def base_runs():
    from decktow.simulate import simulate

    out = {}
    for base in ("three-winch", "rod-traction"):
        r = simulate(decktow.load_scenario(base, ['duration="4 s"', 'traction_start="1 s"', 'steady_start="2 s"']))
        out[base] = r.data
    return out


@pytest.mark.parametrize("name", sorted(EVENT_STUDIES))
def test_sweep_panels_name_existing_variables_and_labels(name, base_runs):
    st = load_study(name)
    ds = base_runs[st.base]
    for spec in st.sweep:
        for p in spec.panels:
            assert p.variable in ds.data_vars, (name, p.variable)
            for dim, val in p.select.items():
                vals = val if isinstance(val, list) else [val]
                assert set(vals) <= {str(x) for x in ds[p.variable][dim].values}, (name, p.variable, dim)
            assert panel_value(ds, p) is not None


def _study_file(tmp_path, text: str):
    path = tmp_path / "study.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("sweep", "expected"),
    [
        ('x = "events.rope_parts.when"', "sweep.0.x = 'events.rope_parts.when': the rule is a key of [grid]"),
        ('x = "events.rope_parts.at"\nlines = "events.rope_parts.at"', "the rule is another grid key than x"),
    ],
)
def test_a_sweep_over_a_key_the_grid_lacks_is_refused(tmp_path, sweep, expected):
    text = _builtin_text("rope-break-timing").replace(
        'x = "events.rope_parts.at"\nlines = "events.rope_parts.element"', sweep, 1
    )
    with pytest.raises(ScenarioError) as err:
        load_study(_study_file(tmp_path, text))
    assert expected in str(err.value)


def test_a_panel_reduces_the_samples_after_the_first_event():
    t = np.arange(0.0, 10.0, 0.5)
    rope = np.column_stack([np.where(t < 4.0, 9.0, 0.0), np.where(t < 6.0, 1.0, 5.0)])
    ds = xr.Dataset({"rope_tension": (("time", "winch"), rope)}, coords={"time": t, "winch": ["a", "b"]})
    ds.attrs["events"] = json.dumps([{"name": "p", "element": "winches.a", "action": "break", "time_s": 4.0}])
    assert panel_value(ds, SweepPanel(variable="rope_tension")) == 9.0
    assert panel_value(ds, SweepPanel(variable="rope_tension", window="after_event")) == 5.0
    assert panel_value(ds, SweepPanel(variable="rope_tension", select={"winch": "b"}, reduce="min")) == 1.0
    assert panel_value(ds, SweepPanel(variable="cg_velocity")) is None


def _reduced(name: str, replace: dict[str, str]) -> str:
    text = _builtin_text(name)
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


def _check_sweep(study, out, case_of_event):
    """The sweep figure is written; each point is the case's own reduction of its time series."""
    (spec,) = study.sweep
    assert (out / "figures" / spec.file).is_file()
    data = {}
    for c in study.cases:
        with xr.open_dataset(out / "results" / f"{c.name}.nc", engine="h5netcdf", decode_times=False) as ds:
            data[c.name] = ds.load()
    rows = sweep_table(study, out, spec, data)
    assert len(rows) == len(study.cases)
    for row in rows:
        ds = data[row["case"]]
        case = next(c for c in study.cases if c.name == row["case"])
        assert row["x"] == grid_value(case, spec.x)[0]
        t_event = json.loads(ds.attrs["events"])[0]["time_s"]
        assert t_event == case_of_event(case)
        after = ds["time"].values >= t_event
        for panel, value in zip(spec.panels, row["values"], strict=True):
            da = ds[panel.variable].sel(panel.select).transpose("time", ...)
            x = np.asarray(da.values, dtype=float)[after]
            expected = {"max": np.nanmax(x), "min": np.nanmin(x), "max_abs": np.nanmax(np.abs(x))}[panel.reduce]
            assert value == pytest.approx(float(expected), rel=1e-12)
        record = json.loads((out / "results" / f"{row['case']}.json").read_text())
        assert row["safe"] == record["summary"]["verdict"]["safe"]
    with open(out / "cases.csv", newline="", encoding="utf-8") as f:  # the table says when each case's event fired
        timed = [
            (r["case"], r["element"], r["value"], r["unit"]) for r in csv.DictReader(f) if r["metric"] == "event_time"
        ]
    assert timed == [(c.name, c.scenario.events[0].name, repr(case_of_event(c)), "s") for c in study.cases]
    return rows


# four 20 s runs of the winch baseline: about 17 s on 2 cores
@pytest.mark.slow
def test_reduced_rope_break_timing_runs_and_draws_the_loads_by_break_time(tmp_path):
    text = _reduced(
        "rope-break-timing",
        {
            'set = { events = [{ name = "rope_parts", element = "winches.front", action = "break", at = "20 s" }] }': (
                'set = { duration = "20 s", events = [{ name = "rope_parts", element = "winches.front", '
                'action = "break", at = "20 s" }] }'
            ),
            '["winches.front", "winches.rear_1", "winches.rear_2"]': '["winches.front", "winches.rear_1"]',
            '["12 s", "18 s", "24 s", "30 s", "36 s"]': '["12 s", "16 s"]',
        },
    )
    study = load_study(_study_file(tmp_path, text))
    out = tmp_path / "out"
    outcome = run_study(study, out, workers=2)
    assert outcome["failed"] == {}
    rows = _check_sweep(study, out, lambda c: c.scenario.events[0].at)
    for row in rows:  # the parted rope pulls nothing from its break on
        ds = xr.open_dataset(out / "results" / f"{row['case']}.nc", engine="h5netcdf", decode_times=False)
        with ds:
            winch = row["line"].split("winches.", 1)[1]
            tension = ds["rope_tension"].sel(winch=winch).values[ds["time"].values >= row["x"]]
            assert np.all(tension == 0.0)
    assert sorted({r["x"] for r in rows}) == [12.0, 16.0]


# four 24 s runs of the rod baseline: about 14 s on 2 cores
@pytest.mark.slow
def test_reduced_emergency_stop_runs_and_draws_the_loads_by_stop_speed(tmp_path):
    text = _reduced(
        "emergency-stop",
        {
            'duration = "32 s"': 'duration = "24 s"',
            '["0.5 m/s", "1.0 m/s", "1.5 m/s"]': '["0.5 m/s", "1.5 m/s"]',
            '["0.5 m/s^2", "1 m/s^2", "2 m/s^2"]': '["0.5 m/s^2", "2 m/s^2"]',
        },
    )
    study = load_study(_study_file(tmp_path, text))
    out = tmp_path / "out"
    outcome = run_study(study, out, workers=2)
    assert outcome["failed"] == {}
    rows = _check_sweep(study, out, lambda c: c.scenario.events[0].at)
    assert sorted({r["x"] for r in rows}) == [0.5, 1.5]
    assert {r["line"] for r in rows} == {"deceleration 0.5 m/s^2", "deceleration 2 m/s^2"}


def test_a_panel_draws_the_limits_its_numbers_run_towards():
    """A peak tension is drawn against the tension limit, a least (compressive) force against the
    compression limit, not both."""
    from decktow.plots.limits import LimitLine
    from decktow.studies.sweep import _facing

    lines = [LimitLine("towbar_tension", 38e3, "N"), LimitLine("towbar_compression", -38e3, "N")]
    assert [ln.criterion for ln in _facing(lines, "max", [7.9e3, 8.1e3])] == ["towbar_tension"]
    assert [ln.criterion for ln in _facing(lines, "min", [-8.2e3, -6.7e3])] == ["towbar_compression"]
    assert _facing([LimitLine("min_stability_margin", 0.0, "N m")], "min", [3.3e4, 3.6e4])
