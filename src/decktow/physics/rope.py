"""Rope: tension-only spring-damper between a deck winch and a body (winch paper Eq. 7)."""

from __future__ import annotations

from ._jit import _JIT, njit


@njit(**_JIT)
def rope_tension(length, length_rate, free_length, free_length_rate, axial_stiffness, damping_time):
    """Trial rope tension T = k dL + c d(dL)/dt [N] (negative means slack), with k = EA / L0.

    Parameters
    ----------
    length : float
        L, straight distance winch exit point to traction point [m].
    length_rate : float
        dL/dt [m/s].
    free_length : float
        L0, unstretched rope paid out between capstan and traction point [m].
    free_length_rate : float
        dL0/dt [m/s] (negative while reeling in).
    axial_stiffness : float
        EA [N].
    damping_time : float
        Kelvin-Voigt retardation time tau [s]: c = tau k.

    Returns
    -------
    trial : float
        ``k (L - L0) + c (dL/dt - dL0/dt)`` [N]; the rope carries ``max(trial, 0)``.
    k : float
        Current stiffness EA / L0 [N/m].
    c : float
        Current damping tau k [N s/m].

    References
    ----------
    Winch paper, section 2.1.2 (2), Eq. 7: F_rope = k dL + c d(dL)/dt.
    """
    k = axial_stiffness / free_length
    c = damping_time * k
    return k * (length - free_length) + c * (length_rate - free_length_rate), k, c
