"""PID controller (winch paper section 2.3, Eqs. 23-24)."""

from __future__ import annotations

from numba import njit

# no allocation inside the kernel: without NRT there are no reference-count operations
_JIT = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", _nrt=False)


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
