"""Tests of running studies (decktow.studies.run): local pool vs dask, kill-and-resume, failures, trends."""

from __future__ import annotations

import csv
import importlib
import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest
from typer.testing import CliRunner

from decktow.cli import app
from decktow.studies import StudyError, load_study, run_case, run_study
from decktow.studies.compare import write_paper_comparison
from decktow.studies.run import code_fingerprint
from decktow.studies.store import finished_cases, result_paths

SHORT = 'set = { duration = "4 s", traction_start = "1 s", steady_start = "2 s" }'


def _write(folder, name, text):
    p = folder / name
    p.write_text(text, encoding="utf-8")
    return p


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _values(rows):
    """{(case, metric, element): value} of the numeric rows of cases.csv."""
    return {(r["case"], r["metric"], r["element"]): float(r["value"]) for r in rows if r["value"] != ""}


def _metric(rows, case, metric, elements=None):
    """Max over ``elements`` (None: all) of ``metric`` of ``case`` from cases.csv rows."""
    vals = [
        float(r["value"])
        for r in rows
        if r["case"] == case and r["metric"] == metric and (elements is None or r["element"] in elements)
    ]
    assert vals, (case, metric, elements)
    return max(vals)


def _cli(args, cwd, monkeypatch):
    monkeypatch.chdir(cwd)
    return CliRunner().invoke(app, args, catch_exceptions=False)


THREE_CASES = f"""
name = "three"
base = "three-winch"
{SHORT}

[[cases]]
name = "calm"
set = {{ "wind.speed" = "2 m/s", "ship.roll.amplitude" = "3 deg" }}

[[cases]]
name = "mid"

[[cases]]
name = "rough"
set = {{ "wind.speed" = "12 m/s", "ship.roll.amplitude" = "9 deg" }}
"""


# --- a. local process pool and dask.distributed give the same numbers --------------------------


@pytest.fixture(scope="module")
def three_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("three")
    st = load_study(_write(tmp, "three.toml", THREE_CASES))
    calls = []
    local = run_study(st, tmp / "local", workers=2, progress=lambda d, t, c: calls.append((d, t, c)))
    serial = run_study(st, tmp / "serial", workers=1)
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, processes=False, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            dask = run_study(st, tmp / "dask", client=client)
        # --scheduler ADDRESS: run_study connects its own client to the running scheduler
        address = run_study(st, tmp / "address", scheduler=cluster.scheduler_address)
    return st, tmp, {"local": local, "serial": serial, "dask": dask, "address": address}, calls


@pytest.mark.slow
def test_all_cases_run_everywhere(three_runs):
    st, tmp, outcomes, _ = three_runs
    names = {c.name for c in st.cases}
    for key, outcome in outcomes.items():
        assert set(outcome["done"]) == names, key
        assert outcome["skipped"] == [] and outcome["failed"] == {}, key
        assert finished_cases(tmp / key) == names
        for n in names:
            nc, js, err = result_paths(tmp / key, n)
            assert nc.is_file() and js.is_file() and not err.exists()
            rec = json.loads(js.read_text(encoding="utf-8"))
            assert rec["case"] == n and rec["complete"] is True
            assert rec["simulated_s"] == pytest.approx(4.0)
        manifest = json.loads((tmp / key / "study.json").read_text(encoding="utf-8"))
        assert manifest == {**st.manifest(), "timeseries": True, "decktow": code_fingerprint()}


@pytest.mark.slow
def test_local_and_dask_give_the_same_numbers(three_runs):
    _, tmp, _, _ = three_runs
    tables = {k: _read_csv(tmp / k / "cases.csv") for k in ("local", "serial", "dask", "address")}
    ref = tables["local"]
    assert ref and {r["case"] for r in ref} == {"calm", "mid", "rough"}
    # rows in study order, whatever order the cases finished in
    assert [r["case"] for r in ref] == sorted((r["case"] for r in ref), key=["calm", "mid", "rough"].index)
    for key in ("serial", "dask", "address"):
        other = tables[key]
        assert [(r["case"], r["metric"], r["element"], r["unit"]) for r in other] == [
            (r["case"], r["metric"], r["element"], r["unit"]) for r in ref
        ], key
        for a, b in zip(ref, other, strict=True):
            if a["value"] == "":
                assert b["value"] == ""
            else:
                va, vb = float(a["value"]), float(b["value"])
                assert va == pytest.approx(vb, rel=1e-12, abs=0.0), (key, a)


@pytest.mark.slow
def test_cases_differ_as_their_overrides_say(three_runs):
    _, tmp, _, _ = three_runs
    rows = _read_csv(tmp / "local" / "cases.csv")
    lat = {c: _metric(rows, c, "max_abs_lateral_tire_force_N") for c in ("calm", "mid", "rough")}
    assert len(set(lat.values())) == 3  # each case simulated its own scenario
    assert lat["rough"] > lat["calm"]


@pytest.mark.slow
def test_progress_called_per_case(three_runs):
    _, _, _, calls = three_runs
    assert calls[0] == (0, 3, "")
    assert [d for d, _, _ in calls[1:]] == [1, 2, 3]
    assert all(t == 3 for _, t, _ in calls)
    assert sorted(c for _, _, c in calls[1:]) == ["calm", "mid", "rough"]


@pytest.mark.slow
def test_rerun_without_resume_refused_and_resume_skips(three_runs, tmp_path):
    st, tmp, _, _ = three_runs
    out = tmp / "serial"
    mtimes = {p.name: p.stat().st_mtime_ns for p in (out / "results").iterdir()}
    with pytest.raises(StudyError):
        run_study(st, out, workers=1)
    outcome = run_study(st, out, workers=1, resume=True)
    assert outcome["done"] == [] and sorted(outcome["skipped"]) == ["calm", "mid", "rough"]
    assert {p.name: p.stat().st_mtime_ns for p in (out / "results").iterdir()} == mtimes
    # --resume with a different study (another --set) is refused
    other = load_study(tmp / "three.toml", ['wind.speed="6 m/s"'])
    with pytest.raises(StudyError, match="different study"):
        run_study(other, out, workers=1, resume=True)


@pytest.mark.slow
def test_resume_refused_when_the_code_changed(three_runs, tmp_path):
    """Cases computed by other decktow code (another fingerprint, or none recorded) are not mixed in."""
    import shutil

    st, tmp, _, _ = three_runs
    out = tmp_path / "copy"
    shutil.copytree(tmp / "serial", out)
    manifest = json.loads((out / "study.json").read_text(encoding="utf-8"))
    assert manifest["decktow"] == code_fingerprint()
    for fingerprint in ("0123456789abcdef", None):
        changed = dict(manifest, decktow=fingerprint) if fingerprint else st.manifest()
        (out / "study.json").write_text(json.dumps(changed), encoding="utf-8")
        mtimes = {p.name: p.stat().st_mtime_ns for p in (out / "results").iterdir()}
        with pytest.raises(StudyError, match="other decktow code") as err:
            run_study(st, out, workers=1, resume=True)
        assert (fingerprint or "not recorded") in str(err.value) and code_fingerprint() in str(err.value)
        assert {p.name: p.stat().st_mtime_ns for p in (out / "results").iterdir()} == mtimes  # nothing rerun


@pytest.mark.slow
def test_resume_refused_without_the_study_file(three_runs, tmp_path):
    """Finished cases but no study.json: nothing says which study nor which code computed them, so --resume
    does not mix them in (nor is a plain run told to --resume); nothing is rerun or changed."""
    import shutil

    st, tmp, _, _ = three_runs
    out = tmp_path / "copy"
    shutil.copytree(tmp / "serial", out)
    (out / "study.json").unlink()
    mtimes = {p.name: p.stat().st_mtime_ns for p in (out / "results").iterdir()}
    for resume in (True, False):
        with pytest.raises(StudyError, match="already holds 3 finished case") as err:
            run_study(st, out, workers=1, resume=resume)
        assert "but no study.json" in str(err.value) and "the rule is --resume" not in str(err.value)
    assert {p.name: p.stat().st_mtime_ns for p in (out / "results").iterdir()} == mtimes  # nothing rerun
    assert not (out / "study.json").exists()


def test_code_fingerprint_follows_the_kernel_sources(monkeypatch, tmp_path):
    import decktow.batch.identity as identity_mod

    fake = tmp_path / "decktow" / "batch"
    fake.mkdir(parents=True)
    (tmp_path / "decktow" / "physics").mkdir()
    kernel = tmp_path / "decktow" / "physics" / "tire.py"
    kernel.write_text("x = 1\n")
    monkeypatch.setattr(identity_mod, "__file__", str(fake / "identity.py"))
    monkeypatch.setattr(identity_mod, "RESULT_SOURCES", ("physics",))
    first = code_fingerprint()
    assert code_fingerprint() == first  # deterministic
    kernel.write_text("x = 2\n")
    assert code_fingerprint() != first


@pytest.mark.slow
def test_no_timeseries_keeps_the_same_summaries_and_resumes(three_runs, tmp_path):
    """--no-timeseries: no results/<case>.nc, the same cases.csv numbers, a resume that skips, and a
    resume with the other choice refused (the two layouts are not mixed)."""
    st, tmp, _, _ = three_runs
    out = tmp_path / "lean"
    outcome = run_study(st, out, workers=2, timeseries=False)
    assert outcome["failed"] == {} and sorted(outcome["done"]) == ["calm", "mid", "rough"]
    assert not list((out / "results").glob("*.nc"))
    assert finished_cases(out, timeseries=False) == {"calm", "mid", "rough"}
    assert _values(_read_csv(out / "cases.csv")) == _values(_read_csv(tmp / "serial" / "cases.csv"))
    again = run_study(st, out, workers=1, resume=True, timeseries=False)
    assert again["done"] == [] and sorted(again["skipped"]) == ["calm", "mid", "rough"]
    with pytest.raises(StudyError, match="timeseries"):
        run_study(st, out, workers=1, resume=True)  # with time series: another layout
    with pytest.raises(StudyError, match="--resume"):
        run_study(st, out, workers=1)  # a plain re-run does not overwrite the finished summaries
    assert not list((out / "results").glob("*.nc"))
    manifest = json.loads((out / "study.json").read_text(encoding="utf-8"))
    assert manifest["timeseries"] is False


# --- b. kill a running study, then resume it ---------------------------------------------------

SIX_CASES = """
name = "six"
base = "three-winch"
set = { duration = "20 s", time_step = "0.5 ms" }
""" + "".join(f'\n[[cases]]\nname = "w{i}"\nset = {{ "wind.speed" = "{i + 1} m/s" }}\n' for i in range(6))


def _study_cmd(*args):
    return [sys.executable, "-m", "decktow", "study", *args]


@pytest.mark.slow  # subprocesses, one killed
def test_kill_and_resume(tmp_path):
    sweep = _write(tmp_path, "sweep.toml", SIX_CASES)
    names = [f"w{i}" for i in range(6)]
    out = tmp_path / "D"
    results = out / "results"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        _study_cmd(str(sweep), "--out", str(out), "--workers", "1", "--quiet"),
        cwd=tmp_path,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        deadline = time.monotonic() + 180  # a guard against a hang, not a timing assertion
        while True:
            if results.is_dir() and any(not p.name.endswith(".error.json") for p in results.glob("*.json")):
                break
            if proc.poll() is not None:
                pytest.fail(f"the study ended before the kill: rc={proc.returncode} {proc.stderr.read().decode()}")
            assert time.monotonic() < deadline, "no case finished"
            time.sleep(0.005)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL

    before = finished_cases(out)
    assert before, "a finished case was seen before the kill"
    assert len(before) < len(names), "the kill came after the last case: nothing left to resume"
    assert set(before) == set(names[: len(before)])  # one worker: the cases run in order
    assert not (out / "cases.csv").exists()  # killed before the tables
    kept = {}
    for n in before:
        nc, js, _ = result_paths(out, n)
        kept[n] = (js.read_bytes(), js.stat().st_mtime_ns, nc.read_bytes(), nc.stat().st_mtime_ns)

    # without --resume: refused, nothing touched
    again = subprocess.run(
        _study_cmd(str(sweep), "--out", str(out), "--workers", "1", "--quiet"),
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert again.returncode == 2, again.stderr
    assert "--resume" in " ".join(again.stderr.split())
    assert finished_cases(out) == before

    resumed = subprocess.run(
        _study_cmd(str(sweep), "--out", str(out), "--resume", "--workers", "1", "--quiet"),
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert resumed.returncode == 0, resumed.stderr

    assert finished_cases(out) == set(names)
    visible = sorted(p.name for p in results.iterdir() if not p.name.startswith("."))
    assert visible == sorted([f"{n}.nc" for n in names] + [f"{n}.json" for n in names])
    for n in names:
        assert len(list(results.glob(f"{n}.nc"))) == 1 and len(list(results.glob(f"{n}.json"))) == 1
        rec = json.loads(result_paths(out, n)[1].read_text(encoding="utf-8"))
        assert rec["case"] == n and rec["complete"] is True
    # the cases finished before the kill were not recomputed
    for n, (jb, jm, nb, nm) in kept.items():
        nc, js, _ = result_paths(out, n)
        assert js.read_bytes() == jb and js.stat().st_mtime_ns == jm, n
        assert nc.read_bytes() == nb and nc.stat().st_mtime_ns == nm, n
    rows = _read_csv(out / "cases.csv")
    assert {r["case"] for r in rows} == set(names)
    assert not any(r["metric"] == "error" for r in rows)
    for n in names:
        assert _values(rows)[(n, "complete", "")] == 1.0
    assert (out / "cases.parquet").is_file()


# --- c. a failing case is recorded, the others finish --------------------------------------------

FAILING = f"""
name = "failing"
base = "three-winch"
{SHORT}

[[cases]]
name = "first"

[[cases]]
name = "boom"
set = {{ "wind.speed" = "6 m/s" }}

[[cases]]
name = "last"
set = {{ "wind.speed" = "8 m/s" }}
"""


def _raise_for(monkeypatch, case):
    mod = importlib.import_module("decktow.simulate")
    real = mod.simulate

    def fake(sc, *a, **k):
        if sc.name == case:
            raise RuntimeError(f"injected failure in {case}")
        return real(sc, *a, **k)

    monkeypatch.setattr(mod, "simulate", fake)


@pytest.mark.slow
def test_raising_case_recorded_others_finish_then_resume_reruns_it(tmp_path, monkeypatch):
    st = load_study(_write(tmp_path, "failing.toml", FAILING))
    out = tmp_path / "out"
    with monkeypatch.context() as mp:
        _raise_for(mp, "boom")
        outcome = run_study(st, out, workers=1)
    assert sorted(outcome["done"]) == ["boom", "first", "last"]
    assert list(outcome["failed"]) == ["boom"]
    assert "injected failure in boom" in outcome["failed"]["boom"]
    nc, js, err = result_paths(out, "boom")
    assert err.is_file() and not js.exists() and not nc.exists()
    rec = json.loads(err.read_text(encoding="utf-8"))
    assert rec["error"] == "RuntimeError: injected failure in boom" and "Traceback" in rec["traceback"]
    assert finished_cases(out) == {"first", "last"}
    rows = _read_csv(out / "cases.csv")
    boom = [r for r in rows if r["case"] == "boom"]
    assert len(boom) == 1 and boom[0]["metric"] == "error"
    assert "injected failure in boom" in boom[0]["element"] and boom[0]["value"] == ""
    for c in ("first", "last"):
        assert _values(rows)[(c, "complete", "")] == 1.0
        assert not any(r["metric"] == "error" for r in rows if r["case"] == c)

    # --resume runs only the failed case again (here it succeeds) and clears its error
    outcome = run_study(st, out, workers=1, resume=True)
    assert outcome["done"] == ["boom"] and sorted(outcome["skipped"]) == ["first", "last"]
    assert outcome["failed"] == {}
    assert js.is_file() and nc.is_file() and not err.exists()
    rows = _read_csv(out / "cases.csv")
    assert not any(r["metric"] == "error" for r in rows)
    assert _values(rows)[("boom", "complete", "")] == 1.0


def test_cli_exit_1_when_a_case_raises(tmp_path, monkeypatch):
    f = _write(tmp_path, "failing.toml", FAILING)
    out = tmp_path / "out"
    _raise_for(monkeypatch, "boom")
    result = _cli(
        ["study", str(f), "--out", str(out), "--workers", "1", "--quiet", "--no-figures"], tmp_path, monkeypatch
    )
    assert result.exit_code == 1, result.output
    assert "boom" in " ".join(result.output.split())
    rows = _read_csv(out / "cases.csv")
    assert [r["metric"] for r in rows if r["case"] == "boom"] == ["error"]
    assert {r["case"] for r in rows} == {"first", "boom", "last"}
    assert finished_cases(out) == {"first", "last"}


DIVERGING = f"""
name = "diverging"
base = "three-winch"
{SHORT}

[[cases]]
name = "ok"

[[cases]]
name = "crash"
set = {{ "aircraft.mass" = "2e5 kg", initial_state = "touching", time_step = "0.5 ms" }}

[[cases]]
name = "ok2"
set = {{ "wind.speed" = "8 m/s" }}
"""


@pytest.mark.slow
def test_diverging_case_is_an_error_row_and_cli_exit_1(tmp_path, monkeypatch):
    # a 200 t aircraft dropped onto its tires: the nose tire goes through the deck, the run stops early
    f = _write(tmp_path, "diverging.toml", DIVERGING)
    out = tmp_path / "out"
    result = _cli(
        ["study", str(f), "--out", str(out), "--workers", "1", "--quiet", "--no-figures"], tmp_path, monkeypatch
    )
    assert result.exit_code == 1, result.output
    text = " ".join(result.output.split())
    assert "crash" in text and "penetrates" in text
    assert finished_cases(out) == {"ok", "crash", "ok2"}  # partial results written, flagged incomplete
    rec = json.loads(result_paths(out, "crash")[1].read_text(encoding="utf-8"))
    assert rec["complete"] is False and rec["simulated_s"] < 4.0
    rows = _read_csv(out / "cases.csv")
    errors = [r for r in rows if r["metric"] == "error"]
    assert [r["case"] for r in errors] == ["crash"]
    assert {r["status"] for r in rows if r["case"] == "crash"} == {"diverged"}  # a failure, not a safety stop
    assert rec["status"] == "diverged"
    assert "penetrates" in errors[0]["element"]
    assert _values(rows)[("crash", "complete", "")] == 0.0
    for c in ("ok", "ok2"):
        assert _values(rows)[(c, "complete", "")] == 1.0
    # a finished but incomplete case still counts as failed on --resume (nothing is rerun)
    again = _cli(
        ["study", str(f), "--out", str(out), "--resume", "--workers", "1", "--no-figures"], tmp_path, monkeypatch
    )
    assert again.exit_code == 1, again.output
    assert "0 case(s) run, 3 already finished, 0 stopped on a safety event, 1 failed" in " ".join(again.output.split())


def test_run_case_with_invalid_dump_writes_error_record(tmp_path):
    st = load_study(_write(tmp_path, "three.toml", THREE_CASES))
    dump = st.cases[0].scenario.model_dump()
    dump["aircraft"]["mass"] = -5.0
    status = run_case("calm", dump, str(tmp_path / "out"))
    assert status["case"] == "calm" and status["ok"] is False
    assert "ValidationError" in status["message"]
    nc, js, err = result_paths(tmp_path / "out", "calm")
    assert err.is_file() and not js.exists() and not nc.exists()
    rec = json.loads(err.read_text(encoding="utf-8"))
    assert rec["case"] == "calm" and rec["error"].startswith("ValidationError")
    assert finished_cases(tmp_path / "out") == set()


# --- d. the built-in trends, at short duration ---------------------------------------------------


@pytest.mark.slow
def test_sea_wind_lateral_tire_force_grows(tmp_path):
    st = load_study("sea-wind", ['duration="20 s"'])
    out = tmp_path / "sea-wind"
    outcome = run_study(st, out, workers=1)
    assert outcome["failed"] == {}
    rows = _read_csv(out / "cases.csv")
    lat = [_metric(rows, c, "max_abs_lateral_tire_force_N") for c in ("L2S3", "L3S6", "L4S9")]
    assert lat[0] < lat[1] < lat[2], lat
    defl = [_metric(rows, c, "max_abs_lateral_tire_deflection_m") for c in ("L2S3", "L3S6", "L4S9")]
    assert defl[0] < defl[1] < defl[2], defl
    trends = {r["quantity"]: r for r in write_paper_comparison(st, out) if r["kind"] == "trend"}
    row = trends["the maximum lateral tire force grows with sea level and wind (L2S3, L3S6, L4S9)"]
    assert row["reproduced"] == "yes"
    assert f"L4S9: {lat[2]:.4g}" in row["decktow"]


@pytest.mark.slow
def test_rod_sea_state_towbar_and_tire_forces_grow(tmp_path):
    st = load_study("rod-sea-state", ['duration="20 s"', 'steady_start="10 s"'])
    out = tmp_path / "rod-sea-state"
    outcome = run_study(st, out, workers=1)
    assert outcome["failed"] == {}
    rows = _read_csv(out / "cases.csv")
    cases = ("ss2", "ss3", "ss4")
    amp = [_metric(rows, c, "towbar_force_amplitude_N", {"tow_bar.longitudinal"}) for c in cases]
    assert amp[0] < amp[1] < amp[2], amp
    aircraft = {"tire_1", "tire_2", "tire_3"}
    lat = [_metric(rows, c, "max_abs_lateral_tire_force_steady_N", aircraft) for c in cases]
    assert lat[0] < lat[1] < lat[2], lat
    trends = {r["quantity"]: r["reproduced"] for r in write_paper_comparison(st, out) if r["kind"] == "trend"}
    assert trends["the lateral force of the aircraft tires grows with the sea state (2, 3, 4)"] == "yes"
    assert trends["the longitudinal tow-bar force fluctuates more with the sea state"] == "yes"
    for c in cases:
        assert math.isfinite(_values(rows)[(c, "towbar_force_amplitude_N", "tow_bar.lateral")])


ROD_SWEEP = f"""
name = "rod-sweep"
base = "rod-traction"
{SHORT}

[[cases]]
name = "slow"
set = {{ "tractors.tractor.drive.speed" = "0.6 m/s" }}

[[cases]]
name = "fast"
set = {{ "tractors.tractor.drive.speed" = "1.2 m/s" }}
"""


def _drawn_lines(monkeypatch):
    """Patch the figure writer of the studies: {file name: [[line label, ...] per axes]}, nothing saved."""
    import decktow.plots.figures as figures

    drawn = {}

    def fake_save(fig, path):
        drawn[path.name] = [[line.get_label() for line in ax.get_lines()] for ax in fig.axes]
        figures.plt.close(fig)
        return path

    monkeypatch.setattr(figures, "save_figure", fake_save)
    return drawn


@pytest.mark.slow
def test_rod_sweep_default_figures_draw_the_tow_bar_per_case(tmp_path, monkeypatch):
    # format 2: towbar_force is (time, tow_bar, component) with one bar too; the overlay draws one line per case
    from decktow.studies.compare import study_figures

    st = load_study(_write(tmp_path, "rod.toml", ROD_SWEEP))
    out = tmp_path / "out"
    assert run_study(st, out, workers=1)["failed"] == {}
    drawn = _drawn_lines(monkeypatch)
    study_figures(st, out)
    # one panel per component; the axial one with the tow-bar limits the cases are judged against
    limits = ["towbar_tension limit 38 kN", "towbar_compression limit -38 kN"]
    assert drawn["towbar_force.png"] == [["slow", "fast"]] * 2 + [["slow", "fast", *limits]]
    rows = _read_csv(out / "cases.csv")
    for case in ("slow", "fast"):
        assert math.isfinite(_values(rows)[(case, "tractor_speed_steady_max_m_s", "tractor")])
        assert math.isfinite(_values(rows)[(case, "max_abs_towbar_force_N", "tow_bar.axial")])


@pytest.mark.slow
def test_builtin_rod_speed_figures_select_the_tow_bar(tmp_path, monkeypatch):
    from decktow.studies.compare import study_figures

    st = load_study("rod-speed", ['duration="4 s"', 'traction_start="1 s"', 'steady_start="2 s"'])
    out = tmp_path / "rod-speed"
    assert run_study(st, out, workers=1)["failed"] == {}
    drawn = _drawn_lines(monkeypatch)
    study_figures(st, out)
    cases = [c.name for c in st.cases]
    assert drawn["fig11a_towbar_longitudinal_force.png"] == [cases]
    assert drawn["fig11b_towbar_lateral_force.png"] == [cases]
    trends = {r["quantity"]: r for r in write_paper_comparison(st, out) if r["kind"] == "trend"}
    assert all(r["decktow"] and "n/a" not in r["decktow"] for r in trends.values()), trends
