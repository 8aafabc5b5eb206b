"""PID controller (winch paper section 2.3, Eqs. 23-24)."""

from __future__ import annotations

from ._jit import _JIT, njit


@njit(**_JIT)
def pid(error, integral, filtered, kp, ki, kd, filter_time, limit):
    """PID output with a filtered derivative and anti-windup clamping.

    Parameters
    ----------
    error : float
        e(t) = y_s(t) - y(t): set rope speed minus traction-point speed [m/s] (Eq. 24).
    integral : float
        Integral of e [m] (a state).
    filtered : float
        First-order filtered copy of e [m/s] (a state); the derivative is (e - filtered)/T_f.
    kp, ki, kd : float
        Gains [N s/m], [N/m], [N s^2/m].
    filter_time : float
        T_f, derivative filter time constant [s].
    limit : float
        |u| limit [N] (the motor's rated pull).

    Returns
    -------
    u : float
        kp e + ki int(e) + kd de/dt, clamped to +-limit [N] (Eq. 23).
    d_integral : float
        d(integral)/dt: e, or 0 while saturated in the direction of e (anti-windup).
    d_filtered : float
        d(filtered)/dt [m/s^2].

    References
    ----------
    Winch paper, section 2.3, Eq. 23.
    """
    derivative = (error - filtered) / filter_time
    u = kp * error + ki * integral + kd * derivative
    d_integral = error
    if u > limit:
        u = limit
        if error > 0.0:
            d_integral = 0.0
    elif u < -limit:
        u = -limit
        if error < 0.0:
            d_integral = 0.0
    return u, d_integral, derivative


@njit(**_JIT)
def drive_force_rate(setpoint, speed, integral, speed_filtered, force, available, kp, ki, kd, filter_time):
    """Rate of the tractor's drive force from the rod paper's PID, with traction-limit anti-windup.

    Parameters
    ----------
    setpoint : float
        Commanded travel speed [m/s] (3.6 km/h in the rod paper).
    speed : float
        Measured travel speed: the tractor CG velocity relative to the deck along its heading [m/s].
    integral : float
        Integral of e = setpoint - speed [m] (a state).
    speed_filtered : float
        First-order filtered copy of the measured speed [m/s] (a state).
    force : float
        F_q, the commanded drive force (a state) [N].
    available : float
        Traction the driven tires can carry now, sum of mu_x Fn over them [N].
    kp, ki, kd : float
        Gains [N/m], [N/(m s)], [N s/m]: u is a force rate [N/s].
    filter_time : float
        T_f, filter time constant of the measured-speed derivative [s].

    Returns
    -------
    u : float
        dF_q/dt = kp e + ki int(e) - kd d(speed)/dt [N/s]; 0 while F_q is at the traction limit and
        u would push it further out.
    d_integral : float
        e, or 0 while saturated in the direction of e (anti-windup).
    d_filtered : float
        d(speed_filtered)/dt = (speed - speed_filtered) / T_f [m/s^2].

    Notes
    -----
    The paper's u(t) = kp e + ki int e + kd de/dt is the first derivative of the drive force. The
    derivative is taken on the measured speed (de/dt = -d speed/dt between set-point changes), so a
    set-point step does not kick the force by kd times the step. With the plant M dv/dt = F_q - R,
    the loop is M s^3 + kd s^2 + kp s + ki = 0: the derivative term is what makes it stable
    (Routh: kd kp > M ki).

    References
    ----------
    Rod paper, section 3.4 ("u(t) ... is the first derivative of the driving force"), Fig. 6;
    section 3.2 (F_q = F_g + F_wt).
    """
    error = setpoint - speed
    d_filtered = (speed - speed_filtered) / filter_time
    u = kp * error + ki * integral - kd * d_filtered
    d_integral = error
    if force >= available and u > 0.0:
        u = 0.0
        if error > 0.0:
            d_integral = 0.0
    elif force <= -available and u < 0.0:
        u = 0.0
        if error < 0.0:
            d_integral = 0.0
    return u, d_integral, d_filtered
