"""Tow bar: a two-ended longitudinal spring-damper between a tractor hitch and a towed body (rod paper).

The bar is massless and hinged at both ends, so it carries only an axial force along the line
between its two end points; its nose-gear end also sets the nose wheel's heading (see
``physics/system.py``: a gear steered by a bar rolls along the bar's direction).
"""

from __future__ import annotations

import math

from ._jit import _JIT, _STAGE, njit
from .body import add_load, pose_of
from .frames import matTvec, matvec, vadd, vcross, vdot, vnorm, vscale, vsub

# tow bars (two-ended spring-damper between two bodies; rod paper section 3.2) -------------------
(TF_AX, TF_AY, TF_AZ, TF_BX, TF_BY, TF_BZ, TF_LENGTH, TF_K, TF_C) = range(9)  # a: hitch, b: towed body
# TF_INTACT: 1.0 while the bar holds, 0.0 once it has broken (an event, model/events.py); TF_EX..TF_EZ: the
# bar's direction in the towed body's axes when it broke (a wheel steered by it keeps that heading)
TF_INTACT, TF_EX, TF_EY, TF_EZ = 9, 10, 11, 12
TF_N = 13
TI_BODY_A, TI_BODY_B = 0, 1
TI_N = 2
# work (Work.tow_bar_dir)
TW_N = 4  # per tow bar: unit vector from the towed body's point to the hitch (3), axial force (1)
# outputs per tow bar
TO_FX, TO_FY, TO_AXIAL, TO_LENGTH, TO_ANGLE = range(5)  # force on the towed body in its axes; bar angle
TO_N = 5


@njit(**_JIT)
def towbar_force(length, length_rate, free_length, stiffness, damping):
    """Axial tow-bar force F_g = k dL + c d(dL)/dt [N], tension positive.

    Parameters
    ----------
    length : float
        L, distance between the hitch point and the towed body's attachment point [m].
    length_rate : float
        dL/dt [m/s].
    free_length : float
        L0, the bar's unloaded length [m] (Table 4: 4000 mm).
    stiffness : float
        k [N/m] (Table 4: 4000 N/mm).
    damping : float
        c [N s/m] (Table 4: 60 N s/mm).

    Returns
    -------
    float
        F_g = k (L - L0) + c dL/dt [N]; positive pulls the two ends together (tension), negative
        pushes them apart (the bar is a rigid strut in compression too).

    Notes
    -----
    The stretch is dL = L - L0 and its rate d(dL)/dt = dL/dt since L0 is constant.

    References
    ----------
    Rod paper (Nan et al. 2026, Aerospace 13:107), section 3.2, F_g = k dL + c dL',
    Table 4.
    """
    return stiffness * (length - free_length) + damping * length_rate


# --- stage function of the right-hand side (physics/system.py) --------------------------------------


@njit(**_STAGE)
def tow_bar_stage(tow_bar_f, tow_bar_i, pose, normal, body_rhs, tow_bar_dir, tow_bar_out, record):
    """Every tow bar: axial spring-damper between the hitch and the towed body (rod paper 3.2).

    Loads both bodies; stores the bar's unit vector (towed point -> hitch, frame) and axial force in
    ``tow_bar_dir`` for the bar-steered gears. ``normal``: the deck normal (frame components).
    """
    n = normal
    for k in range(tow_bar_f.shape[0]):
        tf = tow_bar_f[k]
        ba = tow_bar_i[k, TI_BODY_A]
        bb = tow_bar_i[k, TI_BODY_B]
        Ra, ra, va, wa = pose_of(pose, ba)
        Rb, rb, vb, wb = pose_of(pose, bb)
        pa_b = (tf[TF_AX], tf[TF_AY], tf[TF_AZ])
        pb_b = (tf[TF_BX], tf[TF_BY], tf[TF_BZ])
        pa = vadd(ra, matvec(Ra, pa_b))
        pb = vadd(rb, matvec(Rb, pb_b))
        vpa = vadd(va, matvec(Ra, vcross(wa, pa_b)))
        vpb = vadd(vb, matvec(Rb, vcross(wb, pb_b)))
        d = vsub(pa, pb)  # towed point -> hitch
        length = vnorm(d)
        e = vscale(d, 1.0 / length)
        if tf[TF_INTACT] == 0.0:  # broken: no force; a wheel it steered keeps the heading it had then
            force = 0.0
            fb_b = (0.0, 0.0, 0.0)
            e = matvec(Rb, (tf[TF_EX], tf[TF_EY], tf[TF_EZ]))
        else:
            length_rate = vdot(e, vsub(vpa, vpb))
            force = towbar_force(length, length_rate, tf[TF_LENGTH], tf[TF_K], tf[TF_C])
            f_i = vscale(e, force)  # on the towed body, toward the hitch when in tension
            fb_b = matTvec(Rb, f_i)
            add_load(body_rhs[bb], fb_b, vcross(pb_b, fb_b))
            fa_b = matTvec(Ra, vscale(f_i, -1.0))
            add_load(body_rhs[ba], fa_b, vcross(pa_b, fa_b))
        tow_bar_dir[k, 0] = e[0]
        tow_bar_dir[k, 1] = e[1]
        tow_bar_dir[k, 2] = e[2]
        tow_bar_dir[k, 3] = force
        if record:
            o = tow_bar_out[k]
            o[TO_FX], o[TO_FY], o[TO_AXIAL], o[TO_LENGTH] = fb_b[0], fb_b[1], force, length
            # bar direction relative to the towed body's x axis, in the deck plane [rad]
            xb = (Rb[0], Rb[3], Rb[6])
            e_d = vsub(e, vscale(n, vdot(e, n)))
            x_d = vsub(xb, vscale(n, vdot(xb, n)))
            o[TO_ANGLE] = math.atan2(vdot(n, vcross(x_d, e_d)), vdot(x_d, e_d))
