"""The folder rule of every command and API function that writes a folder: decktow replaces or deletes
only what its own manifest lists, for the same kind of output; another command's results and foreign
files are refused (kept even with --overwrite); nothing outside the folder is touched; one process at
a time; a write cut short never leaves a summary or a manifest claiming success."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
import time

import pytest

from cli_helpers import flat, invoke
from decktow.io import MANIFEST_NAME, OutFolderError, atomic_write_text, open_out, recording, writing
from tiny_inputs import TINY_OPERABILITY

SHORT = ["--set", 'duration="3 s"', "--set", 'traction_start="1 s"']
STUDY = (
    'name = "s"\nbase = "three-winch"\nset = { duration = "2 s", traction_start = "1 s" }\n'
    '[[cases]]\nname = "a"\n[[cases]]\nname = "b"\nset = { "wind.speed" = "3 m/s" }\n'
)
OPERABILITY = TINY_OPERABILITY


def _tree(folder):
    """Every file below ``folder`` with its content (links as 'link -> target')."""
    out = {}
    for root, dirs, names in os.walk(folder):
        for n in names + [d for d in dirs if os.path.islink(os.path.join(root, d))]:
            p = os.path.join(root, n)
            rel = os.path.relpath(p, folder)
            out[rel] = f"link -> {os.readlink(p)}" if os.path.islink(p) else open(p, "rb").read()
    return out


def _manifest(folder):
    return json.loads((folder / MANIFEST_NAME).read_text())


def _write(folder, names):
    with recording(folder):
        for n in names:
            atomic_write_text(folder.path / n, n)


# --- operability: foreign files, temporaries of others, a report.md of the user's


def test_operability_refuses_a_folder_of_foreign_files_and_deletes_none(tmp_path, monkeypatch):
    (tmp_path / "tiny.toml").write_text(OPERABILITY)
    x = tmp_path / "X"
    (x / "sub").mkdir(parents=True)
    (x / ".a.tmp").write_text("k")
    (x / "sub/.b.tmp").write_text("k")
    (x / "report.md").write_text("mine")
    before = _tree(x)
    result = invoke(["operability", "tiny.toml", "--out", "X", "--workers", "1", "-q"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    assert "holds 3 file(s) decktow did not write" in text and "report.md" in text
    assert _tree(x) == before
    # --overwrite: still no file of the user's is replaced (report.md is a name decktow writes)
    result = invoke(
        ["operability", "tiny.toml", "--out", "X", "--workers", "1", "-q", "--overwrite"], tmp_path, monkeypatch
    )
    assert result.exit_code == 2, result.output
    assert "report.md exists and decktow did not write it" in flat(result.stderr)
    assert _tree(x) == before


@pytest.mark.slow  # runs one realisation (a few seconds)
def test_operability_with_overwrite_writes_beside_foreign_files_and_keeps_them(tmp_path, monkeypatch):
    (tmp_path / "tiny.toml").write_text(OPERABILITY)
    x = tmp_path / "X"
    (x / "sub").mkdir(parents=True)
    (x / ".a.tmp").write_text("k")
    (x / "sub/.b.tmp").write_text("k")
    before = _tree(x)
    args = ["operability", "tiny.toml", "--out", "X", "--workers", "1", "-q", "--no-figures"]
    result = invoke([*args, "--overwrite"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    after = _tree(x)
    assert {k: after[k] for k in before} == before
    manifest = _manifest(x)
    assert manifest["command"] == "operability" and manifest["complete"] is True
    assert "report.md" in manifest["files"] and not set(before) & set(manifest["files"])
    # the same study again into its own folder: its files replaced, the foreign ones still kept
    result = invoke([*args, "--overwrite"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output  # realisations there: --resume, as before
    result = invoke([*args, "--overwrite", "--resume"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert {k: _tree(x)[k] for k in before} == before


# --- another command's results


@pytest.mark.slow  # a study of two cases and a run
def test_a_run_into_a_study_folder_is_refused_and_overwrite_keeps_the_study(tmp_path, monkeypatch):
    (tmp_path / "s.toml").write_text(STUDY)
    result = invoke(["study", "s.toml", "--out", "S", "--workers", "1", "-q", "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    s = tmp_path / "S"
    study = _tree(s)
    assert {"study.json", "cases.csv", "results/a.nc", "results/b.json"} <= set(study)
    result = invoke(["run", "--out", "S", *SHORT, "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    assert "holds the results of `decktow study`" in text and "--overwrite" in text
    assert _tree(s) == study
    result = invoke(["run", "--out", "S", *SHORT, "--no-figures", "--overwrite"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    after = _tree(s)
    assert {k: after[k] for k in study if k != MANIFEST_NAME} == {k: v for k, v in study.items() if k != MANIFEST_NAME}
    assert _manifest(s)["command"] == "run" and "results.nc" in after
    # and the study is resumed there only with --overwrite: the folder is now the run's, the study's kept beside
    result = invoke(["study", "s.toml", "--out", "S", "--workers", "1", "-q", "--resume"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert "holds the results of `decktow run`" in flat(result.stderr)
    args = ["study", "s.toml", "--out", "S", "--workers", "1", "-q", "--resume", "--overwrite", "--no-figures"]
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert {"results.nc", "summary.json", "study.json", "results/a.nc"} <= set(_tree(s))


def test_the_kind_of_a_folder_comes_from_its_manifest(tmp_path):
    out = tmp_path / "out"
    folder = open_out(out, command="study")
    _write(folder, ["study.json", "cases.csv"])
    with pytest.raises(OutFolderError, match=r"holds the results of `decktow study` \(2 file\(s\)"):
        open_out(out, command="run")
    with pytest.raises(OutFolderError, match="operability"):
        open_out(out, command="operability")
    again = open_out(out, command="study")  # the same kind: its files may be replaced
    assert again.old == {"study.json", "cases.csv"}
    again.release()
    other = open_out(out, command="run", overwrite=True)  # replaces and deletes none of the study's
    assert other.old == set()
    _write(other, ["results.nc"])
    assert sorted(p.name for p in out.iterdir()) == sorted([MANIFEST_NAME, "cases.csv", "results.nc", "study.json"])
    with pytest.raises(OutFolderError, match="cases.csv exists and decktow did not write it"):
        open_out(out, command="run", overwrite=True, expect=["cases.csv"])


def test_another_commands_results_kept_with_overwrite_stay_known_as_decktows(tmp_path):
    """A run written with --overwrite beside a study: the manifest still knows the study's files as the
    study's (not as files decktow did not write), so the study can be finished there with --overwrite,
    its own files replaced and the run's kept; without --overwrite each is refused as the other's results."""
    out = tmp_path / "out"
    _write(open_out(out, command="study"), ["study.json", "cases.csv"])
    _write(open_out(out, command="run", overwrite=True), ["results.nc"])
    assert _manifest(out)["others"] == {"study": ["cases.csv", "study.json"]}
    with pytest.raises(OutFolderError) as refused:
        open_out(out, command="study")
    assert "holds the results of `decktow run` (1 file(s): results.nc)" in str(refused.value)
    assert "did not write" not in str(refused.value)
    study = open_out(out, command="study", overwrite=True, expect=["study.json", "cases.csv"])
    assert study.old == {"study.json", "cases.csv"}
    _write(study, ["study.json"])  # cases.csv not written again: deleted as the study's own earlier file
    assert sorted(p.name for p in out.iterdir()) == sorted([MANIFEST_NAME, "results.nc", "study.json"])
    manifest = _manifest(out)
    assert manifest["command"] == "study" and manifest["files"] == ["study.json"]
    assert manifest["others"] == {"run": ["results.nc"]}
    with pytest.raises(OutFolderError, match=r"holds the results of `decktow study` \(1 file"):
        open_out(out, command="run")
    assert open_out(out, command="run", overwrite=True).old == {"results.nc"}


# --- links and forged manifests: nothing outside --out


def test_a_link_leading_out_of_the_folder_is_refused_even_with_overwrite(tmp_path, monkeypatch):
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    (outside / "fig12_front_rope_force.png").write_text("precious")
    out = tmp_path / "out"
    out.mkdir()
    os.symlink(outside, out / "figures")
    (out / MANIFEST_NAME).write_text(
        json.dumps({"written_by": "decktow", "command": "run", "files": ["figures/fig12_front_rope_force.png"]})
    )
    result = invoke(["run", "--out", "out", *SHORT, "--no-figures", "--overwrite"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert "link(s) leading out of the folder (figures)" in flat(result.stderr)
    assert (outside / "fig12_front_rope_force.png").read_text() == "precious"


def test_a_manifest_entry_behind_a_link_is_never_deleted(tmp_path):
    out = tmp_path / "out"
    (out / "real").mkdir(parents=True)
    (out / "real/f.png").write_text("mine")
    os.symlink(out / "real", out / "alias")  # a link that stays inside: allowed, never followed
    (out / MANIFEST_NAME).write_text(json.dumps({"command": "run", "files": ["alias/f.png", "real/../real/f.png"]}))
    folder = open_out(out, overwrite=True)
    assert folder.old == set()  # neither entry is decktow's: one is behind a link, one is not plain
    _write(folder, ["a.txt"])
    assert (out / "real/f.png").read_text() == "mine" and (out / "alias").is_symlink()


def test_writing_through_a_link_made_after_opening_is_refused(tmp_path):
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    out = tmp_path / "out"
    with pytest.raises(OutFolderError, match="leads out of the folder through a link"), writing(out, command="run"):
        os.symlink(outside, out / "figures")
        atomic_write_text(out / "figures/x.png", "x")
    assert list(outside.iterdir()) == []


# --- one process at a time


def test_a_second_process_is_refused_while_the_first_writes(tmp_path, monkeypatch):
    out = tmp_path / "out"
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from decktow.io import open_out; f = open_out(sys.argv[1]); "
            "print('locked', flush=True); time.sleep(60)",
            str(out),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout.readline().strip() == "locked"
        with pytest.raises(OutFolderError, match="another decktow command is writing into this folder now"):
            open_out(out)
        result = invoke(["run", "--out", "out", *SHORT, "--no-figures"], tmp_path, monkeypatch)
        assert result.exit_code == 2, result.output
        assert "another decktow command is writing" in flat(result.stderr)
        assert "simulating" not in result.stdout
    finally:
        holder.kill()
        holder.wait()
    deadline = time.monotonic() + 10
    while True:  # the lock ends with its process
        try:
            open_out(out).release()
            break
        except OutFolderError:
            assert time.monotonic() < deadline
            time.sleep(0.05)


def test_the_lock_ends_with_the_recording_and_forked_children_do_not_hold_it(tmp_path):
    out = tmp_path / "out"
    folder = open_out(out)
    ready, started = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: its copy of the lock was closed at fork, before os.fork returned here
        os.write(started, b"x")
        time.sleep(3)
        os._exit(0)
    assert os.read(ready, 1) == b"x"  # the child runs (its fork hooks ran); it lives on for 3 s
    os.close(ready)
    os.close(started)
    try:
        _write(folder, ["a.txt"])  # the recording releases the lock at its end
        open_out(out).release()  # while the child still lives
    finally:
        os.kill(pid, 9)
        os.waitpid(pid, 0)


# --- a write cut short


def test_a_run_that_cannot_write_all_its_files_leaves_no_summary(tmp_path, monkeypatch):
    result = invoke(["run", "--out", "out", *SHORT, "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert json.loads((tmp_path / "out/summary.json").read_text())["verdict"]

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("decktow.result.write_netcdf", full)
    result = invoke(["run", "--out", "out", *SHORT, "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 1, result.output
    assert "cannot write into out: No space left on device" in flat(result.stderr)
    assert "Traceback" not in result.output
    assert not (tmp_path / "out/summary.json").exists()  # the earlier run's summary went first
    manifest = _manifest(tmp_path / "out")
    assert manifest["complete"] is False
    assert all((tmp_path / "out" / f).is_file() for f in manifest["files"])
    assert not [p for p in (tmp_path / "out").rglob("*.tmp")]


def _tmpfs(path, size: str) -> bool:
    path.mkdir()
    if sys.platform != "linux" or os.geteuid() != 0:
        return False
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    return done.returncode == 0


@pytest.fixture
def small_disk(tmp_path):
    disk = tmp_path / "disk"
    if not _tmpfs(disk, "400k"):
        pytest.skip("no small tmpfs here (needs Linux and root): the patched-writer tests cover this")
    yield disk
    subprocess.run(["umount", "-l", str(disk)], check=False)


@pytest.mark.slow  # a run and a study onto a full disk
def test_a_full_disk_gives_one_line_exit_1_and_no_temporaries(small_disk, monkeypatch):
    result = invoke(["run", "--out", "r", *SHORT], small_disk, monkeypatch)
    assert result.exit_code == 1, result.output
    assert "No space left on device" in flat(result.stderr) and "Traceback" not in result.output
    assert not (small_disk / "r/summary.json").exists()
    assert _manifest(small_disk / "r")["complete"] is False
    assert not [p for p in small_disk.rglob("*.tmp")]
    subprocess.run(["rm", "-rf", str(small_disk / "r")], check=True)
    (small_disk / "s.toml").write_text(
        'name = "s"\nbase = "three-winch"\nset = { duration = "3 s", traction_start = "1 s" }\n[grid]\n'
        '"wind.speed" = ["1 m/s", "2 m/s", "3 m/s", "4 m/s", "5 m/s", "6 m/s"]\n'
    )
    result = invoke(["study", "s.toml", "--out", "st", "--workers", "2", "-q"], small_disk, monkeypatch)
    assert result.exit_code == 1, result.output
    text = flat(result.stderr)
    assert "No space left on device" in text and "--resume runs the rest" in text
    assert "Traceback" not in result.output and "BrokenProcessPool" not in result.output
    assert not [p for p in small_disk.rglob("*.tmp")]
    results = small_disk / "st/results"
    assert {p.stem for p in results.glob("*.nc")} == {p.stem for p in results.glob("*.json")}  # no .nc alone


def test_a_study_case_that_cannot_be_written_stops_the_study_with_one_line(tmp_path, monkeypatch):
    (tmp_path / "s.toml").write_text(STUDY)

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr("decktow.studies.run.write_netcdf", full)
    result = invoke(["study", "s.toml", "--out", "S", "--workers", "1", "-q"], tmp_path, monkeypatch)
    assert result.exit_code == 1, result.output
    text = flat(result.stderr)
    assert "cannot write the results of case a: No space left on device" in text
    assert "Traceback" not in result.output
    assert not list((tmp_path / "S/results").iterdir())
    assert _manifest(tmp_path / "S")["complete"] is False


# --- the Python API follows the same rule


def test_result_to_files_follows_the_folder_rule(tmp_path):
    from decktow import load_scenario, simulate

    result = simulate(load_scenario("three-winch", ['duration="1 s"', 'traction_start="0.5 s"']))
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    with pytest.raises(OutFolderError, match=r"notes.txt"):
        result.to_files(mine, figures=False)
    assert sorted(p.name for p in mine.iterdir()) == ["notes.txt"]
    (mine / "summary.json").write_text("mine")
    with pytest.raises(OutFolderError, match="summary.json exists and decktow did not write it"):
        result.to_files(mine, figures=False, overwrite=True)
    assert (mine / "summary.json").read_text() == "mine"
    out = tmp_path / "out"
    result.to_files(out, figures=False)
    assert _manifest(out)["files"] == ["results.nc", "scenario.toml", "summary.json"]
    again = open_out(out)  # a later decktow run takes the folder as decktow's
    assert again.old == {"results.nc", "scenario.toml", "summary.json"}
    again.release()


def test_run_study_and_run_operability_refuse_foreign_files_from_python(tmp_path):
    from decktow.operability import load_operability, run_operability
    from decktow.studies import load_study, run_study

    (tmp_path / "s.toml").write_text(STUDY)
    (tmp_path / "tiny.toml").write_text(OPERABILITY)
    with pytest.raises(OutFolderError, match="s.toml"):
        run_study(load_study(str(tmp_path / "s.toml")), tmp_path, workers=1)
    with pytest.raises(OutFolderError, match="tiny.toml"):
        run_operability(load_operability(tmp_path / "tiny.toml"), tmp_path, workers=1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml", "tiny.toml"]


@pytest.mark.slow
def test_report_never_replaces_a_report_decktow_did_not_write(tmp_path, monkeypatch):
    result = invoke(["run", "--out", "out", *SHORT, "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    (tmp_path / "out/report.html").write_text("mine")
    result = invoke(["report", "out", "-q"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert "report.html exists and decktow did not write it" in flat(result.stderr)
    assert (tmp_path / "out/report.html").read_text() == "mine"
    (tmp_path / "out/report.html").unlink()
    result = invoke(["report", "out", "-q"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    manifest = _manifest(tmp_path / "out")
    assert manifest["command"] == "run" and "report.html" in manifest["files"]
    result = invoke(["report", "out", "-q"], tmp_path, monkeypatch)  # its own report: replaced
    assert result.exit_code == 0, result.output


def test_the_file_writers_of_the_api_replace_no_file_unless_told(tmp_path):
    import numpy as np

    from decktow.sea import rao as R
    from decktow.sea.measured import write_measured_csv

    t = np.linspace(0.0, 1.0, 11)
    mine = tmp_path / "record.csv"
    mine.write_text("mine")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        write_measured_csv(mine, t, np.zeros((t.size, 6)))
    assert mine.read_text() == "mine"
    write_measured_csv(mine, t, np.zeros((t.size, 6)), overwrite=True)
    assert mine.read_text().startswith("time_s,")
    rao = R.load_rao(R.packaged("s175"))
    for path, write in (
        (tmp_path / "r.nc", lambda p, **kw: rao.to_netcdf(p, **kw)),
        (tmp_path / "r.csv", lambda p, **kw: R.write_rao_csv(rao, p, **kw)),
    ):
        path.write_text("mine")
        with pytest.raises(FileExistsError):
            write(path)
        assert path.read_text() == "mine"
        write(path, overwrite=True)
        assert path.stat().st_size > 100


@pytest.mark.slow
def test_ctrl_c_while_forked_workers_render_figures_leaves_no_file_outside_the_manifest(tmp_path, monkeypatch):
    """A SIGINT to decktow alone (``kill -INT``) while its forked renderers draw: they are stopped with it, so
    no figure appears after the manifest was written (a later run would refuse it as a file decktow did not
    write)."""
    import contextlib
    import signal

    from conftest_data import make_dataset
    from decktow.plots import figures, render

    real = figures.save_figure

    def slow(fig, path, *args, **kwargs):
        if os.getpid() != parent:  # a forked renderer interrupts its parent (once), then draws on
            with contextlib.suppress(FileExistsError):
                os.close(os.open(tmp_path / "interrupted", os.O_CREAT | os.O_EXCL))
                os.kill(parent, signal.SIGINT)
            time.sleep(1.0)
        return real(fig, path, *args, **kwargs)

    parent = os.getpid()
    monkeypatch.setattr(figures, "save_figure", slow)
    folder = open_out(tmp_path / "out")
    with pytest.raises(KeyboardInterrupt), recording(folder):
        atomic_write_text(folder.path / "results.nc", "written before the figures")
        render.paper_figures(make_dataset(n=50), folder.path / "figures", workers=2)
        time.sleep(5)  # not reached before the interrupt
    time.sleep(2.5)  # a renderer left running would have written its figures by now
    files = {f for f in _tree(folder.path) if f != MANIFEST_NAME}
    assert files <= set(_manifest(folder.path)["files"])
    assert not any(f.endswith(".tmp") for f in files)


def test_a_foreign_file_named_like_a_figure_is_refused_before_the_run(tmp_path, monkeypatch):
    """With --overwrite a user's figures/fig12_front_rope_force.png is refused by name before anything is
    simulated (not after the run, with results.nc already written), and from Result.to_files alike."""
    out = tmp_path / "out"
    (out / "figures").mkdir(parents=True)
    (out / "figures" / "fig12_front_rope_force.png").write_text("mine")
    before = _tree(out)
    result = invoke(["run", "--out", "out", *SHORT, "--overwrite", "-q"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    assert "nothing was simulated" in text and "figures/fig12_front_rope_force.png exists" in text
    assert _tree(out) == before
    result = invoke(["run", "--out", "out", *SHORT, "--overwrite", "-q", "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output  # without figures that name is not written: the file stays
    assert _tree(out)["figures/fig12_front_rope_force.png"] == b"mine"


@pytest.mark.parametrize(
    "command, name",
    [
        ("operability", "figures/gumbel_max_rope_tension_N.front.png"),
        ("operability", "extremes.parquet"),
        ("study", "figures/rope_tension.png"),
        ("study", "paper_comparison.csv"),
    ],
)
def test_a_foreign_file_a_study_writes_last_is_refused_before_it_runs(tmp_path, monkeypatch, command, name):
    """Files a study or an operability study writes after its cases (figures named by their extremes,
    extremes.parquet, paper_comparison.csv): a foreign one is refused by name before any case runs, even
    with --overwrite; the folder is left as it was."""
    (tmp_path / "s.toml").write_text(OPERABILITY if command == "operability" else STUDY)
    target = tmp_path / "out" / name
    target.parent.mkdir(parents=True)
    target.write_text("mine")
    before = _tree(tmp_path / "out")
    result = invoke([command, "s.toml", "--out", "out", "--workers", "1", "-q", "--overwrite"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert f"{name} exists and decktow did not write it" in flat(result.stderr)
    assert "nothing was simulated" in flat(result.stderr)
    assert _tree(tmp_path / "out") == before


@pytest.mark.parametrize("command, name", [("study", "study.json"), ("operability", "operability.json")])
def test_resume_of_a_folder_with_a_damaged_identity_file_names_it(tmp_path, monkeypatch, command, name):
    """--resume into a folder whose study.json / operability.json was damaged: exit 2 and one line naming
    the file, no JSONDecodeError traceback; nothing is run or changed."""
    (tmp_path / "s.toml").write_text(OPERABILITY if command == "operability" else STUDY)
    args = [command, "s.toml", "--out", "out", "--workers", "1", "-q", "--no-figures"]
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    (tmp_path / "out" / name).write_text("{damaged")
    before = _tree(tmp_path / "out")
    result = invoke([*args, "--resume"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    assert f"{name}: cannot be read" in text and "Traceback" not in result.output
    assert _tree(tmp_path / "out") == before


def test_an_out_that_is_a_dangling_link_is_refused_as_such(tmp_path):
    """--out a link to a folder that does not exist: refused saying so (not "not a folder"), nothing created
    at the link's target."""
    (tmp_path / "out").symlink_to(tmp_path / "gone")
    with pytest.raises(OutFolderError, match="a symbolic link to .*gone, which does not exist"):
        open_out(tmp_path / "out")
    assert not (tmp_path / "gone").exists()


def test_a_foreign_case_result_is_named_by_the_folder_rule_not_taken_for_a_finished_case(tmp_path, monkeypatch):
    """--overwrite into a folder with the user's results/a.json: refused naming that file (decktow did not
    write it), not told to --resume a study that is not there; the file is kept."""
    (tmp_path / "s.toml").write_text(STUDY)
    (tmp_path / "out" / "results").mkdir(parents=True)
    (tmp_path / "out" / "results" / "a.json").write_text("mine")
    before = _tree(tmp_path / "out")
    args = ["study", "s.toml", "--out", "out", "--workers", "1", "-q", "--overwrite", "--no-figures"]
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    assert "results/a.json exists and decktow did not write it" in text and "--resume" not in text
    assert _tree(tmp_path / "out") == before


def test_a_foreign_batch_file_is_named_by_the_folder_rule_not_taken_for_realisations(tmp_path, monkeypatch):
    """--overwrite into a folder with the user's file where a batch file goes: refused naming that file,
    not told to --resume a study that is not there; nothing is written, the file is kept."""
    from decktow.operability import load_operability
    from decktow.operability.runner import condition_folder

    (tmp_path / "tiny.toml").write_text(OPERABILITY)
    st = load_operability(tmp_path / "tiny.toml")
    batch = condition_folder(tmp_path / "out", st.conditions[0].key) / "000000.json"
    batch.parent.mkdir(parents=True)
    batch.write_text("mine")
    before = _tree(tmp_path / "out")
    args = ["operability", "tiny.toml", "--out", "out", "--workers", "1", "-q", "--overwrite", "--no-figures"]
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    rel = batch.relative_to(tmp_path / "out").as_posix()
    assert f"{rel} exists and decktow did not write it" in text and "--resume" not in text
    assert _tree(tmp_path / "out") == before


def test_a_foreign_file_among_the_batch_files_is_neither_read_nor_counted(tmp_path, monkeypatch):
    """A JSON file of the user's in a condition's folder, shaped like a batch file: with --overwrite the
    study runs beside it (no "--resume" refusal), its record is not taken for a realisation, it is kept."""
    from decktow.operability import load_operability
    from decktow.operability.runner import condition_folder, read_records

    (tmp_path / "tiny.toml").write_text(OPERABILITY)
    st = load_operability(tmp_path / "tiny.toml")
    key = st.conditions[0].key
    mine = condition_folder(tmp_path / "out", key) / "mine.json"
    mine.parent.mkdir(parents=True)
    fake = {"index": 0, "seed": 7, "status": "ok", "judged": True, "violated": {"any": True}, "metrics": {}}
    mine.write_text(json.dumps({"format": 1, "condition": st.conditions[0].name, "key": key, "records": [fake]}))
    before = _tree(tmp_path / "out")
    args = ["operability", "tiny.toml", "--out", "out", "--workers", "1", "-q", "--overwrite", "--no-figures"]
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert (
        _tree(tmp_path / "out")[mine.relative_to(tmp_path / "out").as_posix()]
        == before[mine.relative_to(tmp_path / "out").as_posix()]
    )
    assert "realisations/" + mine.parent.name + "/mine.json" not in _manifest(tmp_path / "out")["files"]
    listed = set(_manifest(tmp_path / "out")["files"])
    records = read_records(tmp_path / "out", key, listed)
    assert list(records) == [0] and records[0]["seed"] != 7  # the realisation decktow ran, not the user's
    seeds = json.loads(next(f for f in mine.parent.glob("0*.json")).read_text())["records"]
    assert [r["seed"] for r in seeds] == [records[0]["seed"]]


def test_the_folder_lock_ends_with_the_command_however_it_ends(tmp_path, monkeypatch):
    """A command that fails between opening --out and writing into it still unlocks the folder when
    it ends (the command's context closes it), so the same process can write there again."""
    from decktow.cli import run_cmd

    def boom(*args, **kwargs):
        raise RuntimeError("the simulation failed")

    monkeypatch.setattr(run_cmd, "_simulate", boom)
    with pytest.raises(RuntimeError, match="the simulation failed"):
        invoke(["run", "--out", "out", *SHORT, "--no-figures"], tmp_path, monkeypatch)
    folder = open_out(tmp_path / "out", command="run")  # not "another decktow command is writing"
    folder.release()
