"""simulate(scenario) -> Result: compile the model, run the kernel, build the Dataset."""

from __future__ import annotations

import contextlib
import json
import math
import signal
import threading
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .model.compile import Model, compile_model
from .model.events import schedule_for
from .physics import system as SYS
from .result import Result, build_dataset
from .scenario.load import load_scenario
from .scenario.schema import Scenario

__all__ = ["simulate", "run_kernel", "check_budget", "STATUS_INTERRUPTED"]

STATUS_INTERRUPTED = 100  # not a kernel status: the run was stopped between two spans (Ctrl-C, stop())

_STATUS_TEXT = {
    SYS.STATUS_OK: "complete",
    SYS.STATUS_NONFINITE: "non-finite state",
    SYS.STATUS_PENETRATION: "tire penetrates the deck by more than its radius",
    SYS.STATUS_SINGULAR: "body mass matrix not positive definite",
    SYS.STATUS_OVERTURNED: "overturned (tipped past the point of no return, docs/criteria.md)",
    SYS.STATUS_DECK_PENETRATION: "hard point below the deck by more than its max_penetration",
    STATUS_INTERRUPTED: "interrupted (Ctrl-C)",
}
# the run's status string (summary.json "status"; docs/reference/outputs.md)
_STATUS_NAME = {
    SYS.STATUS_OK: "complete",
    SYS.STATUS_OVERTURNED: "overturned",
    SYS.STATUS_DECK_PENETRATION: "deck_penetration",
    STATUS_INTERRUPTED: "interrupted",
}
SPAN_S = 0.1  # target wall time of one kernel span [s]: the reaction time to Ctrl-C and progress updates
# steps of the first span (30-100 ms on a 2-core AMD EPYC, 2026-12: the baselines run in one span); later spans
# are sized from the measured speed
FIRST_SPAN = 16384


def allocate(model: Model):
    """Scratch (work), per-evaluation outputs (out) and sample buffers (rec, rec_state) for one run."""
    counts = {kind: model.count(kind) for kind in model.names}
    return allocate_for(counts, nstate=model.nstate, nsamples=model.nsteps // model.stride + 1)


def allocate_for(counts: dict, *, nstate: int, nsamples: int):
    """The kernel's work, out, rec and rec_state for the element ``counts`` by kind (absent: none).

    Each element block's scratch arrays (its ``WORK``) have one row per element (or none, for the whole
    run), its record one row per element and its ``RECORD_COLUMNS`` columns; RK4's stages are the
    integrator's own.
    """
    from .elements import BLOCKS
    from .physics.system import Outputs, Work

    fields = {"rk4_stages": np.zeros((6, nstate))}  # RK4's state, its four slopes and the trial state
    fields["event_f"] = np.zeros((0, 1))  # no condition triggers (run_kernel gives a run's own)
    fields["event_i"] = np.zeros((0, SYS.EI_N), dtype=np.int64)
    for blk in BLOCKS:
        for name, s in getattr(blk, "WORK", {}).items():
            fields[name] = np.full(((counts.get(blk.KIND, 0),) if s.per_element else ()) + s.shape, s.fill)
    work = Work(**fields)
    rows = {
        blk.RECORD: (1 if blk.KIND == "ship" else counts.get(blk.KIND, 0), blk.RECORD_COLUMNS)
        for blk in BLOCKS
        if blk.RECORD is not None
    }
    out = Outputs(**{name: np.zeros(rows[name]) for name in Outputs._fields})
    rec = Outputs._make(np.full((nsamples,) + a.shape, np.nan) for a in out)  # field by field
    rec_state = np.full((nsamples, nstate), np.nan)
    return work, out, rec, rec_state


def sample_bytes(model: Model) -> int:
    """Bytes of one output sample: every output buffer's row and the state [bytes]."""
    counts = {kind: model.count(kind) for kind in model.names}
    _, _, rec, rec_state = allocate_for(counts, nstate=model.nstate, nsamples=0)
    return sum(8 * math.prod(a.shape[1:]) for a in rec) + 8 * rec_state.shape[1]


def check_budget(model: Model, max_memory: str | None = None, max_steps: int | str | None = None) -> None:
    """Refuse (ScenarioError) a run whose sample buffers or step count exceed the limits
    (decktow.budget: --max-memory / DECKTOW_MAX_MEMORY, --max-steps / DECKTOW_MAX_STEPS)."""
    from .budget import run_problems
    from .errors import ScenarioError

    try:
        problems = run_problems(
            nsteps=model.nsteps,
            nsamples=model.nsteps // model.stride + 1,
            sample_bytes=sample_bytes(model),
            fixed_bytes=sum(a.nbytes for a in model.arrays),
            dt=model.dt,
            max_memory=max_memory,
            max_steps=max_steps,
        )
    except ValueError as exc:  # a limit that is no size or number
        raise ScenarioError([str(exc)]) from None
    if problems:
        raise ScenarioError(problems)


def _next_span(steps: int, wall: float) -> int:
    """Steps of the next span: SPAN_S of wall time at the speed just measured, growing at most 8x."""
    if wall <= 0.0:
        return 8 * steps
    return max(1, min(8 * steps, int(steps * SPAN_S / wall)))


def run_kernel(model: Model, *, progress: Callable[[int, int], None] | None = None, stop=None, events="auto"):
    """Run the compiled RK4 kernel on a model. Returns (rec, rec_state, nsamples, status, element, t_stop).

    The run goes in spans of about SPAN_S wall time (``physics.integrate.rk4_span``; bit-identical to
    one call). Between spans ``progress(steps done, nsteps)`` is called and, if ``stop()`` is true,
    the run ends with status STATUS_INTERRUPTED at the state reached (``t_stop`` [s]). A scenario with
    events (or rope breaking loads) also ends a span at each event's step and applies it there
    (:mod:`decktow.model.events`; one due at the final step also, before that step's outputs, the last
    sample, are recorded again); ``events``, a :class:`decktow.model.events.Schedule` from
    ``schedule_for(model)``, then holds the log (``"auto"``: the model's own schedule, its log not kept).
    """
    from .physics.integrate import rk4_span

    if isinstance(events, str):
        events = schedule_for(model)

    work, out, rec, rec_state = allocate(model)
    arrays = model.arrays
    if events is not None:
        arrays = events.arrays
        work = work._replace(event_f=events.event_f, event_i=events.event_i)
    y0 = model.y0 if events is None else events.y0
    args = (arrays, y0, 0.0, model.dt, model.nsteps, model.stride, work, out, rec, rec_state)
    first, span = 0, FIRST_SPAN
    while True:
        last = min(model.nsteps, first + span)
        if events is not None:  # the state of step `first`: the start state, or where the last span left it
            events.apply_timed(first, y0 if first == 0 else work.rk4_stages[0])
            due = events.next_step(first)
            last = last if due is None else min(last, due)
        t0 = time.perf_counter()
        ns, status, element, t_stop = rk4_span(*args, first, last)
        if status == SYS.STATUS_EVENT:  # a condition held at the start of a step: apply it, go on from there
            first = int(round(t_stop / model.dt))
            events.apply_condition(element, first, out, y0 if first == 0 else work.rk4_stages[0])
            continue
        span = _next_span(last - first, time.perf_counter() - t0)
        if status == SYS.STATUS_OK and last == model.nsteps and events is not None and events.due(last):
            first = last  # an event at the final step: applied, then that step's outputs again (the last sample)
            continue
        if status != SYS.STATUS_OK or last == model.nsteps:
            break
        first = last
        if progress is not None:
            progress(first, model.nsteps)
        if stop is not None and stop():
            status = STATUS_INTERRUPTED
            break
    return rec, rec_state, int(ns), int(status), int(element), float(t_stop)


@contextlib.contextmanager
def _sigint_stops():
    """While the kernel runs, SIGINT (Ctrl-C) sets a flag the spans check (yields ``stop``); before the
    first span (numba compiling or loading the kernel) it raises KeyboardInterrupt as usual. Only in
    the main thread and where SIGINT is not ignored; elsewhere ``stop`` is never true."""
    state = {"hit": False, "running": False}

    def handler(signum, frame):
        if not state["running"]:
            raise KeyboardInterrupt
        state["hit"] = True

    if threading.current_thread() is not threading.main_thread() or signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        yield state, lambda: False  # not the main thread, or SIGINT ignored (a job started with & by a shell)
        return
    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield state, lambda: state["hit"]
    finally:
        signal.signal(signal.SIGINT, previous)


def _warm(model: Model) -> bool:
    """Compile the kernel, or load it (its native entry, or numba's cache): a span of no step. True when
    numba compiled it (its own count of cache misses grew), False when it was loaded."""
    from .physics._jit import cache_misses
    from .physics.integrate import rk4_span

    misses = cache_misses(rk4_span)
    work, out, rec, rec_state = allocate_for(
        {kind: model.count(kind) for kind in model.names}, nstate=model.nstate, nsamples=1
    )
    rk4_span(model.arrays, model.y0, 0.0, model.dt, max(model.nsteps, 1), model.stride, work, out, rec, rec_state, 0, 0)
    return cache_misses(rk4_span) > misses


def simulate(
    scenario: Scenario | Model | str | Path = "three-winch",
    overrides: list[str] | None = None,
    *,
    progress: Callable[[int, int], None] | None = None,
    interruptible: bool = False,
    max_memory: str | None = None,
    max_steps: int | str | None = None,
) -> Result:
    """Simulate a scenario (a Scenario, a preset name or a TOML path), or a compiled Model.

    Parameters
    ----------
    scenario : Scenario, Model, str or Path
        A Model (:func:`decktow.model.compile.compile_model`) is run as compiled: a caller that checked
        it first (``decktow run``'s budget check) compiles once. ``overrides`` do not apply to it.
    progress : callable, optional
        ``progress(steps done, steps in all)``, called about every 0.1 s of kernel time.
    interruptible : bool
        Ctrl-C (SIGINT, main thread) stops the run within about 0.1 s: the Result holds the samples up
        to then, ``complete`` False and status ``interrupted``. Ctrl-C before the first step (while
        numba compiles) raises KeyboardInterrupt.
    max_memory, max_steps : optional
        Limits of the run's budget (:mod:`decktow.budget`); a run over them is refused (ScenarioError)
        before it allocates or computes anything.

    Returns
    -------
    Result
        ``.data`` (xarray.Dataset with units), ``.summary`` (dict), ``.complete``, ``.message``.
    """
    if isinstance(scenario, Model):
        if overrides:
            raise ValueError(
                "simulate(model, overrides): a compiled Model takes no overrides; apply them to its scenario"
            )
        model, sc = scenario, scenario.scenario
    else:
        sc = load_scenario(scenario, overrides)
        model = compile_model(sc)
    check_budget(model, max_memory, max_steps)
    from .physics._jit import loaded
    from .physics.integrate import rk4_span

    first_call = not loaded(rk4_span)  # this call compiles the kernel or loads it
    t0 = time.perf_counter()
    compiled, warm_s = False, 0.0
    with _sigint_stops() if interruptible else contextlib.nullcontext(({}, None)) as (state, stop):
        if first_call:
            compiled = _warm(model)  # compile or load: Ctrl-C here raises KeyboardInterrupt
            warm_s = time.perf_counter() - t0
        state["running"] = True
        events = schedule_for(model)
        rec, rec_state, ns, status, element, t_stop = run_kernel(model, progress=progress, stop=stop, events=events)
    wall = time.perf_counter() - t0
    result = _result(sc, model, rec, rec_state, ns, status, element, t_stop, wall, first_call, events)
    result.kernel_compiled, result.kernel_load_s = compiled, warm_s
    return result


def run_outcome(model: Model, status: int, element: int, t_stop: float) -> tuple[bool, str, dict]:
    """How a kernel run ended: (complete, message, attributes). The message is results.nc's ``status``
    ("complete", or when and why the run stopped, naming the element); the attributes are ``run_status``
    (summary.json's status) and, after an overturn, ``overturned_body`` and ``overturned_time_s`` [s].
    One place for ``decktow run`` and an operability realisation."""
    complete = status == SYS.STATUS_OK
    if complete:
        message = "complete"
    elif status == STATUS_INTERRUPTED:
        message = f"run stopped at t = {t_stop:.6g} s: {_STATUS_TEXT[status]}"
    else:
        why = f"{_STATUS_TEXT.get(status, status)} ({model.element_name(element)})"
        message = f"run stopped at t = {t_stop:.6g} s: {why}"
    attrs = {"run_status": _STATUS_NAME.get(status, "diverged")}
    if status == SYS.STATUS_OVERTURNED:
        attrs["overturned_body"] = model.body_names[element % 1000]
        attrs["overturned_time_s"] = float(t_stop)
    return complete, message, attrs


def event_flags(ds, sc, events) -> None:
    """The 0/1 flags of the elements events can remove or add: ``rope_intact`` (time, winch),
    ``tow_bar_intact`` (time, tow_bar), ``tie_down_attached`` (time, tie_down)."""
    t = ds["time"].values
    flags = (
        ("rope_intact", "winch", np.ones(len(sc.winches)), (), ("break",), "rope intact (1) or parted (0)"),
        ("tow_bar_intact", "tow_bar", np.ones(len(sc.tow_bars)), (), ("break",), "tow bar intact (1) or broken (0)"),
        (
            "tie_down_attached",
            "tie_down",
            [0 if c.pretension is None and c.slack_length is None else 1 for c in sc.tie_downs],
            ("attach",),
            ("release", "break"),
            "tie-down chain hooked on (1) or not (0: not attached yet, released or broken)",
        ),
    )
    for name, dim, start, on, off, long_name in flags:
        if dim in ds.dims:
            flag = events.timeline(t, dim, start, on, off)
            ds[name] = (("time", dim), flag, {"units": "1", "long_name": long_name})


def _result(sc, model, rec, rec_state, ns, status, element, t_stop, wall, first_call, events=None) -> Result:
    """The Result of a kernel run: the Dataset, its status and message; with events, their log (the
    ``events`` attribute, JSON) and the flags of :func:`event_flags`."""
    complete, message, attrs = run_outcome(model, status, element, t_stop)
    ds = build_dataset(model, sc, rec, rec_state, ns, complete=complete, message=message)
    ds.attrs.update(attrs)
    if events is not None:
        ds.attrs["events"] = json.dumps(events.log)
        event_flags(ds, sc, events)
    return Result(
        status=ds.attrs["run_status"],
        data=ds,
        scenario=sc,
        model=model,
        complete=complete,
        message=message,
        wall_time_s=wall,
        kernel_first_call=first_call,
    )
