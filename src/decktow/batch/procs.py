"""Worker processes of the batch engine (study cases, case checks, operability realisations): they ignore Ctrl-C,
which the main process handles by stopping them, and they die with the main process, also when it is
killed (kill -9). :func:`local_pool` is the process pool of ``decktow study`` and ``decktow
operability``; :func:`stop_workers` kills its workers (Ctrl-C, an error)."""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time

__all__ = ["worker_start", "local_pool", "stop_workers", "sigint_blocked", "warm_kernel", "keep_heap"]

#: glibc mallopt parameters (malloc.h) and the values :func:`keep_heap` sets
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
MMAP_THRESHOLD = 32 * 2**20  # the largest glibc accepts on 64-bit (HEAP_MAX_SIZE / 2)
TRIM_THRESHOLD = 128 * 2**20


def keep_heap() -> bool:
    """Let this process's allocator keep freed blocks of up to 32 MiB for reuse (glibc; elsewhere nothing).

    A realisation allocates and frees the same few MB every time (the sea's motion table and its
    synthesis temporaries, the kernel's sample buffers). glibc serves blocks over its (dynamic) mmap
    threshold with fresh mappings and returns them on free, so every realisation page-faulted them in
    again: 1354 minor faults per motion table of the winch baseline, 3 of its 9 ms on a 2-core AMD EPYC (2026-12-17).
    With blocks up to 32 MiB served from the heap and a heap top trimmed only beyond 128 MiB free,
    the second and later tables fault no page (``tests/studies/test_procs_heap.py``). Memory stays
    bounded by the largest realisation's peak plus 128 MiB. Returns True when the settings were made.
    Called first thing in every pool worker (:func:`worker_start`) and in dask workers that run
    operability batches; not in a user's own process.
    """
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None)
        mallopt = libc.mallopt
    except (OSError, AttributeError):  # not glibc (musl has mallopt as a no-op; others none)
        return False
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))


def warm_kernel(scenario) -> None:
    """Compile (or load from numba's cache) the kernel in this process, with ``scenario``'s model: one
    step-free span of the same types, so the same machine code (forked workers inherit it)."""
    import dataclasses

    from ..model.compile import compile_model
    from ..simulate import run_kernel

    model = compile_model(scenario)
    run_kernel(dataclasses.replace(model, nsteps=1, stride=1))


def local_pool(workers: int, warm=None, initializer=None, initargs=()):
    """A ProcessPoolExecutor of ``workers`` processes that start with :func:`worker_start`, then
    ``initializer(*initargs)``. Where fork exists (Linux, macOS) ``warm()`` runs here first (compile or
    load the kernel once: the forked workers inherit it, none imports or compiles anything); elsewhere
    the workers are spawned. OPENBLAS_NUM_THREADS defaults to 1 (idle OpenBLAS threads spin on small
    machines). Submit the first tasks inside :func:`sigint_blocked`: the workers are forked then."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    try:
        ctx = mp.get_context("fork")
    except ValueError:
        ctx = mp.get_context("spawn")
    if ctx.get_start_method() == "fork" and warm is not None:
        warm()
    return ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=_start, initargs=(os.getpid(), initializer, tuple(initargs))
    )


def _start(parent: int, initializer, initargs) -> None:
    worker_start(parent)
    if initializer is not None:
        initializer(*initargs)


@contextlib.contextmanager
def sigint_blocked():
    """Ctrl-C blocked in this thread while the body runs (a worker forked then does not start with it
    pending; :func:`worker_start` unblocks it there, ignored); delivered after, if it came."""
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def stop_workers(pool) -> None:
    """Kill a pool's workers now (their running tasks are abandoned) and shut it down."""
    procs = list((getattr(pool, "_processes", None) or {}).values())  # no public way before Python 3.14
    for p in procs:
        p.kill()
    for p in procs:
        p.join(5)
    pool.shutdown(wait=True, cancel_futures=True)


def worker_start(parent: int) -> None:
    """First thing in each worker (a pool's initializer): ignore Ctrl-C (the main process stops the
    study and its workers) and die with the main process ``parent``, also when it is killed and cannot
    stop them itself."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    keep_heap()
    if sys.platform.startswith("linux"):  # the kernel sends SIGKILL when the parent dies: also mid-case
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
    else:  # elsewhere a watcher thread (it runs between the kernel's calls, not during one)
        threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(1)
