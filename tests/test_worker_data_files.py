"""A worker that reads other bytes for a scenario's data files (ship.rao) than the process running the
study (another copy on a cluster's machine, a file edited while the study runs) runs none of its job:
the study stops at once naming the worker and the file, and keeps what was finished; --resume is not
needed to notice it."""

from __future__ import annotations

import pickle
import shutil

import pytest

from decktow.operability import OperabilityError, load_operability, run_operability
from decktow.provenance import OtherDataFiles, check_data_files, data_digests
from decktow.scenario.load import load_scenario
from decktow.sea.rao import packaged
from decktow.studies import load_study, run_study
from decktow.studies.run import StudyFailed
from tiny_inputs import RAO_FILE_BASE, TWO_CASES_OF_BASE

OPERABILITY = """
name = "rao-file"
base = "base.toml"
set = { traction_start = "4 s", "sea.ramp" = "4 s", duration = "5 s", steady_start = "4.5 s" }
realisations = 1
seed = 1
acceptance = 0.05

[conditions]
"sea.hs" = ["3 m"]
"""


@pytest.fixture
def folder(tmp_path):
    shutil.copyfile(packaged("supply"), tmp_path / "ship.nc")
    (tmp_path / "base.toml").write_text(RAO_FILE_BASE, encoding="utf-8")
    return tmp_path


def _elsewhere(digests: dict) -> dict:
    """The digests as another machine's copy of the files would give them."""
    return {key: [[path, "f" * 64] for path, _ in files] for key, files in digests.items()}


def test_the_same_bytes_pass_and_other_bytes_are_named(folder):
    sc = load_scenario(folder / "base.toml")
    mine = data_digests(sc)
    assert list(mine) == ["ship.rao"] and mine["ship.rao"][0][0].endswith("ship.nc")
    check_data_files(sc, mine, "tcp://10.0.0.7:4000")  # the same: nothing raised
    with pytest.raises(OtherDataFiles) as err:
        check_data_files(sc, _elsewhere(mine), "tcp://10.0.0.7:4000")
    text = str(err.value)
    assert "worker tcp://10.0.0.7:4000" in text and "ship.rao" in text and "ship.nc" in text
    assert f"sha256 {mine['ship.rao'][0][1][:12]} on the worker" in text and "sha256 ffffffffffff where" in text
    assert str(pickle.loads(pickle.dumps(err.value))) == text  # sent back from a worker process
    sent = {key: [tuple(pair) for pair in files] for key, files in mine.items()}  # another container, same bytes
    check_data_files(sc, sent, "tcp://10.0.0.7:4000")
    (folder / "ship.nc").unlink()
    with pytest.raises(OtherDataFiles, match="missing on the worker"):
        check_data_files(sc, mine, "local process 1")


def test_an_operability_worker_without_the_file_says_so_before_reading_it(folder):
    from decktow.operability.runner import _tasks, run_batch

    (folder / "op.toml").write_text(OPERABILITY, encoding="utf-8")
    study = load_operability(folder / "op.toml")
    (cond,) = study.conditions
    (task,) = _tasks(study, folder / "out", [(cond, [0])], 1, None, 0)
    (folder / "ship.nc").unlink()  # the worker's machine has no copy
    with pytest.raises(OtherDataFiles, match=r"ship\.rao .*ship\.nc: missing on the worker"):
        run_batch(task)
    assert not list((folder / "out").rglob("*.json"))  # nothing ran


def test_a_study_stops_when_a_worker_reads_other_bytes(folder, monkeypatch):
    import decktow.studies.run as R

    # the process running the study sends digests the worker's files do not have
    monkeypatch.setattr(R, "data_digests", lambda sc: _elsewhere(data_digests(sc)))
    (folder / "two.toml").write_text(TWO_CASES_OF_BASE, encoding="utf-8")
    out = folder / "out"
    with pytest.raises(StudyFailed) as err:
        run_study(load_study(folder / "two.toml"), out, workers=1, figures=False, timeseries=False)
    text = " ".join(str(err.value).split())
    assert "reads other data files than the process running the study" in text and "ship.nc" in text
    assert "--resume runs the rest" in text
    assert not list(out.glob("results/*.json"))  # no case ran


def test_an_operability_study_stops_when_a_worker_reads_other_bytes(folder, monkeypatch):
    import decktow.operability.runner as R

    monkeypatch.setattr(R, "data_digests", lambda sc: _elsewhere(data_digests(sc)))
    (folder / "op.toml").write_text(OPERABILITY, encoding="utf-8")
    out = folder / "out"
    with pytest.raises(OperabilityError) as err:
        run_operability(load_operability(folder / "op.toml"), out, workers=1, figures=False)
    text = " ".join(str(err.value).split())
    assert "reads other data files than the process running the study" in text and "ship.rao" in text
    assert not list((out / "realisations").rglob("*.json"))  # the batch ran nothing
