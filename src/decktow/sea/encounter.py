"""Encounter frequency of a ship at forward speed in waves.

decktow's wave heading beta is the direction the waves travel, measured from the ship's bow (+x)
toward port (+y); said as "where the waves come from": 180 deg head seas (from ahead), 90 deg beam
seas from starboard, 0 deg following seas (from astern), 270 deg beam seas from port. A deep-water
wave of frequency omega has wave number ``k = omega^2 / g`` and the elevation, in a frame moving
with the ship's mean speed U along +x (decktow's simulation frame),

    zeta(x, y, t) = Re(a exp(i (omega_e t - k (x cos(beta) + y sin(beta))) + i eps))

so the ship meets it at the encounter frequency ``omega_e = omega - k U cos(beta)``.

References
----------
Newman, J. N. (1977), *Marine Hydrodynamics*, MIT Press, section 6.17 (encounter frequency).
Faltinsen, O. M. (1990), *Sea Loads on Ships and Offshore Structures*, Cambridge University
Press, section 2.1 (Eq. 2.31 with beta = 180 deg head sea).
"""

from __future__ import annotations

import math

import numpy as np

G = 9.80665  # decktow's gravity [m/s^2] (docs/assumptions.md)

__all__ = ["G", "wave_number", "encounter_frequency", "following_sea_turning_frequency"]


def wave_number(omega, g: float = G):
    """Deep-water wave number ``k = omega^2 / g`` [1/m] of ``omega`` [rad/s]."""
    w = np.asarray(omega, dtype=float)
    return w * w / g


def encounter_frequency(omega, speed, heading_deg, g: float = G):
    """Encounter angular frequency ``omega_e = omega - omega^2 U cos(beta) / g`` [rad/s].

    Parameters
    ----------
    omega : array_like
        Wave (absolute) angular frequency omega [rad/s].
    speed : float
        Ship forward speed U [m/s] (along +x).
    heading_deg : array_like
        Wave heading beta [deg], decktow convention (180 head, 90 beam from starboard, 0
        following); broadcast against ``omega``.
    g : float
        Gravity [m/s^2].

    Returns
    -------
    ndarray
        omega_e [rad/s]. Head seas (cos beta < 0) raise it above omega. In following and
        quartering seas (cos beta > 0) it falls, reaches its largest value ``g / (4 U cos beta)``
        at ``omega = g / (2 U cos beta)``, is 0 at ``omega = g / (U cos beta)`` (the ship rides
        with the wave) and negative above: three wave frequencies can give the same encounter
        frequency, so decktow synthesises motion in absolute frequency (each component keeps its
        omega and gets the phase ``omega_e t``) and never maps a spectrum onto omega_e.

    References
    ----------
    Newman (1977) section 6.17; Faltinsen (1990) Eq. 2.31.
    """
    w = np.asarray(omega, dtype=float)
    return w - w * w * float(speed) * np.cos(np.radians(heading_deg)) / g


def following_sea_turning_frequency(speed, heading_deg, g: float = G) -> float:
    """Wave frequency ``g / (2 U cos beta)`` [rad/s] where d omega_e / d omega = 0 (inf if none)."""
    c = float(speed) * math.cos(math.radians(heading_deg))
    return g / (2.0 * c) if c > 0.0 else math.inf
