"""The force laws of the MuJoCo check, written again from the papers and docs/assumptions.md.

Plain Python on tuples (numpy is slow on 3-element arrays; a rotation R is row-major, 9 floats); nothing
is imported from ``decktow.physics``: an error in decktow's kernel is not copied here. Each law is a
small pure function with its equation, [units] and References; :mod:`.plant` applies them per element.
"""

from __future__ import annotations

import math

import numpy as np

GRAVITY = 9.80665  # [m/s^2], the kernel's value (docs/assumptions.md, "Gravity")
ROLLING_SIGN_SPEED = 0.1  # [m/s] v0 of the rolling-resistance sign regularisation (docs/assumptions.md)
PATH_PROGRESS_GAIN = 5.0  # [1/s] pull of u toward the nearest point (docs/assumptions.md, "Path following")


# small 3-vector functions on tuples (numpy is slow on 3-element arrays; R is row-major, 9 floats)


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _sc(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cr(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _mv(R, v):  # R v
    return (
        R[0] * v[0] + R[1] * v[1] + R[2] * v[2],
        R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
        R[6] * v[0] + R[7] * v[1] + R[8] * v[2],
    )


def _mtv(R, v):  # R^T v
    return (
        R[0] * v[0] + R[3] * v[1] + R[6] * v[2],
        R[1] * v[0] + R[4] * v[1] + R[7] * v[2],
        R[2] * v[0] + R[5] * v[1] + R[8] * v[2],
    )


def _norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def ship_kinematics(ship, t):
    """Ship attitude, rotation-centre position/velocity and angular velocity at time t.

    ``phi = phi0 sin(2 pi t / T_phi + eta_phi)``, likewise theta (pitch) and z (heave); the deck
    axes are turned by ``R_s = A_x(phi) A_y(theta)`` (Cardan, roll then pitch) and the rotation
    centre sits at (0, 0, z). The angular velocity of ``A_x(phi) A_y(theta)`` is
    ``omega_s = dphi/dt e_x + dtheta/dt A_x(phi) e_y = (dphi/dt, dtheta/dt cos phi, dtheta/dt sin phi)``
    (frame components).

    Parameters
    ----------
    ship : Scenario.ship
        roll / pitch amplitude [rad], period [s], phase [rad]; heave amplitude [m], period [s], phase [rad].
    t : float
        Time [s].

    Returns
    -------
    R_s : 9-tuple
        Deck axes -> frame rotation, row-major [-].
    origin, origin_velocity : 3-tuple
        Ship rotation centre [m] and its velocity [m/s].
    omega : 3-tuple
        Ship angular velocity, frame components [rad/s].

    References
    ----------
    Winch paper (Nan et al. 2025), section 2.1.4, Eq. 11 (harmonic motions)
    and section 2.2.2, Eq. 17 (Cardan matrix).
    """

    def harm(h):
        w = 2.0 * math.pi / h.period
        a = w * t + h.phase
        return h.amplitude * math.sin(a), h.amplitude * w * math.cos(a)

    phi, dphi = harm(ship.roll)
    th, dth = harm(ship.pitch)
    z, dz = harm(ship.heave)
    cp, sp, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
    # A_x(phi) A_y(theta) = [[ct, 0, st], [sp st, cp, -sp ct], [-cp st, sp, cp ct]]
    R = (ct, 0.0, st, sp * st, cp, -sp * ct, -cp * st, sp, cp * ct)
    return R, (0.0, 0.0, z), (0.0, 0.0, dz), (dphi, dth * cp, dth * sp)


def table_kinematics(table, rate, t):
    """Six-DOF ship kinematics from a motion table (irregular or measured seas, decktow.sea).

    Row ``j = round(t rate)`` (clamped to the table) holds the reference point's x, y, z [m], roll
    phi, pitch theta, yaw psi [rad] and their rates. The ship axes are turned by
    ``R_s = A_z(psi) A_x(phi) A_y(theta)``; its angular velocity, frame components, is
    ``omega_s = dpsi/dt e_z + A_z(psi) (dphi/dt e_x + dtheta/dt A_x(phi) e_y)``.

    Returns the same four tuples as :func:`ship_kinematics`.

    References
    ----------
    docs/sea.md and docs/assumptions.md, "Real seas" (the attitude's order of rotations); the
    angular velocity of a product of rotations, e.g. Goldstein, *Classical Mechanics*, section 4.9.
    """
    j = min(max(int(math.floor(t * rate + 0.5)), 0), len(table) - 1)
    x, y, z, phi, th, psi, dx, dy, dz, dphi, dth, dpsi = (float(v) for v in table[j])
    cp, sp, ct, st, cs, ss = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th), math.cos(psi), math.sin(psi)
    A = (ct, 0.0, st, sp * st, cp, -sp * ct, -cp * st, sp, cp * ct)  # A_x(phi) A_y(theta)
    Z = (cs, -ss, 0.0, ss, cs, 0.0, 0.0, 0.0, 1.0)  # A_z(psi)
    R = tuple(sum(Z[3 * r + k] * A[3 * k + c] for k in range(3)) for r in range(3) for c in range(3))
    w = _mv(Z, (dphi, dth * cp, dth * sp))
    return R, (x, y, z), (dx, dy, dz), (w[0], w[1], w[2] + dpsi)


def deck_material_velocity(origin, origin_velocity, omega, p):
    """Velocity [m/s] of the deck material point at frame position p [m]: ``v_O + omega_s x (p - O)``.

    References
    ----------
    Rigid-ship kinematics of winch paper section 2.1.4 (the deck moves with the ship, Eq. 11).
    """
    return _add(origin_velocity, _cr(omega, _sub(p, origin)))


def wind_force(wind, ship_speed, area, drag_coefficient):
    """Constant horizontal wind force on a body [N], frame components (x, y, 0), applied at the CG.

    Synthetic wind ``V = (V_w cos(psi) - V_ship, V_w sin(psi))`` [m/s] (psi: direction the wind blows
    toward); ``Q = 1676 S (|V|/100)^2`` [N] with S [m^2] (``law = "winch-paper"``) or
    ``Q = 1/2 rho C_d S |V|^2`` [N] (``law = "drag"``, rho [kg/m^3], C_d [-]), along V.

    References
    ----------
    Winch paper, section 2.1.5, Eq. 12; rod paper (Nan et al. 2026),
    section 3.2 (air resistance 1/2 C_d S V^2, with rho as in docs/assumptions.md).
    """
    vx = wind.speed * math.cos(wind.direction) - ship_speed
    vy = wind.speed * math.sin(wind.direction)
    v = math.hypot(vx, vy)
    if v == 0.0 or area == 0.0:
        return (0.0, 0.0, 0.0)
    if wind.law == "winch-paper":
        q = 1676.0 * area * (v / 100.0) ** 2
    else:
        q = 0.5 * wind.air_density * drag_coefficient * area * v * v
    return (q * vx / v, q * vy / v, 0.0)


def strut_force(d1, d1_rate, k_s, c_s):
    """Strut force ``F_s = k_s d1 + c_s dd1/dt`` [N], compression d1 [m] positive, linear both ways.

    In the MuJoCo model this is the slide joint's native spring-damper (joint position q = d1,
    springref 0); this function only evaluates it for the output (works on arrays too).

    References
    ----------
    Winch paper, section 2.1.3, Eq. 8 (k_s [N/m], c_s [N s/m] from Table 1).
    """
    return k_s * d1 + c_s * d1_rate


def tire_normal(compression, compression_rate, k_z, c_z):
    """Unilateral vertical tire force ``F_n = max(0, k_z d2 + c_z dd2/dt)`` if d2 > 0, else 0 [N].

    d2 [m]: tire radius minus the wheel-centre height above the deck; dd2/dt [m/s]; k_z [N/m],
    c_z [N s/m].

    References
    ----------
    Winch paper, section 2.1.3, Eq. 9 (Table 2).
    """
    if compression <= 0.0:
        return 0.0
    f = k_z * compression + c_z * compression_rate
    return f if f > 0.0 else 0.0


def friction_ellipse(deflection, slip_velocity, k, c, capacity):
    """Both horizontal tire forces with their resultant on or inside the friction ellipse.

    Per direction i (longitudinal, lateral) the trial force is ``F*_i = k_i delta_i + c_i v_i``. If
    ``sum (F*_i / C_i)^2 <= 1`` with ``C_i = mu_i F_n`` the tire sticks: ``F_i = -F*_i``,
    ``d delta_i/dt = v_i``. Otherwise the trial vector is shrunk onto the ellipse, ``F_i = -F*_i / rho``
    with ``rho = sqrt(sum (F*_i / C_i)^2)``, and each spring-damper carries its share:
    ``d delta_i/dt = (F*_i / rho - k_i delta_i) / c_i``. With a capacity of 0 in a direction (off the
    ground, or mu = 0 that way) each direction is its own Coulomb slider.

    Arguments are pairs (longitudinal, lateral); returns (F_x, F_y, d delta_x/dt, d delta_y/dt).
    """
    trial = [k[i] * deflection[i] + c[i] * slip_velocity[i] for i in range(2)]
    if capacity[0] <= 0.0 or capacity[1] <= 0.0:  # no friction one way (or off the ground): each on its own
        fx, rx, _ = coulomb_spring_damper(deflection[0], slip_velocity[0], k[0], c[0], capacity[0])
        fy, ry, _ = coulomb_spring_damper(deflection[1], slip_velocity[1], k[1], c[1], capacity[1])
        return fx, fy, rx, ry
    rho = math.sqrt((trial[0] / capacity[0]) ** 2 + (trial[1] / capacity[1]) ** 2)
    if rho <= 1.0:
        return -trial[0], -trial[1], slip_velocity[0], slip_velocity[1]
    held = [trial[i] / rho for i in range(2)]
    rates = [(held[i] - k[i] * deflection[i]) / c[i] for i in range(2)]
    return -held[0], -held[1], rates[0], rates[1]


def coulomb_spring_damper(deflection, slip_velocity, k, c, capacity):
    """Horizontal tire force: spring-damper (k, c) in series with a Coulomb slider of capacity mu F_n.

    The trial force is ``F* = k delta + c v`` with the deflection delta [m] (a state), the contact
    slip velocity v [m/s], k [N/m], c [N s/m]. Sticking (``|F*| <= mu F_n``): ``F = -F*``,
    ``d delta/dt = v``. Sliding: ``F = -sgn(F*) mu F_n`` and ``k delta + c d delta/dt = sgn(F*) mu F_n``
    gives ``d delta/dt = (sgn(F*) mu F_n - k delta) / c``.

    Returns
    -------
    (force [N], d delta/dt [m/s], sliding) : force of the deck on the tire along the direction; the
    lateral slider sliding is the paper's L_y > L_y,max = mu_y F_n / k_y.

    References
    ----------
    Winch paper, section 2.1.3, Eq. 10 and the L_y,max criterion; docs/assumptions.md, "Tires".
    """
    trial = k * deflection + c * slip_velocity
    if abs(trial) <= capacity:
        return -trial, slip_velocity, False
    cap = capacity if trial > 0.0 else -capacity
    return -cap, (cap - k * deflection) / c, True


def wheel_spin_acceleration(f_x, f_n, spin, radius, mu_r, inertia, drive_force=0.0):
    """Wheel spin acceleration ``dOmega/dt = (-R F_x - mu_r F_n R s(Omega R) + F_d R) / J`` [rad/s^2].

    F_x [N]: deck force along the rolling direction; F_n [N]; Omega [rad/s] (forward rolling
    positive); R [m]: the lever arm, the loaded height; mu_r [-]; J [kg m^2]; F_d [N]: drive force on a
    driven wheel (torque F_d R). The sign of the rolling resistance is regularised:
    ``s(x) = x / sqrt(x^2 + v0^2)``, v0 = 0.1 m/s.

    References
    ----------
    Not in the winch paper: docs/assumptions.md, "Tires" (free-rolling wheel with rolling resistance)
    and "Drive" (rod paper section 3.4: F_q applied as a wheel torque F R).
    """
    x = spin * radius
    rolling = mu_r * f_n * radius * x / math.sqrt(x * x + ROLLING_SIGN_SPEED**2)
    return (-radius * f_x - rolling + drive_force * radius) / inertia


def rope_trial_tension(length, length_rate, free_length, drum_speed, ea, tau):
    """Rope tension if the rope moves with the drum: ``T* = k (L - L0) + c (dL/dt + v_d)`` [N].

    ``k = EA / L0`` [N/m] (EA [N]), ``c = tau k`` [N s/m] (tau [s]); L, L0 [m]; dL/dt [m/s]; v_d [m/s]
    drum reel-in speed (dL0/dt = -v_d while the rope grips). Returns (T*, k, c).

    References
    ----------
    Winch paper, section 2.1.2 (2), Eq. 7 (F = k dL + c d(dL)/dt); docs/assumptions.md, "Ropes".
    """
    k = ea / free_length
    c = tau * k
    return k * (length - free_length) + c * (length_rate + drum_speed), k, c


def capstan(trial, length, length_rate, free_length, drum_speed, k, c, capacity):
    """Tension-only rope on a capstan of capacity ``F1 = F2 exp(mu alpha)`` [N].

    Slack (T* <= 0): T = 0, dL0/dt = -v_d. Gripping (T* <= F1): T = T*, dL0/dt = -v_d. Slipping:
    T = F1 and the rope pays out so that ``k (L - L0) + c (dL/dt - dL0/dt) = F1``:
    ``dL0/dt = dL/dt - (F1 - k (L - L0)) / c``. Returns (T [N], dL0/dt [m/s], slipping).

    References
    ----------
    Winch paper, section 2.1.2 (1), Eqs. 3-6 (Euler-Eytelwein) and Eq. 7; docs/assumptions.md, "Ropes".
    """
    if trial <= 0.0:
        return 0.0, -drum_speed, False
    if trial <= capacity:
        return trial, -drum_speed, False
    return capacity, length_rate - (capacity - k * (length - free_length)) / c, True


def winch_pid(error, integral, filtered, kp, ki, kd, t_f, limit):
    """Winch motor pull ``u = kp e + ki int(e) + kd (e - e_f) / T_f``, clamped to +-limit [N].

    e [m/s]: set reel-in speed minus the traction point's speed toward the winch (Eq. 24);
    int(e) [m] and e_f [m/s] (``de_f/dt = (e - e_f) / T_f``, T_f [s]) are states; kp [N s/m],
    ki [N/m], kd [N s^2/m]. Anti-windup: the integral stops while u is clamped in the direction of e.
    Returns (u [N], d int/dt [m/s], de_f/dt [m/s^2]).

    References
    ----------
    Winch paper, section 2.3, Eqs. 23-24; docs/assumptions.md, "Winch control".
    """
    deriv = (error - filtered) / t_f
    u = kp * error + ki * integral + kd * deriv
    dint = error
    if u > limit:
        u = limit
        if error > 0.0:
            dint = 0.0
    elif u < -limit:
        u = -limit
        if error < 0.0:
            dint = 0.0
    return u, dint, deriv


def motor_envelope(motor, drum_speed, no_load_speed):
    """Motor pull the drive gives at drum surface speed v_d [N]: full below v_max / 2 in the pull's direction,
    linear to zero at v_max, zero beyond; full against the pull's direction.

    References
    ----------
    docs/assumptions.md, "Winch control" (`max_line_speed`).
    """
    along = drum_speed * math.copysign(1.0, motor) if motor != 0.0 else drum_speed
    return motor * min(1.0, max(0.0, 2.0 - 2.0 * along / no_load_speed))


def drum_acceleration(motor, tension, tail, equivalent_mass):
    """Drum surface acceleration ``dv_d/dt = (F_m - (T - F2)) / (J / r^2)`` [m/s^2], reel-in positive.

    F_m [N] motor pull at the drum surface, T [N] rope tension, F2 [N] tail tension, J / r^2 [kg].

    References
    ----------
    docs/assumptions.md, "Ropes" (the drum carries tight minus tail tension) and the drum values.
    """
    return (motor - (tension - tail)) / equivalent_mass


def drive_force_rate(setpoint, speed, integral, speed_f, force, available, kp, ki, kd, t_f):
    """Tractor drive: ``dF_q/dt = kp e + ki int(e) - kd dv_f/dt`` [N/s] with e = v_set - v [m/s].

    The derivative acts on the measured speed filtered by ``dv_f/dt = (v - v_f) / T_f`` [m/s^2] (no
    kick on a set-point step); kp [N/m], ki [N/(m s)], kd [N s/m]. Anti-windup: dF_q/dt = 0 while
    |F_q| >= sum(mu_x F_n) of the driven tires (``available`` [N]) and u pushes further out; the
    integral then also stops if e does. Returns (dF_q/dt, d int/dt, dv_f/dt).

    References
    ----------
    Rod paper, section 3.4 ("u(t) ... is the first derivative of the driving force"), Fig. 6;
    docs/assumptions.md (rod), "Drive".
    """
    e = setpoint - speed
    dvf = (speed - speed_f) / t_f
    u = kp * e + ki * integral - kd * dvf
    dint = e
    if force >= available and u > 0.0:
        u = 0.0
        if e > 0.0:
            dint = 0.0
    elif force <= -available and u < 0.0:
        u = 0.0
        if e < 0.0:
            dint = 0.0
    return u, dint, dvf


# the end-of-travel brake's tracking time [s]: docs/assumptions.md, "End of travel" (0.05 s, assumed)
END_OF_TRAVEL_BRAKE_TIME = 0.05


def drum_with_end_stop(dacc, vd, free, free_min, decel, t_b):
    """Drum acceleration [m/s^2] with the end-of-travel brake, and 1.0 while the brake sets it.

    Reel-in speeds above ``sqrt(2 a (L0 - L_min))`` (the speed from which the drum stops at a exactly at
    L_min) are braked toward it with time constant t_b; at L0 <= L_min the drum is held (its speed
    decays to 0 in both directions, the motor is overridden).

    References
    ----------
    docs/assumptions.md, "End of travel" (not in the winch paper).
    """
    if free <= free_min:
        return -vd / t_b, 1.0
    braking = (math.sqrt(2.0 * decel * (free - free_min)) - vd) / t_b
    return (braking, 1.0) if braking < dacc else (dacc, 0.0)


def arc_length_to_end(points, u, intervals=32):
    """Arc length [m] from u to the curve's end, negative past it (the curve continues along its end
    tangent); composite Simpson on |P'| (deck axes, [m]).

    References
    ----------
    docs/assumptions.md, "End of travel"; winch paper Eq. 25.
    """
    if u >= 1.0:
        _, _, dx, dy = bezier(points, 1.0)
        return -(u - 1.0) * math.hypot(dx, dy)
    lo = max(u, 0.0)
    h = (1.0 - lo) / intervals
    total = 0.0
    for j in range(intervals + 1):
        _, _, dx, dy = bezier(points, lo + j * h)
        w = 1.0 if j in (0, intervals) else (4.0 if j % 2 else 2.0)
        total += w * math.hypot(dx, dy)
    length = total * h / 3.0
    if u < 0.0:
        _, _, dx, dy = bezier(points, 0.0)
        length -= u * math.hypot(dx, dy)
    return length


def bezier(points, u):
    """Point P(u) and tangent P'(u) [m] of the Bezier curve of the control points (deck axes, [m]).

    ``P(u) = sum_i C(n, i) u^i (1 - u)^(n - i) P_i``,
    ``P'(u) = n sum_i C(n-1, i) u^i (1-u)^(n-1-i) (P_{i+1} - P_i)``; outside [0, 1] the curve continues
    along its end tangent. Returns (x, y, dx/du, dy/du).

    References
    ----------
    Winch paper, section 2.4, Eqs. 25-27; docs/assumptions.md, "Path following".
    """
    n = len(points) - 1
    uc = min(1.0, max(0.0, u))
    x = y = dx = dy = 0.0
    for i in range(n + 1):
        b = math.comb(n, i) * uc**i * (1.0 - uc) ** (n - i)
        x += b * points[i][0]
        y += b * points[i][1]
        if i < n:
            bd = n * math.comb(n - 1, i) * uc**i * (1.0 - uc) ** (n - 1 - i)
            dx += bd * (points[i + 1][0] - points[i][0])
            dy += bd * (points[i + 1][1] - points[i][1])
    return x + (u - uc) * dx, y + (u - uc) * dy, dx, dy


def path_progress_rate(curve, pos, vel, gain=PATH_PROGRESS_GAIN):
    """``du/dt = (v . P'(u) + g (r - P(u)) . P'(u)) / |P'(u)|^2`` [1/s].

    curve = bezier(points, u); r [m], v [m/s]: CG position and velocity relative to the deck, deck
    axes (x, y); g [1/s]: the pull toward the orthogonal foot point.

    References
    ----------
    docs/assumptions.md, "Path following" (u a state; winch paper section 2.4).
    """
    x, y, dx, dy = curve
    t2 = dx * dx + dy * dy
    if t2 < 1e-12:
        return 0.0
    return (vel[0] * dx + vel[1] * dy + gain * ((pos[0] - x) * dx + (pos[1] - y) * dy)) / t2


def pure_pursuit(points, u, curve, pos, heading, lookahead, wheelbase, max_steer):
    """Steering command ``delta = atan(2 l sin(alpha) / L_d)`` [rad], clamped to +-max_steer [rad].

    Target: the curve point at ``u + L_d / |P'(u)|`` (L_d [m]); alpha: angle from the heading (unit,
    deck x-y) to the vector CG -> target (pos [m]); a target behind the body gives sin(alpha) = +-1;
    l [m]: steered-to-fixed-axle distance.

    References
    ----------
    Winch paper, section 2.4 (last paragraph: the vector from the CG to the target point);
    pure pursuit: Coulter, CMU-RI-TR-92-01 (1992); docs/assumptions.md, "Path following".
    """
    speed = math.hypot(curve[2], curve[3])
    tx, ty, _, _ = bezier(points, u + lookahead / max(speed, 1e-9))
    ddx, ddy = tx - pos[0], ty - pos[1]
    dist = math.hypot(ddx, ddy)
    s = 0.0
    if dist > 1e-9:
        s = (heading[0] * ddy - heading[1] * ddx) / dist
        if heading[0] * ddx + heading[1] * ddy < 0.0:
            s = 1.0 if s >= 0.0 else -1.0
    delta = math.atan(2.0 * wheelbase * s / lookahead)
    return max(-max_steer, min(max_steer, delta))


def towbar_force(length, length_rate, free_length, k, c):
    """Tow-bar axial force ``F_g = k (L - L0) + c dL/dt`` [N], tension positive, both ways.

    L, L0 [m], dL/dt [m/s], k [N/m], c [N s/m]. In the MuJoCo model this is the spatial tendon's
    native spring-damper; this function only evaluates it for the output and the self-check.

    References
    ----------
    Rod paper, section 3.2 (F_g = k dL + c dL'), Table 4.
    """
    return k * (length - free_length) + c * length_rate


def chain_tension(length, length_rate, unstretched_length, k, c):
    """Tie-down chain tension [N]: a tension-only spring-damper, ``T = max(0, k (l - l0) + c dl/dt)``
    while the chain is longer than its unstretched length l0, else 0.

    l [m]: distance from the deck fitting to the body fitting; dl/dt [m/s]; l0 [m]; k [N/m]; c [N s/m].
    A slack chain pushes nothing, nor does a taut one whose damper would: the result is never negative.
    The tension pulls the body at its fitting toward the deck fitting (the ship takes the reaction).

    References
    ----------
    Neither paper secures an aircraft: decktow's documented chain model (the ``[[tie_downs]]`` schema and
    the secured-helicopter preset's notes), a tension-only Kelvin-Voigt lashing as in DNV-RP-C205 (2019)
    section 10 on moorings.
    """
    if length <= unstretched_length:
        return 0.0
    t = k * (length - unstretched_length) + c * length_rate
    return t if t > 0.0 else 0.0


def brake_torque(f_x, f_n, spin, radius, mu_r):
    """Torque [N m] a set parking brake puts on its wheel (about e_lat) so that the wheel does not spin.

    The free wheel would accelerate by ``J dOmega/dt = -R F_x - mu_r F_n R s(Omega R)``
    (:func:`wheel_spin_acceleration` without drive); the brake cancels that:
    ``T_b = R F_x + mu_r F_n R s(Omega R)`` and dOmega/dt = 0. The body takes the reaction ``-T_b e_lat``,
    like a drive torque's. A braked wheel starts with Omega = 0 and keeps it, so the rolling term is 0;
    it is kept for the identity. The tire slides as any other beyond mu_x F_n (no brake slip).

    References
    ----------
    decktow's documented gear model (``brake = true`` on a gear: "the wheel does not spin; the brake
    carries the tire's torque"); the torque balance of docs/assumptions.md, "Tires".
    """
    x = spin * radius
    return radius * f_x + mu_r * f_n * radius * x / math.sqrt(x * x + ROLLING_SIGN_SPEED**2)


def _static_strut_loads(body, gravity):
    """Strut load F_j [N] of each gear parked on a level deck with the CG at ``cg_height`` (see
    :func:`static_strut_geometry`)."""
    x = np.array([g.position[0] for g in body.gears])
    y = np.array([g.position[1] for g in body.gears])
    ks = np.array([g.strut_stiffness for g in body.gears])
    kz = np.array([g.tire.vertical_stiffness for g in body.gears])
    keff = ks * kz / (ks + kz)
    A = np.array(
        [
            [keff.sum(), (keff * y).sum(), (keff * x).sum()],
            [(keff * y).sum(), (keff * y * y).sum(), (keff * x * y).sum()],
            [(keff * x).sum(), (keff * x * y).sum(), (keff * x * x).sum()],
        ]
    )
    a, b, c = np.linalg.solve(A, [body.mass * gravity, 0.0, 0.0])
    return keff * (a + b * y + c * x)


def static_strut_geometry(body, gravity=GRAVITY):
    """Strut-top height z0 [m] (body axes, from the CG) of each gear at zero compression.

    Parked on a level deck with the CG at ``cg_height`` h: strut load F_j of gear j solves
    ``sum F_j = m g``, ``sum F_j x_j = sum F_j y_j = 0`` with ``F_j = k_j (a + b y_j + c x_j)``,
    ``k_j = k_s k_z / (k_s + k_z)`` (a rigid-body deflection; plain statics for three gears); then the
    tire compression is ``(F_j + m_w g) / k_z``, the strut compression ``F_j / k_s`` and
    ``z0 = R - (F_j + m_w g) / k_z - h - F_j / k_s``.

    References
    ----------
    docs/assumptions.md, "Mass and CG" (parked configuration; winch paper Table 1).
    """
    ks = np.array([g.strut_stiffness for g in body.gears])
    kz = np.array([g.tire.vertical_stiffness for g in body.gears])
    r = np.array([g.tire.radius for g in body.gears])
    load = _static_strut_loads(body, gravity)
    return r - static_tire_loads(body, gravity) / kz - body.cg_height - load / ks


def static_tire_loads(body, gravity=GRAVITY):
    """Static load ``F_j + m_w g`` [N] of each tire in the parked configuration (:func:`static_strut_geometry`):
    the brush tire's default nominal load (docs/guides/tire-models.md, "Parameters and defaults")."""
    mw = np.array([g.wheel_mass for g in body.gears])
    return _static_strut_loads(body, gravity) + mw * gravity


def winding_number(polygon, x, y) -> int:
    """Winding number of the closed polygon ``polygon`` ([(x, y), ...] [m]) about the point (x, y) [m]: the
    number of times its boundary turns about the point, by the signed crossings of the ray to +x (Sunday's
    form). Non-zero inside a simple polygon, 0 outside.

    References
    ----------
    Sunday, D. (2001), Inclusion of a point in a polygon (the winding-number algorithm); Hormann, K. and
    Agathos, A. (2001), The point in polygon problem for arbitrary polygons, Comput. Geom. 20, 131-144.
    """
    wn = 0
    n = len(polygon)
    for i in range(n):
        (x1, y1), (x2, y2) = polygon[i], polygon[(i + 1) % n]
        side = (x2 - x1) * (y - y1) - (x - x1) * (y2 - y1)  # > 0: the point left of the edge
        if y1 <= y < y2 and side > 0:
            wn += 1
        elif y2 <= y < y1 and side < 0:
            wn -= 1
    return wn


def zone_friction(zones, x, y, mu_x, mu_y) -> tuple[float, float]:
    """The friction coefficients (mu_x, mu_y) [-] of a tire whose contact point is at deck (x, y) [m]: those
    of the last zone of ``zones`` that holds the point, else the tire's own ``mu_x``, ``mu_y``. A zone is
    ``(polygon, factor, a_x, a_y)``: with ``factor`` true the tire's own values times (a_x, a_y), else
    (a_x, a_y) themselves (docs/assumptions.md, "Deck surfaces")."""
    for polygon, factor, a_x, a_y in reversed(zones):
        if winding_number(polygon, x, y) != 0:
            return (mu_x * a_x, mu_y * a_y) if factor else (a_x, a_y)
    return mu_x, mu_y
