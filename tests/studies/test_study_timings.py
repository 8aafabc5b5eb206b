"""When each case's events fired and its ship manoeuvre began, in a study's table and its sweep windows."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pyarrow.parquet as pq
import pytest
import xarray as xr

from decktow.scenario.load import load_scenario
from decktow.studies import load_study, run_study
from decktow.studies.compare import _metric_value
from decktow.studies.spec import SweepPanel
from decktow.studies.store import expected_timings, result_paths, summary_rows, timings, write_tables
from decktow.studies.sweep import panel_value, window_start

EVENTS = [
    {"name": "p", "element": "winches.front", "action": "break", "trigger": "at 2 s", "time_s": 2.0},
    # a second break of the same rope: logged, not applied (the rope had parted)
    {"name": "r", "element": "winches.front", "action": "break", "trigger": "at 3 s", "time_s": 3.0, "note": "x"},
]
TURN = {"kind": "manoeuvre", "name": "steady turn", "element": "ship", "what": "turn", "start_s": 1.5}
EXPECTED = {"event_time": ["p", "q", "r"], "manoeuvre_start": ["steady turn"], "manoeuvre_steady": ["steady turn"]}


def _timing_rows(rows):
    return {(r["metric"], r["element"]): r for r in rows if r["metric"] in EXPECTED}


def test_each_event_has_one_time_row_nan_when_it_did_not_fire_or_was_not_applied():
    summary = {"complete": True, "events": EVENTS, "manoeuvres": [TURN | {"steady_s": None}]}
    rows = _timing_rows(summary_rows("A", summary, None, EXPECTED))
    assert set(rows) == {("event_time", n) for n in "pqr"} | {("manoeuvre_start", "steady turn")} | {
        ("manoeuvre_steady", "steady turn")
    }
    assert rows["event_time", "p"]["value"] == 2.0
    assert math.isnan(rows["event_time", "q"]["value"]) and math.isnan(rows["event_time", "r"]["value"])
    assert rows["manoeuvre_start", "steady turn"]["value"] == 1.5
    assert math.isnan(rows["manoeuvre_steady", "steady turn"]["value"])  # the ramp outlasted the run
    assert {r["unit"] for r in rows.values()} == {"s"} and {r["status"] for r in rows.values()} == {"complete"}
    # without the scenario's names: the rows of what the summary logs, no NaN row for q
    assert set(_timing_rows(summary_rows("A", summary))) == set(rows) - {("event_time", "q")}


def test_a_manoeuvre_the_run_did_not_reach_has_nan_rows_and_a_run_without_either_none():
    rows = _timing_rows(summary_rows("A", {"complete": False}, "overturned", EXPECTED))
    assert math.isnan(rows["manoeuvre_start", "steady turn"]["value"])
    assert math.isnan(rows["manoeuvre_steady", "steady turn"]["value"])
    assert rows["event_time", "q"]["status"] == "overturned"
    assert not _timing_rows(summary_rows("A", {"complete": True}))
    assert timings({}) == {"event_time": {}, "manoeuvre_start": {}, "manoeuvre_steady": {}}


def test_expected_timings_name_the_events_then_the_automatic_breaks_and_the_turn():
    sc = load_scenario(
        "three-winch",
        [
            'events=[{name="late", element="winches.rear_1", action="break", at="30 s"}]',
            'winches.front.rope.breaking_load="60 kN"',
            'ship.speed="5 m/s"',
            'ship.manoeuvre={start="5 s", yaw_rate="1 deg/s", ramp="5 s", heel="1 deg"}',
        ],
    )
    assert expected_timings(sc) == {
        "event_time": ["late", "front_rope_parts"],
        "manoeuvre_start": ["steady turn"],
        "manoeuvre_steady": ["steady turn"],
    }
    assert expected_timings(load_scenario("three-winch")) == {
        "event_time": [],
        "manoeuvre_start": [],
        "manoeuvre_steady": [],
    }


def test_paper_values_and_trends_read_event_and_manoeuvre_times():
    summary = {"events": EVENTS, "manoeuvres": [TURN | {"steady_s": 4.5}]}
    assert _metric_value(summary, "event_time", "p") == 2.0
    assert _metric_value(summary, "event_time", "r") is None  # logged, not applied
    assert _metric_value(summary, "manoeuvre_steady", "steady turn") == 4.5
    assert _metric_value({}, "event_time", "p") is None


def test_write_tables_asks_for_each_case_s_names(tmp_path):
    out = tmp_path / "study"
    for case, events in (("fired", EVENTS[:1]), ("quiet", [])):
        nc, js, _ = result_paths(out, case)
        nc.parent.mkdir(parents=True, exist_ok=True)
        nc.write_bytes(b"placeholder")
        record = {"case": case, "summary": {"complete": True, "events": events}, "complete": True}
        js.write_text(json.dumps(record), encoding="utf-8")
    asked = []

    def expected(case):
        asked.append(case)
        return {"event_time": ["p"]}

    write_tables(out, ["fired", "quiet"], expected)
    assert asked == ["fired", "quiet"]
    with open(out / "cases.csv", newline="", encoding="utf-8") as f:
        csv_rows = [r for r in csv.DictReader(f) if r["metric"] == "event_time"]
    assert [(r["case"], r["element"], r["value"], r["unit"]) for r in csv_rows] == [
        ("fired", "p", "2.0", "s"),
        ("quiet", "p", "", "s"),
    ]
    parquet = [r for r in pq.read_table(out / "cases.parquet").to_pylist() if r["metric"] == "event_time"]
    assert parquet[0]["value"] == 2.0 and math.isnan(parquet[1]["value"])


def _run(attrs: dict) -> xr.Dataset:
    """A 10 s record whose rope tension is 9 before 3 s, 4 from 3 to 6 s, 1 after."""
    t = np.arange(0.0, 10.0, 0.5)
    rope = np.where(t < 3.0, 9.0, np.where(t < 6.0, 4.0, 1.0))[:, None]
    ds = xr.Dataset({"rope_tension": (("time", "winch"), rope)}, coords={"time": t, "winch": ["a"]})
    ds.attrs.update(attrs)
    return ds


TURN_ATTRS = {"manoeuvre": "steady turn", "manoeuvre_start_s": 3.0, "manoeuvre_ramp_s": 1.0}
TURN_ATTRS |= {"manoeuvre_yaw_rate_deg_s": 2.0, "manoeuvre_heel_deg": 1.0}
BREAK_AT_6 = {"events": json.dumps([{"name": "p", "element": "winches.a", "action": "break", "time_s": 6.0}])}


@pytest.mark.parametrize(
    ("attrs", "start", "peak"),
    [
        (TURN_ATTRS, 3.0, 4.0),  # a turn and no event: from the turn's start
        (TURN_ATTRS | {"events": "[]"}, 3.0, 4.0),  # events in the scenario, none fired: the same
        (TURN_ATTRS | BREAK_AT_6, 6.0, 1.0),  # an event fired: from the event, the turn before it aside
        ({}, None, 9.0),  # neither: the whole run
        (TURN_ATTRS | {"manoeuvre_start_s": 12.0}, None, 9.0),  # a turn the run did not reach
    ],
)
def test_the_after_event_window_starts_at_the_first_event_else_at_the_manoeuvre(attrs, start, peak):
    ds = _run(attrs)
    assert window_start(ds) == start
    assert panel_value(ds, SweepPanel(variable="rope_tension", window="after_event")) == peak
    assert panel_value(ds, SweepPanel(variable="rope_tension")) == 9.0


BREAKING_LOAD_STUDY = """
name = "breaking-load"
base = "three-winch"
set = { duration = "4 s", traction_start = "1 s", steady_start = "2 s" }

[grid]
"winches.front.rope.breaking_load" = ["1 kN", "900 kN"]
"""


def _event_rows(out):
    with open(out / "cases.csv", newline="", encoding="utf-8") as f:
        return {r["case"]: r for r in csv.DictReader(f) if r["metric"] == "event_time"}


def test_a_breaking_load_study_tells_which_cases_parted_and_when_also_after_resume(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(BREAKING_LOAD_STUDY, encoding="utf-8")
    study = load_study(path)
    out = tmp_path / "out"
    run_study(study, out, workers=1, figures=False, timeseries=False)
    rows = _event_rows(out)
    front = {c.name: next(w for w in c.scenario.winches if w.name == "front") for c in study.cases}
    weak, strong = sorted(front, key=lambda name: front[name].rope.breaking_load)
    assert set(rows) == {weak, strong} and {r["element"] for r in rows.values()} == {"front_rope_parts"}
    record = json.loads(result_paths(out, weak)[1].read_text(encoding="utf-8"))
    (parted,) = record["summary"]["events"]
    assert float(rows[weak]["value"]) == parted["time_s"] and 0.0 < parted["time_s"] < 4.0
    assert rows[strong]["value"] == "" and rows[strong]["unit"] == "s"
    (out / "cases.csv").unlink()
    outcome = run_study(study, out, workers=1, figures=False, timeseries=False, resume=True)
    assert sorted(outcome["skipped"]) == sorted([weak, strong]) and not outcome["done"]
    assert _event_rows(out) == rows


FALLBACK_STUDY = """
name = "fallback"
base = "three-winch"

[grid]
"winches.front.rope.breaking_load" = ["100 kN", "200 kN", "300 kN"]

[[sweep]]
file = "sweep.png"
title = "peak tension"
x = "winches.front.rope.breaking_load"

[[sweep.panels]]
variable = "rope_tension"
window = "after_event"

[[sweep.panels]]
variable = "rope_tension"
"""


def test_a_sweep_marks_the_points_whose_window_no_event_started_and_its_table_says_where_each_started(
    tmp_path, monkeypatch
):
    """Of three cases (the rope parted at 6 s; no event but a turn from 3 s; neither) the after_event panel
    draws the second over a square and the third over a diamond, each with its legend entry; the whole-run
    panel marks none; each row of the table gives its window's start and what started it."""
    from decktow.plots import figures
    from decktow.studies import sweep

    path = tmp_path / "study.toml"
    path.write_text(FALLBACK_STUDY, encoding="utf-8")
    study = load_study(path)
    names = [c.name for c in study.cases]
    data = dict(zip(names, [_run(BREAK_AT_6), _run(TURN_ATTRS | {"events": "[]"}), _run({})], strict=True))
    (spec,) = study.sweep
    rows = sweep.sweep_table(study, tmp_path, spec, data)
    got = {r["case"]: (r["window_start"], r["window_from"], r["values"]) for r in rows}
    assert [got[n] for n in names] == [
        (6.0, "event", [1.0, 9.0]),
        (3.0, "manoeuvre", [4.0, 9.0]),
        (None, "run", [9.0] * 2),
    ]
    drawn = {}
    monkeypatch.setattr(figures, "save_figure", lambda fig, p: drawn.setdefault("fig", fig) and p)
    sweep._figure(study, tmp_path, spec, data, tmp_path)
    after, whole = drawn["fig"].axes
    marks = {
        ln.get_label(): (ln.get_marker(), list(zip(ln.get_xdata(), ln.get_ydata(), strict=True))) for ln in after.lines
    }
    assert marks["no event happened: from the ship manoeuvre's start"] == ("s", [(200e3, 4.0)])
    assert marks["no event happened: over the whole run"] == ("D", [(300e3, 9.0)])
    legend = [t.get_text() for t in after.get_legend().get_texts()]
    assert (
        "no event happened: from the ship manoeuvre's start" in legend
        and "no event happened: over the whole run" in legend
    )
    assert [ln.get_marker() for ln in whole.lines] == ["o"]  # the whole-run panel: one line, nothing marked
