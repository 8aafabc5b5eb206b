"""Worker processes of studies (case runs, case checks): they ignore Ctrl-C, which the main process
handles by stopping them, and they die with the main process, also when it is killed (kill -9)."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time

__all__ = ["worker_start"]


def worker_start(parent: int) -> None:
    """First thing in each worker (a pool's initializer): ignore Ctrl-C (the main process stops the
    study and its workers) and die with the main process ``parent``, also when it is killed and cannot
    stop them itself."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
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
