"""Tire forces: vertical spring-damper to the deck (Eq. 9) and horizontal stick-slip (Eq. 10).

Each horizontal direction is a spring-damper (k, c) in series with a Coulomb slider of capacity
mu * Fn: the deflection ``delta`` is a state. While the trial force stays inside the cap the
tire sticks and ``d delta/dt`` equals the contact slip velocity; outside it the tire slides, the
force is the cap and ``d delta/dt`` follows from ``k delta + c d delta/dt = +-mu Fn``. The switch is
continuous in the state, so fixed-step RK4 stays accurate across it.
"""

from __future__ import annotations

import math

from numba import njit

from ._jit import _JIT

# Rolling resistance fades to zero below this rolling speed [m/s] (sign regularisation). It makes a
# standstill damping mu_r Fn / v0 on the wheel spin, a fast mode that model.compile's step check
# includes: 0.1 m/s keeps it near 130 1/s for a Table 2 tire at its static load.
ROLLING_SIGN_SPEED = 0.1


@njit(**_JIT)
def tire_normal_force(compression, compression_rate, stiffness, damping):
    """Unilateral vertical tire force Fn [N] (a tire never pulls the deck).

    Parameters
    ----------
    compression : float
        d2, tire radius minus wheel-centre height above the deck [m]; <= 0 means no contact.
    compression_rate : float
        d d2/dt [m/s].
    stiffness : float
        kz [N/m].
    damping : float
        cz [N s/m].

    Returns
    -------
    float
        ``max(0, kz d2 + cz dd2/dt)`` if ``d2 > 0`` else 0 [N].

    References
    ----------
    Winch paper, section 2.1.3, Eq. 9 (Table 2 values).
    """
    if compression <= 0.0:
        return 0.0
    f = stiffness * compression + damping * compression_rate
    return f if f > 0.0 else 0.0


@njit(**_JIT)
def stick_slip(deflection, slip_velocity, stiffness, damping, capacity):
    """Force, deflection rate and slide flag of a spring-damper with a Coulomb cap.

    Parameters
    ----------
    deflection : float
        delta, the tire's horizontal deflection in this direction [m].
    slip_velocity : float
        Velocity of the tire's contact material point relative to the deck [m/s].
    stiffness, damping : float
        k [N/m], c [N s/m] (Table 2: 1e6 N/m, 1e4 N s/m).
    capacity : float
        mu * Fn [N] (0 off the ground).

    Returns
    -------
    force : float
        Force on the tire from the deck [N], ``-(k delta + c d delta/dt)``.
    rate : float
        d delta / dt [m/s].
    sliding : float
        1.0 when the deflection demand ``delta + (c/k) v`` exceeds ``capacity / k`` (for the lateral
        direction this is the paper's sideslip criterion L_y > L_y,max = mu_y Fn / k_ty), else 0.0.

    References
    ----------
    Winch paper, section 2.1.3, Eq. 10 and the L_y,max criterion below it.
    """
    trial = stiffness * deflection + damping * slip_velocity
    if abs(trial) <= capacity:
        return -trial, slip_velocity, 0.0
    cap = capacity if trial > 0.0 else -capacity
    return -cap, (cap - stiffness * deflection) / damping, 1.0


@njit(**_JIT)
def friction_ellipse(dx, dy, vx, vy, kx, cx, ky, cy, cap_x, cap_y):
    """Longitudinal and lateral stick-slip with the resultant limited by the friction ellipse.

    The trial forces are ``T_x = k_x d_x + c_x v_x`` and ``T_y = k_y d_y + c_y v_y`` (Eq. 10). The tire
    sticks while ``(T_x / cap_x)^2 + (T_y / cap_y)^2 <= 1``; beyond, the force is the trial scaled onto the
    ellipse, ``P = T / sqrt(r2)``, and each deflection relaxes so that its spring-damper carries it:
    ``k d + c dd/dt = P``. With one direction at zero this is :func:`stick_slip`.

    Parameters
    ----------
    dx, dy : float
        Deflections [m]. vx, vy : slip velocities of the contact material point [m/s].
    kx, cx, ky, cy : float
        Stiffness [N/m] and damping [N s/m] per direction.
    cap_x, cap_y : float
        mu_x Fn and mu_y Fn [N] (0 off the ground). With either 0 (off the ground, or mu = 0 one way)
        the ellipse degenerates and each direction is :func:`stick_slip` on its own.

    Returns
    -------
    (fx, fy, dx_rate, dy_rate, sliding, sideslip) : the deck's force on the tire [N], deflection rates
    [m/s]; ``sliding`` 1.0 while the resultant is at the ellipse (the tire slides, in the direction of
    the trial force), else 0.0; ``sideslip`` 1.0 while the lateral demand alone exceeds the lateral
    friction, ``|T_y| > mu_y Fn`` (the winch paper's L_y > L_y,max, the same test as
    :func:`stick_slip` makes laterally), else 0.0. A braked or driven wheel skidding lengthwise slides
    without sideslip; ``sideslip`` implies ``sliding``.

    References
    ----------
    The friction ellipse of combined longitudinal and lateral tire force, e.g. Pacejka, Tire and Vehicle
    Dynamics (3rd ed., 2012), section 1.2 / 4.3.2; the winch paper's Eq. 10 caps each direction alone.
    """
    if cap_x <= 0.0 or cap_y <= 0.0:  # off the ground (both 0), or no friction one way (mu = 0): caps apart
        fx, rx, sx = stick_slip(dx, vx, kx, cx, cap_x)
        fy, ry, sy = stick_slip(dy, vy, ky, cy, cap_y)
        return fx, fy, rx, ry, sx if sx > sy else sy, sy
    tx = kx * dx + cx * vx
    ty = ky * dy + cy * vy
    r2 = (tx / cap_x) ** 2 + (ty / cap_y) ** 2
    if r2 <= 1.0:
        return -tx, -ty, vx, vy, 0.0, 0.0
    s = 1.0 / math.sqrt(r2)
    px = tx * s
    py = ty * s
    return -px, -py, (px - kx * dx) / cx, (py - ky * dy) / cy, 1.0, (1.0 if abs(ty) > cap_y else 0.0)


@njit(**_JIT)
def spin_acceleration(longitudinal_force, normal_force, spin_rate, radius, rolling_resistance, spin_inertia):
    """Wheel spin acceleration d Omega/dt [rad/s^2] of a free-rolling wheel.

    ``J dOmega/dt = -R Fx - mu_r Fn R sgn(Omega R)``: the deck's longitudinal force spins the wheel
    up, rolling resistance mu_r Fn acts at the contact. The sign is regularised near standstill as
    ``x / sqrt(x^2 + v0^2)`` with v0 = ROLLING_SIGN_SPEED = 0.1 m/s (an algebraic form: no
    transcendental call).

    Parameters
    ----------
    longitudinal_force : float
        Fx on the tire along its rolling direction [N].
    normal_force : float
        Fn [N].
    spin_rate : float
        Omega, positive rolling forward [rad/s].
    radius : float
        Lever arm of the contact force about the axle [m]: the kernel passes the loaded height
        h = R - d2 of the wheel centre above the deck, the arm it also uses in the slip ``v - h Omega``,
        so that the tire's moment on the wheel and on the body add up exactly.
    rolling_resistance : float
        mu_r [-].
    spin_inertia : float
        J [kg m^2].

    References
    ----------
    Rolling resistance and wheel spin are not in the winch paper; see docs/assumptions.md.
    """
    x = spin_rate * radius
    rr = rolling_resistance * normal_force * radius * x / math.sqrt(x * x + ROLLING_SIGN_SPEED**2)
    return (-radius * longitudinal_force - rr) / spin_inertia
