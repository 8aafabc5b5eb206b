"""Run a study's cases: on a local process pool or a dask.distributed cluster, resumable.

Each case runs in a worker (:func:`run_case`): simulate, then write ``results/<case>.nc`` and
``results/<case>.json`` atomically, the .json last, the moment the case finishes. A study started
again with ``resume=True`` runs only the cases without a finished result. The numba kernel is
compiled (or loaded from numba's cache) once per worker process and shared by all its cases: the
model arrays change between cases, the compiled code does not.
"""

from __future__ import annotations

import json
import os
import time
import traceback
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from ..io import atomic_write_text, claim, write_netcdf
from .spec import Study
from .store import finished_cases, result_paths, write_tables

__all__ = ["run_case", "run_study", "StudyOutcome", "StudyError", "code_fingerprint"]


class StudyError(ValueError):
    """The study cannot start (for example an --out with other results and no --resume)."""


def run_case(case: str, scenario_dump: dict, out: str, timeseries: bool = True) -> dict[str, Any]:
    """Simulate one case and write its result files (``timeseries=False``: the summary .json only, no .nc).
    Runs in a worker; returns a small status dict."""
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from ..scenario.schema import Scenario
    from ..simulate import simulate

    nc, js, err = result_paths(Path(out), case)
    t0 = time.perf_counter()
    try:
        sc = Scenario.model_validate(scenario_dump)
        result = simulate(sc)
        if timeseries:
            write_netcdf(result.data, nc)
        simulated = float(result.data["time"].values[-1]) if result.data.sizes["time"] else 0.0
        record = {
            "case": case,
            "summary": result.summary,
            "complete": result.complete,
            "message": result.message,
            "wall_time_s": time.perf_counter() - t0,
            "simulated_s": simulated,
        }
        atomic_write_text(js, json.dumps(record, indent=1) + "\n")
        err.unlink(missing_ok=True)
        return {"case": case, "ok": result.complete, "message": result.message}
    except Exception as exc:  # recorded, the study goes on
        record = {"case": case, "error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()}
        atomic_write_text(err, json.dumps(record, indent=1) + "\n")
        return {"case": case, "ok": False, "message": record["error"]}


# the sources that decide a case's numbers: a --resume across a change of any of them is refused
_RESULT_SOURCES = ("physics", "model", "scenario", "analysis", "simulate.py", "result.py")


def code_fingerprint() -> str:
    """sha256 (first 16 hex digits) over decktow's version and the sources that decide a case's numbers
    (kernel, model compiler, scenario schema and presets, metrics, result builder)."""
    import hashlib

    root = Path(__file__).resolve().parents[1]
    from .. import __version__

    digest = hashlib.sha256(__version__.encode())
    for name in _RESULT_SOURCES:
        path = root / name
        files = sorted(f for f in path.rglob("*") if f.suffix in (".py", ".toml")) if path.is_dir() else [path]
        for f in files:
            digest.update(f.relative_to(root).as_posix().encode())
            digest.update(f.read_bytes())
    return digest.hexdigest()[:16]


class StudyOutcome(dict):
    """``{"done": [...], "skipped": [...], "failed": {case: message}, "wall_s": float}``."""


def _warm_kernel(study: Study) -> None:
    """Compile (or load from numba's cache) the kernel here, once: forked workers inherit it."""
    import dataclasses

    from ..model.compile import compile_model
    from ..simulate import run_kernel

    model = compile_model(study.cases[0].scenario)
    run_kernel(dataclasses.replace(model, nsteps=1, stride=1))  # same types, so the same machine code


def _local_executor(workers: int, study: Study):
    """A process pool. Where fork exists (Linux, macOS) the kernel is compiled once here first and the
    workers are forked with it: no worker imports or compiles anything. Elsewhere: spawn."""
    import multiprocessing as mp

    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle OpenBLAS threads spin on small machines
    try:
        ctx = mp.get_context("fork")
    except ValueError:
        ctx = mp.get_context("spawn")
    if ctx.get_start_method() == "fork":
        _warm_kernel(study)
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx)


def run_study(
    study: Study,
    out: Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client=None,
    resume: bool = False,
    progress: Callable[[int, int, str], None] | None = None,
    timeseries: bool = True,
) -> StudyOutcome:
    """Run every case of ``study`` that has no finished result in ``out``.

    Parameters
    ----------
    workers : int, optional
        Local worker processes (default: all cores). Ignored with ``scheduler`` or ``client``.
    scheduler : str, optional
        Address of a running dask.distributed scheduler (``tcp://host:8786``).
    client : dask.distributed.Client, optional
        An existing client (tests use an in-process LocalCluster).
    resume : bool
        Keep the finished cases in ``out`` and run the rest. Without it ``out`` must hold no results.
    progress : callable, optional
        Called as ``progress(done, total, case)`` after each case.
    timeseries : bool
        Write each case's Dataset (``results/<case>.nc``). False keeps only the summaries
        (``results/<case>.json``, ``cases.parquet``/``.csv``): for large sweeps, where the NetCDF
        write is most of a case's time. Part of the study's identity: --resume keeps the choice.
    """
    out = Path(out)
    (out / "results").mkdir(parents=True, exist_ok=True)
    for stale in (out / "results").glob(".*.tmp"):  # a write cut short by a kill: never a finished result
        stale.unlink(missing_ok=True)
    manifest_path = out / "study.json"
    identity = {**study.manifest(), "timeseries": timeseries}
    manifest = {**identity, "decktow": code_fingerprint()}
    have_any = finished_cases(out, timeseries=False)  # any finished case (.json): refused without --resume
    # finished in this layout (with its .nc when the study keeps time series): skipped by --resume
    have = {c for c in have_any if result_paths(out, c)[0].is_file()} if timeseries else have_any
    if manifest_path.is_file():
        old = json.loads(manifest_path.read_text(encoding="utf-8"))
        old_identity = {"timeseries": True, **{k: v for k, v in old.items() if k != "decktow"}}
        if resume and old_identity != identity:
            raise StudyError(
                f"--resume: {out} holds a different study ({old.get('name')!r} with cases "
                f"{sorted(old.get('cases', {}))}, timeseries {old_identity['timeseries']}); the rule is "
                "the same study file, --set and --timeseries/--no-timeseries"
            )
        if resume and have_any and old.get("decktow") != manifest["decktow"]:
            raise StudyError(
                f"--resume: the {len(have_any)} finished case(s) in {out} were computed by other decktow "
                f"code (fingerprint {old.get('decktow', 'not recorded')}, this is {manifest['decktow']}); "
                "the rule is the same decktow for all cases of a study: use another --out"
            )
        if not resume and have_any:
            raise StudyError(
                f"{out} already holds results of {len(have_any)} case(s); the rule is --resume to finish "
                "them or another --out"
            )
    elif have_any and not resume:
        raise StudyError(f"{out} already holds results; the rule is --resume or another --out")
    claim(p for c in study.cases for p in result_paths(out, c.name))  # --out's manifest: workers write them
    atomic_write_text(manifest_path, json.dumps(manifest, indent=1) + "\n")

    names = [c.name for c in study.cases]
    skipped = [n for n in names if n in have]
    todo = [c for c in study.cases if c.name not in have]
    total = len(names)
    done_count = len(skipped)
    failed: dict[str, str] = {}
    done: list[str] = []
    t0 = time.perf_counter()
    if progress:
        progress(done_count, total, "")

    def finished(res):
        nonlocal done_count
        done_count += 1
        done.append(res["case"])
        if not res["ok"]:
            failed[res["case"]] = res["message"]
        if progress:
            progress(done_count, total, res["case"])

    if todo:
        if client is not None or scheduler is not None:
            _run_dask(todo, out, client, scheduler, finished, timeseries)
        else:
            n = max(1, min(workers or os.cpu_count() or 1, len(todo)))
            if n == 1:
                for c in todo:
                    finished(run_case(c.name, c.scenario.model_dump(), str(out), timeseries))
            else:
                with _local_executor(n, study) as pool:
                    pending = {
                        pool.submit(run_case, c.name, c.scenario.model_dump(), str(out), timeseries) for c in todo
                    }
                    while pending:
                        complete, pending = wait(pending, return_when=FIRST_COMPLETED)
                        for f in complete:
                            finished(f.result())
    for n in skipped:  # a finished case of an earlier run that was incomplete still counts as failed
        rec = json.loads(result_paths(out, n)[1].read_text(encoding="utf-8"))
        if not rec.get("complete", True):
            failed[n] = rec.get("message", "incomplete")
    write_tables(out, names)
    return StudyOutcome(done=done, skipped=skipped, failed=failed, wall_s=time.perf_counter() - t0)


def _run_dask(todo, out, client, scheduler, finished, timeseries=True):
    from dask.distributed import Client, as_completed

    own = client is None
    if own:
        client = Client(scheduler)
    try:
        futures = [
            client.submit(
                run_case,
                c.name,
                c.scenario.model_dump(),
                str(out),
                timeseries,
                key=f"decktow-{c.name}-{id(c)}",
                pure=False,
            )
            for c in todo
        ]
        for f in as_completed(futures):
            finished(f.result())
    finally:
        if own:
            client.close()
