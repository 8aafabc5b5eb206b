"""Capstan winch: Euler-Eytelwein holding capacity (winch paper Eq. 6) and drum dynamics."""

from __future__ import annotations

import math

from ._jit import _JIT, _STAGE, njit
from .body import add_load, pose_of
from .control import pid
from .frames import matTvec, matvec, vadd, vcross, vdot, vnorm, vscale, vsub
from .rope import rope_tension
from .ship import deck_point

# winches (rope + capstan + drum + controller) ------------------------------------------------
(
    WF_DX,
    WF_DY,
    WF_DZ,
    WF_AX,
    WF_AY,
    WF_AZ,
    WF_EA,
    WF_TAU,
    WF_TAIL,
    WF_MEQ,
    WF_SPEED,
    WF_TENSION_MOTOR,
    WF_KP,
    WF_KI,
    WF_KD,
    WF_TF,
    WF_FMAX,
    WF_CAPACITY,
    WF_VMAX,
    WF_MIN_FREE,
    WF_DECEL,
    WF_BRAKE_TAU,
    WF_INTACT,
    WF_DRUM,
) = range(24)
# WF_INTACT: 1.0 while the rope holds, 0.0 once it has parted (a break event, model/events.py); WF_DRUM: the
# drum's mode, DRUM_CONTROLLED (its controller drives it), DRUM_HELD (braked) or DRUM_FREE (released)
WF_N = 24
DRUM_CONTROLLED, DRUM_HELD, DRUM_FREE = 0.0, 1.0, 2.0
WI_BODY, WI_STATE, WI_MODE = 0, 1, 2
WI_N = 3
WINCH_MODE_SPEED, WINCH_MODE_TENSION = 0, 1
WINCH_STATES = ["free_length", "drum_speed", "pid_integral", "pid_filter"]
WINCH_NSTATE = len(WINCH_STATES)
# outputs per winch
WO_TENSION, WO_SLIP, WO_FREE_LENGTH, WO_DRUM_SPEED, WO_MOTOR, WO_LENGTH, WO_END_OF_TRAVEL = range(7)
WO_N = 7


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


@njit(**_STAGE)  # inlined: as a call it cost the winch baseline about 4 %
def end_of_travel_brake(drum_acc, drum_speed, free_length, min_free_length, deceleration, brake_time):
    """Drum acceleration under the end-of-travel brake [m/s^2] and whether the brake governs it.

    The brake keeps the drum's reel-in speed below the speed from which it stops at the deceleration
    a_b exactly where the free rope length reaches its minimum L_min:
    ``v_lim = sqrt(2 a_b (L0 - L_min))`` (0 for L0 <= L_min). The brake's command tracks it with time
    constant tau_b: ``a_cmd = (v_lim - v_d) / tau_b``. Above L_min the drum takes the smaller of its own
    acceleration (motor, rope, capstan) and a_cmd, so the brake acts only when the drum would outrun
    the stopping profile (the governed drum decelerates at about a_b and stops within about a_b tau_b^2 of
    L_min); at or below L_min it holds the drum both ways (``a_cmd = -v_d / tau_b``, the motor off).
    The law is continuous in the state above L_min (no latch to switch inside an RK4 step).

    Parameters
    ----------
    drum_acc : float
        The drum's acceleration without the brake (drum_acceleration) [m/s^2].
    drum_speed : float
        v_d, reel-in positive [m/s].
    free_length, min_free_length : float
        L0 and L_min [m].
    deceleration : float
        a_b [m/s^2], > 0.
    brake_time : float
        tau_b [s], > 0.

    Returns
    -------
    (acceleration, governed) : (float, float)
        [m/s^2]; 1.0 while the brake sets the drum's acceleration.

    References
    ----------
    Not in the winch paper (its move ends at 45 s): docs/assumptions.md, "End of travel".
    """
    gap = free_length - min_free_length
    if gap <= 0.0:
        return -drum_speed / brake_time, 1.0
    # a_cmd < drum_acc  <=>  sqrt(2 a_b gap) < w = v_d + tau_b drum_acc: no square root unless it governs
    w = drum_speed + brake_time * drum_acc
    if w <= 0.0 or 2.0 * deceleration * gap >= w * w:
        return drum_acc, 0.0
    return (math.sqrt(2.0 * deceleration * gap) - drum_speed) / brake_time, 1.0


# --- stage function of the right-hand side (physics/system.py) --------------------------------------


@njit(**_STAGE)
def winch_stage(active, y, dy, winch_f, winch_i, ship, deck, pose, body_rhs, winch_out, record):
    """Every winch: rope (Eq. 7), capstan (Eq. 6), drum, PID (section 2.3); loads the rope on its body.

    ``active``: traction has started (before it, the drums hold still and the motors are off).
    """
    Rs, Os, Vs, ws, Od, n = deck
    for k in range(winch_f.shape[0]):
        wf = winch_f[k]
        b = winch_i[k, WI_BODY]
        R, r, v, w = pose_of(pose, b)
        s = winch_i[k, WI_STATE]
        free_length = y[s]
        drum_speed = y[s + 1] if active else 0.0
        drum_mode = wf[WF_DRUM]
        if drum_mode != DRUM_CONTROLLED:  # held: it stands; free: it runs also before traction starts
            drum_speed = y[s + 1] if drum_mode == DRUM_FREE else 0.0
        att = (wf[WF_AX], wf[WF_AY], wf[WF_AZ])
        pa = vadd(r, matvec(R, att))
        va = vadd(v, matvec(R, vcross(w, att)))
        pwch, vwch = deck_point(ship, Rs, Os, ws, Vs, (wf[WF_DX], wf[WF_DY], wf[WF_DZ]))
        d = vsub(pa, pwch)
        length = vnorm(d)
        e = vscale(d, 1.0 / length)
        length_rate = vdot(e, vsub(va, vwch))
        if wf[WF_INTACT] == 0.0:  # parted: no force, the winch's states held (its free end is not modelled)
            for i in range(WINCH_NSTATE):
                dy[s + i] = 0.0
            if record:
                o = winch_out[k]
                o[WO_TENSION], o[WO_SLIP], o[WO_FREE_LENGTH] = 0.0, 0.0, free_length
                o[WO_DRUM_SPEED], o[WO_MOTOR], o[WO_LENGTH], o[WO_END_OF_TRAVEL] = 0.0, 0.0, length, 0.0
            continue
        trial, kr, cr = rope_tension(length, length_rate, free_length, -drum_speed, wf[WF_EA], wf[WF_TAU])
        # capacity F2 exp(mu alpha), precomputed by model.compile (Eq. 6)
        tension, free_rate, slipping = capstan_rope(
            trial, length_rate, drum_speed, length, free_length, kr, cr, wf[WF_CAPACITY]
        )
        f_b = matTvec(R, vscale(e, -tension))
        add_load(body_rhs[b], f_b, vcross(att, f_b))
        motor = 0.0
        d_int = 0.0
        d_filt = 0.0
        drum_acc = 0.0
        governed = 0.0
        if drum_mode != DRUM_CONTROLLED:  # held: the drum stands (the rope a fixed-length link while it grips);
            if drum_mode == DRUM_FREE:  # free: no motor, the drum runs against the rope and its tail tension
                drum_acc = drum_acceleration(0.0, tension, wf[WF_TAIL], wf[WF_MEQ])
        elif active:
            if winch_i[k, WI_MODE] == WINCH_MODE_SPEED:
                err = wf[WF_SPEED] + length_rate  # set reel-in speed - traction-point speed (Eq. 24)
                motor, d_int, d_filt = pid(
                    err, y[s + 2], y[s + 3], wf[WF_KP], wf[WF_KI], wf[WF_KD], wf[WF_TF], wf[WF_FMAX]
                )
            else:
                motor = wf[WF_TENSION_MOTOR]  # constant pull (schema: tension <= max_force)
            available = motor_speed_limit(motor, drum_speed, wf[WF_VMAX])  # the drive's torque-speed envelope
            if available != motor and d_int * motor > 0.0:
                d_int = 0.0  # anti-windup: the envelope caps the pull the error asks for
            motor = available
            drum_acc = drum_acceleration(motor, tension, wf[WF_TAIL], wf[WF_MEQ])
            drum_acc, governed = end_of_travel_brake(
                drum_acc, drum_speed, free_length, wf[WF_MIN_FREE], wf[WF_DECEL], wf[WF_BRAKE_TAU]
            )
            if governed > 0.0:
                # the motor and brake's net pull that gives the drum the brake's acceleration; no PID wind-up
                motor = wf[WF_MEQ] * drum_acc + tension - wf[WF_TAIL]
                d_int = 0.0
        dy[s] = free_rate
        dy[s + 1] = drum_acc
        dy[s + 2] = d_int
        dy[s + 3] = d_filt
        if record:
            o = winch_out[k]
            o[WO_TENSION], o[WO_SLIP], o[WO_FREE_LENGTH] = tension, slipping, free_length
            o[WO_DRUM_SPEED], o[WO_MOTOR], o[WO_LENGTH] = drum_speed, motor, length
            o[WO_END_OF_TRAVEL] = governed
