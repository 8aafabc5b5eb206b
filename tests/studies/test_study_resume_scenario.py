"""--resume keeps a finished case only when it was computed from the scenario this study gives it: an
edited base scenario or an edited data file it names (ship.rao) is refused, naming the cases; an
unchanged study resumes."""

from __future__ import annotations

import json
import shutil
import time

import pytest
from typer.testing import CliRunner

from decktow.cli import app
from decktow.provenance import scenario_hash
from decktow.sea.rao import packaged
from decktow.studies import StudyError, load_study, run_study
from decktow.studies.store import result_paths
from tiny_inputs import RAO_FILE_BASE, TWO_CASES_OF_BASE

BASE = """
extends = "three-winch"
duration = "2 s"
traction_start = "1 s"
steady_start = "1.5 s"

[aircraft]
mass = "13000 kg"
"""


def _write(folder, name, text):
    p = folder / name
    p.write_text(text, encoding="utf-8")
    return p


def _drop(out, case):
    for p in result_paths(out, case):
        p.unlink(missing_ok=True)


def _refusal(study, out, **kw) -> str:
    with pytest.raises(StudyError) as info:
        run_study(study, out, resume=True, workers=1, figures=False, **kw)
    return " ".join(str(info.value).split())


@pytest.mark.slow  # two runs of two short cases
def test_an_edited_base_scenario_is_refused_on_resume_naming_the_case(tmp_path):
    _write(tmp_path, "base.toml", BASE)
    sweep = _write(tmp_path, "two.toml", TWO_CASES_OF_BASE)
    out = tmp_path / "S"
    run_study(load_study(sweep), out, workers=1, figures=False)
    _drop(out, "b")
    _write(tmp_path, "base.toml", BASE.replace("13000 kg", "26000 kg"))
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*")}
    msg = _refusal(load_study(sweep), out)
    assert "1 of the finished case(s)" in msg and "another scenario than this study's (a)" in msg
    assert "another --out" in msg
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*")} == before  # refused before anything ran
    res = CliRunner().invoke(app, ["study", str(sweep), "--out", str(out), "--resume"], catch_exceptions=False)
    assert res.exit_code == 2 and "another scenario than this study's (a)" in " ".join(res.output.split())
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*")} == before
    # the same study unchanged resumes: the kept case's record is that of its scenario
    _write(tmp_path, "base.toml", BASE)
    st = load_study(sweep)
    outcome = run_study(st, out, resume=True, workers=1, figures=False)
    assert outcome["skipped"] == ["a"] and outcome["done"] == ["b"]
    for case in st.cases:
        rec = json.loads(result_paths(out, case.name)[1].read_text(encoding="utf-8"))
        assert rec["summary"]["provenance"]["scenario_sha256"] == scenario_hash(case.scenario)


@pytest.mark.slow  # a run of two short cases in an irregular sea
def test_an_edited_rao_file_is_refused_on_resume(tmp_path):
    shutil.copyfile(packaged("supply"), tmp_path / "ship.nc")
    _write(tmp_path, "base.toml", RAO_FILE_BASE)
    sweep = _write(tmp_path, "two.toml", TWO_CASES_OF_BASE)
    out = tmp_path / "R"
    run_study(load_study(sweep), out, workers=1, figures=False, timeseries=False)
    _drop(out, "b")
    with open(tmp_path / "ship.nc", "ab") as f:  # the file's bytes changed, its path the same
        f.write(b"\0")
    msg = _refusal(load_study(sweep), out, timeseries=False)
    assert "another scenario than this study's (a)" in msg and "ship.rao" in msg


def test_the_scenario_hash_covers_the_bytes_of_the_files_it_names(tmp_path):
    from decktow.scenario.load import load_scenario

    shutil.copyfile(packaged("supply"), tmp_path / "ship.nc")
    base = _write(tmp_path, "base.toml", RAO_FILE_BASE)
    before = scenario_hash(load_scenario(base))
    assert scenario_hash(load_scenario(base)) == before
    with open(tmp_path / "ship.nc", "ab") as f:
        f.write(b"\0")
    assert scenario_hash(load_scenario(base)) != before
    # a packaged set is a name (decktow's own data, in its code fingerprint): the preset's hash is its values'
    assert scenario_hash(load_scenario("three-winch-irregular")) == _values_hash(load_scenario("three-winch-irregular"))


def test_the_packaged_rao_names_are_those_of_the_sea():
    from decktow.provenance import PACKAGED_RAO
    from decktow.sea.rao import PACKAGED

    assert sorted(PACKAGED_RAO) == sorted(PACKAGED)


def _values_hash(scenario) -> str:
    import hashlib

    data = scenario.model_dump(mode="json")
    data.pop("notes", None)
    data.pop("description", None)
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@pytest.mark.slow  # 1000 cases written and checked
def test_the_check_of_1000_finished_cases_takes_well_under_two_seconds(tmp_path):
    """The check reads every kept case's record and hashes its scenario: 1000 cases in well under 2 s."""
    from decktow.studies.run import _other_scenarios

    grid = '\n[grid]\n"wind.speed" = [' + ", ".join(f'"{1 + 0.01 * i:.2f} m/s"' for i in range(1000)) + "]\n"
    head = 'name = "g"\nbase = "three-winch"\nset = { duration = "1 s", traction_start = "0.5 s" }\n'
    st = load_study(_write(tmp_path, "g.toml", head + grid), workers=1)
    (tmp_path / "results").mkdir()
    for case in st.cases:
        rec = {"case": case.name, "summary": {"provenance": {"scenario_sha256": scenario_hash(case.scenario)}}}
        result_paths(tmp_path, case.name)[1].write_text(json.dumps(rec), encoding="utf-8")
    names = {c.name for c in st.cases}
    t0 = time.perf_counter()
    assert _other_scenarios(st, tmp_path, names) == []
    elapsed = time.perf_counter() - t0
    assert elapsed < 2.0, elapsed  # about 0.3-0.8 s measured (the record read and the hash, per case)
    odd = st.cases[500].name
    rec = json.loads(result_paths(tmp_path, odd)[1].read_text(encoding="utf-8"))
    rec["summary"]["provenance"]["scenario_sha256"] = "0" * 64
    result_paths(tmp_path, odd)[1].write_text(json.dumps(rec), encoding="utf-8")
    assert _other_scenarios(st, tmp_path, names) == [odd]
