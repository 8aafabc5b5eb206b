"""Bezier path (winch paper section 2.4, Eqs. 25-27) and nose-wheel steering toward it."""

from __future__ import annotations

import math

from ._jit import _JIT, _STAGE, njit
from .body import pose_of
from .frames import matTvec, vsub
from .ship import deck_velocity_at

# path followers ----------------------------------------------------------------------------
PF_LOOKAHEAD, PF_WHEELBASE, PF_MAX_STEER, PF_STEER_TAU, PF_GAIN = 0, 1, 2, 3, 4
PF_N = 5
PI_BODY, PI_STATE, PI_NPTS = 0, 1, 2
PI_N = 3
PATH_STATES = ["u", "steer"]  # Bezier parameter, steering angle
PATH_NSTATE = len(PATH_STATES)
# outputs per path follower
PO_STEER_CMD, PO_CROSS_TRACK, PO_U = 0, 1, 2
PO_N = 3


@njit(**_JIT)
def _binom(n, k):
    r = 1.0
    for j in range(1, k + 1):
        r = r * (n - k + j) / j
    return r


@njit(**_JIT)
def bernstein(i, n, u):
    """Bernstein basis B_{i,n}(u) = n! / (i! (n-i)!) u^i (1-u)^(n-i) (Eq. 26)."""
    return _binom(n, i) * u**i * (1.0 - u) ** (n - i)


@njit(**_JIT)
def bezier_point(points, npts, u):
    """Point and derivative of a Bezier curve of degree npts-1 at parameter u.

    Parameters
    ----------
    points : ndarray (>= npts, 2)
        Control points P_i in deck axes [m].
    npts : int
        Number of control points (degree + 1), >= 2.
    u : float
        Curve parameter. Outside [0, 1] the curve is continued along its end tangents.

    Returns
    -------
    (x, y, dx/du, dy/du) : tuple of float
        [m], [m].

    Notes
    -----
    ``P(u) = sum_i P_i B_{i,n}(u)`` and ``P'(u) = n sum_i (P_{i+1} - P_i) B_{i,n-1}(u)``.

    References
    ----------
    Winch paper, section 2.4, Eqs. 25-27.
    """
    n = npts - 1
    uc = min(1.0, max(0.0, u))
    omu = 1.0 - uc
    x = 0.0
    y = 0.0
    dx = 0.0
    dy = 0.0
    if omu == 0.0:
        x, y = points[n, 0], points[n, 1]
        dx = n * (points[n, 0] - points[n - 1, 0])
        dy = n * (points[n, 1] - points[n - 1, 1])
    else:
        # Bernstein weights by recurrence: B_{i+1,n} = B_{i,n} (n - i) / (i + 1) * u / (1 - u)
        ratio = uc / omu
        b = 1.0
        for _ in range(n):
            b *= omu
        bd = b / omu  # B_{0,n-1}
        for i in range(npts):
            x += points[i, 0] * b
            y += points[i, 1] * b
            if i < n:
                dx += (points[i + 1, 0] - points[i, 0]) * bd
                dy += (points[i + 1, 1] - points[i, 1]) * bd
                bd *= ratio * (n - 1 - i) / (i + 1)
            b *= ratio * (n - i) / (i + 1)
        dx *= n
        dy *= n
    if u != uc:
        x += (u - uc) * dx
        y += (u - uc) * dy
    return x, y, dx, dy


# 6-point Gauss-Legendre nodes +-x and weights on [-1, 1] (exact for polynomials of degree 11)
_GL_X = (0.2386191860831969, 0.6612093864662645, 0.9324695142031521)
_GL_W = (0.4679139345726910, 0.3607615730481386, 0.1713244923791704)


@njit(**_JIT)
def remaining_length(points, npts, u):
    """Arc length of the curve from parameter u to its end [m]; negative past the end.

    ``s(u) = int_u^1 |P'(t)| dt`` by 6-point Gauss-Legendre quadrature (the speed |P'| of a Bezier
    curve of degree <= 3 is smooth; the quadrature is exact for a straight one). Past the end (u > 1)
    the curve continues along its end tangent (bezier_point), so ``s = -(u - 1) |P'(1)|``.

    References
    ----------
    Winch paper, Eq. 25 (the curve); Abramowitz and Stegun (1964), 25.4.29 and Table 25.4 (the nodes).
    """
    if u >= 1.0:
        _, _, dx, dy = bezier_point(points, npts, 1.0)
        return -(u - 1.0) * math.sqrt(dx * dx + dy * dy)
    a = max(u, 0.0)
    half = 0.5 * (1.0 - a)
    total = 0.0
    for i in range(3):
        for sign in (-1.0, 1.0):
            _, _, dx, dy = bezier_point(points, npts, a + half * (sign * _GL_X[i] + 1.0))
            total += _GL_W[i] * math.sqrt(dx * dx + dy * dy)
    s = half * total
    if u < 0.0:
        _, _, dx, dy = bezier_point(points, npts, 0.0)
        s += -u * math.sqrt(dx * dx + dy * dy)
    return s


@njit(**_JIT)
def path_progress_rate(points, npts, u, px, py, vx, vy, gain):
    """du/dt that keeps u at the point of the curve nearest the body.

    ``du/dt = (v . P'(u) + gain (p - P(u)) . P'(u)) / |P'(u)|^2``: the projection of the body's
    velocity on the tangent, plus a first-order pull (gain [1/s]) toward the orthogonal foot point.
    p, v are the CG position [m] and velocity [m/s] in deck axes.
    """
    return progress_rate_at(bezier_point(points, npts, u), px, py, vx, vy, gain)


@njit(**_JIT)
def progress_rate_at(curve, px, py, vx, vy, gain):
    """:func:`path_progress_rate` given ``curve = bezier_point(points, npts, u)``."""
    x, y, dx, dy = curve
    t2 = dx * dx + dy * dy
    if t2 < 1e-12:
        return 0.0
    return (vx * dx + vy * dy + gain * ((px - x) * dx + (py - y) * dy)) / t2


@njit(**_JIT)
def pursuit_steer_angle(points, npts, u, px, py, heading_x, heading_y, lookahead, wheelbase, max_steer):
    """Nose-wheel steering command [rad] toward a look-ahead target point on the path.

    The target point is the curve point about ``lookahead`` [m] beyond the nearest point u. The
    heading error alpha is the angle from the body heading (unit vector heading_x, heading_y in deck
    axes) to the vector from the CG (px, py) [m] to the target (the paper's 'vector difference
    between the aircraft's centre of mass and the target position'). Pure-pursuit law:
    ``delta = atan(2 l sin(alpha) / L_d)`` with wheelbase l [m], clamped to +-max_steer [rad].

    Returns
    -------
    (delta_cmd, cross_track) : tuple of float
        Command [rad]; signed distance from the nearest curve point, positive to the left [m].

    References
    ----------
    Winch paper, section 2.4 (last paragraph); pure pursuit: Coulter, CMU-RI-TR-92-01 (1992).
    """
    return pursuit_at(
        points, npts, u, bezier_point(points, npts, u), px, py, heading_x, heading_y, lookahead, wheelbase, max_steer
    )


@njit(**_JIT)
def pursuit_at(points, npts, u, curve, px, py, heading_x, heading_y, lookahead, wheelbase, max_steer):
    """:func:`pursuit_steer_angle` given ``curve = bezier_point(points, npts, u)``."""
    x, y, dx, dy = curve
    speed = math.sqrt(dx * dx + dy * dy)
    ut = u + lookahead / max(speed, 1e-9)
    tx, ty, _, _ = bezier_point(points, npts, ut)
    # sin(alpha) from the cross product of the heading and the CG->target vector (no atan2 needed)
    ddx = tx - px
    ddy = ty - py
    dist = math.sqrt(ddx * ddx + ddy * ddy)
    sin_alpha = 0.0
    if dist > 1e-9:
        sin_alpha = (heading_x * ddy - heading_y * ddx) / dist
        if heading_x * ddx + heading_y * ddy < 0.0:  # target behind: steer fully toward it
            sin_alpha = 1.0 if sin_alpha >= 0.0 else -1.0
    delta = math.atan(2.0 * wheelbase * sin_alpha / lookahead)
    if delta > max_steer:
        delta = max_steer
    elif delta < -max_steer:
        delta = -max_steer
    cross = ((px - x) * (-dy) + (py - y) * dx) / max(speed, 1e-9)
    return delta, cross


# --- stage function of the right-hand side (physics/system.py) --------------------------------------


@njit(**_STAGE)
def path_stage(y, dy, path_f, path_i, path_points, pose, deck, path_out, record):
    """Every path follower: Bezier progress (Eq. 25) and pure-pursuit nose-wheel steering (section 2.4)."""
    Rs, Os, Vs, ws, Od, n = deck
    for p in range(path_f.shape[0]):
        pf = path_f[p]
        R, r, v, w = pose_of(pose, path_i[p, PI_BODY])
        s = path_i[p, PI_STATE]
        u = y[s]
        steer = y[s + 1]
        rel = matTvec(Rs, vsub(r, Od))
        vrel = matTvec(Rs, vsub(v, deck_velocity_at(Os, Vs, ws, r)))
        hx = matTvec(Rs, (R[0], R[3], R[6]))
        hn = math.sqrt(hx[0] * hx[0] + hx[1] * hx[1])
        pts = path_points[p]
        npts = path_i[p, PI_NPTS]
        curve = bezier_point(pts, npts, u)  # shared by the progress rate and the pursuit law
        du = progress_rate_at(curve, rel[0], rel[1], vrel[0], vrel[1], pf[PF_GAIN])
        cmd, cross = pursuit_at(
            pts,
            npts,
            u,
            curve,
            rel[0],
            rel[1],
            hx[0] / hn,
            hx[1] / hn,
            pf[PF_LOOKAHEAD],
            pf[PF_WHEELBASE],
            pf[PF_MAX_STEER],
        )
        dy[s] = du
        dy[s + 1] = (cmd - steer) / pf[PF_STEER_TAU]
        if record:
            o = path_out[p]
            o[PO_STEER_CMD], o[PO_CROSS_TRACK], o[PO_U] = cmd, cross, u
