"""On a dask cluster every job runs only on a worker whose decktow code is the client's: a worker with
another fingerprint (another install) runs nothing, and the study stops saying so, with nothing of its
stored. An in-process cluster whose worker-side fingerprint is monkeypatched plays the other install."""

from __future__ import annotations

import operator

import pytest

import decktow.batch as batch
from decktow.operability import OperabilityError, load_operability, run_operability
from decktow.studies import StudyFailed, load_study, run_study
from decktow.studies.store import finished_cases
from tiny_inputs import SHORT_STUDY, TINY_OPERABILITY

OTHER = "0123456789abcdef"

SHORT, OPERABILITY = SHORT_STUDY, TINY_OPERABILITY


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, processes=False, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as c:
            yield c


def test_the_engine_runs_jobs_on_workers_with_this_code_only(client, monkeypatch):
    got = []
    batch.engine(client=client).run([(operator.add, (1, 2))], got.append)
    assert got == [3]
    monkeypatch.setattr(batch, "worker_fingerprint", lambda: OTHER)
    ran = []
    with pytest.raises(batch.ForeignCode) as info:
        batch.engine(client=client).run([(ran.append, (1,))], got.append)
    assert ran == [] and got == [3]  # the job did not run, its result was not handed on
    msg = str(info.value)
    assert f"fingerprint {OTHER}, this is {batch.code_fingerprint()}" in msg and "install this decktow" in msg
    assert info.value.worker.startswith(("tcp://", "inproc://"))


def test_a_study_on_a_worker_with_other_code_stops_and_stores_nothing(client, monkeypatch, tmp_path):
    sweep = tmp_path / "short.toml"
    sweep.write_text(SHORT, encoding="utf-8")
    monkeypatch.setattr(batch, "worker_fingerprint", lambda: OTHER)
    out = tmp_path / "S"
    with pytest.raises(StudyFailed) as info:
        run_study(load_study(sweep), out, client=client, figures=False)
    msg = " ".join(str(info.value).split())
    assert "runs other decktow code" in msg and "--resume runs the rest" in msg
    assert finished_cases(out, timeseries=False) == set() and not list((out / "results").glob("*"))


def test_an_operability_study_on_a_worker_with_other_code_stops_and_stores_nothing(client, monkeypatch, tmp_path):
    path = tmp_path / "op.toml"
    path.write_text(OPERABILITY, encoding="utf-8")
    monkeypatch.setattr(batch, "worker_fingerprint", lambda: OTHER)
    out = tmp_path / "O"
    with pytest.raises(OperabilityError, match="runs other decktow code") as info:
        run_operability(load_operability(path), out, client=client, figures=False)
    assert "--resume runs the rest" in str(info.value)
    assert not list((out / "realisations").rglob("*.json"))


def test_the_worker_computes_its_fingerprint_once(monkeypatch):
    calls = []
    monkeypatch.setattr(batch, "_FINGERPRINT", [])
    monkeypatch.setattr(batch, "code_fingerprint", lambda: calls.append(1) or OTHER)
    assert [batch.worker_fingerprint() for _ in range(3)] == [OTHER] * 3 and calls == [1]
