"""Hard points: body points (fuselage belly, tail skid, tractor corners) that must not touch the deck.

The model has no contact force for them: a hard point at or below the deck plane is a strike (an
event in the outputs), one deeper than its ``max_penetration`` stops the run (status
``deck_penetration``), since the motion beyond is not modelled.

References
----------
docs/criteria.md, "Hard points".
"""

from __future__ import annotations

from ._jit import _JIT, _STAGE, njit
from .frames import vdot

HF_X, HF_Y, HF_Z, HF_MAX_PENETRATION = 0, 1, 2, 3  # point from the CG, body axes [m]; stop depth [m]
HF_N = 4
HI_BODY = 0
HI_N = 1
HO_CLEARANCE = 0  # height above the deck plane [m], negative below
HO_N = 1


@njit(**_JIT)
def clearance(cg_height, normal, point):
    """Height of a body point above the deck plane [m]: ``h_cg + n . r_p``.

    Parameters
    ----------
    cg_height : float
        The CG's height above the deck plane [m].
    normal : 3-tuple
        Unit deck normal in body axes [-].
    point : 3-tuple
        The point from the CG, body axes [m].
    """
    return cg_height + vdot(normal, point)


@njit(**_STAGE)
def hard_point_stage(hard_point_f, hard_point_i, pose, hard_point_out, record, check):
    """Clearance of every hard point when ``record``; returns the first one deeper than its limit
    (checked when ``check``), or -1."""
    culprit = -1
    if not (record or check):
        return culprit
    for k in range(hard_point_f.shape[0]):
        p = pose[hard_point_i[k, HI_BODY]]
        h = clearance(
            p[24], (p[21], p[22], p[23]), (hard_point_f[k, HF_X], hard_point_f[k, HF_Y], hard_point_f[k, HF_Z])
        )
        if record:
            hard_point_out[k, HO_CLEARANCE] = h
        if check and culprit < 0 and h < -hard_point_f[k, HF_MAX_PENETRATION]:
            culprit = k
    return culprit
