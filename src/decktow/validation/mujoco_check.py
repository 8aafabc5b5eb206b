"""An open, repeatable check of decktow's multibody part against MuJoCo (issue 5).

The same :class:`~decktow.scenario.schema.Scenario` is built as a MuJoCo model and integrated by
MuJoCo's own fixed-step RK4, then compared with ``decktow.simulate`` on the decktow output grid.

What MuJoCo does itself (native elements)
-----------------------------------------
- every body (the aircraft; each tractor) is a free body with the scenario's mass, diagonal inertia
  and its CG at the body origin; MuJoCo integrates its pose and velocity (free joint: qvel is the
  linear velocity in the world frame and the angular velocity in the body frame, which is exactly
  decktow's body state, see :func:`_initial_mujoco_state`);
- every gear is a child body on a slide joint along its strut axis, carrying the wheel mass as a
  point mass (MuJoCo needs an inertia: 1e-6 kg m^2 about each axis, ``WHEEL_POINT_INERTIA``); the
  strut spring-damper is the slide joint's own ``stiffness``/``damping`` with ``springref = 0``:
  MuJoCo's joint force ``-k q - c dq/dt`` on the wheel along the axis is decktow's Eq. 8 with
  ``q = d1`` = compression (the joint's reference position is the fully extended strut);
- every tow bar is a spatial tendon between a site on the tractor (hitch) and a site on the towed
  body (tow fitting) with ``stiffness``, ``damping`` and ``springlength``: MuJoCo's tendon force
  ``-k (L - L0) - c dL/dt`` along the line is decktow's ``F_g = k dL + c dL'`` (physics/towbar.py),
  linear in tension and in compression;
- gravity (``opt.gravity``) with the kernel's 9.80665 m/s^2 (the scenario has no gravity key:
  docs/assumptions.md, "Gravity").

What is applied as forces each RK4 stage (MuJoCo has no such element)
---------------------------------------------------------------------
Tire-deck contact, wheel spin and parking brakes, ropes with capstans, drums and PIDs, tie-down chains
(tension-only, so not a MuJoCo tendon spring; their deck fittings move with the ship inside each RK4
stage), the wind, the tractor drive and the path follower's steering; their laws are written again
below in plain Python/numpy from the papers, docs/assumptions.md and the kernel's documented
equations (nothing is imported from ``decktow.physics``; the initial state is decktow's ``y0`` from
``decktow.model.compile``, and a chain given by its ``pretension`` takes decktow's unstretched length
l0 from the compiled model, so an error there would be shared). One ``mujoco.set_mjcb_passive``
callback computes, inside every RK4 stage's forward pass (MuJoCo calls it in ``mj_passive``, after
the position and velocity stages and before actuation), all these forces -- added with
``mj_applyFT`` into ``d.qfrc_passive`` -- and the derivatives of all auxiliary states. The
auxiliary states (tire deflections, wheel spin, winch free length / drum speed / PID states, path
parameter and steering angle, drive force and its PID states) are activations of ``dyntype="user"``
actuators with zero gain and bias (they apply no force); ``mujoco.set_mjcb_act_dyn`` returns their
derivatives, so MuJoCo's RK4 integrates them together with qpos and qvel. MuJoCo's collisions are
off (``<flag contact="disable"/>``, every geom ``contype = conaffinity = 0``); the deck is a mocap
body for display only, its kinematics are computed from ``d.time`` in the callback.

What the check does not model it refuses (:func:`unmodelled`): every schema field it reads is listed
in ``_MODELLED``; any other field, or an unknown value of a mode switch, set away from its default
makes :func:`build_mjcf`, :func:`compare` and :func:`validate` raise ScenarioError (the CLI's exit 2)
instead of leaving an element out of the comparison.

Checked in MuJoCo 4.0.1 (:func:`mujoco_self_check`): the passive and act-dyn callbacks run in every RK4 stage
with ``d.time`` at the stage time (t, t + h/2, t + h/2, t + h); ``act`` is integrated by RK4 (4th
order on da/dt = a); forces added to ``qfrc_passive`` in the callback reach ``qacc``; ``d.cvel`` is
the current stage's; free-joint qvel convention; slide-joint and tendon spring-damper signs.
"""

from __future__ import annotations

import math
import time as _time
from pathlib import Path

import numpy as np
import xarray as xr

from ..io import atomic_path, atomic_write_text

__all__ = [
    "mujoco_available",
    "mujoco_self_check",
    "build_mjcf",
    "run_mujoco",
    "compare",
    "validate",
    "markdown",
    "EXTREME_TARGET",
    "NRMS_TARGET",
]

GRAVITY = 9.80665  # [m/s^2], the kernel's value (docs/assumptions.md, "Gravity")
WHEEL_POINT_INERTIA = 1e-6  # [kg m^2] per axis: MuJoCo needs one; decktow's wheel is a point mass
ROLLING_SIGN_SPEED = 0.1  # [m/s] v0 of the rolling-resistance sign regularisation (docs/assumptions.md)
PATH_PROGRESS_GAIN = 5.0  # [1/s] pull of u toward the nearest point (docs/assumptions.md, "Path following")
EXTREME_TARGET = 0.01  # relative difference on every compared extreme
NRMS_TARGET = 0.02  # RMS(difference) / range(decktow) on every compared time history
FINE_FACTOR = 4  # the second MuJoCo run uses time_step / FINE_FACTOR


# small 3-vector helpers on tuples (numpy is slow on 3-element arrays; R is row-major, 9 floats)
CG_DISPLACEMENT_FLOOR = 1e-3  # [m] scale of a CG displacement axis that hardly moves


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


def mujoco_available() -> bool:
    """True if the ``mujoco`` python package can be imported."""
    try:
        import mujoco  # noqa: F401
    except Exception:  # ImportError, or a broken binary wheel
        return False
    return True


# =====================================================================================================
# The laws, written again from the papers and docs/assumptions.md (plain Python, no decktow.physics)
# =====================================================================================================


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
    Winch paper (../shared/papers/000_6729f3d8dd7ea967.txt), section 2.1.4, Eq. 11 (harmonic motions)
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


def _ship_motion(sc, dt: float):
    """``t -> (R_s, origin, origin_velocity, omega)``: the papers' harmonic motion, or the six-DOF
    table of an irregular / measured sea at this check's RK4 stage times (a half-step grid of ``dt``).
    The table comes from decktow.sea (decktow's own synthesis): the check re-derives the kinematics
    from it, not the sea."""
    if sc.sea is None:
        return lambda t: ship_kinematics(sc.ship, t)
    from ..model.elements.ship import sea_motion_table

    table, _ = sea_motion_table(sc, 0.5 * dt, 2 * int(round(sc.duration / dt)) + 1)
    return lambda t: table_kinematics(table, 2.0 / dt, t)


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
    Winch paper, section 2.1.5, Eq. 12; rod paper (../shared/papers/001_4b3027bf9b9dad89.txt),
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
    x = np.array([g.position[0] for g in body.gears])
    y = np.array([g.position[1] for g in body.gears])
    ks = np.array([g.strut_stiffness for g in body.gears])
    kz = np.array([g.tire.vertical_stiffness for g in body.gears])
    mw = np.array([g.wheel_mass for g in body.gears])
    r = np.array([g.tire.radius for g in body.gears])
    keff = ks * kz / (ks + kz)
    A = np.array(
        [
            [keff.sum(), (keff * y).sum(), (keff * x).sum()],
            [(keff * y).sum(), (keff * y * y).sum(), (keff * x * y).sum()],
            [(keff * x).sum(), (keff * x * y).sum(), (keff * x * x).sum()],
        ]
    )
    a, b, c = np.linalg.solve(A, [body.mass * gravity, 0.0, 0.0])
    load = keff * (a + b * y + c * x)
    return r - (load + mw * gravity) / kz - body.cg_height - load / ks


# =====================================================================================================
# The MuJoCo model
# =====================================================================================================


# Every schema field the check reads (or that changes nothing of the dynamics: names, notes, limits, the
# steady-stage start of decktow's metrics), by schema class (decktow.scenario.schema). Anything else --
# a field of a class not listed, or a listed field's value not in _MODELLED_VALUES -- set to other than
# its default is refused by :func:`unmodelled`: the check never silently leaves an element out.
_BODY = {"name", "mass", "inertia", "cg_height", "initial_position", "initial_heading", "wind_area"}
_BODY |= {"drag_coefficient", "gears", "hard_points"}  # hard points: outputs and stops only, no force
_HARMONIC = {"amplitude", "period", "phase"}
_MODELLED = {
    "Scenario": {
        *("name", "description", "notes", "limits", "duration", "time_step", "output_step", "traction_start"),
        *("steady_start", "initial_state", "sea_state", "ship", "sea", "wind", "aircraft", "tractors", "tow_bars"),
        *("winches", "path", "tie_downs"),
    },
    # the verdict's limits judge the outputs and change nothing of the dynamics
    "Limits": {
        *("rope_safe_working_load", "towbar_tension", "towbar_compression", "strut_force", "tire_load"),
        *("tie_down_load", "min_stability_margin", "max_sideslip_time", "lift_off_allowed"),
        *("max_relative_roll", "max_relative_pitch", "tractor_tire_load", "max_sliding_time"),
    },
    "Ship": {"roll", "pitch", "heave", "speed", "spot", "rao", "particulars"},
    # the sea and the RAOs only make the motion table, which the check reads as decktow does
    "Sea": {
        *("spectrum", "hs", "tp", "t1", "gamma", "table", "heading", "spreading", "components", "seed"),
        *("random_amplitudes", "ramp", "motion"),
    },
    "ShipParticulars": {*("length", "beam", "draught", "block_coefficient", "gm", "roll_period", "roll_damping")},
    "AngularHarmonic": _HARMONIC,
    "LinearHarmonic": _HARMONIC,
    "Harmonic": _HARMONIC,
    "Wind": {"speed", "direction", "law", "air_density"},
    "Aircraft": _BODY,
    "Tractor": _BODY | {"drive"},
    "HardPoint": {"name", "position", "max_penetration"},
    "Gear": {"name", "position", "strut_stiffness", "strut_damping", "wheel_mass", "steerable", "brake", "tire"},
    "Tire": {
        *("radius", "vertical_stiffness", "vertical_damping", "longitudinal_stiffness", "longitudinal_damping"),
        *("lateral_stiffness", "lateral_damping", "friction_longitudinal", "friction_lateral"),
        *("rolling_resistance", "spin_inertia", "friction_limit"),
    },
    "Drive": {"gears", "speed", "kp", "ki", "kd", "derivative_filter", "deceleration"},
    "TowBar": {"name", "tractor", "hitch", "body", "attachment", "length", "stiffness", "damping", "steer_gear"},
    "Winch": {"name", "deck_point", "body", "attachment", "rope", "capstan", "drum", "control"},
    "Rope": {"axial_stiffness", "damping_time"},
    "Capstan": {"friction", "wrap_angle", "tail_tension"},
    "Drum": {"inertia", "radius"},
    "WinchControl": {
        *("mode", "speed", "tension", "kp", "ki", "kd", "derivative_filter", "max_force", "max_line_speed"),
        *("min_free_length", "deceleration"),
    },
    "Path": {"control_points", "body", "steer_gear", "lookahead", "max_steer", "steer_time_constant"},
    # pretension enters through decktow's l0 (and y0); rated_load only scales decktow's load-ratio output
    "TieDown": {
        *("name", "body", "deck_point", "attachment", "stiffness", "damping", "pretension", "slack_length"),
        "rated_load",
    },
}
# the values of the switches the check implements (a new mode would otherwise fall to an else branch)
_MODELLED_VALUES = {
    ("Scenario", "initial_state"): {"static", "touching"},  # through decktow's y0
    ("Wind", "law"): {"winch-paper", "drag"},
    ("WinchControl", "mode"): {"speed", "tension"},
    ("Tire", "friction_limit"): {"ellipse", "independent"},
}


def _brief(value) -> str:
    from pydantic import BaseModel

    if isinstance(value, list | tuple) and value and all(isinstance(v, BaseModel) for v in value):
        return "[" + ", ".join(str(getattr(v, "name", type(v).__name__)) for v in value) + "]"
    if isinstance(value, BaseModel):
        return f"a {type(value).__name__}"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def unmodelled(scenario) -> list[str]:
    """What the MuJoCo check does not model in ``scenario``: one line per schema field it would ignore.

    A field is modelled if its schema class and name are in ``_MODELLED`` (and, for a switch, its value in
    ``_MODELLED_VALUES``); any other field is accepted only at its default value (an empty list, None...),
    so a new element or option added to the schema is refused here until the check implements it.
    """
    from pydantic import BaseModel

    out = []

    def walk(obj, where):
        cls = type(obj).__name__
        known = _MODELLED.get(cls, set())
        for name, field in type(obj).model_fields.items():
            value = getattr(obj, name)
            path = f"{where}.{name}" if where else name
            if name not in known:
                if field.is_required() or value != field.get_default(call_default_factory=True):
                    out.append(
                        f"{path} = {_brief(value)}: the MuJoCo check does not model {cls}.{name}; it refuses "
                        "the scenario rather than leave it out of the comparison"
                    )
                continue
            allowed = _MODELLED_VALUES.get((cls, name))
            if allowed is not None and value not in allowed:
                out.append(
                    f"{path} = {value!r}: the MuJoCo check models only {sorted(allowed)}; it refuses the scenario "
                    "rather than compare something else"
                )
            items = value if isinstance(value, list | tuple) else [value]
            for i, item in enumerate(items):
                if isinstance(item, BaseModel):
                    label = getattr(item, "name", None) if isinstance(value, list | tuple) else None
                    sub = path if item is value else f"{path}.{label if isinstance(label, str) else i}"
                    walk(item, sub)

    walk(scenario, "")
    return out


def _require_modelled(scenario) -> None:
    """Raise ScenarioError (the CLI's exit 2) listing what the check does not model, if anything."""
    problems = unmodelled(scenario)
    if problems:
        from ..scenario.load import ScenarioError

        raise ScenarioError([f"{scenario.name}: {p}" for p in problems])


def _f(*v) -> str:
    return " ".join(f"{float(x):.17g}" for x in v)


def _aux_states(sc) -> list[str]:
    """Names of the auxiliary states, one ``dyntype="user"`` actuator each (decktow's state names)."""
    names = []
    for b in sc.bodies:
        for g in b.gears:
            names += [f"{g.name}.deflection_x", f"{g.name}.deflection_y", f"{g.name}.spin"]
    for w in sc.winches:
        names += [f"winch_{w.name}.{s}" for s in ("free_length", "drum_speed", "pid_integral", "pid_filter")]
    for b in sc.bodies:
        if getattr(b, "drive", None) is not None:
            names += [f"drive_{b.name}.{s}" for s in ("drive_force", "pid_integral", "speed_filter")]
    for p in sc.paths:
        names += [f"path_{p.body}.u", f"path_{p.body}.steer"]
    return names


def build_mjcf(scenario, time_step: float | None = None) -> str:
    """MJCF text of the scenario: free bodies, strut slide joints, tow-bar tendons, aux actuators.

    Raises ScenarioError if the scenario holds anything the check does not model (:func:`unmodelled`).
    """
    sc = scenario
    _require_modelled(sc)
    dt = sc.time_step if time_step is None else time_step
    out = [
        f'<mujoco model="decktow-{sc.name}">',
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="{dt:.17g}" integrator="RK4" gravity="0 0 {-GRAVITY:.17g}" density="0" viscosity="0">',
        '    <flag contact="disable"/>',
        "  </option>",
        '  <visual><global offwidth="1280" offheight="720"/></visual>',
        "  <worldbody>",
        '    <light pos="0 0 50" dir="0 0 -1" directional="true"/>',
        '    <body name="deck" mocap="true">',
        '      <geom name="deck" type="box" size="120 30 0.02" pos="40 0 -0.02" contype="0" conaffinity="0" '
        'rgba="0.45 0.47 0.5 1"/>',
        "    </body>",
    ]
    for b in sc.bodies:
        z0 = static_strut_geometry(b)
        out.append(f'    <body name="{b.name}" pos="{_f(b.initial_position[0], b.initial_position[1], b.cg_height)}">')
        out.append(f'      <freejoint name="{b.name}"/>')
        out.append(f'      <inertial pos="0 0 0" mass="{b.mass:.17g}" diaginertia="{_f(*b.inertia)}"/>')
        half = (3.0, 1.0, 0.6) if b is sc.aircraft else (1.4, 0.8, 0.3)
        out.append(f'      <geom type="box" size="{_f(*half)}" contype="0" conaffinity="0" rgba="0.8 0.8 0.85 0.6"/>')
        for w in sc.winches:
            if w.body == b.name:
                a = w.attachment
                out.append(f'      <site name="attach:{w.name}" pos="{_f(a[0], a[1], a[2] - b.cg_height)}"/>')
        for t in sc.tow_bars:
            if t.tractor == b.name:
                out.append(
                    f'      <site name="hitch:{t.name}" pos="{_f(t.hitch[0], t.hitch[1], t.hitch[2] - b.cg_height)}"/>'
                )
            if t.body == b.name:
                a = t.attachment
                out.append(f'      <site name="fitting:{t.name}" pos="{_f(a[0], a[1], a[2] - b.cg_height)}"/>')
        for c in sc.tie_downs:
            if c.body == b.name:
                a = c.attachment
                out.append(f'      <site name="tie:{c.name}" pos="{_f(a[0], a[1], a[2] - b.cg_height)}"/>')
        for g, z in zip(b.gears, z0, strict=True):
            out.append(f'      <body name="wheel:{g.name}" pos="{_f(g.position[0], g.position[1], z)}">')
            out.append(
                f'        <joint name="strut:{g.name}" type="slide" axis="0 0 1" stiffness="{g.strut_stiffness:.17g}" '
                f'damping="{g.strut_damping:.17g}" springref="0" ref="0" armature="0" frictionloss="0" '
                'limited="false"/>'
            )
            out.append(
                f'        <inertial pos="0 0 0" mass="{g.wheel_mass:.17g}" '
                f'diaginertia="{_f(*(3 * [WHEEL_POINT_INERTIA]))}"/>'
            )
            out.append(
                f'        <geom type="cylinder" size="{_f(g.tire.radius, 0.1)}" euler="1.5707963267948966 0 0" '
                'contype="0" conaffinity="0" rgba="0.1 0.1 0.1 1"/>'
            )
            out.append("      </body>")
        out.append("    </body>")
    out.append("  </worldbody>")
    if sc.tow_bars:
        out.append("  <tendon>")
        for t in sc.tow_bars:
            out.append(
                f'    <spatial name="bar:{t.name}" stiffness="{t.stiffness:.17g}" damping="{t.damping:.17g}" '
                f'springlength="{t.length:.17g}" limited="false" width="0.05">'
            )
            out.append(f'      <site site="hitch:{t.name}"/>')
            out.append(f'      <site site="fitting:{t.name}"/>')
            out.append("    </spatial>")
        out.append("  </tendon>")
    first_strut = f"strut:{sc.aircraft.gears[0].name}"
    out.append("  <actuator>")
    for name in _aux_states(sc):
        out.append(
            f'    <general name="{name}" joint="{first_strut}" dyntype="user" gaintype="fixed" gainprm="0" '
            'biastype="none" ctrllimited="false" actlimited="false"/>'
        )
    out.append("  </actuator>")
    out.append("</mujoco>")
    return "\n".join(out) + "\n"


class _Plant:
    """The callbacks' state: index maps, parameters, the aux derivatives and the output records."""

    def __init__(self, mujoco, m, sc, unstretched=None, dt=None):
        """``unstretched``: {tie-down name: unstretched length l0 [m]} (decktow's compiled model, which
        derives l0 from a ``pretension``); a chain given by ``slack_length`` needs no entry."""
        self.mj, self.m, self.sc = mujoco, m, sc
        self.ts = sc.traction_start
        self.deck_origin = tuple(float(v) for v in sc.ship.spot)
        self.ship_at = _ship_motion(sc, sc.time_step if dt is None else dt)
        oid = lambda kind, name: int(mujoco.mj_name2id(m, kind, name))  # noqa: E731
        OB, OJ, OS, OA = (
            mujoco.mjtObj.mjOBJ_BODY,
            mujoco.mjtObj.mjOBJ_JOINT,
            mujoco.mjtObj.mjOBJ_SITE,
            mujoco.mjtObj.mjOBJ_ACTUATOR,
        )
        self.names = _aux_states(sc)
        self.act = {n: int(m.actuator_actadr[oid(OA, n)]) for n in self.names}
        bodies = sc.bodies
        self.body_names = [b.name for b in bodies]
        self.bid = [oid(OB, b.name) for b in bodies]
        self.bv = [int(m.jnt_dofadr[oid(OJ, b.name)]) for b in bodies]
        self.bwind = [wind_force(sc.wind, sc.ship.speed, b.wind_area, b.drag_coefficient) for b in bodies]
        self.gears = []
        for k, b in enumerate(bodies):
            for g in b.gears:
                t = g.tire
                jid = oid(OJ, f"strut:{g.name}")
                self.gears.append(
                    dict(
                        name=g.name,
                        body=k,
                        wid=oid(OB, f"wheel:{g.name}"),
                        q=int(m.jnt_qposadr[jid]),
                        v=int(m.jnt_dofadr[jid]),
                        axis=(0.0, 0.0, 1.0),
                        ks=g.strut_stiffness,
                        cs=g.strut_damping,
                        R=t.radius,
                        kz=t.vertical_stiffness,
                        cz=t.vertical_damping,
                        kx=t.longitudinal_stiffness,
                        cx=t.longitudinal_damping,
                        ky=t.lateral_stiffness,
                        cy=t.lateral_damping,
                        mux=t.friction_longitudinal,
                        muy=t.friction_lateral,
                        mur=t.rolling_resistance,
                        J=t.spin_inertia,
                        brake=bool(g.brake),
                        ellipse=t.friction_limit == "ellipse",
                        a_dx=self.act[f"{g.name}.deflection_x"],
                        a_dy=self.act[f"{g.name}.deflection_y"],
                        a_sp=self.act[f"{g.name}.spin"],
                        steer_act=-1,
                        steer_bar=-1,
                        drive=-1,
                        share=0.0,
                    )
                )
        self.gear_names = [g["name"] for g in self.gears]
        self.ks = np.array([g["ks"] for g in self.gears])
        self.cs = np.array([g["cs"] for g in self.gears])
        self.gq = [g["q"] for g in self.gears]
        self.gv = [g["v"] for g in self.gears]
        self.paths = []
        for p in sc.paths:
            k = self.body_names.index(p.body)
            body = bodies[k]
            fixed_x = [g.position[0] for g in body.gears if g.name not in p.steer_gears and not g.steerable]
            steer_x = sum(g.position[0] for g in body.gears if g.name in p.steer_gears) / len(p.steer_gears)
            wheelbase = abs(steer_x - (sum(fixed_x) / len(fixed_x) if fixed_x else 0.0))
            a_u, a_s = self.act[f"path_{p.body}.u"], self.act[f"path_{p.body}.steer"]
            for gname in p.steer_gears:  # several steered wheels share one steering state
                self.gears[self.gear_names.index(gname)]["steer_act"] = a_s
            self.paths.append(
                dict(
                    body=k,
                    pts=[tuple(map(float, c)) for c in p.control_points],
                    a_u=a_u,
                    a_s=a_s,
                    lookahead=p.lookahead,
                    wheelbase=wheelbase,
                    max_steer=p.max_steer,
                    tau=p.steer_time_constant,
                )
            )
        self.bars = []
        for i, t in enumerate(sc.tow_bars):
            self.bars.append(
                dict(
                    a=self.body_names.index(t.tractor),
                    b=self.body_names.index(t.body),
                    sa=oid(OS, f"hitch:{t.name}"),
                    sb=oid(OS, f"fitting:{t.name}"),
                    ten=oid(mujoco.mjtObj.mjOBJ_TENDON, f"bar:{t.name}"),
                    L0=t.length,
                    k=t.stiffness,
                    c=t.damping,
                )
            )
            if t.steer_gear is not None:
                self.gears[self.gear_names.index(t.steer_gear)]["steer_bar"] = i
        self.winches = []
        for w in sc.winches:
            c = w.control
            self.winches.append(
                dict(
                    body=self.body_names.index(w.body),
                    site=oid(OS, f"attach:{w.name}"),
                    dp=_add(self.deck_origin, tuple(map(float, w.deck_point))),
                    ea=w.rope.axial_stiffness,
                    tau=w.rope.damping_time,
                    tail=w.capstan.tail_tension,
                    capacity=w.capstan.tail_tension * math.exp(w.capstan.friction * w.capstan.wrap_angle),
                    meq=w.drum.inertia / w.drum.radius**2,
                    speed_mode=c.mode == "speed",
                    speed=c.speed,
                    motor_tension=c.tension - w.capstan.tail_tension,
                    kp=c.kp,
                    ki=c.ki,
                    kd=c.kd,
                    tf=c.derivative_filter,
                    fmax=c.max_force,
                    vmax=c.max_line_speed,
                    free_min=c.min_free_length,
                    decel=c.deceleration,
                    a=[
                        self.act[f"winch_{w.name}.{s}"]
                        for s in ("free_length", "drum_speed", "pid_integral", "pid_filter")
                    ],
                )
            )
        self.drives = []
        for k, b in enumerate(bodies):
            dr = getattr(b, "drive", None)
            if dr is None:
                continue
            i = len(self.drives)
            self.drives.append(
                dict(
                    body=k,
                    speed=dr.speed,
                    kp=dr.kp,
                    ki=dr.ki,
                    kd=dr.kd,
                    tf=dr.derivative_filter,
                    decel=dr.deceleration,
                    path=next((q for q, sp in zip(self.paths, sc.paths, strict=True) if sp.body == b.name), None),
                    a=[self.act[f"drive_{b.name}.{s}"] for s in ("drive_force", "pid_integral", "speed_filter")],
                )
            )
            for gname in dr.gears:  # equal shares (an open differential), each capped by mu_x Fn
                g = self.gears[self.gear_names.index(gname)]
                g["drive"], g["share"] = i, 1.0 / len(dr.gears)
        self.ties = []
        for c in sc.tie_downs:
            l0 = c.slack_length if c.slack_length is not None else (unstretched or {}).get(c.name)
            if l0 is None:
                raise ValueError(f"tie_downs.{c.name}: given by pretension, its unstretched length is needed")
            self.ties.append(
                dict(
                    body=self.body_names.index(c.body),
                    site=oid(OS, f"tie:{c.name}"),
                    dp=_add(self.deck_origin, tuple(map(float, c.deck_point))),
                    l0=float(l0),
                    k=c.stiffness,
                    c=c.damping,
                )
            )
        self.act_dot = [0.0] * m.na
        self.actadr = [int(a) for a in m.actuator_actadr]
        self.record = False
        self.rec = []
        self.tendon_check = 0.0  # largest |F(MuJoCo tendon length/rate) - F(site kinematics)| [N]

    # --- one RK4 stage ------------------------------------------------------------------------------
    def passive(self, m, d):
        """All applied forces (into qfrc_passive) and aux derivatives (into act_dot) of this stage."""
        mj = self.mj
        t = d.time
        active = t >= self.ts
        Rs, O, V0, ws = self.ship_at(t)
        n = (Rs[2], Rs[5], Rs[8])  # deck normal: the deck z axis, frame components
        Od = _add(O, _mv(Rs, self.deck_origin))
        act = d.act.tolist()
        qvel = d.qvel.tolist()
        xmat = d.xmat.tolist()
        xpos = d.xpos.tolist()
        site = d.site_xpos.tolist()
        adot = self.act_dot
        qfrc = d.qfrc_passive
        zero = (0.0, 0.0, 0.0)
        Rb, rb, vb, wb = [], [], [], []
        for k, bid in enumerate(self.bid):
            R = xmat[bid]
            v0 = self.bv[k]
            Rb.append(R)
            rb.append(tuple(xpos[bid]))
            vb.append((qvel[v0], qvel[v0 + 1], qvel[v0 + 2]))  # free joint: world-frame linear velocity
            wb.append(_mv(R, (qvel[v0 + 3], qvel[v0 + 4], qvel[v0 + 5])))  # body-frame angular -> world
            mj.mj_applyFT(m, d, self.bwind[k], zero, rb[k], bid, qfrc)  # wind at the CG (Eq. 12)

        def point_velocity(k, p):  # velocity of a point fixed to body k [m/s]
            return _add(vb[k], _cr(wb[k], _sub(p, rb[k])))

        # --- tow bars (native tendons): direction for the bar-steered wheel, force for the output
        bar_out = []
        for bar in self.bars:
            pa, pb = tuple(site[bar["sa"]]), tuple(site[bar["sb"]])
            dv = _sub(pa, pb)  # towed point -> hitch
            L = _norm(dv)
            e = _sc(dv, 1.0 / L)
            Ld = _dot(e, _sub(point_velocity(bar["a"], pa), point_velocity(bar["b"], pb)))
            F = towbar_force(
                float(d.ten_length[bar["ten"]]), float(d.ten_velocity[bar["ten"]]), bar["L0"], bar["k"], bar["c"]
            )
            self.tendon_check = max(self.tendon_check, abs(F - towbar_force(L, Ld, bar["L0"], bar["k"], bar["c"])))
            bar_out.append((e, F))

        # --- gears: tires (Eqs. 9, 10), wheel spin, drive torque
        avail = [0.0] * len(self.drives)
        applied = [0.0] * len(self.drives)
        tire_out = []
        for g in self.gears:
            k = g["body"]
            R = Rb[k]
            w = wb[k]
            pw = tuple(xpos[g["wid"]])  # wheel centre (MuJoCo: body on the slide joint)
            axis_i = _mv(R, g["axis"])
            vw = _add(point_velocity(k, pw), _sc(axis_i, qvel[g["v"]]))  # + strut sliding rate
            height = _dot(n, _sub(pw, Od))
            comp = g["R"] - height
            pc = _sub(pw, _sc(n, height))  # contact point on the deck
            vrel = _sub(vw, deck_material_velocity(O, V0, ws, pc))
            fn = tire_normal(comp, -_dot(n, vrel), g["kz"], g["cz"])
            if g["steer_bar"] >= 0:  # rolls along the bar (rod paper 3.3; docs/assumptions.md "Tow bar")
                e_i = bar_out[g["steer_bar"]][0]
            elif g["steer_act"] >= 0:  # body x turned by the steering angle about the strut axis (Rodrigues)
                delta = act[g["steer_act"]]
                cd, sd = math.cos(delta), math.sin(delta)
                a = g["axis"]
                e_b = _add(_add(_sc((1.0, 0.0, 0.0), cd), _sc(_cr(a, (1.0, 0.0, 0.0)), sd)), _sc(a, a[0] * (1.0 - cd)))
                e_i = _mv(R, e_b)
            else:
                e_i = (R[0], R[3], R[6])
            e_roll = _sub(e_i, _sc(n, _dot(e_i, n)))
            e_roll = _sc(e_roll, 1.0 / _norm(e_roll))
            e_lat = _cr(n, e_roll)
            vs = _add(vrel, _cr(w, _sub(pc, pw)))  # contact material point of the wheel, spin excluded
            spin = act[g["a_sp"]]
            slip_x = _dot(e_roll, vs) - height * spin  # lever arm: the loaded height
            slip_y = _dot(e_lat, vs)
            if g["ellipse"]:
                fx, fy, ddx, ddy = friction_ellipse(
                    (act[g["a_dx"]], act[g["a_dy"]]),
                    (slip_x, slip_y),
                    (g["kx"], g["ky"]),
                    (g["cx"], g["cy"]),
                    (g["mux"] * fn, g["muy"] * fn),
                )
            else:
                fx, ddx, _ = coulomb_spring_damper(act[g["a_dx"]], slip_x, g["kx"], g["cx"], g["mux"] * fn)
                fy, ddy, _ = coulomb_spring_damper(act[g["a_dy"]], slip_y, g["ky"], g["cy"], g["muy"] * fn)
            fd = 0.0
            if g["drive"] >= 0:
                i = g["drive"]
                cap = g["mux"] * fn
                fd = min(cap, max(-cap, act[self.drives[i]["a"][0]] * g["share"]))
                avail[i] += cap
                applied[i] += fd
            adot[g["a_dx"]] = ddx
            adot[g["a_dy"]] = ddy
            axle = fd * height  # torque of the body on the wheel about e_lat, through the axle
            if g["brake"]:  # a set brake holds the wheel still: it takes the tire's torque
                axle = brake_torque(fx, fn, spin, height, g["mur"])
                adot[g["a_sp"]] = 0.0
            else:
                adot[g["a_sp"]] = wheel_spin_acceleration(fx, fn, spin, height, g["mur"], g["J"], fd)
            flat = _sc(e_lat, fy)
            F = _add(_add(_sc(e_roll, fx), flat), _sc(n, fn))
            T = _cr(_sub(pc, pw), flat)  # the lateral force acts at the contact point
            if axle != 0.0:  # drive or brake torque on the wheel about e_lat; its reaction turns the body
                T = _sub(T, _sc(e_lat, axle))
            mj.mj_applyFT(m, d, F, T, pw, g["wid"], qfrc)
            tire_out.append((fx, fy, fn))

        # --- winches: rope (Eq. 7), capstan (Eq. 6), drum, PID (Eqs. 23-24)
        tensions = []
        for wch in self.winches:
            k = wch["body"]
            a0, a1, a2, a3 = wch["a"]
            pa = tuple(site[wch["site"]])
            arm = _mv(Rs, wch["dp"])
            pwch, vwch = _add(O, arm), _add(V0, _cr(ws, arm))
            dv = _sub(pa, pwch)
            L = _norm(dv)
            e = _sc(dv, 1.0 / L)
            Ld = _dot(e, _sub(point_velocity(k, pa), vwch))
            L0 = act[a0]
            vd = act[a1] if active else 0.0  # drums braked before traction_start
            trial, kr, cr = rope_trial_tension(L, Ld, L0, vd, wch["ea"], wch["tau"])
            Tn, dL0, _ = capstan(trial, L, Ld, L0, vd, kr, cr, wch["capacity"])
            mj.mj_applyFT(m, d, _sc(e, -Tn), zero, pa, self.bid[k], qfrc)
            motor = dint = dfilt = dacc = 0.0
            if active:
                if wch["speed_mode"]:
                    motor, dint, dfilt = winch_pid(
                        wch["speed"] + Ld, act[a2], act[a3], wch["kp"], wch["ki"], wch["kd"], wch["tf"], wch["fmax"]
                    )
                else:
                    motor = wch["motor_tension"]
                capped = motor_envelope(motor, vd, wch["vmax"])
                if capped != motor and dint * motor > 0.0:  # no integration into the envelope's cap
                    dint = 0.0
                motor = capped
                dacc = drum_acceleration(motor, Tn, wch["tail"], wch["meq"])
                dacc, held = drum_with_end_stop(dacc, vd, L0, wch["free_min"], wch["decel"], END_OF_TRAVEL_BRAKE_TIME)
                if held:
                    dint = 0.0  # the brake, not the PID, sets the drum: no integration
            adot[a0], adot[a1], adot[a2], adot[a3] = dL0, dacc, dint, dfilt
            tensions.append(Tn)

        # --- tie-down chains: tension only, from the deck fitting to the body fitting
        ties = []
        for c in self.ties:
            k = c["body"]
            pa = tuple(site[c["site"]])
            arm = _mv(Rs, c["dp"])
            pdk, vdk = _add(O, arm), _add(V0, _cr(ws, arm))
            dv = _sub(pa, pdk)  # deck fitting -> body fitting
            L = _norm(dv)
            e = _sc(dv, 1.0 / L)
            Tc = chain_tension(L, _dot(e, _sub(point_velocity(k, pa), vdk)), c["l0"], c["k"], c["c"])
            mj.mj_applyFT(m, d, _sc(e, -Tc), zero, pa, self.bid[k], qfrc)
            ties.append((Tc, L))

        # --- drives (rod paper 3.4)
        for i, dr in enumerate(self.drives):
            k = dr["body"]
            vrel_b = _sub(vb[k], deck_material_velocity(O, V0, ws, rb[k]))
            hx = (Rb[k][0], Rb[k][3], Rb[k][6])
            hd = _sub(hx, _sc(n, _dot(hx, n)))
            speed = _dot(vrel_b, hd) / _norm(hd)
            a0, a1, a2 = dr["a"]
            v_set = dr["speed"] if active else 0.0
            if dr["path"] is not None and v_set > 0.0:  # stop at the path's end: v <= sqrt(2 a s_left)
                pts, u_now = dr["path"]["pts"], act[dr["path"]["a_u"]]
                x0, y0, _, _ = bezier(pts, u_now)
                if u_now >= 1.0 or math.dist((x0, y0), pts[-1]) < v_set**2 / (2.0 * dr["decel"]):  # chord <= arc
                    s_left = arc_length_to_end(pts, u_now)
                    v_set = min(v_set, math.sqrt(2.0 * dr["decel"] * max(s_left, 0.0)))
            u, dint, dvf = drive_force_rate(
                v_set,
                speed,
                act[a1],
                act[a2],
                act[a0],
                avail[i],
                dr["kp"],
                dr["ki"],
                dr["kd"],
                dr["tf"],
            )
            adot[a0], adot[a1], adot[a2] = u, dint, dvf

        # --- path followers (section 2.4)
        for p in self.paths:
            k = p["body"]
            pos = _mtv(Rs, _sub(rb[k], Od))
            vel = _mtv(Rs, _sub(vb[k], deck_material_velocity(O, V0, ws, rb[k])))
            hx = _mtv(Rs, (Rb[k][0], Rb[k][3], Rb[k][6]))
            hn = math.hypot(hx[0], hx[1])
            u = act[p["a_u"]]
            curve = bezier(p["pts"], u)
            adot[p["a_u"]] = path_progress_rate(curve, pos, vel)
            cmd = pure_pursuit(
                p["pts"], u, curve, pos, (hx[0] / hn, hx[1] / hn), p["lookahead"], p["wheelbase"], p["max_steer"]
            )
            adot[p["a_s"]] = (cmd - act[p["a_s"]]) / p["tau"]

        if self.record:  # the first stage of an output step: the state at the sample time
            self.record = False
            d1 = np.array([d.qpos[q] for q in self.gq])
            d1d = np.array([qvel[v] for v in self.gv])
            cg = [_mtv(Rs, _sub(rb[k], Od)) for k in range(len(self.bid))]
            towed = []
            for bar, (e, Fb) in zip(self.bars, bar_out, strict=True):
                fb = _mtv(Rb[bar["b"]], _sc(e, Fb))
                towed.append((fb[0], fb[1], Fb))
            self.rec.append(
                dict(
                    t=t,
                    tension=tensions,
                    tire=tire_out,
                    gear=strut_force(d1, d1d, self.ks, self.cs),
                    cg=cg,
                    towbar=towed,
                    drive=applied,
                    tie=ties,
                )
            )

    def act_dyn(self, m, d, i):
        """d(act_i)/dt, computed by :meth:`passive` in this stage."""
        return self.act_dot[self.actadr[i]]


_CHECK_MJCF = """
<mujoco>
  <compiler inertiafromgeom="false"/>
  <option timestep="0.01" integrator="RK4" gravity="0 0 0"><flag contact="disable"/></option>
  <worldbody>
    <body name="b" pos="0 0 1" quat="0.9238795325112867 0.3826834323650898 0 0">
      <freejoint name="fj"/>
      <inertial pos="0 0 0" mass="2" diaginertia="1 2 3"/>
      <site name="s1" pos="1 0 0"/>
      <body name="w" pos="0.5 0 -0.5">
        <joint name="sl" type="slide" axis="0 0 1" stiffness="100" damping="3" springref="0"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
      </body>
    </body>
    <body name="b2" pos="3 0 1"><freejoint/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/><site name="s2"/></body>
  </worldbody>
  <tendon>
    <spatial name="bar" stiffness="50" damping="2" springlength="1.5"><site site="s1"/><site site="s2"/></spatial>
  </tendon>
  <actuator>
    <general joint="sl" dyntype="user" gaintype="fixed" gainprm="0" biastype="none"/>
  </actuator>
</mujoco>"""


def mujoco_self_check() -> dict[str, bool]:
    """Check the MuJoCo behaviour this comparison relies on, in the installed MuJoCo; {check: ok}.

    - ``rk4_stage_times``: with mjINT_RK4 the passive callback runs 4 times per step, d.time = t,
      t + h/2, t + h/2, t + h;
    - ``act_rk4``: act with da/dt = a (act-dyn callback) integrated over 1 s at h = 0.01 s is e to
      RK4 accuracy (|error| < 1e-8; explicit Euler would be off by 1e-2);
    - ``qfrc_passive_reaches_qacc``: a force added with mj_applyFT into qfrc_passive in the callback
      is in qacc of the same forward pass;
    - ``free_joint_velocity``: free-joint qvel[0:3] is the world-frame linear velocity and qvel[3:6]
      the body-frame angular velocity;
    - ``slide_spring_sign`` / ``tendon_spring_law``: joint force -k q - c dq/dt; tendon force
      -k (L - L0) - c dL/dt along the tendon.
    """
    import mujoco

    m = mujoco.MjModel.from_xml_string(_CHECK_MJCF)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    ok = {}
    times = []
    b2 = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "b2")
    push = [0.0]

    def passive(m_, d_):
        times.append(float(d_.time))
        if push[0]:
            mujoco.mj_applyFT(m_, d_, [push[0], 0.0, 0.0], [0.0, 0.0, 0.0], d_.xpos[b2].copy(), b2, d_.qfrc_passive)

    try:
        mujoco.set_mjcb_passive(passive)
        mujoco.set_mjcb_act_dyn(lambda m_, d_, i: float(d_.act[i]))
        d = mujoco.MjData(m)
        d.act[0] = 1.0
        mujoco.mj_step(m, d)
        ok["rk4_stage_times"] = np.allclose(times[:4], [0.0, 0.005, 0.005, 0.01], atol=1e-15) and len(times) == 4
        for _ in range(99):
            mujoco.mj_step(m, d)
        ok["act_rk4"] = abs(d.act[0] - math.e) < 1e-8
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        dof = m.body_dofadr[b2]
        a0 = float(d.qacc[dof])
        push[0] = 1.0
        mujoco.mj_forward(m, d)
        ok["qfrc_passive_reaches_qacc"] = abs(float(d.qacc[dof]) - a0 - 1.0) < 1e-9  # mass 1 kg, no coupling
        push[0] = 0.0
    finally:
        mujoco.set_mjcb_passive(None)
        mujoco.set_mjcb_act_dyn(None)
    d = mujoco.MjData(m)
    d.qvel[0:6] = [0.3, -0.2, 0.1, 0.0, 1.0, 0.0]
    d.qpos[7] = 0.1
    d.qvel[6] = 0.2
    mujoco.mj_forward(m, d)
    res = np.zeros(6)
    mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, 1, res, 0)
    R = d.xmat[1].reshape(3, 3)
    ok["free_joint_velocity"] = np.allclose(res[:3], R @ [0.0, 1.0, 0.0]) and np.allclose(res[3:], [0.3, -0.2, 0.1])
    ok["slide_spring_sign"] = math.isclose(d.qfrc_spring[6], -10.0) and math.isclose(d.qfrc_damper[6], -0.6)
    s1, s2 = d.site_xpos[0], d.site_xpos[1]
    e = (s2 - s1) / np.linalg.norm(s2 - s1)
    f = -(50.0 * (d.ten_length[0] - 1.5) + 2.0 * d.ten_velocity[0]) * e  # on b2 (the second site)
    dof = m.body_dofadr[b2]
    ok["tendon_spring_law"] = np.allclose(d.qfrc_spring[dof : dof + 3] + d.qfrc_damper[dof : dof + 3], f)
    return {k: bool(v) for k, v in ok.items()}


def _initial_mujoco_state(mujoco, m, d, sc, model):
    """Copy decktow's y0 into qpos / qvel / act by decktow's state names.

    decktow's body state is (r, q, v, omega): r and v in frame components, q (w, x, y, z) body -> frame,
    omega in body axes (physics/layout.BODY_STATES; system.rhs integrates ``dq = 1/2 q (0, omega)`` and
    ``dv/dt = R a_b``). MuJoCo's free joint has qpos = (position, quaternion w x y z body -> world) and
    qvel = (linear velocity in the world frame, angular velocity in the body frame), checked by
    :func:`mujoco_self_check`: the same numbers. Gear: strut compression / rate -> slide qpos / qvel; tire
    deflections, spin, winch, drive and path states -> act.
    """
    y0 = np.asarray(model.y0)
    idx = {name: i for i, name in enumerate(model.state_names)}
    OJ = mujoco.mjtObj.mjOBJ_JOINT
    for b in sc.bodies:
        j = mujoco.mj_name2id(m, OJ, b.name)
        qa, va = m.jnt_qposadr[j], m.jnt_dofadr[j]
        s = idx[f"{b.name}.x"]
        d.qpos[qa : qa + 7] = y0[s : s + 7]
        d.qvel[va : va + 6] = y0[s + 7 : s + 13]
        for g in b.gears:
            jg = mujoco.mj_name2id(m, OJ, f"strut:{g.name}")
            d.qpos[m.jnt_qposadr[jg]] = y0[idx[f"{g.name}.strut_compression"]]
            d.qvel[m.jnt_dofadr[jg]] = y0[idx[f"{g.name}.strut_rate"]]
    for i, name in enumerate(_aux_states(sc)):
        d.act[m.actuator_actadr[i]] = y0[idx[name]]
    d.time = 0.0


def _with_duration(sc, duration):
    """The scenario with another duration, validated again by the schema (its rules hold: a whole
    number of output steps, traction_start before the end...). A ``steady_start`` at or after the new
    end is dropped to its default (the midpoint): the comparison does not use it."""
    if duration is None:
        return sc
    data = sc.model_dump()
    data["duration"] = float(duration)
    if data.get("steady_start") is not None and data["steady_start"] >= data["duration"]:
        data["steady_start"] = None
    return type(sc).model_validate(data)


def run_mujoco(scenario, duration: float | None = None, time_step: float | None = None) -> xr.Dataset:
    """Integrate the scenario in MuJoCo (RK4); outputs on decktow's output time grid.

    Parameters
    ----------
    scenario : Scenario or str
        A Scenario or a preset name / TOML path.
    duration : float, optional
        [s]; default the scenario's.
    time_step : float, optional
        MuJoCo's ``opt.timestep`` [s]; default the scenario's ``time_step``. It must divide the output
        step: the output samples are the states at t = i * output_step.

    Returns
    -------
    xarray.Dataset
        ``rope_tension(time, winch)``, ``tire_force(time, tire, direction)``, ``gear_force(time, gear)``,
        ``cg_position(time, axis)`` (aircraft CG in deck axes from the deck origin),
        ``towbar_force(time, component)`` (one tow bar), ``tie_down_tension(time, tie_down)``,
        ``tie_down_length``, ``tie_down_slack``, with decktow's names and meanings; attribute
        ``wall_time_s``.
    """
    import mujoco

    from ..model.compile import compile_model
    from ..scenario.load import load_scenario

    sc = _with_duration(load_scenario(scenario), duration)
    model = compile_model(sc)  # decktow's y0 and its time grid (the model arrays are not used)
    dt = sc.time_step if time_step is None else float(time_step)
    out_dt = model.stride * model.dt
    stride = int(round(out_dt / dt))
    if abs(stride * dt - out_dt) > 1e-9 * out_dt:
        raise ValueError(f"time_step {dt} s does not divide the output step {out_dt} s")
    nsteps = int(round(sc.duration / dt))
    m = mujoco.MjModel.from_xml_string(build_mjcf(sc, dt))
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    m.opt.timestep = dt
    d = mujoco.MjData(m)
    _initial_mujoco_state(mujoco, m, d, sc, model)
    unstretched = {c.name: model.tie_down(c.name).params["slack_length"] for c in sc.tie_downs}
    plant = _Plant(mujoco, m, sc, unstretched, dt)
    deck_mocap = m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "deck")]
    quat = np.zeros(4)
    t0 = _time.perf_counter()
    complete = True
    try:
        mujoco.set_mjcb_passive(plant.passive)
        mujoco.set_mjcb_act_dyn(plant.act_dyn)
        for step in range(nsteps + 1):
            d.time = step * dt  # the same time grid as decktow's rk4 (t0 + step dt), no accumulated sum
            Rs, O, _, _ = plant.ship_at(d.time)  # deck display only
            mujoco.mju_mat2Quat(quat, np.asarray(Rs))
            d.mocap_pos[deck_mocap] = O
            d.mocap_quat[deck_mocap] = quat
            plant.record = step % stride == 0
            if step == nsteps:
                mujoco.mj_forward(m, d)
                break
            mujoco.mj_step(m, d)
            if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.act))) or d.time < step * dt:
                complete = False
                break
    finally:
        mujoco.set_mjcb_passive(None)
        mujoco.set_mjcb_act_dyn(None)
    wall = _time.perf_counter() - t0
    return _dataset(sc, model, plant, complete, wall, dt)


def _tire_name(gear_name: str) -> str:
    return gear_name.replace("gear", "tire", 1) if "gear" in gear_name else f"tire_{gear_name}"


def _dataset(sc, model, plant, complete, wall, dt) -> xr.Dataset:
    rec = plant.rec
    time = np.round(np.array([r["t"] for r in rec]), 9)
    dv = {}
    coords = {
        "time": ("time", time, {"units": "s"}),
        "gear": plant.gear_names,
        "tire": [_tire_name(g) for g in plant.gear_names],
        "direction": ["longitudinal", "lateral", "vertical"],
        "axis": ["x", "y", "z"],
    }
    if plant.winches:
        coords["winch"] = [w.name for w in sc.winches]
        dv["rope_tension"] = (("time", "winch"), np.array([r["tension"] for r in rec]), {"units": "N"})
    dv["tire_force"] = (("time", "tire", "direction"), np.array([r["tire"] for r in rec]), {"units": "N"})
    dv["gear_force"] = (("time", "gear"), np.array([r["gear"] for r in rec]), {"units": "N"})
    dv["cg_position"] = (("time", "axis"), np.array([r["cg"][0] for r in rec]), {"units": "m"})
    if plant.bars:
        coords["component"] = ["longitudinal", "lateral", "axial"]
        dv["towbar_force"] = (("time", "component"), np.array([r["towbar"][0] for r in rec]), {"units": "N"})
    if plant.ties:
        coords["tie_down"] = [c.name for c in sc.tie_downs]
        tie = np.array([r["tie"] for r in rec]).reshape(len(rec), len(plant.ties), 2)
        dv["tie_down_tension"] = (("time", "tie_down"), tie[:, :, 0], {"units": "N"})
        dv["tie_down_length"] = (("time", "tie_down"), tie[:, :, 1], {"units": "m"})
        dv["tie_down_slack"] = (("time", "tie_down"), (tie[:, :, 0] <= 0.0).astype("int8"), {"units": "1"})
    if plant.drives:
        dv["drive_force"] = (("time",), np.array([r["drive"][0] for r in rec]), {"units": "N"})
    return xr.Dataset(
        dv,
        coords=coords,
        attrs={
            "wall_time_s": wall,
            "complete": int(complete),
            "time_step_s": dt,
            "tendon_check_N": plant.tendon_check,
            "scenario_name": sc.name,
        },
    )


# =====================================================================================================
# Comparison
# =====================================================================================================


def _quantities(sc):
    """(quantity, variable, selection dims, elements, kind) of the compared quantities."""
    q = []
    speed = [w.name for w in sc.winches if w.control.mode == "speed"]
    if speed:
        q.append(("max_rope_tension", "rope_tension", "winch", speed, "max"))
    if sc.tow_bars:
        q.append(("max_abs_towbar_axial_force", "towbar_force", "component", ["axial"], "maxabs"))
    tires = [_tire_name(g.name) for b in sc.bodies for g in b.gears]
    gears = [g.name for b in sc.bodies for g in b.gears]
    q.append(("lateral_tire_force_range", "tire_force", "tire", tires, "range"))
    braked = _braked_tires(sc)
    if braked:
        q.append(("longitudinal_tire_force_range", "tire_force_longitudinal", "tire", braked, "range"))
    q.append(("gear_force_range", "gear_force", "gear", gears, "range"))
    if sc.tie_downs:
        q.append(("max_tie_down_tension", "tie_down_tension", "tie_down", [c.name for c in sc.tie_downs], "max"))
    q.append(("cg_displacement", "cg_position", "axis", ["x", "y", "z"], "displacement"))
    return q


def _compared_elements(ds, sc):
    """decktow's Dataset narrowed to the elements the MuJoCo model records one of: its first tow bar
    (decktow's ``towbar_force`` is (time, tow_bar, component), MuJoCo's record (time, component))."""
    if sc.tow_bars:
        ds = ds.sel(tow_bar=sc.tow_bars[0].name, drop=True)
    return ds


def _braked_tires(sc):
    """The tires of the braked gears: their longitudinal force carries the brake (a free wheel's hardly any)."""
    return [_tire_name(g.name) for b in sc.bodies for g in b.gears if g.brake]


def _series(ds, var, dim, el):
    if var == "tire_force_longitudinal":
        return np.asarray(ds["tire_force"].sel({dim: el, "direction": "longitudinal"}).values, float)
    da = ds[var].sel({dim: el})
    if var == "tire_force":
        da = da.sel(direction="lateral")
    return np.asarray(da.values, float)


def _history_names(sc):
    h = []
    if sc.winches:
        h.append(("rope_tension_history", "rope_tension", "winch", [w.name for w in sc.winches]))
    if sc.tow_bars:
        h.append(("towbar_force_history", "towbar_force", "component", ["longitudinal", "lateral", "axial"]))
    h.append(
        ("lateral_tire_force_history", "tire_force", "tire", [_tire_name(g.name) for b in sc.bodies for g in b.gears])
    )
    if _braked_tires(sc):
        h.append(("longitudinal_tire_force_history", "tire_force_longitudinal", "tire", _braked_tires(sc)))
    h.append(("gear_force_history", "gear_force", "gear", [g.name for b in sc.bodies for g in b.gears]))
    if sc.tie_downs:
        h.append(("tie_down_tension_history", "tie_down_tension", "tie_down", [c.name for c in sc.tie_downs]))
    h.append(("cg_position_history", "cg_position", "axis", ["x", "y", "z"]))
    return h


def _extreme(x, kind):
    if kind == "max":
        return float(np.max(x))
    if kind == "maxabs":
        return float(np.max(np.abs(x)))
    if kind == "range":
        return float(np.max(x) - np.min(x))
    return float(x[-1] - x[0])


def _nrms(a, ref):
    """RMS(a - ref) / range(ref); 0 if both are identical constants."""
    rng = float(np.max(ref) - np.min(ref))
    rms = float(np.sqrt(np.mean((a - ref) ** 2)))
    if rng == 0.0:
        return 0.0 if rms == 0.0 else math.inf
    return rms / rng


def compare(scenario, duration: float | None = None, fine: bool = True, _runs: dict | None = None) -> list[dict]:
    """Run decktow and MuJoCo (at the scenario's time step, and at time_step / 4 if ``fine``) and compare.

    Rows: ``scenario, quantity, element, decktow, mujoco, relative_difference, target, pass`` and, for
    information, ``mujoco_fine`` (the dt/4 MuJoCo value) and ``fine_difference`` (MuJoCo dt against
    dt/4, on the same measure: MuJoCo's own discretisation error), ``unit``.

    - extremes (``max_rope_tension`` of the speed-controlled winch, ``max_abs_towbar_axial_force``,
      ``max_tie_down_tension`` per chain, ``lateral_tire_force_range``, ``longitudinal_tire_force_range``
      of the braked tires and ``gear_force_range`` = max - min over the run, per element):
      relative difference ``|mujoco - decktow| / |decktow|``, target 1 %;
    - ``cg_displacement`` (last minus first aircraft CG position in deck axes, per axis): relative
      difference per axis ``|d_mj - d_dt|_i / max(|d_dt,i|, 1 mm)`` (an axis that hardly moves is
      judged on a 1 mm scale, ``CG_DISPLACEMENT_FLOOR``), target 1 %;
    - ``run_complete`` per side (decktow, MuJoCo, MuJoCo dt/4): a run that stopped early fails.
    - ``*_history``: the time histories, normalised RMS difference ``RMS(mujoco - decktow) /
      (max - min of decktow)``; the decktow and mujoco columns hold each side's range; target 2 %.
    """
    from ..scenario.load import load_scenario
    from ..simulate import simulate

    sc = _with_duration(load_scenario(scenario), duration)
    _require_modelled(sc)  # before either side runs
    res = simulate(sc)
    dt_ds = _compared_elements(res.data, sc)
    mj = run_mujoco(sc)
    mjf = run_mujoco(sc, time_step=sc.time_step / FINE_FACTOR) if fine else None
    if _runs is not None:
        _runs.update(
            decktow=dt_ds,
            mujoco=mj,
            mujoco_fine=mjf,
            wall={
                "decktow": res.wall_time_s,
                "mujoco": mj.attrs["wall_time_s"],
                "mujoco_fine": mjf.attrs["wall_time_s"] if fine else None,
            },
        )
    complete = {"decktow": bool(res.complete), "mujoco": bool(mj.attrs["complete"])}
    if fine:
        complete["mujoco_fine"] = bool(mjf.attrs["complete"])
    n = min(dt_ds.sizes["time"], mj.sizes["time"])
    if not np.allclose(dt_ds.time.values[:n], mj.time.values[:n], atol=1e-9):
        raise RuntimeError("decktow and MuJoCo output grids differ")
    dt_ds, mj = dt_ds.isel(time=slice(0, n)), mj.isel(time=slice(0, n))
    if mjf is not None:
        mjf = mjf.isel(time=slice(0, n))
    rows = []
    # a run that stopped early is a failed comparison, whatever its shorter common part shows
    for side, ok in complete.items():
        rows.append(
            dict(
                scenario=sc.name,
                quantity="run_complete",
                element=side,
                decktow=float(complete["decktow"]),
                mujoco=float(ok),
                relative_difference=0.0 if ok else 1.0,
                target=0.0,
                **{"pass": ok},
                mujoco_fine=None,
                fine_difference=None,
                unit="-",
            )
        )

    def row(quantity, element, a, b, rel, target, fine_val, fine_diff, unit):
        rows.append(
            dict(
                scenario=sc.name,
                quantity=quantity,
                element=element,
                decktow=a,
                mujoco=b,
                relative_difference=rel,
                target=target,
                **{"pass": bool(rel <= target)},
                mujoco_fine=fine_val,
                fine_difference=fine_diff,
                unit=unit,
            )
        )

    for quantity, var, dim, elements, kind in _quantities(sc):
        unit = "m" if var == "cg_position" else "N"
        if kind == "displacement":
            ref = np.array([_extreme(_series(dt_ds, var, dim, e), kind) for e in elements])
            got = np.array([_extreme(_series(mj, var, dim, e), kind) for e in elements])
            fin = np.array([_extreme(_series(mjf, var, dim, e), kind) for e in elements]) if fine else None
            for i, e in enumerate(elements):
                norm = max(abs(ref[i]), CG_DISPLACEMENT_FLOOR)  # per axis; a ~zero axis on a 1 mm scale
                row(
                    quantity,
                    e,
                    ref[i],
                    got[i],
                    abs(got[i] - ref[i]) / norm,
                    EXTREME_TARGET,
                    None if fin is None else fin[i],
                    None if fin is None else abs(got[i] - fin[i]) / norm,
                    unit,
                )
            continue
        for e in elements:
            a = _extreme(_series(dt_ds, var, dim, e), kind)
            b = _extreme(_series(mj, var, dim, e), kind)
            f = _extreme(_series(mjf, var, dim, e), kind) if fine else None
            scale = abs(a) if a != 0.0 else 1.0
            row(
                quantity,
                e,
                a,
                b,
                abs(b - a) / scale,
                EXTREME_TARGET,
                f,
                None if f is None else abs(b - f) / scale,
                unit,
            )
    for quantity, var, dim, elements in _history_names(sc):
        unit = "m" if var == "cg_position" else "N"
        for e in elements:
            a, b = _series(dt_ds, var, dim, e), _series(mj, var, dim, e)
            f = _series(mjf, var, dim, e) if fine else None
            rng = float(np.max(a) - np.min(a))
            fdiff = None
            if f is not None:
                fdiff = float(np.sqrt(np.mean((b - f) ** 2))) / rng if rng > 0 else 0.0
            row(
                quantity,
                e,
                rng,
                float(np.max(b) - np.min(b)),
                _nrms(b, a),
                NRMS_TARGET,
                None if f is None else float(np.max(f) - np.min(f)),
                fdiff,
                unit,
            )
    return rows


COLUMNS = [
    "scenario",
    "quantity",
    "element",
    "decktow",
    "mujoco",
    "relative_difference",
    "target",
    "pass",
    "mujoco_fine",
    "fine_difference",
    "unit",
]


def _csv(rows) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(
            {k: ("" if r.get(k) is None else (f"{r[k]:.10g}" if isinstance(r[k], float) else r[k])) for k in COLUMNS}
        )
    return buf.getvalue()


def _figures(sc, runs, rows, fig_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig_dir.mkdir(parents=True, exist_ok=True)
    written = []
    dt_ds, mj, mjf = runs["decktow"], runs["mujoco"], runs["mujoco_fine"]
    n = min(dt_ds.sizes["time"], mj.sizes["time"])
    t = dt_ds.time.values[:n]
    nrms = {(r["quantity"], r["element"]): r["relative_difference"] for r in rows}
    for quantity, var, dim, elements in _history_names(sc):
        fig, axes = plt.subplots(len(elements), 1, figsize=(9, 1.9 * len(elements) + 0.8), sharex=True, squeeze=False)
        for ax, e in zip(axes[:, 0], elements, strict=True):
            ax.plot(t, _series(dt_ds, var, dim, e)[:n], "-", lw=1.6, color="tab:blue", label="decktow")
            ax.plot(t, _series(mj, var, dim, e)[:n], "--", lw=1.1, color="tab:red", label="MuJoCo")
            if mjf is not None:
                ax.plot(t, _series(mjf, var, dim, e)[:n], ":", lw=1.0, color="k", label=f"MuJoCo dt/{FINE_FACTOR}")
            unit = "m" if var == "cg_position" else "N"
            diff = ax.twinx()  # the differences, on their own scale (they are far below the line widths)
            diff.plot(
                t,
                _series(mj, var, dim, e)[:n] - _series(dt_ds, var, dim, e)[:n],
                lw=0.7,
                color="tab:green",
                label="MuJoCo - decktow (right)",
            )
            if mjf is not None:
                diff.plot(
                    t,
                    _series(mjf, var, dim, e)[:n] - _series(mj, var, dim, e)[:n],
                    lw=0.6,
                    color="0.5",
                    label=f"MuJoCo dt/{FINE_FACTOR} - MuJoCo dt (right)",
                )
            diff.set_ylabel(f"difference [{unit}]", fontsize=7)
            diff.tick_params(labelsize=7)
            if ax is axes[0, 0]:  # one legend for both scales, outside the axes (never over the data)
                h1, l1 = ax.get_legend_handles_labels()
                h2, l2 = diff.get_legend_handles_labels()
                ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left", bbox_to_anchor=(1.12, 1.0), borderaxespad=0)
            ax.set_ylabel(f"{e} [{unit}]", fontsize=8)
            ax.set_title(f"{e}: NRMS {100 * nrms[(quantity, e)]:.3g} % of range", fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("time [s]")
        fig.suptitle(f"{sc.name}: {quantity.replace('_', ' ')}, decktow vs MuJoCo", fontsize=10)
        fig.tight_layout()
        path = fig_dir / f"{sc.name}_{quantity}.png"
        try:
            with atomic_path(path) as tmp:
                fig.savefig(tmp, dpi=90, format="png", bbox_inches="tight")  # the legend outside
        finally:
            plt.close(fig)
        written.append(path)
    return written


def validate(
    scenarios=("three-winch", "rod-traction"),
    out_dir="decktow-validation",
    duration: float | None = None,
    fine: bool = True,
    overrides: list[str] | None = None,
    figures: bool = True,
    overwrite: bool = False,
) -> list[dict]:
    """Compare each scenario; write ``out_dir/validation.csv`` (atomically) and ``out_dir/figures/*.png``.

    ``out_dir``: a folder path or an :class:`decktow.io.OutFolder`; decktow's folder rule applies
    (:mod:`decktow.io`; ``overwrite`` as for ``decktow validate mujoco --overwrite``).

    A scenario with an element the check does not model is refused (ScenarioError) before any run.
    """
    from ..io import writing
    from ..scenario.load import load_scenario

    rows = []
    loaded = [load_scenario(s, list(overrides or [])) for s in scenarios]
    for sc in loaded:  # refuse before anything runs or is written
        _require_modelled(sc)
    with writing(out_dir, command="validate mujoco", overwrite=overwrite, expect=["validation.csv"]) as folder:
        out = Path(folder.path)
        for sc in loaded:
            runs = {}
            r = compare(sc, duration=duration, fine=fine, _runs=runs)
            rows += r
            if figures:
                _figures(_with_duration(sc, duration), runs, r, out / "figures")
        atomic_write_text(out / "validation.csv", _csv(rows))
    return rows


def markdown(rows, figure_dir_relative: str = "figures") -> str:
    """A markdown section for docs/validation.md: the table and links to the overlay figures."""
    lines = [
        "## decktow against MuJoCo",
        "",
        "Same scenario, same laws, same initial state, both by fixed-step RK4 at the scenario's time step. "
        "Extremes: |mujoco - decktow| / |decktow| (CG displacement: per axis, over max(|decktow|, 1 mm)), "
        "target 1 %. `run_complete`: each run reached the end (1) or stopped early (0, a failure). "
        "Histories: RMS(mujoco - decktow) / range(decktow), target 2 % (the decktow and "
        "mujoco columns hold the ranges). `MuJoCo dt/4`: MuJoCo's own discretisation difference.",
        "",
        "| scenario | quantity | element | decktow | MuJoCo | difference | target | pass | MuJoCo dt/4 diff. |",
        "|---|---|---|---:|---:|---:|---:|---|---:|",
    ]
    for r in rows:
        fd = "" if r.get("fine_difference") is None else f"{100 * r['fine_difference']:.3g} %"
        lines.append(
            f"| {r['scenario']} | {r['quantity']} | {r['element']} | {r['decktow']:.6g} | {r['mujoco']:.6g} | "
            f"{100 * r['relative_difference']:.3g} % | {100 * r['target']:g} % | "
            f"{'yes' if r['pass'] else '**no**'} | {fd} |"
        )
    lines.append("")
    seen = []
    for r in rows:
        key = (r["scenario"], r["quantity"])
        if r["quantity"].endswith("_history") and key not in seen:
            seen.append(key)
            lines.append(
                f"![{r['scenario']} {r['quantity']}]({figure_dir_relative}/{r['scenario']}_{r['quantity']}.png)"
            )
    return "\n".join(lines) + "\n"
