"""Tow bar: a two-ended longitudinal spring-damper between a tractor hitch and a towed body (rod paper).

The bar is massless and hinged at both ends, so it carries only an axial force along the line
between its two end points; its nose-gear end also sets the nose wheel's heading (see
``physics/system.py``: a gear steered by a bar rolls along the bar's direction).
"""

from __future__ import annotations

from numba import njit

# no allocation inside the kernel: without NRT there are no reference-count operations
_JIT = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", _nrt=False)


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
    Rod paper (../shared/papers/001_4b3027bf9b9dad89.txt), section 3.2, F_g = k dL + c dL',
    Table 4.
    """
    return stiffness * (length - free_length) + damping * length_rate
