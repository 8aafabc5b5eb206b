"""--out: a manifest of decktow's files, stale files removed, foreign files refused, probed before
the run."""

from __future__ import annotations

import json
import signal
import subprocess
import sys

import pytest

from cli_helpers import flat, invoke
from decktow.io import MANIFEST_NAME, OutFolderError, atomic_write_text, open_out, recording

SHORT = ["--set", 'duration="3 s"', "--set", 'traction_start="1 s"']


def _write(folder, names):
    with recording(folder):
        for n in names:
            atomic_write_text(folder.path / n, n)


def _manifest(path):
    return json.loads((path / MANIFEST_NAME).read_text())["files"]


def test_a_new_run_removes_the_files_of_the_earlier_run_it_does_not_write(tmp_path):
    out = tmp_path / "out"
    _write(open_out(out), ["a.txt", "figures/fig12.png", "figures/fig13.png"])
    assert _manifest(out) == ["a.txt", "figures/fig12.png", "figures/fig13.png"]
    _write(open_out(out), ["a.txt", "b.txt"])
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*")) == [MANIFEST_NAME, "a.txt", "b.txt"]
    assert _manifest(out) == ["a.txt", "b.txt"]  # figures/ went with its files


def test_a_folder_with_files_decktow_did_not_write_is_refused_naming_them(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    for i in range(8):
        (out / f"mine_{i}.txt").write_text("keep")
    with pytest.raises(OutFolderError) as exc:
        open_out(out)
    (line,) = exc.value.messages
    assert "holds 8 file(s) decktow did not write (mine_0.txt, mine_1.txt" in line and "and 3 more" in line
    assert "--overwrite" in line
    _write(open_out(out, overwrite=True), ["a.txt"])
    _write(open_out(out, overwrite=True), ["b.txt"])
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [MANIFEST_NAME, "b.txt"] + [f"mine_{i}.txt" for i in range(8)]
    )


def test_a_file_outside_the_manifest_is_never_deleted(tmp_path):
    out = tmp_path / "out"
    _write(open_out(out), ["a.txt"])
    (tmp_path / "outside.txt").write_text("keep")
    (out / MANIFEST_NAME).write_text(json.dumps({"files": ["a.txt", "../outside.txt", "/etc/hostname"]}))
    _write(open_out(out), ["b.txt"])
    assert (tmp_path / "outside.txt").read_text() == "keep"
    assert not (out / "a.txt").exists()


def test_a_write_cut_short_leaves_every_file_in_the_manifest(tmp_path):
    out = tmp_path / "out"
    _write(open_out(out), ["a.txt"])
    with pytest.raises(KeyboardInterrupt), recording(open_out(out)) as folder:
        atomic_write_text(folder.path / "b.txt", "b")
        raise KeyboardInterrupt
    assert _manifest(out) == ["a.txt", "b.txt"]  # both known: the next run is not refused
    _write(open_out(out), ["c.txt"])
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST_NAME, "c.txt"]


def test_temporaries_of_a_killed_write_are_removed(tmp_path):
    out = tmp_path / "out"
    _write(open_out(out), ["a.txt"])
    (out / ".a.txt.0123abcd.tmp").write_text("half")  # a write of a.txt (in the manifest) killed
    open_out(out).release()
    assert not (out / ".a.txt.0123abcd.tmp").exists()


def test_a_first_write_killed_before_its_rename_leaves_a_folder_the_next_run_accepts(tmp_path):
    out = tmp_path / "out"
    _write(open_out(out), ["a.txt"])
    # kill -9 inside the first write of b.txt: claimed in the manifest, its temporary half written, no b.txt
    code = (
        "import os, signal, sys\n"
        "from decktow.io import atomic_path, open_out, recording\n"
        "with recording(open_out(sys.argv[1])) as folder:\n"
        "    with atomic_path(folder.path / 'sub' / 'b.txt') as tmp:\n"
        "        tmp.write_text('half')\n"
        "        os.kill(os.getpid(), signal.SIGKILL)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code, str(out)], check=False)
    assert proc.returncode == -signal.SIGKILL
    (left,) = (out / "sub").iterdir()
    assert left.name.startswith(".b.txt.") and left.name.endswith(".tmp") and not (out / "sub" / "b.txt").exists()
    assert "sub/b.txt" in _manifest(out)
    open_out(out).release()  # not refused: the temporary is of a name decktow claimed
    assert not left.exists()


def test_a_temporary_of_a_file_decktow_never_listed_is_foreign_and_kept(tmp_path):
    out = tmp_path / "out"
    _write(open_out(out), ["a.txt"])
    (out / ".mine.txt.0123abcd.tmp").write_text("mine")  # the name of a temporary, not of decktow's file
    (out / ".b.tmp").write_text("mine")
    with pytest.raises(OutFolderError, match=r"holds 2 file\(s\) decktow did not write"):
        open_out(out)
    open_out(out, overwrite=True).release()
    assert (out / ".mine.txt.0123abcd.tmp").read_text() == "mine" and (out / ".b.tmp").read_text() == "mine"


def test_an_unwritable_out_is_refused_before_the_run(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("x")
    # before: simulated first, then exit 1 when writing
    result = invoke(["run", "--out", "file/sub", *SHORT], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    assert "--out file/sub: cannot be written" in text and "nothing was simulated or written" in text
    assert "simulating" not in result.stdout


def test_out_under_a_read_only_file_system_is_refused(tmp_path, monkeypatch):
    result = invoke(["run", "--out", "/proc/decktow-out", *SHORT], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert "cannot be written" in flat(result.stderr)


@pytest.mark.slow  # over 4 s: out of the quick loop (CI runs it)
def test_cli_run_again_replaces_its_own_files_and_refuses_foreign_ones(tmp_path, monkeypatch):
    result = invoke(
        [
            "run",
            "rod-traction",
            "--out",
            "out",
            "--set",
            'duration="3 s"',
            "--set",
            'traction_start="1 s"',
            "--set",
            'steady_start="2 s"',
        ],
        tmp_path,
        monkeypatch,
    )
    assert result.exit_code == 0, result.output
    assert (tmp_path / "out/figures/fig8_towbar_force.png").is_file()
    result = invoke(["run", "three-winch", "--out", "out", *SHORT], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    figures = {p.name for p in (tmp_path / "out/figures").iterdir()}
    assert "fig12_front_rope_force.png" in figures and "fig8_towbar_force.png" not in figures  # one run only
    result = invoke(["run", "--out", "out", *SHORT, "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert not (tmp_path / "out/figures").exists()
    (tmp_path / "out/notes.txt").write_text("mine")
    result = invoke(["run", "--out", "out", *SHORT, "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert "holds 1 file(s) decktow did not write (notes.txt)" in flat(result.stderr)
    result = invoke(["run", "--out", "out", *SHORT, "--no-figures", "--overwrite"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "out/notes.txt").read_text() == "mine"


@pytest.mark.slow  # over 4 s: out of the quick loop (CI runs it)
def test_cli_study_refuses_foreign_files_and_a_resume_keeps_its_cases(tmp_path, monkeypatch):
    (tmp_path / "s.toml").write_text(
        'name = "s"\nbase = "three-winch"\nset = { duration = "2 s", traction_start = "1 s" }\n'
        '[[cases]]\nname = "a"\n[[cases]]\nname = "b"\nset = { "wind.speed" = "3 m/s" }\n'
    )
    (tmp_path / "out").mkdir()
    (tmp_path / "out/mine.csv").write_text("x")
    args = ["study", "s.toml", "--out", "out", "--workers", "1", "--quiet"]
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert "mine.csv" in flat(result.stderr)
    (tmp_path / "out/mine.csv").unlink()
    assert invoke(args, tmp_path, monkeypatch).exit_code == 0
    (tmp_path / "out/results/b.json").unlink()  # as if b had not finished
    result = invoke([*args, "--resume"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    files = _manifest(tmp_path / "out")
    assert {"results/a.nc", "results/a.json", "results/b.nc", "results/b.json", "study.json", "cases.csv"} <= set(files)
    assert (tmp_path / "out/results/a.json").is_file()


def test_cli_validate_refuses_foreign_files_before_running(tmp_path, monkeypatch):
    pytest.importorskip("mujoco")
    (tmp_path / "out").mkdir()
    (tmp_path / "out/mine.txt").write_text("x")
    result = invoke(["validate", "mujoco", "three-winch", "--out", "out", "--duration", "12"], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    assert "mine.txt" in flat(result.stderr)


def test_a_refusal_after_opening_a_new_folder_leaves_no_trace(tmp_path):
    out = tmp_path / "new"
    with pytest.raises(ValueError), recording(open_out(out)) as folder:
        (folder.path / "results").mkdir()
        raise ValueError("refused")
    assert not out.exists()
    out.mkdir()  # a folder that was there stays
    with pytest.raises(ValueError), recording(open_out(out)):
        raise ValueError("refused")
    assert out.is_dir()
