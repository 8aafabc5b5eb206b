"""Studies under interruption and bad input: kill -9 and Ctrl-C of a running study with real
signals to real subprocesses, an unreachable scheduler, too many cases, and the messages of refusals."""

from __future__ import annotations

import importlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from decktow.cli import app
from decktow.errors import ScenarioError
from decktow.io import MANIFEST_NAME
from decktow.studies import StudyError, load_study, run_study
from decktow.studies.store import finished_cases
from tiny_inputs import SHORT_STUDY

SIX_CASES = """
name = "six"
base = "three-winch"
set = { duration = "20 s", time_step = "0.5 ms" }
""" + "".join(f'\n[[cases]]\nname = "w{i}"\nset = {{ "wind.speed" = "{i + 1} m/s" }}\n' for i in range(6))

SHORT = SHORT_STUDY


def _write(folder, name, text):
    p = folder / name
    p.write_text(text, encoding="utf-8")
    return p


def _cli(args, cwd, monkeypatch):
    monkeypatch.chdir(cwd)
    return CliRunner().invoke(app, args, catch_exceptions=False)


def _flat(text: str) -> str:
    return " ".join(text.split())


# --- processes, read from /proc -------------------------------------------------------------------


def _alive(pid: int) -> bool:
    """True while ``pid`` runs (a zombie waiting for its reaper counts as gone)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def _descendants(pid: int) -> set[int]:
    """Every living process below ``pid`` (children, their children, ...)."""
    parent_of = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                parent_of[int(d.name)] = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
    found, frontier = set(), {pid}
    while frontier:
        frontier = {p for p, pp in parent_of.items() if pp in frontier and p not in found}
        found |= frontier
    return {p for p in found if _alive(p)}


def _start_study(tmp_path, *args):
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(
        [sys.executable, "-m", "decktow", "study", *args],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group, as a shell's job: Ctrl-C goes to the group
    )


def _wait_for_a_finished_case_and_workers(proc, out: Path, workers: int) -> set[int]:
    """Wait until a case has finished and ``workers`` worker processes run; return the workers."""
    deadline = time.monotonic() + 240  # a guard against a hang, not a timing assertion
    while True:
        kids = _descendants(proc.pid)
        if len(kids) >= workers and finished_cases(out):
            return kids
        if proc.poll() is not None:
            pytest.fail(f"the study ended first: rc={proc.returncode} {proc.stderr.read().decode()}")
        assert time.monotonic() < deadline, "no case finished"
        time.sleep(0.01)


def _kill_group(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


pytestmark_linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")


# --- kill -9 of the main process leaves no worker ---------------------------------------


@pytestmark_linux
@pytest.mark.slow  # subprocesses, the kernel compiled in them
def test_kill_9_of_the_study_leaves_no_worker_alive(tmp_path):
    sweep = _write(tmp_path, "sweep.toml", SIX_CASES)
    out = tmp_path / "K"
    proc = _start_study(tmp_path, str(sweep), "--out", str(out), "--workers", "2", "--quiet")
    workers = set()
    try:
        workers = _wait_for_a_finished_case_and_workers(proc, out, 2)
        assert len(finished_cases(out)) < 6, "the kill came after the last case"
        os.kill(proc.pid, signal.SIGKILL)  # the main process only: the workers must notice by themselves
        proc.wait()
        deadline = time.monotonic() + 10
        while any(_alive(p) for p in workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        survivors = [p for p in workers if _alive(p)]
    finally:
        for p in workers:  # never leave them behind, even when the test fails
            if _alive(p):
                os.kill(p, signal.SIGKILL)
        _kill_group(proc)
        proc.stdout.close()
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL
    assert not survivors, f"workers alive 10 s after kill -9 of the study: {survivors}"


# --- Ctrl-C stops everything, cleanly, exit 130 -------------------------------------------


@pytestmark_linux
@pytest.mark.slow  # subprocesses, the kernel compiled in them
def test_ctrl_c_stops_the_study_cleanly_and_resume_finishes_it(tmp_path):
    sweep = _write(tmp_path, "sweep.toml", SIX_CASES)
    out = tmp_path / "C"
    proc = _start_study(tmp_path, str(sweep), "--out", str(out), "--workers", "2", "--quiet")
    workers = set()
    try:
        workers = _wait_for_a_finished_case_and_workers(proc, out, 2)
        os.killpg(proc.pid, signal.SIGINT)  # as Ctrl-C in a terminal: the whole process group
        t0 = time.monotonic()
        try:
            _, stderr = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            pytest.fail("the study went on for 30 s after Ctrl-C")
        stopped_after = time.monotonic() - t0
        time.sleep(0.5)
        survivors = [p for p in workers if _alive(p)]
    finally:
        for p in workers:
            if _alive(p):
                os.kill(p, signal.SIGKILL)
        _kill_group(proc)
    stderr = stderr.decode()
    assert proc.returncode == 130, stderr
    assert stopped_after < 5, stopped_after
    assert not survivors
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in stderr, stderr
    done = finished_cases(out)
    assert 1 <= len(done) < 6
    assert f"interrupted: {len(done)} of 6 case(s) finished" in lines[0] and "--resume" in lines[0]
    results = out / "results"
    assert not list(results.glob("*.error.json")), "a spurious error record"
    assert not list(results.glob(".*")), "a temporary file left"
    assert {p.stem for p in results.glob("*.nc")} == done, "a .nc without its .json"
    assert not (out / "cases.csv").exists()  # no tables of a study cut short

    resumed = subprocess.run(
        [sys.executable, "-m", "decktow", "study", str(sweep), "--out", str(out), "--resume", "--quiet", "-j", "2"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert resumed.returncode == 0, resumed.stderr
    assert finished_cases(out) == {f"w{i}" for i in range(6)}


def test_interrupted_case_is_no_error_record(tmp_path, monkeypatch):
    """Ctrl-C inside the kernel surfaces as a SystemError caused by KeyboardInterrupt: run_case re-raises
    it as KeyboardInterrupt and records nothing; run_study removes the case's partial files."""
    sim = importlib.import_module("decktow.simulate")  # the module: decktow.simulate is also the function

    def interrupted(sc, *a, **k):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise SystemError("CPUDispatcher(<function run>) returned a result with an exception set") from exc

    st = load_study(_write(tmp_path, "short.toml", SHORT))
    monkeypatch.setattr(sim, "simulate", interrupted)
    from decktow.studies import StudyInterrupted

    with pytest.raises(StudyInterrupted) as info:
        run_study(st, tmp_path / "I", workers=1)
    assert (info.value.finished, info.value.total) == (0, 2)
    assert not list((tmp_path / "I" / "results").iterdir())


# --- an unreachable scheduler -------------------------------------------------------------


@pytest.mark.parametrize(
    "address, reason", [("notanaddress", "missing port"), ("tcp://127.0.0.1:1", "Timed out trying to connect")]
)
def test_unreachable_scheduler_exit_2_nothing_written(tmp_path, monkeypatch, address, reason):
    sweep = _write(tmp_path, "short.toml", SHORT)
    t0 = time.monotonic()
    res = _cli(
        ["study", str(sweep), "--out", "S", "--scheduler", address, "--scheduler-timeout", "1", "-q"],
        tmp_path,
        monkeypatch,
    )
    text = _flat(res.output)
    assert res.exit_code == 2, text
    assert f"--scheduler {address}: cannot connect" in text and reason in text and "nothing was written" in text
    assert "Traceback" not in text
    assert not (tmp_path / "S").exists()
    assert time.monotonic() - t0 < 15  # the 1 s timeout, not dask's 30 s


def test_scheduler_timeout_must_be_positive(tmp_path, monkeypatch):
    sweep = _write(tmp_path, "short.toml", SHORT)
    res = _cli(
        ["study", str(sweep), "--scheduler", "tcp://127.0.0.1:1", "--scheduler-timeout", "0"], tmp_path, monkeypatch
    )
    assert res.exit_code == 2 and "--scheduler-timeout" in res.output


@pytest.mark.slow
def test_unreachable_scheduler_leaves_an_earlier_study_untouched(tmp_path):
    st = load_study(_write(tmp_path, "short.toml", SHORT))
    out = tmp_path / "R"
    run_study(st, out, workers=1)
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*")}
    with pytest.raises(StudyError, match="cannot connect"):
        run_study(st, out, scheduler="tcp://127.0.0.1:1", resume=True, connect_timeout=0.5)
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*")} == before


# --- --resume names what differs ---------------------------------------------------------


@pytest.mark.slow
def test_resume_refusal_names_what_differs(tmp_path):
    sweep = _write(tmp_path, "short.toml", SHORT)
    out = tmp_path / "D"
    run_study(load_study(sweep, ['ship.roll.amplitude="4 deg"']), out, workers=1)

    def refusal(study, **kw):
        with pytest.raises(StudyError) as info:
            run_study(study, out, resume=True, workers=1, **kw)
        return str(info.value)

    msg = refusal(load_study(sweep, ['ship.roll.amplitude="6 deg"']))
    assert "--set differs" in msg and "6 deg" in msg and "study file differs" not in msg
    msg = refusal(load_study(sweep, ['ship.roll.amplitude="4 deg"']), timeseries=False)
    assert msg.count("differs") == 1 and "time-series choice differs" in msg and "--timeseries" in msg
    changed = _write(tmp_path, "short.toml", SHORT.replace('"7 m/s"', '"8 m/s"'))
    msg = refusal(load_study(changed, ['ship.roll.amplitude="4 deg"']))
    assert "the study file differs: 1 case(s) with other values (b)" in msg and "--set differs" not in msg


def test_resume_refusal_shows_a_few_cases_not_all(tmp_path):
    grid = '\n[grid]\n"wind.speed" = [' + ", ".join(f'"{v} m/s"' for v in range(1, 41)) + "]\n"
    head = 'name = "g"\nbase = "three-winch"\nset = { duration = "1 s", traction_start = "0.5 s" }\n'
    out = tmp_path / "G"
    (out).mkdir()
    st = load_study(_write(tmp_path, "g.toml", head + grid))
    (out / "study.json").write_text(json.dumps({**st.manifest(), "name": "other", "cases": {}}), encoding="utf-8")
    # as an earlier decktow study left it (its manifest lists it)
    (out / MANIFEST_NAME).write_text(json.dumps({"command": "study", "files": ["study.json"]}), encoding="utf-8")
    with pytest.raises(StudyError) as info:
        run_study(st, out, resume=True, workers=1)
    msg = str(info.value)
    assert "name 'other', now 'g'" in msg and "40 case(s) new" in msg and "and 37 more" in msg
    assert "speed=40-m-s" not in msg and len(msg) < 600


# --- the number of cases first, a maximum ------------------------------------------------

BIG = """
name = "big"
base = "three-winch"
[grid]
"ship.roll.amplitude" = [{}]
"wind.speed" = [{}]
"""


def _big(tmp_path, n_roll, n_wind):
    rolls = ", ".join(f'"{1 + 0.001 * i:.3f} deg"' for i in range(n_roll))
    winds = ", ".join(f'"{1 + 0.001 * i:.3f} m/s"' for i in range(n_wind))
    return _write(tmp_path, "big.toml", BIG.format(rolls, winds))


def test_study_over_the_maximum_refused_with_its_count_at_once(tmp_path, monkeypatch):
    sweep = _big(tmp_path, 1000, 1000)  # a million cases: refused before one is expanded
    t0 = time.monotonic()
    with pytest.raises(ScenarioError) as info:
        load_study(sweep)
    assert time.monotonic() - t0 < 2
    msg = " ".join(info.value.messages)
    assert "1,000,000 cases (1000 (ship.roll.amplitude) x 1000 (wind.speed))" in msg and "100,000" in msg
    res = _cli(["study", str(sweep), "--max-cases", "10"], tmp_path, monkeypatch)
    assert res.exit_code == 2 and "at most 10 cases" in _flat(res.output) and "--max-cases" in _flat(res.output)
    assert not list(tmp_path.glob("decktow-study-*"))


def test_progress_gets_the_count_first_and_a_refusal_shows_20_problems(tmp_path):
    sweep = _write(
        tmp_path,
        "bad.toml",
        'name = "bad"\nbase = "three-winch"\n[grid]\n"aircraft.mass" = ['
        + ", ".join(f'"{-i - 1} kg"' for i in range(30))
        + ']\n"wind.speed" = ["1 m/s", "2 m/s"]\n',
    )
    calls = []
    with pytest.raises(ScenarioError) as info:
        load_study(sweep, progress=lambda done, total: calls.append((done, total)))
    assert calls[0] == (0, 60) and calls[-1] == (60, 60)
    assert (
        len(info.value.messages) == 21 and "... and 40 more problem(s) (0 of 60 cases valid)" in info.value.messages[-1]
    )


def test_a_large_study_keeps_overrides_not_scenarios(tmp_path, monkeypatch):
    from decktow.studies import spec

    monkeypatch.setattr(spec, "KEEP_SCENARIOS", 3)
    st = load_study(_big(tmp_path, 2, 3), workers=1)
    assert len(st.cases) == 6 and all(c._kept is None for c in st.cases)
    c = st.cases[4]
    assert c.scenario.name == c.name and c.scenario.wind.speed == pytest.approx(1.001)
    assert load_study(_big(tmp_path, 1, 3)).cases[0]._kept is not None


def test_parallel_check_gives_the_same_cases_and_problems(tmp_path, monkeypatch):
    from decktow.studies import spec

    monkeypatch.setattr(spec, "KEEP_SCENARIOS", 3)
    monkeypatch.setattr(spec, "_CHUNK", 2)
    sweep = _write(
        tmp_path,
        "mixed.toml",
        'name = "m"\nbase = "three-winch"\n[grid]\n"aircraft.mass" = ["13000 kg", "-1 kg", "14000 kg"]\n'
        '"wind.speed" = ["1 m/s", "2 m/s"]\n',
    )
    with pytest.raises(ScenarioError) as serial:
        load_study(sweep, workers=1)
    with pytest.raises(ScenarioError) as parallel:
        load_study(sweep, workers=2)
    assert serial.value.messages == parallel.value.messages and len(serial.value.messages) == 2


# --- messages ----------------------------------------------------------------------------


@pytest.mark.parametrize("grid", ["[grid]\n", "grid = {}\n"])
def test_empty_grid_says_it_is_empty(tmp_path, grid):
    sweep = _write(tmp_path, "e.toml", f'name = "e"\nbase = "three-winch"\n{grid}')
    with pytest.raises(ScenarioError) as info:
        load_study(sweep)
    assert "[grid] is empty" in " ".join(info.value.messages)


@pytest.mark.parametrize(
    "assignment, wanted",
    [
        ("ship.roll=5", "ship.roll = 5: the rule is a table"),
        ("wind=7", "wind = 7: the rule is a table"),
        ("path=5", "path = 5: the rule is a table or a list of tables"),
        ("path.control_points=5", "path.control_points = 5: the rule is a list"),
        ("path=[1, 2]", "path.0 = 1: the rule is a table"),
        ('initial_state="flying"', "initial_state = 'flying': the rule is one of 'static' or 'touching'"),
        ("limits.lift_off_allowed=3", "limits.lift_off_allowed = 3: the rule is true or false"),
        ('winches.front.control.kp="x"', "cannot read 'x' as a quantity (an unknown unit)"),
    ],
)
def test_typical_mistakes_are_told_without_pydantic_internals(assignment, wanted):
    from decktow.scenario.load import load_scenario

    with pytest.raises(ScenarioError) as info:
        load_scenario("three-winch", [assignment])
    text = "\n".join(info.value.messages)
    assert wanted in text, text
    for internal in ("instance of", "valid dictionary", "list[", "Path.", "Input should", "Error)", "[["):
        assert internal not in text, text


def test_study_file_mistakes_without_pydantic_internals(tmp_path):
    sweep = _write(tmp_path, "s.toml", 'name = "s"\nbase = "three-winch"\ncases = 5\n')
    with pytest.raises(ScenarioError) as info:
        load_study(sweep)
    text = " ".join(info.value.messages)
    assert "cases: the rule is a list" in text and "Input should" not in text


@pytest.mark.slow  # over 4 s: out of the quick loop (CI runs it)
def test_dask_submits_a_bounded_number_of_cases_at_a_time(tmp_path, monkeypatch):
    from dask.distributed import Client, LocalCluster

    import decktow.batch as batch

    monkeypatch.setattr(batch, "DASK_IN_FLIGHT", 2)
    grid = '\n[grid]\n"wind.speed" = ["1 m/s", "2 m/s", "3 m/s", "4 m/s", "5 m/s"]\n'
    st = load_study(_write(tmp_path, "g.toml", SHORT.split("[[cases]]")[0] + grid))
    submitted = []
    with LocalCluster(n_workers=1, processes=False, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            real = client.submit

            def counting(*a, **k):
                submitted.append(len([f for f in client.futures.values() if f.status == "pending"]))
                return real(*a, **k)

            monkeypatch.setattr(client, "submit", counting)
            outcome = run_study(st, tmp_path / "B", client=client)
    assert sorted(outcome["done"]) == sorted(c.name for c in st.cases) and not outcome["failed"]
    assert len(submitted) == 5 and 1 <= max(submitted) <= 2  # pending futures when one more is submitted


@pytest.mark.slow
def test_a_scheduler_that_cannot_be_reached_leaves_dask_as_it_was():
    # in a process of its own: the connection attempts start dask's event loop, which other tests share
    code = (
        "import dask\n"
        "from decktow.studies.run import StudyError, connect_scheduler\n"
        "before = dask.config.get('scheduler', None)\n"
        "for address in ('garbage', 'tcp://127.0.0.1:1'):\n"
        "    try:\n"
        "        connect_scheduler(address, 0.5)\n"
        "    except StudyError as exc:\n"
        "        assert 'cannot connect' in str(exc), exc\n"
        "    assert dask.config.get('scheduler', None) == before, dask.config.get('scheduler', None)\n"
        "print('unchanged', flush=True)\n"
        "import os; os._exit(0)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "unchanged" in done.stdout, done.stderr[-2000:]
