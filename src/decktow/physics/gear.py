"""Telescopic landing-gear strut (winch paper section 2.1.3, Eq. 8)."""

from __future__ import annotations

from numba import njit

# no allocation inside the kernel: without NRT there are no reference-count operations
_JIT = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", _nrt=False)


@njit(**_JIT)
def strut_force(compression, compression_rate, stiffness, damping):
    """Axial strut force F = k_spring d1 + c_spring dd1/dt [N], compression positive.

    Parameters
    ----------
    compression : float
        d1, strut shortening from its extended length [m].
    compression_rate : float
        d d1 / dt [m/s].
    stiffness : float
        k_spring [N/m] (Table 1: 8.8e5 nose, 3.7e5 mains).
    damping : float
        c_spring [N s/m] (Table 1: 1.5e4 nose, 4.9e4 mains).

    Returns
    -------
    float
        Force pushing the wheel away from the fuselage [N]. Linear both ways: the strut is a
        structural member that also holds the wheel's weight when the tire is off the ground.

    References
    ----------
    Winch paper, section 2.1.3, Eq. 8.
    """
    return stiffness * compression + damping * compression_rate
