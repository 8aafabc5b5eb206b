"""Wheel chocks: a deck-fixed wedge in front of or behind a wheel, in point contact with the tire's circle.

A chock is fixed to the deck where it was placed at t = 0. Its corner (the top edge of the face that
meets the tire) is a straight edge on the deck at the chock's height, across the wheel: the corner point
``p_k`` (deck axes) and the face's normal ``n_k`` (in the deck plane, from the chock toward the wheel).
The tire is its circle of radius R about the wheel centre ``c``, in the wheel's plane, which is taken
across the edge (the chock is placed square to the wheel). The contact is the edge against that circle:

    d = (c - p_k) - ((c - p_k) . t) t,     t = n_deck x n_k  (the edge's direction)
    delta = R - |d|                         (penetration [m])
    F = max(0, k delta + c_d d(delta)/dt)   for delta > 0, else 0   (compression only)

and the force ``F d / |d|`` acts on the wheel along the line from the corner to the wheel centre: it has
no moment about the axle (no friction at the chock face). So a wheel pushed against its chock climbs it
once the push exceeds what its load holds down, and rolls over it with no extra rule; for a rigid
wheel of load W over a step of height h the horizontal push at lift-off is the classic

    F_h = W sqrt(h (2 R - h)) / (R - h).

On the body the force acts at the wheel centre, as the tire's deck force does (physics/gear.py): its
component along the strut goes to the wheel's axial equation (``work.gear_h``), the rest to the body's
6x6 system.

Column layouts of the model arrays (``chock_f``, ``chock_i``) and of the outputs (``Outputs.chock``)
are here, beside the physics that reads them.

References
----------
Neither paper chocks a wheel; the law is the point contact of a rigid edge with a circle, a
compression-only Kelvin-Voigt spring-damper along the contact normal, the usual penalty contact of
multibody codes. The wheel-over-a-step threshold is the statics of a rigid wheel against a step (the
moments of the load and the push about the step's edge as the wheel leaves the deck);
docs/assumptions.md, "Wheel chocks".
"""

from __future__ import annotations

from ._jit import _JIT, _STAGE, njit
from .body import add_load, pose_of
from .frames import matTvec, matvec, vadd, vcross, vdot, vnorm, vscale, vsub
from .gear import GF_AX, GF_AY, GF_AZ, GF_R, GF_X, GF_Y, GF_Z, GI_BODY, GI_STATE
from .ship import deck_point

# model arrays: float columns (chock_f) and integer columns (chock_i)
(CKF_PX, CKF_PY, CKF_PZ, CKF_NX, CKF_NY, CKF_K, CKF_C, CKF_RATED) = range(8)
CKF_N = 8
CKI_GEAR = 0
CKI_N = 1
# outputs per chock
CKO_HORIZONTAL, CKO_VERTICAL, CKO_RESULTANT, CKO_PENETRATION, CKO_RIDE_OVER, CKO_LOAD_RATIO = range(6)
CKO_N = 6


@njit(**_JIT)
def edge_offset(centre, corner, edge):
    """The wheel centre from the chock's edge, across the edge, and its length.

    Parameters
    ----------
    centre : 3-tuple
        c, wheel centre [m], frame components.
    corner : 3-tuple
        p_k, a point of the chock's edge [m], frame components.
    edge : 3-tuple
        t, unit direction of the edge, frame components.

    Returns
    -------
    tuple
        (d, |d|): ``d = (c - p_k) - ((c - p_k) . t) t`` [m], from the edge to the wheel centre in the
        plane across the edge, and its length [m].
    """
    r = vsub(centre, corner)
    d = vsub(r, vscale(edge, vdot(r, edge)))
    return d, vnorm(d)


@njit(**_JIT)
def chock_force(penetration, penetration_rate, stiffness, damping):
    """Contact force of the chock's edge on the tire [N], compression only.

    Parameters
    ----------
    penetration : float
        delta = R - |d|, how far the edge is inside the tire's circle [m].
    penetration_rate : float
        d delta / dt [m/s].
    stiffness : float
        k, contact stiffness of tire and chock in series [N/m].
    damping : float
        c, contact damping [N s/m].

    Returns
    -------
    float
        ``max(0, k delta + c d(delta)/dt)`` for ``delta > 0``, else 0 [N]: the chock pushes, it never
        pulls (a separating wheel faster than the damper allows feels nothing).
    """
    if penetration <= 0.0:
        return 0.0
    force = stiffness * penetration + damping * penetration_rate
    return force if force > 0.0 else 0.0


@njit(**_STAGE)
def chock_stage(y, gear_f, gear_i, chock_f, chock_i, ship, deck, pose, body_rhs, gear_h, chock_out, record):
    """Every chock: its contact force on its wheel, split between the strut's axial equation and the body.

    The wheel centre is ``rho = rho0 + axis d1`` from the body's CG (physics/gear.py); the force
    ``f`` (body axes) on it adds ``axis . f`` to the wheel's axial right-hand side ``gear_h`` and
    ``f - axis (axis . f)`` with its moment ``rho x (...)`` to the body, as the tire's force does
    through ``body.add_wheel``. Run after the gears' stage, before the body solves and the struts.
    """
    Rs, Os, Vs, ws, Od, n = deck
    for k in range(chock_f.shape[0]):
        cf = chock_f[k]
        j = chock_i[k, CKI_GEAR]
        g = gear_f[j]
        b = gear_i[j, GI_BODY]
        s = gear_i[j, GI_STATE]
        d1, d1d = y[s], y[s + 1]
        R, r, v, w = pose_of(pose, b)
        axis = (g[GF_AX], g[GF_AY], g[GF_AZ])
        rho = (g[GF_X] + axis[0] * d1, g[GF_Y] + axis[1] * d1, g[GF_Z] + axis[2] * d1)
        centre = vadd(r, matvec(R, rho))
        vc = vadd(v, matvec(R, vadd(vcross(w, rho), vscale(axis, d1d))))
        pk, vk = deck_point(ship, Rs, Os, ws, Vs, (cf[CKF_PX], cf[CKF_PY], cf[CKF_PZ]))
        nk = matvec(Rs, (cf[CKF_NX], cf[CKF_NY], 0.0))  # face normal, frame components
        edge = vcross(n, nk)
        d, dist = edge_offset(centre, pk, edge)
        u = vscale(d, 1.0 / dist)  # corner -> wheel centre
        penetration = g[GF_R] - dist
        force = chock_force(penetration, -vdot(u, vsub(vc, vk)), cf[CKF_K], cf[CKF_C])
        f_b = matTvec(R, vscale(u, force))
        axial = vdot(axis, f_b)
        f_body = vsub(f_b, vscale(axis, axial))
        add_load(body_rhs[b], f_body, vcross(rho, f_body))
        gear_h[j, 0] += axial
        if record:
            o = chock_out[k]
            o[CKO_HORIZONTAL], o[CKO_VERTICAL] = force * vdot(u, nk), force * vdot(u, n)
            o[CKO_RESULTANT], o[CKO_PENETRATION] = force, (penetration if penetration > 0.0 else 0.0)
            o[CKO_RIDE_OVER] = 1.0 if vdot(vsub(centre, pk), nk) <= 0.0 else 0.0
            o[CKO_LOAD_RATIO] = force / cf[CKF_RATED]
