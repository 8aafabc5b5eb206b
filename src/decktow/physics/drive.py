"""Tractor drive: the rod paper's PID on the drive-force rate, per driven body (rod paper section 3.4).

The drive's force F_q is a state; the gear stage (physics/gear.py) shares it over the driven wheels,
caps each share by its traction mu_x Fn and accumulates the available and applied totals in
``drive_sum``, which this stage reads.
"""

from __future__ import annotations

import math

from ._jit import _JIT, _STAGE, njit
from .body import pose_of
from .control import drive_force_rate
from .frames import vdot, vnorm, vscale, vsub
from .path import PI_NPTS, PI_STATE, remaining_length
from .ship import deck_velocity_at

# drives (tractor rear-wheel drive with the rod paper's PID on the drive-force rate) ---------------
# DF_PATH_RATE: a lower bound of |dP/du| on the body's path [m] (elements/path.py), 0 without a path
# DF_STOP_TIME, DF_STOP_SPEED, DF_STOP_DECEL: an emergency stop's start [s] (inf: none), the set point it
# ramps down from [m/s] and its deceleration [m/s^2] (emergency_stop_speed; set by simulate.run_kernel)
(DF_SPEED, DF_KP, DF_KI, DF_KD, DF_TF, DF_SHARE, DF_DECEL, DF_PATH_RATE) = range(8)
DF_STOP_TIME, DF_STOP_SPEED, DF_STOP_DECEL = 8, 9, 10
DF_N = 11
DI_BODY, DI_STATE, DI_PATH = 0, 1, 2  # DI_PATH: the path the drive's body follows (-1: none)
DI_N = 3
DRIVE_STATES = ["drive_force", "pid_integral", "speed_filter"]
DRIVE_NSTATE = len(DRIVE_STATES)
DW_N = 2  # per drive: available traction sum(mu_x Fn) of its wheels (1), applied drive force (1)
# outputs per drive
DO_FORCE, DO_COMMAND, DO_AVAILABLE, DO_SPEED, DO_SETPOINT, DO_PATH_REMAINING = range(6)
DO_N = 6


@njit(**_STAGE)
def drive_reset(drive_sum):
    """Zero the per-drive traction and force sums before the gear stage adds its wheels' shares."""
    for d in range(drive_sum.shape[0]):
        drive_sum[d, 0] = 0.0
        drive_sum[d, 1] = 0.0


@njit(**_JIT)
def end_of_path_speed(speed, remaining, deceleration):
    """Speed set point [m/s] that stops a tractor at its path's end: ``min(v_set, sqrt(2 a s))``.

    ``s`` [m] is the arc length left to the path's end (0 past it), ``a`` [m/s^2] the deceleration.
    A tractor that follows this set point slows at a from the stopping distance v_set^2 / (2 a) before
    the end and stands at the end: a set-point ramp of slope -a timed to reach zero there, written as a
    function of the state (no switch to latch inside an RK4 step). Only a forward set point (> 0) is
    limited.

    References
    ----------
    Not in the rod paper (its move does not reach an end): docs/assumptions.md, "End of travel".
    """
    if speed <= 0.0:
        return speed
    return min(speed, math.sqrt(2.0 * deceleration * max(remaining, 0.0)))


@njit(**_JIT)
def emergency_stop_speed(speed, t, stop_time, stop_speed, deceleration):
    """Speed set point [m/s] of an emergency stop: ``min(v_set, max(0, v_0 - a (t - t_0)))`` from t_0 on.

    The set point falls from v_0 (the set point when the stop was ordered) at the deceleration a to zero;
    the drive's PID follows it with its usual lag, braking through the driven wheels (a negative drive
    force, capped by their traction mu_x Fn), and then holds the tractor at zero speed the same way.
    Before t_0 (inf: no stop ordered) the set point is unchanged.

    References
    ----------
    Not in the rod paper: docs/assumptions.md, "Events".
    """
    if t < stop_time:
        return speed
    return min(speed, max(0.0, stop_speed - deceleration * (t - stop_time)))


@njit(**_STAGE)
def drive_stage(t, active, y, dy, drive_f, drive_i, path_i, path_points, pose, deck, drive_sum, drive_out, record):
    """PID on the drive-force rate of every drive, from the body's travel speed relative to the deck.

    ``active``: traction has started (before it, the set point is zero: the drive holds still). A drive
    whose body follows a path stops at the path's end (end_of_path_speed).
    """
    Rs, Os, Vs, ws, Od, n = deck
    for d in range(drive_f.shape[0]):
        df = drive_f[d]
        R, r, v, w = pose_of(pose, drive_i[d, DI_BODY])
        s = drive_i[d, DI_STATE]
        vrel = vsub(v, deck_velocity_at(Os, Vs, ws, r))
        hx = (R[0], R[3], R[6])
        hd = vsub(hx, vscale(n, vdot(hx, n)))
        speed = vdot(vrel, hd) / vnorm(hd)  # travel speed relative to the deck along the heading
        setpoint = df[DF_SPEED] if active else 0.0
        if t >= df[DF_STOP_TIME]:
            setpoint = emergency_stop_speed(setpoint, t, df[DF_STOP_TIME], df[DF_STOP_SPEED], df[DF_STOP_DECEL])
        p = drive_i[d, DI_PATH]
        remaining = math.nan
        if p >= 0:
            pts = path_points[p]
            npts = path_i[p, PI_NPTS]
            u = y[path_i[p, PI_STATE]]
            # (1 - u) min|P'| is a lower bound of the arc length left: no quadrature while it is long
            far = u < 1.0 and 2.0 * df[DF_DECEL] * (1.0 - u) * df[DF_PATH_RATE] >= setpoint * setpoint
            near = record or (setpoint > 0.0 and not far)
            if near:
                remaining = remaining_length(pts, npts, u)
                setpoint = end_of_path_speed(setpoint, remaining, df[DF_DECEL])
        u, d_int, d_filt = drive_force_rate(
            setpoint, speed, y[s + 1], y[s + 2], y[s], drive_sum[d, 0], df[DF_KP], df[DF_KI], df[DF_KD], df[DF_TF]
        )
        dy[s] = u
        dy[s + 1] = d_int
        dy[s + 2] = d_filt
        if record:
            o = drive_out[d]
            o[DO_FORCE], o[DO_COMMAND], o[DO_AVAILABLE] = drive_sum[d, 1], y[s], drive_sum[d, 0]
            o[DO_SPEED], o[DO_SETPOINT], o[DO_PATH_REMAINING] = speed, setpoint, remaining
