"""The command line's progress bars: the simulated time of a run, and a count (cases, realisations).

Both draw on the console they are given, and only when it is a terminal: a redirected stdout (a file,
a pipe) gets no bar's last state.
"""

from __future__ import annotations

import contextlib
import time

from rich.console import Console


@contextlib.contextmanager
def kernel_progress(console: Console, duration: float, quiet: bool, after_s: float):
    """Yield a ``progress(done, total)`` for simulate: a bar of simulated time (of ``duration`` s) on a
    terminal, shown once the kernel has run ``after_s``; None with --quiet or when stdout is no terminal."""
    if quiet or not console.is_terminal:
        yield None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    bar = Progress(
        TextColumn("simulating"),
        BarColumn(),
        TextColumn("{task.completed:,.1f} of {task.total:,g} s"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console,
        transient=True,
    )
    state = {"t0": None, "task": None}

    def progress(done: int, total: int) -> None:
        now = time.perf_counter()
        state["t0"] = state["t0"] or now
        if state["task"] is None and now - state["t0"] >= after_s:
            bar.start()
            state["task"] = bar.add_task("run", total=duration)
        if state["task"] is not None:
            bar.update(state["task"], completed=duration * done / total)

    try:
        yield progress
    finally:
        if state["task"] is not None:
            bar.stop()


class Counter:
    """A rich progress bar of a count (cases checked or run, realisations) for ``progress(done, total,
    *_)`` callbacks: the task is added on the first call; no refresh thread (``auto_refresh=False``,
    drawn on each call), because study and operability workers are forked. ``quiet``, or stdout no
    terminal (a file, a pipe): draws nothing, so no bar's last state ends up in a redirected output.
    A context manager: the bar shows inside the ``with`` and is gone before an exception is handled."""

    def __init__(
        self,
        console: Console,
        label: str,
        unit: str,
        *,
        quiet: bool = False,
        eta: bool = True,
        rate: str | None = None,
        **kw,
    ):
        self.bar, self.task = None, None
        if quiet or not console.is_terminal:
            return
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            ProgressColumn,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        columns = [TextColumn(label), BarColumn(), MofNCompleteColumn(), TextColumn(unit)]
        if rate:
            from rich.text import Text

            class _Rate(ProgressColumn):
                def render(self, task):
                    return Text("" if task.speed is None else f"{task.speed:.2f} {rate}/s")

            columns.append(_Rate())
        columns.append(TimeElapsedColumn())
        if eta:
            columns += [TextColumn("eta"), TimeRemainingColumn()]
        self.bar = Progress(*columns, console=console, auto_refresh=False, **kw)

    def __call__(self, done: int, total: int, *_) -> None:
        if self.bar is None:
            return
        if self.task is None:
            self.task = self.bar.add_task("count", total=total, completed=done)
        else:
            self.bar.update(self.task, completed=done, total=total)
        self.bar.refresh()

    def __enter__(self):
        if self.bar is not None:
            self.bar.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None
