"""Tire forces: vertical spring-damper to the deck (Eq. 9) and horizontal stick-slip (Eq. 10).

Each horizontal direction is a spring-damper (k, c) in series with a Coulomb slider of capacity
mu * Fn: the deflection ``delta`` is a state. While the trial force stays inside the cap the
tire sticks and ``d delta/dt`` equals the contact slip velocity; outside it the tire slides, the
force is the cap and ``d delta/dt`` follows from ``k delta + c d delta/dt = +-mu Fn``. The switch is
continuous in the state, so fixed-step RK4 stays accurate across it.

The brush model (``tire.model = "brush"``: :func:`brush_tire`, :func:`brush_force`,
:func:`brush_load_factors`) replaces the horizontal law by Pacejka's brush model of the contact patch with a
first-order relaxation in travelled distance and load-dependent stiffness and friction, on the same
deflection states (docs/guides/tire-models.md).
"""

from __future__ import annotations

import math

from ._jit import _JIT, njit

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


# Floor of the load factors of the brush model's stiffness and friction (1 + q dFz): they stay positive at
# any load, continuously (a linear law would turn negative beyond Fz = Fz0 (1 - 1/q) for q < 0).
BRUSH_LOAD_FACTOR_FLOOR = 0.05
# A friction coefficient below this is taken as it in the brush model (theta = C / (3 mu Fz) stays finite):
# a frictionless direction then carries at most 1e-6 Fn.
BRUSH_MIN_FRICTION = 1e-6


@njit(**_JIT)
def brush_load_factors(fn, nominal_load, stiffness_sensitivity, friction_sensitivity):
    """Load factors of the brush model: (Fz / Fz0, stiffness factor g_C, friction factor g_mu) [-].

    ``C(Fz) = C0 (Fz / Fz0) g_C`` and ``mu(Fz) = mu0 g_mu`` with ``g = max(1 + q dfz, floor)``,
    ``dfz = (Fz - Fz0) / Fz0``, the normalised load increment of Pacejka's Magic Formula (Tire and Vehicle
    Dynamics, 3rd ed. 2012, ch. 4; there ``mu = p_D1 (1 + p_D2 dfz)``); floor = BRUSH_LOAD_FACTOR_FLOOR.
    """
    load = fn / nominal_load
    dfz = load - 1.0
    gc = 1.0 + stiffness_sensitivity * dfz
    gm = 1.0 + friction_sensitivity * dfz
    return load, max(gc, BRUSH_LOAD_FACTOR_FLOOR), max(gm, BRUSH_LOAD_FACTOR_FLOOR)


@njit(**_JIT)
def brush_force(a_x, a_y, cap_x, cap_y):
    """Steady-state brush force of the normalised slips ``a = theta s`` with a parabolic pressure [N].

    ``lambda = |(a_x, a_y)|``; below full sliding (``lambda < 1``) ``F_i = -cap_i a_i (3 - 3 lambda + lambda^2)``,
    beyond ``F_i = -cap_i a_i / lambda`` (on the friction ellipse). One direction alone is Pacejka's
    ``F = 3 mu Fz theta s (1 - |theta s| + (theta s)^2 / 3)``, ``theta = C / (3 mu Fz)`` (ch. 3, the brush
    model with a parabolic pressure); combined, ``(F_x / cap_x)^2 + (F_y / cap_y)^2 = (3 lambda - 3 lambda^2 +
    lambda^3)^2 <= 1`` (ch. 3, combined slip). The force is continuous with its slope at ``lambda = 1``.
    Returns (fx, fy, lambda).
    """
    lam = math.sqrt(a_x * a_x + a_y * a_y)
    g = 3.0 - 3.0 * lam + lam * lam if lam < 1.0 else 1.0 / lam
    return -cap_x * a_x * g, -cap_y * a_y * g, lam


@njit(**_JIT)
def brush_tire(u, v, slip_x, slip_y, speed, fn, mux, muy, brush, cx, cy):
    """Transient brush tire through standstill and reversal: forces, deflection rates and flags.

    The contact patch's deflections ``u`` (along the rolling direction) and ``v`` (lateral) [m] lag the slip
    in travelled distance (Pacejka, ch. 7, the single-contact-point transient model):
    ``du/dt = V_sx - |V_x| u / sigma_x`` (and v alike), so at a rolling speed |V_x| a slip step reaches the
    steady state ``u = sigma V_sx / |V_x|`` as a first-order lag of time constant sigma / |V_x|; at standstill
    the patch is a spring of stiffness ``C / sigma`` and a parked tire below mu Fn holds. The transient slips
    ``s = u / sigma`` (practical slip, kappa' and tan alpha') enter the steady brush law (:func:`brush_force`)
    through the demand ``s_d = s + c r / C(Fz)``: the tread damping c acts on the deflection rate r only,
    which is zero in the steady state (a low-speed damping, as Pacejka's low-speed treatment adds, ch. 7-8,
    that changes no steady force). Beyond full sliding of the deflection itself (``lambda_s > 1``) the
    deflection relaxes back to the sliding surface at the rate ``beta = C / (sigma c)``
    (``r -= beta (1 - 1 / lambda_s) u``), so a sliding tire's state stays bounded at standstill, as the paper
    model's series damper.

    Parameters
    ----------
    u, v : float
        Deflection states [m].
    slip_x, slip_y : float
        Slip velocities of the contact material point along the rolling direction and laterally [m/s].
    speed : float
        V_x, the contact point's rolling speed along the rolling direction [m/s] (either sign).
    fn : float
        Normal force [N].
    mux, muy : float
        Friction coefficients at the nominal load [-].
    brush : 7-tuple
        (C_x0 [N], C_y0 [N/rad], sigma_x [m], sigma_y [m], Fz0 [N], q_C, q_mu): slip stiffnesses at the nominal
        load Fz0, relaxation lengths and load sensitivities (:func:`brush_load_factors`).
    cx, cy : float
        Tread damping [N s/m].

    Returns
    -------
    (fx, fy, u_rate, v_rate, sliding, sideslip_force, sideslip_deformation) : forces of the deck on the tire
    [N], deflection rates [m/s]; flags 1.0 when set: ``sliding`` the demand at the friction ellipse
    (lambda >= 1), ``sideslip_force`` the lateral demand alone at full sliding (theta_y |s_d,y| >= 1, the
    analogue of the paper's trial-force test), ``sideslip_deformation`` the lateral deflection alone beyond
    full sliding of the patch (|v| >= sigma_y / theta_y = 3 mu_y Fz sigma_y / C_y, the paper's L_y test).
    Off the ground (Fn = 0) there is no force, the deflections relax at ``C0 / (sigma c)`` and the flags are
    set, as the paper model's.
    """
    c_x0, c_y0, sig_x, sig_y, fz0, q_c, q_mu = brush
    if fn <= 0.0:
        return 0.0, 0.0, -u * c_x0 / (sig_x * cx), -v * c_y0 / (sig_y * cy), 1.0, 1.0, 1.0
    load, gc, gm = brush_load_factors(fn, fz0, q_c, q_mu)
    sx = u / sig_x
    sy = v / sig_y
    # theta = C / (3 mu Fz) with C = C0 (Fz / Fz0) g_C, mu = mu0 g_mu: no division by Fz
    mux = max(mux, BRUSH_MIN_FRICTION)
    muy = max(muy, BRUSH_MIN_FRICTION)
    th_x = c_x0 * gc / (3.0 * mux * gm * fz0)
    th_y = c_y0 * gc / (3.0 * muy * gm * fz0)
    a = abs(speed)
    rx = slip_x - a * sx
    ry = slip_y - a * sy
    lam_s = math.sqrt((th_x * sx) ** 2 + (th_y * sy) ** 2)
    if lam_s > 1.0:  # the deflection beyond full sliding relaxes back to the sliding surface
        back = 1.0 - 1.0 / lam_s
        rx -= c_x0 * gc * load / (sig_x * cx) * back * u
        ry -= c_y0 * gc * load / (sig_y * cy) * back * v
    kx_c = cx / (c_x0 * gc * load)  # c / C(Fz)
    ky_c = cy / (c_y0 * gc * load)
    ax = th_x * (sx + kx_c * rx)
    ay = th_y * (sy + ky_c * ry)
    fx, fy, lam = brush_force(ax, ay, mux * gm * fn, muy * gm * fn)
    sliding = 1.0 if lam >= 1.0 else 0.0
    return fx, fy, rx, ry, sliding, (1.0 if abs(ay) >= 1.0 else 0.0), (1.0 if abs(th_y * sy) >= 1.0 else 0.0)
