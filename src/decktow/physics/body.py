"""Rigid body with point-mass wheels sliding on body-fixed struts: Newton-Euler (section 2.1.1).

Unknowns per body: the CG acceleration a (body-axes components), the angular acceleration alpha
(body axes) and the strut accelerations dd1_j of its wheels. Each wheel j sits at
``rho_j = rho0_j + axis_j d1_j`` (body axes, from the CG) and moves with the body except along its
strut axis. Eliminating the wheel equations leaves a 6x6 symmetric positive-definite system:

    [ m I + sum m_j P_j              sum m_j (-[rho_j]x - axis_j s_j^T) ] [a    ]   [f]
    [ sym.                I + sum m_j (|rho_j|^2 I - rho_j rho_j^T - s_j s_j^T) ] [alpha] = [g]

with ``P_j = I - axis_j axis_j^T`` and ``s_j = rho_j x axis_j``; then
``dd1_j = h_j / m_j - axis_j . a - s_j . alpha``. The 6x6 system is solved by an explicit
LDL^T factorisation (faster than np.linalg.solve at this size, and allocation-free).

References
----------
Winch paper, section 2.1.1, Eqs. 1-2 (Newton and Euler equations); the wheel masses of Table 1
moving along the telescopic struts of section 2.1.3.
"""

from __future__ import annotations

from ._jit import _JIT, _STAGE, njit
from .frames import (
    cardan_angles,
    matTmat,
    matTvec,
    matvec,
    quat_derivative,
    quat_to_matrix,
    vadd,
    vcross,
    vdot,
    vscale,
    vsub,
)
from .ship import deck_velocity_at
from .wind import GUST_END, GUST_START, gust_force

# bodies --------------------------------------------------------------------------------------
B_MASS, B_IXX, B_IYY, B_IZZ, B_WIND_FX, B_WIND_FY = 0, 1, 2, 3, 4, 5  # wind: constant per run (Eq. 12)
B_WIND_C = 6  # C of the body's wind law Q = C V^2 [N s^2/m^2] (a gust's force, physics/wind.py)
B_NF = 7
BI_STATE = 0
B_NI = 1
BODY_STATES = ["x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"]  # r, q, v, omega
BODY_NSTATE = len(BODY_STATES)  # r inertial, q body->frame, v inertial, omega body axes
# outputs per body
(BO_PX, BO_PY, BO_PZ, BO_VX, BO_VY, BO_VZ, BO_ROLL, BO_PITCH, BO_YAW, BO_IX, BO_IY, BO_IZ) = range(12)
# stability (physics/tipover.py): force-angle margin [N m], its minimum angle [rad], tip ratios lateral, longitudinal
BO_MARGIN, BO_MARGIN_ANGLE, BO_TIP_LAT, BO_TIP_LON = 12, 13, 14, 15
BO_N = 16
# work: the pose block per body (Work.pose), shared by its elements: R (9), r (3), v (3), omega (3),
# then in body axes: gravity (3), deck normal (3), CG height above the deck plane (1), CG from the
# ship's rotation centre (3), ship origin velocity (3), ship angular velocity (3), CG velocity (3)
POSE_N = 37


@njit(**_JIT)
def init_body_system(M, rhs, mass, ixx, iyy, izz, force, moment, omega):
    """Start the 6x6 system of a bare rigid body: diag(m, m, m, I) and the rhs (F, M - w x I w).

    The system is symmetric and only its lower triangle is stored: this zeroes the lower triangle
    and leaves the strict upper triangle as it was.

    Parameters
    ----------
    M : ndarray (6, 6), rhs : ndarray (6,)
        Work arrays, overwritten.
    mass : float
        m [kg]. ixx, iyy, izz : principal inertia about the CG [kg m^2].
    force, moment : 3-tuple
        Resultant external force [N] (including the body's weight) and moment about the CG [N m],
        body axes.
    omega : 3-tuple
        Angular velocity, body axes [rad/s].
    """
    for i in range(6):
        for j in range(i + 1):  # the lower triangle: the only part add_wheel and solve_spd6 use
            M[i, j] = 0.0
    M[0, 0] = mass
    M[1, 1] = mass
    M[2, 2] = mass
    M[3, 3] = ixx
    M[4, 4] = iyy
    M[5, 5] = izz
    iw = (ixx * omega[0], iyy * omega[1], izz * omega[2])
    gyro = vcross(omega, iw)
    rhs[0] = force[0]
    rhs[1] = force[1]
    rhs[2] = force[2]
    rhs[3] = moment[0] - gyro[0]
    rhs[4] = moment[1] - gyro[1]
    rhs[5] = moment[2] - gyro[2]


@njit(**_JIT)
def add_load(rhs, force, moment):
    """Add a force [N] and its moment about the CG [N m], both body axes, to a body's 6x6 rhs."""
    rhs[0] += force[0]
    rhs[1] += force[1]
    rhs[2] += force[2]
    rhs[3] += moment[0]
    rhs[4] += moment[1]
    rhs[5] += moment[2]


@njit(inline="always", **_JIT)  # 7 calls per rhs: inlined, a call costs more than its body
def add_wheel(M, rhs, wheel_mass, rho, axis, axial_rhs, bias):
    """Add one strut-guided wheel to a body's 6x6 system.

    Parameters
    ----------
    wheel_mass : float
        m_j [kg].
    rho : 3-tuple
        Wheel centre from the body CG, body axes [m].
    axis : 3-tuple
        Unit strut axis, body axes, pointing from the wheel toward the fuselage.
    axial_rhs : float
        h_j = axis . (F_tire + m_j g) - F_strut - m_j axis . bias [N].
    bias : 3-tuple
        Velocity-dependent wheel acceleration omega x (omega x rho) + 2 dd1/dt omega x axis [m/s^2].

    Notes
    -----
    Only the lower triangle of M is updated (the system is symmetric; solve_spd6 reads no other
    entry). The external forces on the wheel (tire force, its weight) are added to the rhs by the caller;
    this adds the inertial coupling and moves ``axis h_j + m_j bias`` to the rhs.
    """
    m = wheel_mass
    s = vcross(rho, axis)
    rr = vdot(rho, rho)
    # known part of the wheel's inertial force, moved to the right-hand side
    kx = axis[0] * axial_rhs + m * bias[0]
    ky = axis[1] * axial_rhs + m * bias[1]
    kz = axis[2] * axial_rhs + m * bias[2]
    k = (kx, ky, kz)
    mk = vcross(rho, k)
    rhs[0] -= kx
    rhs[1] -= ky
    rhs[2] -= kz
    rhs[3] -= mk[0]
    rhs[4] -= mk[1]
    rhs[5] -= mk[2]
    # lower triangle only (solve_spd6 reads no other entry): the translational and rotational
    # 3x3 blocks on and below their diagonals, and the whole coupling block M[3:6, 0:3]
    ax0, ax1, ax2 = axis
    r0, r1, r2 = rho
    s0, s1, s2 = s
    M[0, 0] += m * (1.0 - ax0 * ax0)
    M[1, 0] -= m * ax1 * ax0
    M[1, 1] += m * (1.0 - ax1 * ax1)
    M[2, 0] -= m * ax2 * ax0
    M[2, 1] -= m * ax2 * ax1
    M[2, 2] += m * (1.0 - ax2 * ax2)
    # coupling M[3 + j, i] = m (-[rho]x[i, j] - axis_i s_j)
    M[3, 0] -= m * ax0 * s0
    M[3, 1] += m * (-r2 - ax1 * s0)
    M[3, 2] += m * (r1 - ax2 * s0)
    M[4, 0] += m * (r2 - ax0 * s1)
    M[4, 1] -= m * ax1 * s1
    M[4, 2] += m * (-r0 - ax2 * s1)
    M[5, 0] += m * (-r1 - ax0 * s2)
    M[5, 1] += m * (r0 - ax1 * s2)
    M[5, 2] -= m * ax2 * s2
    # rotational block m (|rho|^2 I - rho rho^T - s s^T)
    M[3, 3] += m * (rr - r0 * r0 - s0 * s0)
    M[4, 3] -= m * (r1 * r0 + s1 * s0)
    M[4, 4] += m * (rr - r1 * r1 - s1 * s1)
    M[5, 3] -= m * (r2 * r0 + s2 * s0)
    M[5, 4] -= m * (r2 * r1 + s2 * s1)
    M[5, 5] += m * (rr - r2 * r2 - s2 * s2)


@njit(inline="always", **_JIT)  # one call site per body loop: inlined, 2.6 % faster rod rhs (in-process A/B)
def solve_spd6(M, rhs):
    """Solve the 6x6 symmetric positive-definite system M x = rhs in place (x in rhs).

    Explicit LDL^T factorisation (no square roots; one division per pivot), lower triangle of M
    overwritten. Returns False if a pivot is not positive (a non-physical model), True otherwise.
    """
    n = 6
    for j in range(n):
        d = M[j, j]
        for k in range(j):
            d -= M[j, k] * M[j, k] * M[k, k]
        if d <= 0.0:
            return False
        M[j, j] = d
        dj = 1.0 / d
        for i in range(j + 1, n):
            s = M[i, j]
            for k in range(j):
                s -= M[i, k] * M[j, k] * M[k, k]
            M[i, j] = s * dj
    for i in range(n):
        s = rhs[i]
        for k in range(i):
            s -= M[i, k] * rhs[k]
        rhs[i] = s
    for i in range(n):
        rhs[i] = rhs[i] / M[i, i]
    for i in range(n - 1, -1, -1):
        s = rhs[i]
        for k in range(i + 1, n):
            s -= M[k, i] * rhs[k]
        rhs[i] = s
    return True


# --- stage functions of the right-hand side (physics/system.py) -------------------------------------


@njit(**_JIT)
def body_pose(y, s):
    """Rotation matrix (body -> frame), CG position, CG velocity (frame) and omega (body axes) at slot s."""
    R = quat_to_matrix(y[s + 3], y[s + 4], y[s + 5], y[s + 6])
    r = (y[s], y[s + 1], y[s + 2])
    v = (y[s + 7], y[s + 8], y[s + 9])
    w = (y[s + 10], y[s + 11], y[s + 12])
    return R, r, v, w


@njit(**_JIT)
def store_pose(pose, b, R, r, v, w, g_b, n_b, height0, rO_b, vO_b, ws_b, v_b):
    """Per-body quantities shared by its gears (POSE_N columns): the gear loop works in body axes."""
    p = pose[b]
    for i in range(9):
        p[i] = R[i]
    for i in range(3):
        p[9 + i] = r[i]
        p[12 + i] = v[i]
        p[15 + i] = w[i]
        p[18 + i] = g_b[i]
        p[21 + i] = n_b[i]
        p[25 + i] = rO_b[i]
        p[28 + i] = vO_b[i]
        p[31 + i] = ws_b[i]
        p[34 + i] = v_b[i]
    p[24] = height0


@njit(**_JIT)
def pose_of(pose, b):
    """Rotation matrix, CG position, CG velocity and omega of body b from the pose block."""
    p = pose[b]
    R = (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8])
    return R, (p[9], p[10], p[11]), (p[12], p[13], p[14]), (p[15], p[16], p[17])


@njit(**_STAGE)
def body_stage(t, y, body_f, body_i, glob, deck, pose, body_matrix, body_rhs, body_out, record):
    """Start each body's 6x6 system with its weight and the wind (body axes); store its pose block.

    ``deck`` = (Rs, Os, Vs, ws, Od, n): ship rotation, origin, origin velocity, angular velocity,
    deck origin and deck normal (frame components). ``glob``: gravity and a gust (its columns in
    physics/wind.py). Outputs: pose relative to the deck (BO_*).
    """
    Rs, Os, Vs, ws, Od, n = deck
    grav = glob[0]  # system.G_GRAVITY
    gusting = glob[GUST_START] <= t < glob[GUST_END]
    for b in range(body_f.shape[0]):
        s = body_i[b, BI_STATE]
        R, r, v, w = body_pose(y, s)
        g_b = matTvec(R, (0.0, 0.0, -grav))
        # deck quantities in body axes, once per body for all its gears
        rO = vsub(r, Os)
        store_pose(
            pose,
            b,
            R,
            r,
            v,
            w,
            g_b,
            matTvec(R, n),
            vdot(n, vsub(r, Od)),
            matTvec(R, rO),
            matTvec(R, Vs),
            matTvec(R, ws),
            matTvec(R, v),
        )
        m = body_f[b, B_MASS]
        # wind at the CG (winch paper Eq. 12): a constant force in the frame, from model.compile
        fw = (body_f[b, B_WIND_FX], body_f[b, B_WIND_FY], 0.0)
        if gusting:  # the wind of the steady speed and the gust's (physics/wind.py)
            fw = gust_force(glob, t, body_f[b, B_WIND_C])
        fwb = matTvec(R, fw)
        weight_and_wind = vadd(vscale(g_b, m), fwb)
        if record:  # outputs: pose relative to the deck
            rel = matTvec(Rs, vsub(r, Od))
            vrel = matTvec(Rs, vsub(v, deck_velocity_at(Os, Vs, ws, r)))
            eul = cardan_angles(matTmat(Rs, R))
            o = body_out[b]
            o[BO_PX], o[BO_PY], o[BO_PZ] = rel[0], rel[1], rel[2]
            o[BO_VX], o[BO_VY], o[BO_VZ] = vrel[0], vrel[1], vrel[2]
            o[BO_ROLL], o[BO_PITCH], o[BO_YAW] = eul[0], eul[1], eul[2]
            o[BO_IX], o[BO_IY], o[BO_IZ] = r[0], r[1], r[2]
        init_body_system(
            body_matrix[b],
            body_rhs[b],
            m,
            body_f[b, B_IXX],
            body_f[b, B_IYY],
            body_f[b, B_IZZ],
            weight_and_wind,
            (0.0, 0.0, 0.0),
            w,
        )


@njit(**_STAGE)
def solve_stage(y, dy, body_i, body_matrix, body_rhs, pose):
    """Newton-Euler solve of every body with its strut-guided wheels; body state derivatives.

    Leaves (a, alpha) in body axes in ``body_rhs``; returns the index of the first body whose
    matrix is not positive definite, or -1.
    """
    culprit = -1
    for b in range(body_i.shape[0]):
        s = body_i[b, BI_STATE]
        R, r, v, w = pose_of(pose, b)
        if not solve_spd6(body_matrix[b], body_rhs[b]):
            culprit = b
        acc_b = (body_rhs[b, 0], body_rhs[b, 1], body_rhs[b, 2])
        alpha = (body_rhs[b, 3], body_rhs[b, 4], body_rhs[b, 5])
        acc = matvec(R, acc_b)
        qd = quat_derivative(y[s + 3], y[s + 4], y[s + 5], y[s + 6], w[0], w[1], w[2])
        dy[s] = v[0]
        dy[s + 1] = v[1]
        dy[s + 2] = v[2]
        dy[s + 3] = qd[0]
        dy[s + 4] = qd[1]
        dy[s + 5] = qd[2]
        dy[s + 6] = qd[3]
        dy[s + 7] = acc[0]
        dy[s + 8] = acc[1]
        dy[s + 9] = acc[2]
        dy[s + 10] = alpha[0]
        dy[s + 11] = alpha[1]
        dy[s + 12] = alpha[2]
    return culprit
