"""Capstan winch: Euler-Eytelwein holding capacity (winch paper Eq. 6) and drum dynamics."""

from __future__ import annotations

import math

from numba import njit

# no allocation inside the kernel: without NRT there are no reference-count operations
_JIT = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", _nrt=False)


@njit(**_JIT)
def capstan_capacity(tail_tension, friction, wrap_angle):
    """Largest tight-side tension the capstan holds without the rope slipping [N].

    Parameters
    ----------
    tail_tension : float
        F2, loose-end (tailing) tension [N].
    friction : float
        mu between rope and capstan groove [-] (paper: 0.5).
    wrap_angle : float
        alpha, angle of wrap [rad].

    Returns
    -------
    float
        ``F1 = F2 exp(mu alpha)`` [N].

    References
    ----------
    Winch paper, section 2.1.2 (1), Eqs. 3-6.
    """
    return tail_tension * math.exp(friction * wrap_angle)


@njit(**_JIT)
def capstan_rope(trial_tension, length_rate, drum_speed, length, free_length, k, c, capacity):
    """Rope tension, free-length rate and slip flag of a rope held by a capstan.

    Parameters
    ----------
    trial_tension : float
        Tension the rope would carry if it moved with the drum [N] (see rope.rope_tension with
        ``free_length_rate = -drum_speed``).
    length_rate : float
        dL/dt [m/s].
    drum_speed : float
        Drum surface reel-in speed v_d [m/s].
    length, free_length : float
        L, L0 [m].
    k, c : float
        Rope stiffness [N/m] and damping [N s/m].
    capacity : float
        Capstan holding capacity F2 exp(mu alpha) [N].

    Returns
    -------
    tension : float
        [N], 0 when slack.
    free_length_rate : float
        dL0/dt [m/s]: -v_d while the rope grips; when the trial tension exceeds the capacity the
        rope slides out so that the tension equals the capacity.
    slipping : float
        1.0 while the rope slips on the capstan.
    """
    if trial_tension <= 0.0:
        return 0.0, -drum_speed, 0.0
    if trial_tension <= capacity:
        return trial_tension, -drum_speed, 0.0
    rate = length_rate - (capacity - k * (length - free_length)) / c
    return capacity, rate, 1.0


@njit(**_JIT)
def drum_acceleration(motor_force, rope_tension, tail_tension, equivalent_mass):
    """Drum surface acceleration d v_d/dt [m/s^2], reel-in positive.

    ``(J / r^2) dv_d/dt = F_motor - (T - F2)``: the capstan carries the tight-minus-loose
    difference; F_motor is the motor torque over the drum radius [N].
    """
    return (motor_force - (rope_tension - tail_tension)) / equivalent_mass


@njit(**_JIT)
def motor_speed_limit(motor_force, drum_speed, max_line_speed):
    """Motor pull [N] the drive can give at drum surface speed v_d: a linear torque-speed envelope.

    ``F = F_cmd * clip(2 (1 - u / v_max), 0, 1)`` with ``u = v_d sign(F_cmd)``: the full commanded pull
    while the drum runs in the pull's direction below half the no-load line speed v_max, falling
    linearly to zero at v_max (a motor's torque-speed curve; a hydraulic drive's flow limit, smoothed
    so that fixed-step RK4 stays stable). Against the pull's direction (a reel-in pull while the drum
    pays out) the full pull holds. Without it a drum whose rope slips on the capstan, loaded only by
    capacity minus tail tension, would speed up without bound.

    Parameters
    ----------
    motor_force : float
        F_cmd, the PID's or the tension set point's motor pull at the drum surface [N].
    drum_speed : float
        v_d, drum surface reel-in speed [m/s].
    max_line_speed : float
        v_max, no-load line speed [m/s], > 0.

    References
    ----------
    Not in the winch paper (its motor model is not given): docs/assumptions.md, "Winch control".
    """
    u = drum_speed if motor_force >= 0.0 else -drum_speed
    share = 2.0 * (1.0 - u / max_line_speed)
    if share >= 1.0:
        return motor_force
    if share <= 0.0:
        return 0.0
    return motor_force * share
