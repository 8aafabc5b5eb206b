"""Classic fixed-step RK4 over the whole state vector, with output sampling and divergence stops.

References
----------
Winch paper, section 3: "The set of governing equations was solved using the fourth-order
Runge-Kutta method".
"""

from __future__ import annotations

import math

from ._jit import _JIT, njit
from .system import (
    EI_ARMED,
    EI_COLUMN,
    EI_FIELD,
    EI_OP,
    EI_ROW,
    ELEMENT_STATE,
    EVENT_GE,
    EVENT_GT,
    EVENT_LE,
    STATUS_EVENT,
    STATUS_NONFINITE,
    STATUS_OK,
    rhs,
)

# No allocation and no reference counting (_nrt=False): the caller passes the RK4 scratch in
# work.rk4_stages, and rhs is inlined at its one call site below. A call to rhs passes every array of
# the kernel contract (about 30) as separate arguments, four times a step; inlined, the kernel ran
# 10-15 % faster than with the calls (benchmarks/ab_kernel.py, both baselines, bit-identical), and
# one call site keeps the compile time at that of a separate rhs (12 s against 54 s for four sites).


@njit(**_JIT)
def _copy2(dst, src, i):
    """dst[i] = src for a 3-D sample buffer and a 2-D output block (explicit loops: numba's
    broadcasting setitem costs seconds of compile time)."""
    for a in range(src.shape[0]):
        for b in range(src.shape[1]):
            dst[i, a, b] = src[a, b]


def rk4(model, y0, t0, dt, nsteps, stride, work, out, rec, rec_state):
    """Integrate from ``t0`` [s] for ``nsteps`` steps of ``dt`` [s] in one call; sample every ``stride`` steps.

    The whole run as one span of :func:`rk4_span` (same arguments, ``first = 0``, ``last = nsteps``).
    A Python function, not a second compiled one: a jitted caller of rk4_span compiled the kernel a
    second time (2 min cold on a 2-core AMD EPYC, 2026-12).

    Parameters
    ----------
    model, work, out : system.ModelArrays, system.Work, system.Outputs
        Frozen model arrays (model.compile), scratch (``work.rk4_stages`` (6, nstate) holds the state,
        the four slopes and the trial state) and per-evaluation outputs (see system.rhs).
    y0 : ndarray
        Initial state; not modified.
    rec, rec_state : system.Outputs, ndarray (nsamples, nstate)
        Sample buffers of the outputs and the state, leading dimension ``nsteps // stride + 1``;
        sample i is time t0 + i stride dt.

    Returns
    -------
    (nsamples, status, element, t_stop)
        Samples written (all unless the run stopped early); system.STATUS_* of the stop (STATUS_OK when
        complete); the offending element's code (1000 * kind + index, -1 if none); the time of the last
        good state [s], which is left in ``work.rk4_stages[0]``.
    """
    return rk4_span(model, y0, t0, dt, nsteps, stride, work, out, rec, rec_state, 0, nsteps)


@njit(**_JIT)
def condition_holds(out, event_f, event_i):
    """The first armed condition trigger that holds in this evaluation's outputs (its index), or -1."""
    for e in range(event_i.shape[0]):
        if event_i[e, EI_ARMED] == 0:
            continue
        v = out[event_i[e, EI_FIELD]][event_i[e, EI_ROW], event_i[e, EI_COLUMN]]
        lim = event_f[e, 0]
        op = event_i[e, EI_OP]
        if op == EVENT_GT:
            hit = v > lim
        elif op == EVENT_GE:
            hit = v >= lim
        elif op == EVENT_LE:
            hit = v <= lim
        else:
            hit = v < lim
        if hit:
            return e
    return -1


@njit(**_JIT)
def rk4_span(model, y0, t0, dt, nsteps, stride, work, out, rec, rec_state, first, last):
    """Steps ``first`` .. ``last`` of a run of ``nsteps`` steps (arguments and returns as :func:`rk4`).

    ``first = 0`` starts from ``y0``; a later span goes on from the state the span before left in
    ``work.rk4_stages[0]`` (same ``work``, ``out`` and buffers). A span with ``last < nsteps`` returns
    at the state of step ``last`` with STATUS_OK, before its evaluation, which the next span does
    first: spans of any lengths compute exactly the operations of one call, so the results are
    bit-identical (times are ``t0 + step * dt`` of the run's step count).

    With condition triggers (``work.event_i`` rows, armed), every step's first evaluation records its
    outputs, and the span returns STATUS_EVENT with the trigger's index at the first step whose outputs
    meet one, before the step is taken: the caller applies the event and goes on from that step.
    """
    n = y0.shape[0]
    st = work.rk4_stages
    y, k1, k2, k3, k4, tmp = st[0], st[1], st[2], st[3], st[4], st[5]
    if first == 0:
        for i in range(n):
            y[i] = y0[i]
    t = t0 + first * dt
    isample = (first + stride - 1) // stride  # samples of the steps before this span
    half = 0.5 * dt
    quiet = nsteps < 0  # a run-time False: one compiled signature of rhs for every call
    conditions = work.event_i.shape[0] > 0
    for step in range(first, last + 1):
        t = t0 + step * dt
        if step == last and last < nsteps:  # the span ends here; the next one goes on from y
            return isample, STATUS_OK, -1, t
        t_next = t0 + (step + 1) * dt  # bit-identical to the next step's t: the ship cache hits there
        sample = step % stride == 0
        for stage in range(4):  # one call site: rhs is inlined here once
            ts, src, dst, record = t, y, k1, sample or conditions
            if stage == 1:
                ts, src, dst, record = t + half, tmp, k2, quiet
                for i in range(n):
                    tmp[i] = y[i] + half * k1[i]
            elif stage == 2:
                ts, src, dst, record = t + half, tmp, k3, quiet
                for i in range(n):
                    tmp[i] = y[i] + half * k2[i]
            elif stage == 3:
                ts, src, dst, record = t_next, tmp, k4, quiet
                for i in range(n):
                    tmp[i] = y[i] + dt * k3[i]
            status, element = rhs(ts, src, dst, model, work, out, record, stage == 0)
            if stage == 0:
                if sample:
                    for k in range(len(out)):  # Outputs: 2-D float64 arrays, one per element type
                        _copy2(rec[k], out[k], isample)
                    for i in range(n):
                        rec_state[isample, i] = y[i]
                    isample += 1
                if status != STATUS_OK:
                    return isample, status, element, t
                if conditions:
                    fired = condition_holds(out, work.event_f, work.event_i)
                    if fired >= 0:
                        return isample, STATUS_EVENT, fired, t
                if step == nsteps:
                    return isample, STATUS_OK, -1, t
        bad = -1
        for i in range(n):
            tmp[i] = y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            if not math.isfinite(tmp[i]):
                bad = i
        if bad >= 0:  # keep the last good state
            return isample, STATUS_NONFINITE, ELEMENT_STATE * 1000 + bad, t
        for i in range(n):
            y[i] = tmp[i]
    return isample, STATUS_OK, -1, t
