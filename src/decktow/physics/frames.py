"""Frames, rotations and small vector algebra for the kernel (winch paper section 2.2).

Vectors are 3-tuples and matrices 9-tuples (row-major) of floats: numba keeps them on the stack,
so the right-hand side allocates nothing. Rotation matrices map body components to fixed-frame
components: ``x_fixed = A @ x_body``.
"""

from __future__ import annotations

import math

from ._jit import _JIT, njit


@njit(**_JIT)
def vadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(**_JIT)
def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(**_JIT)
def vscale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


@njit(**_JIT)
def vdot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(**_JIT)
def vcross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(**_JIT)
def vnorm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@njit(**_JIT)
def matvec(m, v):
    """``m @ v`` for a row-major 9-tuple ``m``."""
    return (
        m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
        m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
        m[6] * v[0] + m[7] * v[1] + m[8] * v[2],
    )


@njit(**_JIT)
def matTvec(m, v):
    """``m.T @ v`` for a row-major 9-tuple ``m``."""
    return (
        m[0] * v[0] + m[3] * v[1] + m[6] * v[2],
        m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
        m[2] * v[0] + m[5] * v[1] + m[8] * v[2],
    )


@njit(**_JIT)
def matmul(a, b):
    """``a @ b`` for row-major 9-tuples."""
    return (
        a[0] * b[0] + a[1] * b[3] + a[2] * b[6],
        a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
        a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
        a[3] * b[0] + a[4] * b[3] + a[5] * b[6],
        a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
        a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
        a[6] * b[0] + a[7] * b[3] + a[8] * b[6],
        a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
        a[6] * b[2] + a[7] * b[5] + a[8] * b[8],
    )


@njit(**_JIT)
def matTmat(a, b):
    """``a.T @ b`` for row-major 9-tuples."""
    return (
        a[0] * b[0] + a[3] * b[3] + a[6] * b[6],
        a[0] * b[1] + a[3] * b[4] + a[6] * b[7],
        a[0] * b[2] + a[3] * b[5] + a[6] * b[8],
        a[1] * b[0] + a[4] * b[3] + a[7] * b[6],
        a[1] * b[1] + a[4] * b[4] + a[7] * b[7],
        a[1] * b[2] + a[4] * b[5] + a[7] * b[8],
        a[2] * b[0] + a[5] * b[3] + a[8] * b[6],
        a[2] * b[1] + a[5] * b[4] + a[8] * b[7],
        a[2] * b[2] + a[5] * b[5] + a[8] * b[8],
    )


@njit(**_JIT)
def rot_x(phi1):
    """Rotation about x by ``phi1`` [rad]: A(phi1) of winch paper section 2.2.2 (Eq. 14)."""
    c, s = math.cos(phi1), math.sin(phi1)
    return (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)


@njit(**_JIT)
def rot_y(phi2):
    """Rotation about y by ``phi2`` [rad]: A(phi2) of winch paper section 2.2.2 (Eq. 15)."""
    c, s = math.cos(phi2), math.sin(phi2)
    return (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)


@njit(**_JIT)
def rot_z(phi3):
    """Rotation about z by ``phi3`` [rad]: A(phi3) of winch paper section 2.2.2 (Eq. 16)."""
    c, s = math.cos(phi3), math.sin(phi3)
    return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


@njit(**_JIT)
def cardan_matrix(phi1, phi2, phi3):
    """Combined Cardan rotation A = A(phi1) A(phi2) A(phi3), x-y-z sequence.

    Parameters
    ----------
    phi1, phi2, phi3 : float
        Cardan angles about x, then the new y, then the new z [rad].

    Returns
    -------
    tuple of 9 float
        Row-major orthogonal matrix mapping body to fixed components.

    Notes
    -----
    ``A = [[c2 c3, -c2 s3, s2], [c1 s3 + s1 s2 c3, c1 c3 - s1 s2 s3, -s1 c2],
    [s1 s3 - c1 s2 c3, s1 c3 + c1 s2 s3, c1 c2]]``.

    References
    ----------
    Winch paper (Nan et al. 2025, Aerospace 12(7):579), section 2.2.2, Eq. 17.
    """
    c1, s1 = math.cos(phi1), math.sin(phi1)
    c2, s2 = math.cos(phi2), math.sin(phi2)
    c3, s3 = math.cos(phi3), math.sin(phi3)
    return (
        c2 * c3,
        -c2 * s3,
        s2,
        c1 * s3 + s1 * s2 * c3,
        c1 * c3 - s1 * s2 * s3,
        -s1 * c2,
        s1 * s3 - c1 * s2 * c3,
        s1 * c3 + c1 * s2 * s3,
        c1 * c2,
    )


@njit(**_JIT)
def cardan_angles(m):
    """Cardan x-y-z angles (phi1, phi2, phi3) [rad] of a rotation matrix (inverse of Eq. 17)."""
    s2 = min(1.0, max(-1.0, m[2]))
    phi2 = math.asin(s2)
    phi1 = math.atan2(-m[5], m[8])
    phi3 = math.atan2(-m[1], m[0])
    return (phi1, phi2, phi3)


@njit(**_JIT)
def cardan_rate_matrix(phi2, phi3):
    """zeta: body angular velocity from Cardan angle rates, ``omega = zeta @ dphi/dt``.

    Notes
    -----
    ``zeta = [[c2 c3, s3, 0], [-c2 s3, c3, 0], [s2, 0, 1]]``; omega in body axes [rad/s].

    References
    ----------
    Winch paper, section 2.2.2, Eqs. 18 and 21.
    """
    c2, s2 = math.cos(phi2), math.sin(phi2)
    c3, s3 = math.cos(phi3), math.sin(phi3)
    return (c2 * c3, s3, 0.0, -c2 * s3, c3, 0.0, s2, 0.0, 1.0)


@njit(**_JIT)
def cardan_rate_matrix_inverse(phi2, phi3):
    """zeta^-1: Cardan angle rates from body angular velocity (winch paper Eqs. 19 and 22).

    Singular at ``phi2 = +-pi/2``; the kernel integrates quaternions and uses this only for output.
    """
    c2 = math.cos(phi2)
    t2 = math.tan(phi2)
    c3, s3 = math.cos(phi3), math.sin(phi3)
    return (c3 / c2, -s3 / c2, 0.0, s3, c3, 0.0, -t2 * c3, t2 * s3, 1.0)


@njit(**_JIT)
def quat_to_matrix(qw, qx, qy, qz):
    """Rotation matrix (body to fixed) of a unit quaternion; normalises the input."""
    n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    w, x, y, z = qw / n, qx / n, qy / n, qz / n
    return (
        1 - 2 * (y * y + z * z),
        2 * (x * y - w * z),
        2 * (x * z + w * y),
        2 * (x * y + w * z),
        1 - 2 * (x * x + z * z),
        2 * (y * z - w * x),
        2 * (x * z - w * y),
        2 * (y * z + w * x),
        1 - 2 * (x * x + y * y),
    )


@njit(**_JIT)
def matrix_to_quat(m):
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    tr = m[0] + m[4] + m[8]
    if tr > 0.0:
        s = math.sqrt(tr + 1.0) * 2.0
        return (0.25 * s, (m[7] - m[5]) / s, (m[2] - m[6]) / s, (m[3] - m[1]) / s)
    if m[0] > m[4] and m[0] > m[8]:
        s = math.sqrt(1.0 + m[0] - m[4] - m[8]) * 2.0
        return ((m[7] - m[5]) / s, 0.25 * s, (m[1] + m[3]) / s, (m[2] + m[6]) / s)
    if m[4] > m[8]:
        s = math.sqrt(1.0 + m[4] - m[0] - m[8]) * 2.0
        return ((m[2] - m[6]) / s, (m[1] + m[3]) / s, 0.25 * s, (m[5] + m[7]) / s)
    s = math.sqrt(1.0 + m[8] - m[0] - m[4]) * 2.0
    return ((m[3] - m[1]) / s, (m[2] + m[6]) / s, (m[5] + m[7]) / s, 0.25 * s)


@njit(**_JIT)
def quat_derivative(qw, qx, qy, qz, wx, wy, wz):
    """dq/dt = 1/2 q (x) (0, omega) with omega in body axes [rad/s], plus a norm-restoring term."""
    err = 1.0 - (qw * qw + qx * qx + qy * qy + qz * qz)
    g = 0.5 * err  # Baumgarte-like drift correction [1/s per unit error] at rate ~1; harmless when |q|=1
    return (
        0.5 * (-qx * wx - qy * wy - qz * wz) + g * qw,
        0.5 * (qw * wx + qy * wz - qz * wy) + g * qx,
        0.5 * (qw * wy - qx * wz + qz * wx) + g * qy,
        0.5 * (qw * wz + qx * wy - qy * wx) + g * qz,
    )
