"""Run a study's cases: on a local process pool or a dask.distributed cluster, resumable.

Each case runs in a worker (:func:`run_case`): simulate, then write ``results/<case>.nc`` and
``results/<case>.json`` atomically, the .json last, the moment the case finishes. A study started
again with ``resume=True`` runs only the cases without a finished result. The numba kernel is
compiled (or loaded from numba's cache) once per worker process and shared by all its cases: the
model arrays change between cases, the compiled code does not.
"""

from __future__ import annotations

import functools
import json
import os
import signal
import time
import traceback
from collections.abc import Callable
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from ..batch import (
    ForeignCode,
    IdentityRule,
    available_cpus,
    check_out,
    check_scenarios,
    code_fingerprint,
    engine,
    warm_kernel,
)
from ..io import atomic_write_text, claim, discard_temporaries, write_netcdf, writing
from ..provenance import OtherDataFiles, data_digests
from ..result import SAFETY_STOPS
from .spec import Study
from .store import FAILED, case_status, expected_timings, finished_cases, read_case, result_paths, write_tables

__all__ = [
    "run_case",
    "run_study",
    "StudyOutcome",
    "StudyError",
    "StudyFailed",
    "StudyInterrupted",
    "code_fingerprint",
    "connect_scheduler",
]


STUDY_FILES = ("study.json", "cases.csv", "cases.parquet")  # beside results/<case>.{nc,json}
STUDY_OUTPUTS = (*STUDY_FILES, "paper_comparison.csv")  # and, once its cases ran, figures/*.png


class StudyError(ValueError):
    """The study cannot start (for example an --out with other results and no --resume)."""


class StudyFailed(RuntimeError):
    """The study stopped before its end: a case's results could not be written (a full disk) or a
    worker process ended abruptly. The finished cases stay in ``out``; ``--resume`` runs the rest."""


class StudyInterrupted(Exception):
    """Ctrl-C stopped the study: ``finished`` of ``total`` cases have a result in ``out``, nothing
    half-done is left, and ``--resume`` runs the rest."""

    def __init__(self, out: Path, finished: int, total: int):
        self.out, self.finished, self.total = Path(out), finished, total
        super().__init__(f"interrupted: {finished} of {total} case(s) finished in {out}")


def _interrupted(exc: BaseException) -> bool:
    """Ctrl-C inside the kernel surfaces as ``SystemError: CPUDispatcher(...) returned a result with an
    exception set`` whose cause is the KeyboardInterrupt: an interruption, not a failed case."""
    seen = 0
    while exc is not None and seen < 10:
        if isinstance(exc, KeyboardInterrupt):
            return True
        exc, seen = exc.__cause__ or exc.__context__, seen + 1
    return False


def run_case(
    case: str, scenario_dump: dict, out: str, timeseries: bool = True, data_files: dict | None = None
) -> dict[str, Any]:
    """Simulate one case and write its result files (``timeseries=False``: the summary .json only, no .nc).
    Runs in a worker; returns a small dict: ``case``, ``status`` (the run's: ``complete``, ``overturned``,
    ``deck_penetration``, ``diverged``; ``error`` when it raised), ``ok`` (it ran to its end), ``message``.
    ``data_files``: the digests of the scenario's data files where the study runs
    (:func:`decktow.provenance.data_digests`); a worker that reads other bytes runs nothing and raises
    :class:`decktow.provenance.OtherDataFiles`."""
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from ..scenario.schema import Scenario
    from ..simulate import simulate

    nc, js, err = result_paths(Path(out), case)
    t0 = time.perf_counter()
    try:
        sc = Scenario.model_validate(scenario_dump)
        if data_files:
            from ..batch import worker_address
            from ..provenance import check_data_files

            check_data_files(sc, data_files, worker_address())  # raised past the except below: nothing ran
        result = simulate(sc)
        if getattr(result, "status", None) == "interrupted":  # a run stopped by Ctrl-C is no result
            raise KeyboardInterrupt
        simulated = float(result.data["time"].values[-1]) if result.data.sizes["time"] else 0.0
        record = {
            "case": case,
            "status": result.status,
            "summary": result.summary,
            "complete": result.complete,
            "message": result.message,
            "wall_time_s": None,
            "simulated_s": simulated,
        }
        try:
            if timeseries:
                write_netcdf(result.data, nc)
            record["wall_time_s"] = time.perf_counter() - t0
            atomic_write_text(js, json.dumps(record, indent=1) + "\n")
        except OSError as exc:  # a full disk: no .nc without its .json
            nc.unlink(missing_ok=True)
            return {"case": case, "ok": False, "message": str(exc), "write_error": exc.strerror or str(exc)}
        err.unlink(missing_ok=True)
        return {"case": case, "status": result.status, "ok": result.complete, "message": result.message}
    except Exception as exc:  # recorded, the study goes on
        if isinstance(exc, OtherDataFiles):  # the study stops: this worker's files are not the study's
            raise
        if _interrupted(exc):
            raise KeyboardInterrupt from None
        record = {
            "case": case,
            "status": "error",
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
        }
        failed = {"case": case, "status": "error", "ok": False, "message": record["error"]}
        return _write_record(case, err, record) or failed


def _write_record(case: str, path: Path, record: dict) -> dict | None:
    """Write a case's .json; None, or the status of a write that failed (a full disk: ``write_error``)."""
    try:
        atomic_write_text(path, json.dumps(record, indent=1) + "\n")
    except OSError as exc:
        return {"case": case, "ok": False, "message": str(exc), "write_error": exc.strerror or str(exc)}
    return None


class StudyOutcome(dict):
    """``{"done": [...], "skipped": [...], "status": {case: status}, "stopped": {case: message}, "failed":
    {case: message}, "wall_s": float, "written": [files and folders written], "comparison": [rows of
    paper_comparison.csv]}``.

    ``status``: how each case of the study ended (``complete``, ``overturned``, ``deck_penetration``,
    ``diverged``, ``error``; cases.csv's ``status`` column). ``stopped``: the cases stopped on a safety
    event (overturned, a hard point through the deck): results, their summaries up to the stop kept.
    ``failed``: the cases that diverged or raised (``decktow study`` exits 1). Both with the run's message.
    """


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
    connect_timeout: float = 10.0,
    overwrite: bool = False,
    figures: bool = True,
) -> StudyOutcome:
    """Run every case of ``study`` that has no finished result in ``out``.

    Parameters
    ----------
    workers : int, optional
        Local worker processes (default: one per CPU this process may use, :func:`decktow.budget.available_cpus`).
        Ignored with ``scheduler`` or ``client``.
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
    connect_timeout : float
        Seconds to wait for ``scheduler`` to answer.
    figures : bool
        Draw the study's overlay figures (``figures/``, from the cases' time series: only with
        ``timeseries``). The paper comparison (``paper_comparison.csv``) is written for a study with
        paper values or trends. The folder is then the one ``decktow study`` writes.
    overwrite : bool
        Write into a folder holding files decktow did not write, or another command's results (the
        folder rule of :mod:`decktow.io`: none of them is replaced or deleted). ``out`` may also be an
        :class:`decktow.io.OutFolder` the caller opened.

    Returns
    -------
    StudyOutcome
        What ran, each case's ``status`` and, apart, the cases ``stopped`` on a safety event (results)
        and those that ``failed`` (diverged or raised).

    Raises
    ------
    StudyError
        Before anything is written: ``out`` holds other results, or ``scheduler`` cannot be reached.
    StudyInterrupted
        Ctrl-C (KeyboardInterrupt): the workers are stopped, the running cases' partial files removed;
        the finished cases stay and ``resume=True`` runs the rest.
    """
    with writing(out, command="study", overwrite=overwrite, expect=STUDY_FILES) as folder:
        out = Path(folder.path)
        manifest = {**study.manifest(), "timeseries": timeseries, "decktow": code_fingerprint()}
        have_any, have = _check_out(out, manifest, resume, timeseries, folder.old)  # reads only
        check_scenarios(out, STUDY_IDENTITY, _other_scenarios(study, out, have))
        own_client = client is None and scheduler is not None
        if own_client:
            client = connect_scheduler(scheduler, connect_timeout)  # before anything is written
        try:
            # --out's manifest (the workers write them); refused here if one is a file decktow did not write
            claim(p for c in study.cases for p in result_paths(out, c.name))
            (out / "results").mkdir(parents=True, exist_ok=True)
            atomic_write_text(out / "study.json", json.dumps(manifest, indent=1) + "\n")
            outcome = _run_cases(study, out, have, workers, client, progress, timeseries, manifest["decktow"])
        finally:
            if own_client:
                client.close()
        _write_study_outputs(study, out, outcome, figures and timeseries)
        return outcome


def _write_study_outputs(study: Study, out: Path, outcome: StudyOutcome, figures: bool) -> None:
    """After the cases: the figures (from the cases' time series) and the paper comparison; the files
    written are listed in ``outcome["written"]``, the comparison's rows in ``outcome["comparison"]``."""
    from .compare import study_figures, write_paper_comparison
    from .sweep import sweep_figures

    outcome["written"] = ["cases.parquet", "cases.csv", "results/"]
    if figures:
        study_figures(study, out)
        sweep_figures(study, out)
        outcome["written"].append("figures/")
    outcome["comparison"] = []
    if study.paper or study.trend:
        outcome["comparison"] = write_paper_comparison(study, out)
        outcome["written"].append("paper_comparison.csv")


def _check_out(out: Path, manifest: dict, resume: bool, timeseries: bool, listed=None) -> tuple[set, set]:
    """The finished cases in ``out`` (any, and those --resume keeps), after the refusals of an ``out``
    that holds another study's results (:func:`decktow.batch.check_out`). ``listed``: the files of this
    study in the folder's manifest; a case result that is not among them is no finished case (the folder
    rule refuses it). Writes nothing."""
    have_any = finished_cases(out, timeseries=False)  # any finished case (.json): refused without --resume
    if listed is not None:
        have_any = {c for c in have_any if result_paths(out, c)[1].relative_to(out).as_posix() in listed}
    # finished in this layout (with its .nc when the study keeps time series): skipped by --resume
    have = {c for c in have_any if result_paths(out, c)[0].is_file()} if timeseries else have_any
    check_out(out, STUDY_IDENTITY, manifest, len(have_any), resume, manifest["decktow"])
    return have_any, have


def _other_scenarios(study: Study, out: Path, have: set) -> list[str]:
    """The finished cases --resume would keep whose record names another scenario than this study gives
    them: their summary's ``provenance.scenario_sha256`` (the hash of the scenario the case ran, data files'
    bytes included) is not :func:`decktow.provenance.scenario_hash` of the case's scenario now (an edited
    base scenario, or an edited RAO or motion file). In the study's order."""
    from ..provenance import scenario_hash

    differing = []
    for case in study.cases:
        if case.name not in have:
            continue
        try:
            recorded = (read_case(out, case.name) or {}).get("summary", {}).get("provenance", {}).get("scenario_sha256")
        except (OSError, ValueError, AttributeError):  # a damaged record: no hash of what it ran
            recorded = None
        if recorded != scenario_hash(case.scenario):
            differing.append(case.name)
    return differing


def _differences(old: dict, new: dict, shown: int = 3) -> list[str]:
    """What differs between an earlier study.json and this study: the study file (name, base, cases and
    their overrides), --set, the time-series choice; a few case names, not all of them."""
    out = []
    old_set, new_set = old.get("set"), new.get("set", [])

    def own(cases: dict, extra) -> dict:  # each case's overrides without the --set ones at their end
        n = len(extra or [])
        return {c: list(o[: len(o) - n]) for c, o in cases.items()} if extra is not None else cases

    old_cases, new_cases = own(old.get("cases", {}), old_set), own(new.get("cases", {}), new_set)
    file_diff = []
    for key in ("name", "base"):
        if old.get(key) != new.get(key):
            file_diff.append(f"{key} {old.get(key)!r}, now {new.get(key)!r}")
    for label, names in (
        ("only in the earlier run", sorted(set(old_cases) - set(new_cases))),
        ("new", sorted(set(new_cases) - set(old_cases))),
        ("with other values", sorted(c for c in set(old_cases) & set(new_cases) if old_cases[c] != new_cases[c])),
    ):
        if names:
            more = f" and {len(names) - shown} more" if len(names) > shown else ""
            file_diff.append(f"{len(names)} case(s) {label} ({', '.join(names[:shown])}{more})")
    if file_diff:
        what = "the study file" if old_set is not None else "the study file or --set"
        out.append(f"{what} differs: " + ", ".join(file_diff))
    if old_set is not None and list(old_set) != list(new_set):
        out.append(f"--set differs: {old_set or 'none'} then, {new_set or 'none'} now")
    old_ts = old.get("timeseries", True)
    if old_ts != new.get("timeseries", True):
        flag = "--timeseries" if old_ts else "--no-timeseries"
        out.append(f"the time-series choice differs: it was written with {flag}")
    return out


STUDY_IDENTITY = IdentityRule(
    file="study.json",
    jobs="finished case(s)",
    same="study file, --set and --timeseries/--no-timeseries",
    differences=_differences,
    error=StudyError,
)


def connect_scheduler(
    scheduler: str, timeout: float, error: type[Exception] = StudyError, what: str = "nothing was written"
):
    """A dask client of the scheduler at ``scheduler``, or ``error`` saying why not (in ``timeout`` s), one
    line ending with ``what`` (``decktow study`` and ``decktow operability``)."""
    from dask.distributed import Client

    if not (isinstance(scheduler, str) and scheduler.strip()):
        raise error(
            f"--scheduler {scheduler!r}: the rule is the address of a running dask scheduler, e.g. "
            f"tcp://host:8786; {what}"
        )
    try:  # not the process's default scheduler: a failed or closed client leaves dask's config as it was
        return Client(scheduler, timeout=timeout, set_as_default=False)
    except Exception as exc:  # a bad address (ValueError), no answer (OSError), anything else dask raises
        reason = " ".join(str(exc).split())
        raise error(
            f"--scheduler {scheduler}: cannot connect ({type(exc).__name__}: {reason}); the rule is the address "
            f"of a running dask scheduler, e.g. tcp://host:8786, answering within --scheduler-timeout "
            f"({timeout:g} s); {what}"
        ) from None


def _run_cases(study, out, have, workers, client, progress, timeseries, fingerprint) -> StudyOutcome:
    names = [c.name for c in study.cases]
    skipped = [n for n in names if n in have]
    todo = [c for c in study.cases if c.name not in have]
    total = len(names)
    done_count = len(skipped)
    status: dict[str, str] = {}
    stopped: dict[str, str] = {}
    failed: dict[str, str] = {}
    done: list[str] = []
    t0 = time.perf_counter()
    if progress:
        progress(done_count, total, "")

    def _classify(case: str, how: str, message: str) -> None:
        status[case] = how
        if how in SAFETY_STOPS:
            stopped[case] = message
        elif how in FAILED:
            failed[case] = message

    def finished(res):
        nonlocal done_count
        if res.get("write_error"):  # a full disk: every later case would fail the same way
            raise StudyFailed(
                f"cannot write the results of case {res['case']}: {res['write_error']}; the {len(done)} case(s) "
                f"finished now and the earlier ones stay in {out}/, --resume runs the rest"
            )
        done_count += 1
        done.append(res["case"])
        _classify(res["case"], res.get("status") or ("complete" if res["ok"] else "error"), res["message"])
        if progress:
            progress(done_count, total, res["case"])

    try:
        if todo:
            n = max(1, min(workers or available_cpus(), len(todo)))
            jobs = (
                (run_case, (c.name, sc.model_dump(), str(out), timeseries, data_digests(sc)))
                for c in todo
                for sc in (c.scenario,)  # built once per case (a large study's cases are built on access)
            )
            warm = functools.partial(warm_kernel, todo[0].scenario)
            runner = engine(workers=n, client=client, warm=warm, fingerprint=fingerprint)
            runner.run(jobs, finished)  # stops its workers on any error or Ctrl-C
            runner.close()
    except (StudyFailed, BrokenProcessPool, ForeignCode, OtherDataFiles) as exc:
        _remove_unfinished(out, [c.name for c in todo if c.name not in set(done)])
        if isinstance(exc, StudyFailed):
            raise
        if isinstance(exc, ForeignCode | OtherDataFiles):  # its jobs were not run; the other workers' stay
            raise StudyFailed(
                f"{exc}; the {len(done)} case(s) finished now and the earlier ones stay in {out}/, --resume "
                "runs the rest"
            ) from None
        raise StudyFailed(
            f"a worker process ended abruptly ({exc}); {_disk_note(out)}the finished cases stay in {out}/, "
            "--resume runs the rest"
        ) from None
    except KeyboardInterrupt:
        try:  # a second Ctrl-C must not cut the clean-up short
            previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        except ValueError:  # not the main thread: no handler to change
            previous = None
        try:
            _remove_unfinished(out, [c.name for c in todo if c.name not in set(done)])
        finally:
            if previous is not None:
                signal.signal(signal.SIGINT, previous)
        raise StudyInterrupted(out, len(finished_cases(out, timeseries=timeseries) & set(names)), total) from None
    for n in skipped:  # a finished case of an earlier run: its status as then (a diverged one still failed)
        rec = read_case(out, n)
        _classify(n, case_status(rec), rec.get("message", "incomplete"))
    by_name = {c.name: c for c in study.cases}
    write_tables(out, names, lambda name: expected_timings(by_name[name].scenario))  # NaN rows for what did not happen
    status = {n: status[n] for n in names if n in status}  # in the study's order
    return StudyOutcome(
        done=done, skipped=skipped, status=status, stopped=stopped, failed=failed, wall_s=time.perf_counter() - t0
    )


def _disk_note(out: Path) -> str:
    """'the disk holding OUT is full; ' when it has less than 1 MB free (a worker killed by a full disk)."""
    import shutil

    try:
        free = shutil.disk_usage(out).free
    except OSError:
        return ""
    return f"the disk holding {out} is full ({free / 1e3:.0f} kB free); " if free < 1e6 else ""


def _remove_unfinished(out: Path, cases: list[str]) -> None:
    """After Ctrl-C, with the workers stopped: the partial files of the cases that were running (a
    temporary file, a .nc without its .json) go; finished results stay."""
    for case in cases:
        nc, js, err = result_paths(out, case)
        for target in (nc, js, err):
            discard_temporaries(target)
        if not js.is_file():
            nc.unlink(missing_ok=True)
