"""Events in an operability study: each realisation records when each event fired (the same log as
``decktow run`` of its seed), realisations.parquet ``event_<name>_time_s`` (NaN when it did not fire),
events.csv / .parquet per condition and event (fired of n, earliest, median, latest time) against a hand
count, in report.md and report.html; an automatic break is a violation of its criterion and of ``any``, as
in a run's verdict; a resumed record without events (an earlier decktow's batch file) is counted as not
recorded, never a crash. A study without events writes none of it."""

from __future__ import annotations

import json
import math

import pyarrow.parquet as pq
import pytest
import xarray as xr

import decktow
from decktow.model.compile import compile_model
from decktow.operability import load_operability, run_operability
from decktow.operability.envelope import event_rows
from decktow.operability.outputs import realisation_rows, write_outputs
from decktow.operability.realisation import criteria_of, evaluate, realisation_scenario
from decktow.operability.runner import condition_folder
from decktow.report.operability import operability_sections
from decktow.simulate import run_kernel

# the winch baseline in a random sea: the rear rope cut at 3 s, the front drum braked when its rope pulls
# 25 kN (a condition that holds at a different time in each sea); the other rear rope parts at 12 kN
SCENARIO = """
extends = "three-winch-irregular"

[[events]]
name = "rear_parts"
element = "winches.rear_1"
action = "break"
at = "3 s"

[[events]]
name = "front_brakes"
element = "winches.front"
action = "brake"
when = "rope_tension.front > 25 kN"
"""
STUDY = """
name = "ev"
base = "{base}"
set = {{ traction_start = "4 s", "sea.ramp" = "4 s", duration = "5 s", "winches.rear_2.rope.breaking_load" = "12 kN" }}
realisations = {n}
seed = 1
[conditions]
"sea.hs" = {hs}
"""
NAMES = ["rear_parts", "front_brakes", "rear_2_rope_parts"]


def _study(tmp_path, n=3, hs='["6 m"]', base="sc.toml", file="st.toml"):
    (tmp_path / "sc.toml").write_text(SCENARIO, encoding="utf-8")
    (tmp_path / file).write_text(STUDY.format(base=base, n=n, hs=hs), encoding="utf-8")
    return load_operability(tmp_path / file)


def _manifest(study, out):
    """operability.json as the runner writes it (what the HTML report reads the conditions' keys from)."""
    conditions = {c.name: {"key": c.key} for c in study.conditions}
    (out / "operability.json").write_text(json.dumps({"name": study.name, "conditions": conditions}), encoding="utf-8")


def _record(seed, events=None, judged=True):
    r = {"seed": seed, "status": "complete" if judged else "diverged", "judged": judged, "violated": {}}
    r |= {"metrics": {}, "utilisation": {}}
    return r if events is None else r | {"events": events}


def test_the_break_criteria_are_judged_in_a_study_with_automatic_breaks(tmp_path):
    sc = _study(tmp_path).conditions[0].scenario
    assert criteria_of(sc)[-3:] == ["rope_breaking_load", "overturning", "any"]
    assert "rope_breaking_load" not in criteria_of(decktow.load_scenario("three-winch-irregular"))


def test_counts_and_times_per_condition_against_a_hand_count(tmp_path):
    """Condition 0: four judged realisations record their events, one diverged (left out), one resumed
    from an earlier decktow (no events: not recorded); condition 1: nothing fired in its two."""
    study = _study(tmp_path, hs='["3 m", "6 m"]')
    c0, c1 = study.conditions
    first = {
        0: _record(0, {"rear_parts": 3.0, "front_brakes": 4.5}),
        1: _record(1, {"rear_parts": 3.0, "front_brakes": 4.0, "rear_2_rope_parts": 3.2}),
        2: _record(2, {"rear_parts": 3.0}),
        3: _record(3, {"rear_parts": 3.0, "front_brakes": 4.75, "rear_2_rope_parts": 4.1}),
        4: _record(4, {"front_brakes": 0.5}, judged=False),
        5: _record(5),
    }
    records = {c0.key: first, c1.key: {0: _record(0, {}), 1: _record(1, {})}}
    rows = {(r["condition"], r["event"]): r for r in event_rows(study, records)}
    assert list(rows) == [(c.name, n) for c in (c0, c1) for n in NAMES]
    brake = rows[c0.name, "front_brakes"]
    assert (brake["element"], brake["action"], brake["trigger"]) == (
        "winches.front",
        "brake",
        "when " + "rope_tension.front > 25 kN",
    )
    assert (brake["n"], brake["fired"], brake["not_recorded"], brake["fraction"]) == (4, 3, 1, 0.75)
    assert (brake["min_time_s"], brake["median_time_s"], brake["max_time_s"]) == (4.0, 4.5, 4.75)
    parts = rows[c0.name, "rear_2_rope_parts"]
    assert (parts["fired"], parts["trigger"], parts["median_time_s"]) == (2, "breaking_load", pytest.approx(3.65))
    none = rows[c1.name, "rear_parts"]
    assert (none["n"], none["fired"], none["not_recorded"]) == (2, 0, 0) and math.isnan(none["median_time_s"])

    real = {(r["condition"], r["realisation"]): r for r in realisation_rows(study, records)}
    assert real[c0.name, 1]["event_rear_2_rope_parts_time_s"] == 3.2 and real[c0.name, 1]["events_recorded"]
    assert math.isnan(real[c0.name, 2]["event_front_brakes_time_s"])
    assert real[c0.name, 5]["events_recorded"] is False and math.isnan(real[c0.name, 5]["event_rear_parts_time_s"])

    out = tmp_path / "o"
    out.mkdir()
    write_outputs(study, out, records, figures=False, warnings=[])
    _manifest(study, out)
    assert pq.read_table(out / "events.parquet").num_rows == 6
    assert pq.read_table(out / "realisations.parquet").column("event_front_brakes_time_s").to_pylist()[1] == 4.0
    md = (out / "report.md").read_text(encoding="utf-8")
    assert "## Events per condition" in md
    assert (
        f"| {c0.name} | front_brakes | winches.front: brake | when rope_tension.front > 25 kN | 3 of 4 (75 %) "
        "| 4.00 s | 4.50 s | 4.75 s |" in md
    )
    assert f"| {c0.name} | rear_2_rope_parts | winches.rear_2: break | its breaking load (automatic) | 2 of 4" in md
    assert f"| {c1.name} | rear_parts | winches.rear_1: break | at 3 s | 0 of 2 (0 %) |  |  |  |" in md
    assert "1 of 7 judged realisations carry no record of their events" in md
    html = {s.id: s for s in operability_sections(out)}["events"].body
    assert "3 of 4 (75 %)" in html and "its breaking load (automatic)" in html and "4.75 s" in html
    assert "1 of 7 judged realisations carry no record of their events" in html


def test_a_study_without_events_writes_no_events_table(tmp_path):
    (tmp_path / "st.toml").write_text(
        'name = "u"\nbase = "three-winch-irregular"\nrealisations = 2\nseed = 1\n[conditions]\n"sea.hs" = ["3 m"]\n',
        encoding="utf-8",
    )
    study = load_operability(tmp_path / "st.toml")
    records = {study.conditions[0].key: {0: _record(0, {}), 1: _record(1)}}
    assert event_rows(study, records) == []
    assert not [k for r in realisation_rows(study, records) for k in r if k.startswith("event")]
    out = tmp_path / "o"
    out.mkdir()
    write_outputs(study, out, records, figures=False, warnings=[])
    assert not (out / "events.csv").exists() and not (out / "events.parquet").exists()
    assert "## Events per condition" not in (out / "report.md").read_text(encoding="utf-8")
    _manifest(study, out)
    assert "events" not in {s.id for s in operability_sections(out)}


def test_realisations_log_their_events_as_a_run_does_and_a_resume_keeps_old_records(tmp_path):
    """Two realisations (the first kept), each record's event times equal to ``decktow.simulate`` of its
    seed, bit for bit, a break at the breaking load a violation of rope_breaking_load and any exactly when
    the run's verdict says so; the batch files rewritten without events (an earlier decktow), one more
    realisation resumed: events.csv counts the two old ones as not recorded."""
    study = _study(tmp_path, n=2)
    out = tmp_path / "r"
    res = run_operability(study, out, workers=1, figures=False, keep_timeseries=1)
    c = study.conditions[0]
    for i, rec in res["records"][c.key].items():
        ref = decktow.simulate(realisation_scenario(c.scenario, rec["seed"])).summary
        assert rec["events"] == {e["name"]: e["time_s"] for e in ref["events"]}, i
        assert rec["events"]["rear_parts"] == 3.0
        broke = any(v["criterion"] == "rope_breaking_load" for v in ref["verdict"]["violations"])
        assert rec["violated"]["rope_breaking_load"] == broke == ("rear_2_rope_parts" in rec["events"])
        assert rec["violated"]["any"] == (not ref["verdict"]["safe"])
    assert any("rear_2_rope_parts" in r["events"] for r in res["records"][c.key].values())  # the seeds differ here
    model = compile_model(c.scenario)  # its events run, their log not handed over: no record of them
    assert "events" not in evaluate(model, c.scenario, run_kernel(model), criteria_of(c.scenario))[0]
    (kept,) = (out / "timeseries").rglob("r000000.nc")
    with xr.open_dataset(kept) as ds:  # a kept realisation has the log and the flags of a run
        assert json.loads(ds.attrs["events"])[0]["name"] == "rear_parts"
        assert float(ds["rope_intact"].sel(winch="rear_1").isel(time=-1)) == 0.0

    for f in condition_folder(out, c.key).glob("*.json"):
        doc = json.loads(f.read_text())
        for r in doc["records"]:
            del r["events"]
        f.write_text(json.dumps(doc))
    more = _study(tmp_path, n=3, file="more.toml")
    res = run_operability(more, out, workers=1, resume=True, figures=False)
    assert res["ran"] == 1
    rows = {r["event"]: r for r in event_rows(more, res["records"])}
    assert (rows["rear_parts"]["n"], rows["rear_parts"]["not_recorded"], rows["rear_parts"]["fired"]) == (1, 2, 1)
    table = pq.read_table(out / "realisations.parquet").to_pylist()
    assert [r["events_recorded"] for r in table] == [False, False, True]
    assert "2 of 3 judged realisations carry no record of their events" in (out / "report.md").read_text()
