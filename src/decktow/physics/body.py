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

from numba import njit

from .frames import vcross, vdot

# no allocation inside the kernel: without NRT there are no reference-count operations
_JIT = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", _nrt=False)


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
