"""One batch engine for studies and operability studies: jobs run in this process, on a local process
pool or on a dask.distributed cluster, with the same Ctrl-C and kill -9 behaviour everywhere.

A job is ``(function, args)``: ``function(*args)`` runs where the engine puts it and returns a small
result, handed to ``finished(result)`` in this process as jobs complete (in completion order). The
caller keeps what is its own: what a job writes, the folder rule (:mod:`decktow.io`), resuming and
what an interruption leaves; the ``--out`` identity rule (:func:`check_out`, :mod:`.identity`) is here,
with the caller's file, identity, finished jobs and error as parameters.

- :func:`engine` picks the executor: a dask ``client`` (a cluster: jobs submitted at most
  ``in_flight`` at a time, cancelled on :meth:`Engine.stop`); ``workers`` > 1 (a local pool of
  :func:`.procs.local_pool`: forked after ``warm()`` compiled the kernel here, workers that ignore
  Ctrl-C and die with this process, at most two jobs per worker in flight); else this process
  (``around``, a context manager, wraps the jobs, e.g. one BLAS thread).
- :meth:`Engine.run` runs the jobs; on any exception or Ctrl-C it stops the workers (killed, pending
  jobs cancelled) and re-raises; :meth:`Engine.close` shuts a finished engine down.
- On a cluster every job runs only on a worker whose decktow code is this process's (its
  :func:`code_fingerprint`, computed once per worker process: :func:`worker_fingerprint`); a worker with
  other code runs nothing and its answer stops the batch with :class:`ForeignCode` (the local pool's
  workers are forks of this process: its code).
"""

from __future__ import annotations

import contextlib
import itertools
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, wait

from ..budget import available_cpus
from .identity import IdentityRule, check_out, check_scenarios, code_fingerprint, keyed_differences, read_identity
from .procs import keep_heap, local_pool, sigint_blocked, stop_workers, warm_kernel, worker_start

__all__ = [
    "Engine",
    "engine",
    "ForeignCode",
    "worker_fingerprint",
    "worker_address",
    "IdentityRule",
    "check_out",
    "check_scenarios",
    "code_fingerprint",
    "keyed_differences",
    "read_identity",
    "keep_heap",
    "local_pool",
    "available_cpus",
    "sigint_blocked",
    "stop_workers",
    "warm_kernel",
    "worker_start",
]

DASK_IN_FLIGHT = 1000  # jobs submitted to a cluster at a time: a study's 100,000 cases are not all sent at once

Job = tuple[Callable, tuple]


class Engine:
    """Runs jobs (:func:`engine`). ``remote``: the jobs run in other processes of a cluster."""

    remote = False

    def run(self, jobs: Iterable[Job], finished: Callable) -> None:
        """Run ``jobs``, calling ``finished(result)`` for each as it completes; stop and re-raise on error."""
        try:
            self._run(iter(jobs), finished)
        except BaseException:
            self.stop()
            raise

    def _run(self, jobs, finished) -> None:
        raise NotImplementedError

    def stop(self) -> None:
        """Abandon the running jobs (workers killed, pending jobs cancelled)."""

    def close(self) -> None:
        """Shut the engine down after its jobs."""


class _Serial(Engine):
    def __init__(self, around=None):
        self.around = around

    def _run(self, jobs, finished) -> None:
        with self.around() if self.around is not None else contextlib.nullcontext():
            for fn, args in jobs:
                finished(fn(*args))


class _Local(Engine):
    def __init__(self, workers: int, warm=None, initializer=None, initargs=()):
        self.workers = workers
        self.pool = local_pool(workers, warm, initializer, initargs)

    def _run(self, jobs, finished) -> None:
        def submit():
            job = next(jobs, None)
            return None if job is None else self.pool.submit(job[0], *job[1])

        with sigint_blocked():  # the workers are forked at the first submits: none starts with Ctrl-C pending
            pending = {f for f in (submit() for _ in range(2 * self.workers)) if f is not None}
        while pending:
            complete, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in complete:
                finished(f.result())
                nxt = submit()
                if nxt is not None:
                    pending.add(nxt)

    def stop(self) -> None:
        stop_workers(self.pool)

    def close(self) -> None:
        self.pool.shutdown(wait=True)


class ForeignCode(RuntimeError):
    """A cluster's worker runs other decktow code than this process (another install or version): it ran
    none of the jobs, and the batch stopped. ``worker``: its address; ``fingerprint``: its code's."""

    def __init__(self, worker: str, fingerprint: str, expected: str):
        self.worker, self.fingerprint, self.expected = worker, fingerprint, expected
        super().__init__(
            f"worker {worker} of the dask cluster runs other decktow code (fingerprint {fingerprint}, this is "
            f"{expected}) and ran none of its jobs; the rule is one decktow for all results of a study: install "
            "this decktow on every worker"
        )


_FINGERPRINT: list[str] = []  # this process's code fingerprint, once computed (a worker's)


def worker_fingerprint() -> str:
    """:func:`code_fingerprint` of this process's decktow, computed once per process (a cluster's worker
    runs thousands of jobs; its code does not change under it)."""
    if not _FINGERPRINT:
        _FINGERPRINT.append(code_fingerprint())
    return _FINGERPRINT[0]


def worker_address() -> str:
    """Where this job runs, for messages: a dask worker's address, else ``local process <pid>``."""
    import os

    try:
        from dask.distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):  # not in a dask worker
        return f"local process {os.getpid()}"


def _checked_job(expected: str, fn: Callable, *args):
    """A job on a cluster's worker: ``(its fingerprint, its address, fn(*args))`` when the worker's code is
    ``expected`` (the client's), else ``(its fingerprint, its address, None)`` with nothing run."""
    mine = worker_fingerprint()
    where = worker_address()
    if mine != expected:
        return mine, where, None
    return mine, where, fn(*args)


class _Dask(Engine):
    remote = True

    def __init__(self, client, in_flight: int = DASK_IN_FLIGHT, fingerprint: str | None = None):
        self.client, self.in_flight, self.futures = client, in_flight, []
        self._ids = itertools.count()
        self.fingerprint = fingerprint or code_fingerprint()  # what every worker must run

    def _run(self, jobs, finished) -> None:
        from dask.distributed import as_completed

        def submit():
            job = next(jobs, None)
            if job is None:
                return None
            fn, args = job
            key = f"decktow-{getattr(fn, '__name__', 'job')}-{id(self)}-{next(self._ids)}"
            return self.client.submit(_checked_job, self.fingerprint, fn, *args, key=key, pure=False)

        self.futures = [f for f in (submit() for _ in range(self.in_flight)) if f is not None]
        running = as_completed(self.futures, loop=self.client.loop)  # the client need not be the default one
        for f in running:
            fingerprint, where, result = f.result()
            if fingerprint != self.fingerprint:  # not stored: the caller stops the batch
                raise ForeignCode(where, fingerprint, self.fingerprint)
            finished(result)
            nxt = submit()
            if nxt is not None:
                self.futures.append(nxt)
                running.add(nxt)

    def stop(self) -> None:
        if self.futures:
            self.client.cancel(self.futures)


def engine(
    *,
    workers: int = 1,
    client=None,
    warm: Callable | None = None,
    initializer: Callable | None = None,
    initargs=(),
    around=None,
    in_flight: int | None = None,
    fingerprint: str | None = None,
) -> Engine:
    """The engine for a batch: a dask ``client``'s cluster; else ``workers`` local processes (``warm``
    runs here before they are forked, ``initializer(*initargs)`` in each); else this process, the jobs
    inside ``around()`` when given. ``in_flight``: jobs submitted to a cluster at a time (default
    :data:`DASK_IN_FLIGHT`); ``fingerprint``: the code every worker of a cluster must run (default this
    process's :func:`code_fingerprint`: the one the batch's identity file records)."""
    if client is not None:
        return _Dask(client, in_flight or DASK_IN_FLIGHT, fingerprint)
    if workers > 1:
        return _Local(workers, warm, initializer, initargs)
    return _Serial(around)
