"""Ship motion and deck kinematics: the papers' harmonic motion (winch paper section 2.1.4, Eq. 11) or
a six-degree-of-freedom motion table (irregular seas, measured motion; decktow.sea).

The simulation frame moves with the ship's mean forward speed (a Galilean frame, so it is
inertial): x forward, y to port, z up, origin at the ship's motion reference point (the papers:
the rotation centre) at its mean position. The deck origin is the point ``ship.spot`` of the ship
in ship axes. The ship speed enters the kernel only through the wind (Eq. 12); in irregular seas
it also sets the encounter frequencies of the table (decktow.sea.encounter).
"""

from __future__ import annotations

import math

from ._jit import _JIT, njit
from .frames import matmul, matvec, rot_x, rot_y, rot_z, vadd, vcross, vsub

# outputs (one row): the reference point's six motions (surge, sway, heave [m], roll, pitch, yaw
# [rad]), then the deck origin's displacement from its mean position and its velocity (frame axes)
SO_SURGE, SO_SWAY, SO_HEAVE, SO_ROLL, SO_PITCH, SO_YAW = range(6)
SO_DECK_X, SO_DECK_Y, SO_DECK_Z, SO_DECK_VX, SO_DECK_VY, SO_DECK_VZ = range(6, 12)
SO_N = 12
# work: the ship kinematics of the last time evaluated (Work.ship_cache)
SHIP_CACHE_N = 25  # time, R (9), origin (3), origin velocity (3), omega (3), motions (6)

# layout of the ship parameter block (model.compile writes it)
SHIP_ROLL_AMP, SHIP_ROLL_PERIOD, SHIP_ROLL_PHASE = 0, 1, 2
SHIP_PITCH_AMP, SHIP_PITCH_PERIOD, SHIP_PITCH_PHASE = 3, 4, 5
SHIP_HEAVE_AMP, SHIP_HEAVE_PERIOD, SHIP_HEAVE_PHASE = 6, 7, 8
SHIP_DECK_X, SHIP_DECK_Y, SHIP_DECK_Z = 9, 10, 11
SHIP_SPEED = 12
# motion source: SHIP_MODE_HARMONIC (the papers' Eq. 11) or SHIP_MODE_TABLE (the rows of
# ModelArrays.ship_table at times SHIP_TABLE_T0 + j / SHIP_TABLE_RATE)
SHIP_MODE, SHIP_TABLE_T0, SHIP_TABLE_RATE = 13, 14, 15
SHIP_NPARAM = 16
SHIP_MODE_HARMONIC, SHIP_MODE_TABLE = 0.0, 1.0
# columns of the motion table: the motion of the reference point in the simulation frame
# (surge, sway, heave [m], roll, pitch, yaw [rad]) and their time derivatives
(TAB_SURGE, TAB_SWAY, TAB_HEAVE, TAB_ROLL, TAB_PITCH, TAB_YAW) = range(6)
TAB_RATE = 6  # column of d/dt of DOF k: TAB_RATE + k
TAB_N = 12


@njit(**_JIT)
def ramp_rows(table, r, dr):
    """Ramp the first ``len(r)`` rows of a motion table in place: f -> r f, f' -> r f' + r' f.

    ``r``, ``dr``: the ramp and its rate at those rows (computed by the caller). The same operations
    in the same order as the numpy expression ``r * f' + dr * f`` (no contraction: bit-identical),
    in one pass without the strided temporaries of broadcasting (the ramp of the winch baseline's 5000
    ramped rows, with its cos and sin: 0.83 -> 0.23 ms).
    """
    for i in range(r.shape[0]):
        ri, dri = r[i], dr[i]
        for k in range(TAB_RATE):
            f = table[i, k]
            table[i, TAB_RATE + k] = ri * table[i, TAB_RATE + k] + dri * f
            table[i, k] = ri * f


@njit(**_JIT)
def harmonic(amplitude, period, phase, t):
    """Value and rate of ``amplitude * sin(2 pi t / period + phase)``.

    Parameters
    ----------
    amplitude : float
        phi0, theta0 [rad] or z0 [m].
    period : float
        T_phi, T_theta or T_z [s].
    phase : float
        eta [rad].
    t : float
        Time [s].

    Returns
    -------
    (value, rate) : tuple of float
        [rad] and [rad/s], or [m] and [m/s].

    References
    ----------
    Winch paper, section 2.1.4, Eq. 11.
    """
    w = 2.0 * math.pi / period
    arg = w * t + phase
    return amplitude * math.sin(arg), amplitude * w * math.cos(arg)


@njit(**_JIT)
def harmonic_state(ship, t):
    """Ship attitude and motion at time ``t`` in the papers' harmonic roll, pitch and heave.

    Parameters
    ----------
    ship : ndarray (SHIP_NPARAM,)
        Ship parameter block (SI units: rad, s, m, m/s).
    t : float
        Time [s].

    Returns
    -------
    R : 9-tuple
        Ship (deck) axes to simulation-frame rotation, Cardan roll-pitch ``A(phi) A(theta)``.
    origin : 3-tuple
        Ship rotation centre [m] (heave along z).
    origin_velocity : 3-tuple
        [m/s].
    omega : 3-tuple
        Ship angular velocity in simulation-frame components [rad/s]:
        ``(dphi/dt, dtheta/dt cos(phi), dtheta/dt sin(phi))``.
    motion : 6-tuple
        (surge [m], sway [m], heave [m], roll [rad], pitch [rad], yaw [rad]); surge, sway, yaw = 0.

    References
    ----------
    Winch paper, Eq. 11 (motions) and section 2.2.2 (Cardan matrix, angular-velocity map Eq. 18
    with phi3 = 0).
    """
    phi, dphi = harmonic(ship[SHIP_ROLL_AMP], ship[SHIP_ROLL_PERIOD], ship[SHIP_ROLL_PHASE], t)
    theta, dtheta = harmonic(ship[SHIP_PITCH_AMP], ship[SHIP_PITCH_PERIOD], ship[SHIP_PITCH_PHASE], t)
    z, dz = harmonic(ship[SHIP_HEAVE_AMP], ship[SHIP_HEAVE_PERIOD], ship[SHIP_HEAVE_PHASE], t)
    R = matmul(rot_x(phi), rot_y(theta))
    omega = (dphi, dtheta * math.cos(phi), dtheta * math.sin(phi))
    return R, (0.0, 0.0, z), (0.0, 0.0, dz), omega, (0.0, 0.0, z, phi, theta, 0.0)


@njit(**_JIT)
def table_state(ship, table, t):
    """Ship attitude and motion at time ``t`` from the motion table (six degrees of freedom).

    Row ``j = round((t - t0) * rate)`` of ``table`` holds the reference point's surge x, sway y, heave
    z [m], roll phi, pitch theta, yaw psi [rad] and their rates. The rows are computed before the
    run at the RK4 stage times (fixed step dt: a half-step grid, rate = 2 / dt), so the motion the
    kernel sees is exact there, not interpolated; times before the first or after the last row
    take the nearest row.

    The attitude is ``R = A_z(psi) A_x(phi) A_y(theta)``: with psi = 0 the papers' Cardan matrix
    ``A(phi) A(theta)`` (winch paper section 2.2.2). Its angular velocity, frame components:
    ``omega = (0, 0, dpsi/dt) + A_z(psi) (dphi/dt, dtheta/dt cos(phi), dtheta/dt sin(phi))``.

    Returns the same five tuples as :func:`harmonic_state`.
    """
    n = table.shape[0]
    j = int(math.floor((t - ship[SHIP_TABLE_T0]) * ship[SHIP_TABLE_RATE] + 0.5))
    j = min(max(j, 0), n - 1)
    x, y, z = table[j, TAB_SURGE], table[j, TAB_SWAY], table[j, TAB_HEAVE]
    phi, theta, psi = table[j, TAB_ROLL], table[j, TAB_PITCH], table[j, TAB_YAW]
    dphi, dtheta, dpsi = table[j, TAB_RATE + TAB_ROLL], table[j, TAB_RATE + TAB_PITCH], table[j, TAB_RATE + TAB_YAW]
    Rz = rot_z(psi)
    R = matmul(Rz, matmul(rot_x(phi), rot_y(theta)))
    w = matvec(Rz, (dphi, dtheta * math.cos(phi), dtheta * math.sin(phi)))
    omega = (w[0], w[1], w[2] + dpsi)
    V = (table[j, TAB_RATE + TAB_SURGE], table[j, TAB_RATE + TAB_SWAY], table[j, TAB_RATE + TAB_HEAVE])
    return R, (x, y, z), V, omega, (x, y, z, phi, theta, psi)


@njit(**_JIT)
def ship_state(ship, table, t):
    """Ship attitude and motion at time ``t``: :func:`harmonic_state` or :func:`table_state`.

    Parameters
    ----------
    ship : ndarray (SHIP_NPARAM,)
        Ship parameter block (SI units: rad, s, m, m/s); ``ship[SHIP_MODE]`` selects the source.
    table : ndarray (n, TAB_N)
        Motion table (read only in table mode; a (1, TAB_N) placeholder otherwise).
    t : float
        Time [s].

    Returns
    -------
    (R, origin, origin_velocity, omega, motion)
        Ship axes to frame rotation (9-tuple, row major), reference point [m] and its velocity
        [m/s], angular velocity in frame components [rad/s], and the six motions (surge, sway,
        heave [m], roll, pitch, yaw [rad]).
    """
    if ship[SHIP_MODE] == SHIP_MODE_TABLE:
        return table_state(ship, table, t)
    return harmonic_state(ship, t)


@njit(**_JIT)
def deck_point(ship, R, origin, omega, origin_velocity, p_deck):
    """Position and velocity [m, m/s] of a point fixed on the deck, given in deck axes [m].

    The deck frame has the ship's axes and its origin at ``ship[SHIP_DECK_X:SHIP_DECK_Z+1]`` in
    ship axes. Velocity is ``v_O + omega x (p - O)`` (rigid ship).
    """
    rel = (ship[SHIP_DECK_X] + p_deck[0], ship[SHIP_DECK_Y] + p_deck[1], ship[SHIP_DECK_Z] + p_deck[2])
    arm = matvec(R, rel)
    pos = vadd(origin, arm)
    vel = vadd(origin_velocity, vcross(omega, arm))
    return pos, vel


@njit(inline="always", **_JIT)
def ship_record(ship, motion, Od, Vd, out):
    """Record the ship's outputs in ``out`` (1, SO_N): the reference point's six motions, the
    deck origin's displacement from its mean position ``ship.spot`` and its velocity (frame axes)."""
    for k in range(6):
        out[0, SO_SURGE + k] = motion[k]
    for k in range(3):
        out[0, SO_DECK_X + k] = Od[k] - ship[SHIP_DECK_X + k]
        out[0, SO_DECK_VX + k] = Vd[k]


@njit(**_JIT)
def deck_velocity_at(origin, origin_velocity, omega, p):
    """Velocity [m/s] of the deck material point at simulation-frame position ``p`` [m]."""
    return vadd(origin_velocity, vcross(omega, vsub(p, origin)))


@njit(**_JIT)
def ship_state_cached(ship, table, t, cache):
    """:func:`ship_state` memoised on ``t`` in ``cache`` (25 floats; cache[0] = time, NaN = empty).

    RK4 evaluates the ship twice at t + dt/2 and the first stage of each step at the previous
    step's end time: the cache saves a third of the trigonometry.
    """
    if cache[0] == t:
        R = (cache[1], cache[2], cache[3], cache[4], cache[5], cache[6], cache[7], cache[8], cache[9])
        return (
            R,
            (cache[10], cache[11], cache[12]),
            (cache[13], cache[14], cache[15]),
            (cache[16], cache[17], cache[18]),
            (cache[19], cache[20], cache[21], cache[22], cache[23], cache[24]),
        )
    R, O, V, w, a = ship_state(ship, table, t)
    cache[0] = t
    for i in range(9):
        cache[1 + i] = R[i]
    for i in range(3):
        cache[10 + i] = O[i]
        cache[13 + i] = V[i]
        cache[16 + i] = w[i]
    for i in range(6):
        cache[19 + i] = a[i]
    return R, O, V, w, a
