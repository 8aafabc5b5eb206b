"""Safety stops in studies are results: a case that overturns or strikes the deck with a hard point is
recorded with its status and its metrics up to the stop, counted apart from the cases that failed, and
``decktow study`` exits 0 (1 only when a case diverged or raised). The words are the run's (summary.json
``status``) and an operability realisation's (realisations.csv ``status``)."""

from __future__ import annotations

import csv
import json
import re

import pyarrow.parquet as pq
import pytest

from cli_helpers import invoke
from decktow.scenario.load import load_scenario
from decktow.simulate import simulate

BASE = """
name = "{name}"
base = "three-winch"
set = {{ duration = "6 s", traction_start = "1 s", steady_start = "2 s" }}

[[cases]]
name = "calm"

[[cases]]
name = "capsize"
set = {{ "ship.roll.amplitude" = "45 deg" }}

[[cases]]
name = "strike"
set = {{ "aircraft.hard_points" = [{{ name = "skid", position = ["-9 m", "0 m", "-0.1 m"] }}] }}
"""

# a 200 t aircraft dropped onto its tires: the nose tire goes through the deck (status diverged)
CRASH = """
[[cases]]
name = "crash"
set = { "aircraft.mass" = "2e5 kg", initial_state = "touching", time_step = "0.5 ms" }
"""

CAPSIZE = ['duration="6 s"', 'traction_start="1 s"', 'steady_start="2 s"', 'ship.roll.amplitude="45 deg"']
STATUS = {"calm": "complete", "capsize": "overturned", "strike": "deck_penetration"}


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _flat(text: str) -> str:
    return " ".join(text.split())


def _study(tmp_path, monkeypatch, text: str, *extra: str):
    f = tmp_path / "stops.toml"
    f.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    args = ["study", str(f), "--out", str(out), "--workers", "1", "--no-figures", *extra]
    return invoke(args, tmp_path, monkeypatch), out


@pytest.fixture(scope="module")
def stops(tmp_path_factory):
    """The study of a calm case, a capsize and a deck strike, run once by the CLI."""
    tmp = tmp_path_factory.mktemp("stops")
    with pytest.MonkeyPatch.context() as mp:
        result, out = _study(tmp, mp, BASE.format(name="stops"))
    return result, out


def test_a_study_with_an_overturning_case_exits_0_and_records_the_status(stops):
    result, out = stops
    assert result.exit_code == 0, result.output
    text = _flat(result.output)
    assert "3 case(s) run, 0 already finished, 2 stopped on a safety event, 0 failed" in text
    assert "safety stop: case capsize, status overturned: run stopped at t = " in text
    assert "safety stop: case strike, status deck_penetration: " in text
    assert "failed:" not in text
    rows = _read_csv(out / "cases.csv")
    assert list(rows[0]) == ["case", "metric", "element", "value", "unit", "status"]
    assert {r["case"]: r["status"] for r in rows} == STATUS  # the case's status on each of its rows
    assert all(r["status"] == STATUS[r["case"]] for r in rows)
    assert not any(r["metric"] == "error" for r in rows)  # a safety stop is no error
    parquet = pq.read_table(out / "cases.parquet")
    assert parquet.column_names == list(rows[0]) and str(parquet.schema.field("status").type) == "string"
    assert [r["status"] for r in parquet.to_pylist()] == [r["status"] for r in rows]
    for case, status in STATUS.items():
        rec = json.loads((out / "results" / f"{case}.json").read_text(encoding="utf-8"))
        assert rec["status"] == status and rec["summary"]["status"] == status
        assert rec["complete"] is (status == "complete")


def test_the_capsize_keeps_its_metrics_up_to_the_stop(stops):
    """The capsize case's rows are the summary of `decktow run` of the same scenario: its answer."""
    _, out = stops
    rows = [r for r in _read_csv(out / "cases.csv") if r["case"] == "capsize"]
    by = {(r["metric"], r["element"]): r for r in rows}
    alone = simulate(load_scenario("three-winch", CAPSIZE)).summary
    assert alone["status"] == "overturned"
    t = alone["overturned"]["aircraft"]
    assert 2.0 < t < 6.0
    assert float(by[("overturned", "aircraft")]["value"]) == t and by[("overturned", "aircraft")]["unit"] == "s"
    assert float(by[("safety_stop", "")]["value"]) == 1.0 and float(by[("complete", "")]["value"]) == 0.0
    margin = by[("min_stability_margin", "aircraft")]
    assert float(margin["value"]) == alone["min_stability_margin"]["aircraft"] < 0.0
    for rope, peak in alone["max_rope_tension_N"].items():
        assert float(by[("max_rope_tension_N", rope)]["value"]) == peak
    assert float(by[("safe", "")]["value"]) == 0.0  # NOT SAFE: a capsize is the answer


@pytest.mark.slow
def test_resume_and_report_count_the_stops_apart(stops, tmp_path, monkeypatch):
    result, out = stops
    f = tmp_path / "stops.toml"
    f.write_text(BASE.format(name="stops"), encoding="utf-8")
    again = invoke(
        ["study", str(f), "--out", str(out), "--workers", "1", "--no-figures", "--resume", "--report"],
        tmp_path,
        monkeypatch,
    )
    assert again.exit_code == 0, again.output
    assert "0 case(s) run, 3 already finished, 2 stopped on a safety event, 0 failed" in _flat(again.output)
    html = (out / "report.html").read_text(encoding="utf-8")
    line = re.search(r'id="verdict-text">(.*?)</p>', html)[1]
    assert "2 stopped on a safety event (capsize overturned, strike deck_penetration), 0 failed" in line
    cells = re.findall(r"<td>(capsize|strike|calm)</td><td>[^<]*</td><td>([a-z_]+)</td>", html)
    assert dict(cells) == STATUS


@pytest.mark.slow
def test_a_diverged_case_still_fails_the_study(tmp_path, monkeypatch):
    """Exit 1 for the case that diverged only; the capsize beside it is counted as a stop, not a failure."""
    text = BASE.format(name="mixed").split('[[cases]]\nname = "strike"')[0] + CRASH
    result, out = _study(tmp_path, monkeypatch, text)
    assert result.exit_code == 1, result.output
    flat = _flat(result.output)
    assert "3 case(s) run, 0 already finished, 1 stopped on a safety event, 1 failed" in flat
    assert "failed: case crash:" in flat and "failed: case capsize" not in flat
    rows = _read_csv(out / "cases.csv")
    assert {r["case"]: r["status"] for r in rows} == {"calm": "complete", "capsize": "overturned", "crash": "diverged"}
    assert [r["case"] for r in rows if r["metric"] == "error"] == ["crash"]


@pytest.mark.slow
def test_run_study_outcome_counts_stops_apart(tmp_path):
    from decktow.studies import load_study, run_study

    f = tmp_path / "stops.toml"
    f.write_text(BASE.format(name="api"), encoding="utf-8")
    outcome = run_study(load_study(f), tmp_path / "out", workers=1, figures=False)
    assert outcome["status"] == STATUS and list(outcome["status"]) == ["calm", "capsize", "strike"]
    assert set(outcome["stopped"]) == {"capsize", "strike"} and outcome["failed"] == {}
    assert "overturned" in outcome["stopped"]["capsize"]


def test_operability_says_the_same_of_the_same_capsize():
    """An operability realisation of the capsize scenario: status ``overturned`` (the study's word) and
    the ``overturning`` criterion violated, judged: an outcome, as in the study."""
    from decktow.model.compile import compile_model
    from decktow.operability.realisation import OVERTURNING, criteria_of, evaluate
    from decktow.simulate import run_kernel
    from decktow.studies.store import case_status

    sc = load_scenario("three-winch", CAPSIZE)
    model = compile_model(sc)
    record, _ = evaluate(model, sc, run_kernel(model), criteria_of(sc))
    assert record["status"] == "overturned" and record["judged"] is True
    assert record["violated"][OVERTURNING] is True
    assert case_status({"summary": simulate(sc).summary}) == record["status"]
