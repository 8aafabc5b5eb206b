"""Run an operability study: realisations in batches on local processes or a dask cluster, resumable.

A task is a batch of realisations of one condition. The worker validates the condition's scenario
and compiles its model once (cached per worker process), then per realisation re-seeds the sea
(:mod:`decktow.operability.realisation`) and runs the kernel; the kernel itself is compiled (or loaded
from numba's cache) once per worker. After every realisation the worker rewrites its batch file
``realisations/<condition hash>/<first index>.json`` atomically with all the batch's records so far,
so a study killed at any moment loses at most the realisations in flight; ``resume=True`` reads every
batch file and runs only the missing (condition, index) pairs. The tables are rebuilt from the batch
files in a fixed order (conditions in study order, realisations by index), so an interrupted and
resumed study gives the same tables bit for bit as an uninterrupted one.

Adaptive: after the first ``realisations`` of every condition, each undecided condition gets
``adaptive.batch`` more, round after round, until decided or ``adaptive.max_realisations``. Every
round's decisions are computed from exactly the realisations below its target, so a resumed study
takes the same rounds.

Ctrl-C (KeyboardInterrupt) in the parent: the local workers (the studies' pool,
:mod:`decktow.batch`) ignore SIGINT and are killed by the parent, pending batches are cancelled,
finished realisations are on disk; ``--resume`` continues. A parent killed by kill -9 takes its workers
with it (Linux: PR_SET_PDEATHSIG), so no worker writes into the folder after it.
"""

from __future__ import annotations

import contextlib
import json
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..batch import (
    ForeignCode,
    IdentityRule,
    available_cpus,
    check_out,
    check_scenarios,
    code_fingerprint,
    keyed_differences,
    read_identity,
)
from ..io import atomic_write_text, claim, writing
from ..provenance import OtherDataFiles, check_data_files, data_digests, data_files, file_digest, scenario_hash
from .seeds import condition_hash, realisation_seed
from .spec import OperabilityStudy

__all__ = ["run_operability", "run_batch", "OperabilityError", "read_records", "condition_folder"]

FORMAT = 1  # of the batch files and operability.json


# the files of an operability study's folder beside realisations/, timeseries/ and figures/
OPERABILITY_FILES = (
    "operability.json",
    "conditions.parquet",
    "conditions.csv",
    "realisations.parquet",
    "extremes.csv",
    "envelope.nc",
    "report.md",
    "extremes.parquet",
    "utilisation.parquet",
    "utilisation.csv",
    "events.parquet",
    "events.csv",
    "operability.csv",
    "figures/envelope*.png",  # the figures' names come from the conditions and the extremes
    "figures/exceedance_*.png",
    "figures/gumbel_*.png",
)


class OperabilityError(ValueError):
    """The study cannot start (an --out holding another study's results, and so on)."""


def condition_folder(out: Path, key: str) -> Path:
    return Path(out) / "realisations" / f"{condition_hash(key):016x}"


# per worker process: validated scenario and compiled model per condition, RAO per source
_WORKER: dict[str, Any] = {"conditions": {}, "rao": {}}


def _condition(task: dict):
    cache = _WORKER["conditions"]
    key = task["scenario_id"]  # the scenario itself, not the condition key: another study may share that
    if key not in cache:
        from ..elements.ship import sea_plan, ship_rao
        from ..model.compile import compile_model
        from ..scenario.schema import Scenario
        from .realisation import criteria_of

        sc = Scenario.model_validate(task["scenario"])
        if task.get("data_files"):  # the bytes the parent read, checked before any file is read here (its
            from ..batch import worker_address  # model is kept for the batches that follow: they use those bytes)

            check_data_files(sc, task["data_files"], worker_address())
        # a RAO file by its path and its bytes: an edited file is read again by a worker that outlives a study
        source = str(sc.ship.rao) if sc.ship.rao is not None else json.dumps(sc.ship.model_dump(), default=str)
        files = data_files({"ship": {"rao": sc.ship.rao}}).get("ship.rao", [])
        source = json.dumps([source, [file_digest(f) for f in files]])
        if source not in _WORKER["rao"]:
            _WORKER["rao"][source] = ship_rao(sc)
        if len(cache) >= 4:  # bounded memory: a worker holds a few conditions' models
            cache.pop(next(iter(cache)))
        model, rao = compile_model(sc), _WORKER["rao"][source]
        plan = sea_plan(sc, rao)  # the sea's seed-free part: once
        cache[key] = (sc, model, criteria_of(sc), rao, plan, scenario_hash(sc))
    return cache[key]


def run_batch(task: dict) -> dict:
    """Run one batch of realisations (in a worker) and write its batch file; returns its records."""
    if task.get("remote") and not _WORKER.get("blas"):  # a dask worker process: one BLAS thread
        import multiprocessing

        if multiprocessing.parent_process() is not None:  # not a user's own process (an in-process cluster)
            from ..batch import keep_heap

            set_blas_threads(1)
            keep_heap()
        _WORKER["blas"] = True
    from ..io import write_netcdf
    from .realisation import run_realisation

    sc, model, criteria, rao, plan, digest = _condition(task)
    path = Path(task["path"])
    records: list[dict] = []
    for index, seed in zip(task["indices"], task["seeds"], strict=True):
        t0 = time.perf_counter()
        try:
            full = index < task["keep_timeseries"]
            rec, ds = run_realisation(model, sc, seed, criteria, rao, full=full, plan=plan)
        except Exception as exc:  # recorded as not judged, like a diverged run; the study goes on
            rec, ds = (
                {
                    "seed": int(seed),
                    "status": "error",
                    "judged": False,
                    "violated": dict.fromkeys(criteria),
                    "metrics": {},
                    "utilisation": {},
                    "message": f"{type(exc).__name__}: {exc}",
                },
                None,
            )
        if ds is not None and index < task["keep_timeseries"]:
            write_netcdf(ds, Path(task["timeseries"]) / f"r{index:06d}.nc")
        records.append({"index": int(index), **rec, "wall_time_s": time.perf_counter() - t0})
        doc = {"format": FORMAT, "condition": task["name"], "key": task["key"], "scenario_sha256": digest}
        doc["records"] = records  # the scenario they were computed from first: --resume compares it
        atomic_write_text(path, json.dumps(doc, separators=(",", ":")) + "\n")
    return {"key": task["key"], "records": records}


def _read_json(path: Path) -> dict:
    """A JSON object decktow wrote into --out; OperabilityError naming the file when it is damaged."""
    return read_identity(path, OperabilityError)


def read_records(out: Path, key: str, listed=None) -> dict[int, dict]:
    """Every finished realisation of a condition in ``out``: {index: record}. ``listed``: the files of
    the folder's manifest (:class:`decktow.io.OutFolder`); a batch file not among them is not read."""
    folder = condition_folder(out, key)
    found: dict[int, dict] = {}
    if not folder.is_dir():
        return found
    for f in sorted(folder.glob("*.json")):
        if listed is not None and f.relative_to(out).as_posix() not in listed:
            continue
        doc = _read_json(f)
        if doc.get("key") != key:
            continue
        for r in doc["records"]:
            found.setdefault(int(r["index"]), r)
    return found


_BLAS_SETTERS = (
    "scipy_openblas_set_num_threads64_",
    "scipy_openblas_set_num_threads",
    "openblas_set_num_threads",
    "openblas_set_num_threads64_",
)
_BLAS_GETTERS = tuple(n.replace("set_", "get_") for n in _BLAS_SETTERS)


def _blas_libraries():
    """The OpenBLAS libraries loaded in this process (Linux: from /proc/self/maps; elsewhere none)."""
    import ctypes

    try:
        with open("/proc/self/maps", encoding="utf-8") as f:
            paths = {line.split()[-1] for line in f if "openblas" in line.lower() and line.rstrip().endswith(".so")}
    except OSError:
        return []
    libs = []
    for p in sorted(paths):
        try:
            libs.append(ctypes.CDLL(p))
        except OSError:
            continue
    return libs


def set_blas_threads(n: int) -> list[int]:
    """Set the OpenBLAS thread count of this process to ``n``; return the previous counts.

    OPENBLAS_NUM_THREADS is read when numpy loads OpenBLAS, so setting it in a forked worker does
    nothing: its pool keeps the parent's threads, which spin and compete with the other workers (the
    motion table's complex matrix product used 2 threads per worker on a 2-core AMD EPYC: a realisation
    took 0.46 s instead of 0.32 s, and 1.15 s instead of 0.71 s on 2 workers). As threadpoolctl does,
    call OpenBLAS's own setter."""
    old = []
    for lib in _blas_libraries():
        for setter, getter in zip(_BLAS_SETTERS, _BLAS_GETTERS, strict=True):
            if hasattr(lib, setter):
                old.append(int(getattr(lib, getter)()) if hasattr(lib, getter) else n)
                getattr(lib, setter)(int(n))
                break
    return old


@contextlib.contextmanager
def _one_blas_thread():
    """This process's OpenBLAS on one thread while the body runs (the serial engine), restored after."""
    old = set_blas_threads(1)
    try:
        yield
    finally:
        if old:
            set_blas_threads(old[0])


def _engine(study: OperabilityStudy, workers: int, client, fingerprint: str):
    """The batch engine of a study's realisations (decktow.batch): a cluster (whose workers must run the
    code of ``fingerprint``), local processes that run OpenBLAS on one thread (forked after the kernel was
    compiled here), or this process."""
    import functools

    from ..batch import engine, warm_kernel

    warm = functools.partial(warm_kernel, study.conditions[0].scenario)
    return engine(
        workers=workers,
        client=client,
        warm=warm,
        initializer=set_blas_threads,
        initargs=(1,),
        around=_one_blas_thread,
        fingerprint=fingerprint,
    )


#: what identifies an operability study in its --out (operability.json), for --resume
_IDENTITY_LABELS = {"base": "base", "set": "set", "extra": "--set", "seed": "master seed", "keys": "condition keys"}

OPERABILITY_IDENTITY = IdentityRule(
    file="operability.json",
    jobs="batch file(s) of realisations",
    same="base, set, --set, master seed and condition keys",
    differences=lambda old, new: keyed_differences(old.get("identity") or {}, new["identity"], _IDENTITY_LABELS),
    error=OperabilityError,
)


def _batch_files(out: Path, listed=None) -> list[Path]:
    """The batch files in ``out`` (realisations/<condition hash>/*.json); ``listed``: the files of the
    folder's manifest, a batch file not among them is none (decktow did not write it)."""
    folder = Path(out) / "realisations"
    files = sorted(folder.rglob("*.json")) if folder.is_dir() else []
    return [f for f in files if listed is None or f.relative_to(out).as_posix() in listed]


def _check_out(out: Path, study: OperabilityStudy, resume: bool, keep_timeseries: int, listed=None) -> dict:
    """The refusals of an --out holding another study's realisations (:func:`decktow.batch.check_out`);
    returns the operability.json to write. ``listed``: the files of the folder's manifest. Writes nothing."""
    manifest = {
        "format": FORMAT,
        "name": study.name,
        "identity": study.identity(),
        "decktow": code_fingerprint(),
        "keep_timeseries": keep_timeseries,
        "conditions": {c.name: {"key": c.key, "hash": f"{condition_hash(c.key):016x}"} for c in study.conditions},
    }
    finished = len(_batch_files(out, listed))
    check_out(out, OPERABILITY_IDENTITY, manifest, finished, resume, manifest["decktow"])
    if resume and finished:
        check_scenarios(out, OPERABILITY_IDENTITY, _other_scenarios(out, study, listed))
    return manifest


def _other_scenarios(out: Path, study: OperabilityStudy, listed=None) -> list[str]:
    """The conditions whose batch files in ``out`` were computed from another scenario than the one this
    study gives the condition: the ``scenario_sha256`` a batch file records (:func:`decktow.provenance.
    scenario_hash` of the condition's scenario in the worker, data files' bytes included) is not this
    study's (an edited base scenario, or an edited RAO or motion file). In the study's order."""
    differing = []
    for c in study.conditions:
        folder = condition_folder(out, c.key)
        files = sorted(folder.glob("*.json")) if folder.is_dir() else []
        docs = [_read_json(f) for f in files if listed is None or f.relative_to(out).as_posix() in listed]
        recorded = {d.get("scenario_sha256") for d in docs if d.get("key") == c.key}
        if recorded and recorded != {scenario_hash(c.scenario)}:
            differing.append(c.name)
    return differing


def _targets_round(study, targets, records):
    """Raise the target of every undecided condition by one adaptive batch; True if any rose."""
    from .statistics import decide, wilson_interval

    if study.adaptive is None:
        return False
    raised = False
    for c in study.conditions:
        n_target = targets[c.key]
        if n_target >= study.adaptive.max_realisations:
            continue
        rs = [records[c.key][i] for i in range(n_target) if i in records[c.key]]
        judged = [r for r in rs if r["judged"]]
        k = sum(1 for r in judged if r["violated"].get("any"))
        lo, hi = wilson_interval(k, len(judged))
        if decide(lo, hi, study.acceptance) == "undecided":
            targets[c.key] = min(study.adaptive.max_realisations, n_target + study.adaptive.batch)
            raised = True
    return raised


def run_operability(
    study: OperabilityStudy,
    out: Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client=None,
    resume: bool = False,
    keep_timeseries: int = 0,
    batch: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    write: bool = True,
    figures: bool = True,
    overwrite: bool = False,
    connect_timeout: float = 10.0,
) -> dict:
    """Run every realisation of ``study`` that ``out`` does not hold yet, then write the outputs.

    Parameters
    ----------
    workers : int, optional
        Local worker processes (default: one per CPU this process may use, :func:`decktow.budget.available_cpus`; 1
        runs in this process). Ignored with a scheduler.
    scheduler, client :
        A dask.distributed scheduler address, or a Client. The scheduler is connected to (within
        ``connect_timeout`` s) before anything is written: OperabilityError when it does not answer.
    resume : bool
        Keep the finished realisations in ``out`` and run the rest.
    keep_timeseries : int
        Write the Dataset of the first N realisations of each condition (``timeseries/<condition>/``).
    batch : int, optional
        Realisations per task (default: about a quarter of a condition's share per worker, 1..8).
    progress : callable, optional
        ``progress(done, total)`` after each batch (realisations).
    overwrite : bool
        Write into a folder holding files decktow did not write, or another command's results (the
        folder rule of :mod:`decktow.io`: none of them is replaced or deleted). ``out`` may also be an
        :class:`decktow.io.OutFolder` the caller opened.

    Returns
    -------
    dict
        ``records`` {condition key: {index: record}} (those the tables use), ``targets``, ``ran``
        (realisations run now), ``wall_s``, and ``paths`` of the files written with ``warnings`` (what of
        the study's scenarios lies off the ship's deck: operability.report.study_warnings).
    """
    own_client = client is None and scheduler is not None
    if own_client:  # before anything is written or run
        from ..studies.run import connect_scheduler

        client = connect_scheduler(
            scheduler, connect_timeout, OperabilityError, "no realisation was run and nothing was written"
        )
    try:
        with writing(out, command="operability", overwrite=overwrite, expect=OPERABILITY_FILES) as folder:
            return _run(study, folder, workers, client, resume, keep_timeseries, batch, progress, write, figures)
    finally:
        if own_client:
            client.close()


def _run(study, folder, workers, client, resume, keep_timeseries, batch, progress, write, figures) -> dict:
    """run_operability in its opened --out (decktow.io.writing), with the scheduler's client connected."""
    out = Path(folder.path)
    identity = _check_out(out, study, resume, keep_timeseries, folder.old)
    fingerprint = identity["decktow"]
    t0 = time.perf_counter()
    records = {c.key: read_records(out, c.key, folder.old) for c in study.conditions}
    # the finished realisations stay on disk: the folder rule removes what a run does not write again
    claim(out / rel for rel in sorted(folder.old) if rel.startswith(("realisations/", "timeseries/")))
    targets = {c.key: study.realisations for c in study.conditions}
    n_workers = max(1, workers or available_cpus())
    executor = None
    ran = 0
    try:
        while True:
            todo = []
            for c in study.conditions:
                missing = [i for i in range(targets[c.key]) if i not in records[c.key]]
                if missing:
                    todo.append((c, missing))
            total = sum(targets.values())
            done = total - sum(len(m) for _, m in todo)
            if progress:
                progress(done, total)
            tasks = _tasks(study, out, todo, n_workers if client is None else 64, batch, keep_timeseries)
            if identity is not None:  # once the first batch files are claimed: a foreign one is refused before
                atomic_write_text(out / OPERABILITY_IDENTITY.file, json.dumps(identity, indent=1) + "\n")
                identity = None
            if todo:
                if executor is None:
                    executor = _engine(study, n_workers, client, fingerprint)

                def finished(res, _total=total):
                    nonlocal done, ran
                    for r in res["records"]:
                        records[res["key"]].setdefault(int(r["index"]), r)
                    done += len(res["records"])
                    ran += len(res["records"])
                    if progress:
                        progress(done, _total)

                remote = executor.remote  # a cluster's worker sets its own BLAS threads and heap (run_batch)
                try:
                    executor.run(((run_batch, ({**t, "remote": remote},)) for t in tasks), finished)  # stops on error
                except (ForeignCode, OtherDataFiles) as exc:  # its batches were not run; the others' stay
                    raise OperabilityError(
                        f"{exc}; the finished realisations stay in {out}/, --resume runs the rest"
                    ) from None
            if not _targets_round(study, targets, records):
                break
    finally:
        if executor is not None:
            executor.close()
    used = {
        c.key: {i: records[c.key][i] for i in range(targets[c.key]) if i in records[c.key]} for c in study.conditions
    }
    result = {"records": used, "targets": targets, "ran": ran, "wall_s": time.perf_counter() - t0}
    if write:
        from .outputs import write_outputs
        from .report import study_warnings

        result["warnings"] = study_warnings(study, used)  # deck points off the ship (decktow.elements.geometry)
        result["paths"] = write_outputs(study, out, used, figures=figures, warnings=result["warnings"])
    return result


def _tasks(study, out, todo, slots, batch, keep_timeseries):
    n = sum(len(m) for _, m in todo)
    size = batch or max(1, min(8, math.ceil(n / (4 * slots))))
    tasks = []
    for c, missing in todo:
        dump = c.scenario.model_dump()
        scenario_id = scenario_hash(c.scenario)  # the worker's cache key: the values and the data files' bytes
        files = data_digests(c.scenario)  # each worker checks that it reads these bytes
        folder = condition_folder(out, c.key)
        folder.mkdir(parents=True, exist_ok=True)
        ts = out / "timeseries" / c.name
        if keep_timeseries:
            ts.mkdir(parents=True, exist_ok=True)
        for j in range(0, len(missing), size):
            idx = missing[j : j + size]
            # in --out's manifest before a worker writes them; refused if one is a file decktow did not write
            claim([folder / f"{idx[0]:06d}.json", *(ts / f"r{i:06d}.nc" for i in idx if i < keep_timeseries)])
            tasks.append(
                {
                    "key": c.key,
                    "name": c.name,
                    "scenario": dump,
                    "scenario_id": scenario_id,
                    "data_files": files,
                    "indices": idx,
                    "seeds": [realisation_seed(study.seed, c.key, i) for i in idx],
                    "path": str(folder / f"{idx[0]:06d}.json"),
                    "keep_timeseries": int(keep_timeseries),
                    "timeseries": str(ts),
                }
            )
    return tasks
