"""Tip-over stability of each body on its wheels: the force-angle margin and the overturn stop.

Everything is in the body's axes. Lever arms are taken from the CG of the body with its wheels
(their point masses at the wheel centres: 3 x 150 kg lower the helicopter's CG by 8 cm), where the
net force acts. The support polygon is the convex hull of the body's
tire contact points ``c_j = rho_j - n h_j`` (wheel centre minus the deck normal times the wheel's
height above the deck), its vertices in counter-clockwise order seen from above (elements.body
orders them from the gear positions). Its edges are the tip-over axes.

The net force at the CG that the support must react is taken as the negative resultant of the deck's
forces on the tires, ``f_r = -sum_j F_tire_j``. From Newton's law of the body with its wheels,
``sum m a = m g + F_other + sum F_tire``, so ``f_r = m g - m a + F_other`` (weight, d'Alembert inertia,
wind, ropes, tow bar, chains) exactly, with the wheel masses lumped with the body; the moment of the
body's angular acceleration is left out (Papadopoulos and Rey's n_r term).

References
----------
E. G. Papadopoulos and D. A. Rey, "A new measure of tipover stability margin for mobile manipulators",
Proc. IEEE ICRA 1996, pp. 3111-3116 (the force-angle stability measure).
docs/criteria.md, "Stability margin" and "Overturn stop".
"""

from __future__ import annotations

import math

from ._jit import _JIT, _STAGE, njit
from .body import B_MASS, BO_MARGIN, BO_MARGIN_ANGLE, BO_TIP_LAT, BO_TIP_LON
from .frames import vcross, vdot, vnorm, vscale, vsub
from .gear import GF_MW, GI_BODY

# support polygon per body: float columns (support_f) and the hull's gear indices (support_i)
SF_HALF_TRACK, SF_LEVER_LON, SF_CG_HEIGHT = 0, 1, 2  # [m]: static tip ratios' d_lat, d_lon and h
SF_N = 3
SUPPORT_MAX = 8  # at most this many hull vertices per body
SI_NV = 0  # number of hull vertices; then SUPPORT_MAX gear indices, counter-clockwise from above
SI_N = 1 + SUPPORT_MAX


@njit(**_JIT)
def edge_angle(ca, cb, f):
    """Force angle theta [rad] and the lever |d| [m] of force f about the tip-over axis from ca to cb.

    Parameters
    ----------
    ca, cb : 3-tuple
        Consecutive support-polygon vertices (counter-clockwise seen from above) from the CG [m].
    f : 3-tuple
        Net force at the CG the support must react, f_r [N].

    Returns
    -------
    theta, d : float
        ``theta = atan2(a . (l x f), l . f)``: the signed angle between l, the axis normal from the CG
        to the axis (``l = ca - (ca . a) a``, a the unit axis), and f's component normal to the axis;
        positive when f points inside the polygon, zero when f's line through the CG meets the axis
        (tip-over onset), negative beyond. ``d = |a . (l x f)| / |f_perp|``: the distance from the
        axis to f's line of action (Papadopoulos and Rey's ||d_i||).

    References
    ----------
    Papadopoulos and Rey (1996), section 3 (theta_i, sign sigma_i, d_i).
    """
    e = vsub(cb, ca)
    a = vscale(e, 1.0 / vnorm(e))
    lc = vsub(ca, vscale(a, vdot(ca, a)))
    fp = vsub(f, vscale(a, vdot(f, a)))
    s = vdot(a, vcross(lc, fp))
    theta = math.atan2(s, vdot(lc, fp))
    nf = vnorm(fp)
    d = abs(s) / nf if nf > 0.0 else 0.0
    return theta, d


@njit(**_STAGE)
def _contact(gear_contact, j, cg):
    """Contact point of gear j from the point ``cg`` (body axes) [m]."""
    c = gear_contact[j]
    return (c[0] - cg[0], c[1] - cg[1], c[2] - cg[2])


@njit(**_STAGE)
def system_cg(body_mass, gear_f, gear_i, gear_contact, b, n_b):
    """CG of body b with its wheels (point masses at the wheel centres ``c_j + n h_j``) from the body CG [m]."""
    mass, sx, sy, sz = body_mass, 0.0, 0.0, 0.0
    for j in range(gear_i.shape[0]):
        if gear_i[j, GI_BODY] == b:
            c, mw = gear_contact[j], gear_f[j, GF_MW]
            mass += mw
            sx += mw * (c[0] + n_b[0] * c[7])
            sy += mw * (c[1] + n_b[1] * c[7])
            sz += mw * (c[2] + n_b[2] * c[7])
    return (sx / mass, sy / mass, sz / mass)


@njit(**_STAGE)
def overturned(support_i, gear_contact, b, down, cg):
    """True once body b has tipped past the point of no return (docs/criteria.md, "Overturn stop").

    About some edge of the support polygon, (i) the CG lies beyond the plane through the edge along
    ``down`` (the deck normal into the deck, body axes): the body has rotated off the deck by more than
    its static tip angle atan(d / h) about that edge, so that on a level deck its weight would turn
    it further; and (ii) every other hull tire is off the deck.
    """
    nv = support_i[b, SI_NV]
    for i in range(nv):
        ja = support_i[b, 1 + i]
        jb = support_i[b, 1 + (i + 1) % nv]
        ca, cb = _contact(gear_contact, ja, cg), _contact(gear_contact, jb, cg)
        e = vsub(cb, ca)
        lc = vsub(ca, vscale(e, vdot(ca, e) / vdot(e, e)))
        if vdot(e, vcross(lc, down)) < 0.0:  # the CG is past the edge's plane normal to the deck
            lifted = True
            for k in range(nv):
                jk = support_i[b, 1 + k]
                if jk != ja and jk != jb and gear_contact[jk, 6] > 0.0:
                    lifted = False
            if lifted:
                return True
    return False


@njit(**_STAGE)
def margin(support_i, gear_contact, b, f, cg):
    """Force-angle margin of body b: ``beta = |f_r| min_i(theta_i |d_i|)`` [N m] and ``min_i theta_i`` [rad]."""
    nv = support_i[b, SI_NV]
    best = math.inf
    best_angle = math.inf
    for i in range(nv):
        ca = _contact(gear_contact, support_i[b, 1 + i], cg)
        cb = _contact(gear_contact, support_i[b, 1 + (i + 1) % nv], cg)
        theta, d = edge_angle(ca, cb, f)
        if theta * d < best:
            best = theta * d
        if theta < best_angle:
            best_angle = theta
    return best * vnorm(f), best_angle


@njit(**_STAGE)
def tip_ratios(f, n_b, half_track, lever_lon, cg_height):
    """Lateral and longitudinal tip ratios [-]: horizontal over normal specific force at the CG, over
    the static tip ratio (half track / CG height, wheelbase share / CG height); 1 at static tip-over.

    Horizontal axes: the body's y and x axes projected on the deck plane (``n_b``, the deck normal in
    body axes); normal component ``-f . n``. Signed: lateral positive toward +y, longitudinal toward +x.
    """
    fn = -vdot(f, n_b)
    ey = vsub((0.0, 1.0, 0.0), vscale(n_b, n_b[1]))
    ex = vsub((1.0, 0.0, 0.0), vscale(n_b, n_b[0]))
    fy = vdot(f, ey) / vnorm(ey)
    fx = vdot(f, ex) / vnorm(ex)
    if fn <= 0.0:
        return math.nan, math.nan
    return (fy / fn) / (half_track / cg_height), (fx / fn) / (lever_lon / cg_height)


@njit(**_STAGE)
def tipover_stage(support_f, support_i, body_f, gear_f, gear_i, gear_contact, pose, body_out, record, check):
    """Stability outputs of every body when ``record``; the overturn check when ``check``.

    Returns the index of the first overturned body, or -1 (only checked when ``check``).
    """
    culprit = -1
    for b in range(support_i.shape[0]):
        p = pose[b]
        # an overturn needs a lifted hull tire: without one (nearly every step) the check costs this loop only
        lifted = False
        if check and culprit < 0:
            if p[24] < 0.0:  # the CG below the deck plane: past any recovery
                culprit = b
            for k in range(support_i[b, SI_NV]):
                if gear_contact[support_i[b, 1 + k], 6] <= 0.0:
                    lifted = True
        if not (record or lifted):
            continue
        n_b = (p[21], p[22], p[23])
        cg = system_cg(body_f[b, B_MASS], gear_f, gear_i, gear_contact, b, n_b)
        if lifted and culprit < 0 and overturned(support_i, gear_contact, b, (-n_b[0], -n_b[1], -n_b[2]), cg):
            culprit = b
        if record:
            fx, fy, fz = 0.0, 0.0, 0.0
            for j in range(gear_i.shape[0]):
                if gear_i[j, GI_BODY] == b:
                    fx -= gear_contact[j, 3]
                    fy -= gear_contact[j, 4]
                    fz -= gear_contact[j, 5]
            f = (fx, fy, fz)
            o = body_out[b]
            o[BO_MARGIN], o[BO_MARGIN_ANGLE] = margin(support_i, gear_contact, b, f, cg)
            s = support_f[b]
            o[BO_TIP_LAT], o[BO_TIP_LON] = tip_ratios(f, n_b, s[SF_HALF_TRACK], s[SF_LEVER_LON], s[SF_CG_HEIGHT])
    return culprit
