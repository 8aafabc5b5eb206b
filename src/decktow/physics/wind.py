"""Wind load on a body at its CG (winch paper Eq. 12; rod paper's drag form as an option)."""

from __future__ import annotations

import math

from numba import njit

from ._jit import _JIT

WIND_LAW_WINCH_PAPER = 0
WIND_LAW_DRAG = 1


@njit(**_JIT)
def wind_force(wind_speed, wind_direction, ship_speed, area, drag_coefficient, air_density, law):
    """Horizontal wind force [N] in simulation-frame components (x, y, 0).

    Parameters
    ----------
    wind_speed : float
        V_wind, sea-surface wind [m/s].
    wind_direction : float
        Direction the wind blows toward, from x toward y [rad].
    ship_speed : float
        V_ship, forward speed [m/s]; the ship's own motion adds -V_ship along x.
    area : float
        S, area normal to the wind [m^2].
    drag_coefficient, air_density : float
        Cd [-], rho [kg/m^3] (drag law only).
    law : int
        WIND_LAW_WINCH_PAPER: Q = 1676 S (V/100)^2 with V in m/s (Eq. 12);
        WIND_LAW_DRAG: Q = 1/2 rho Cd S V^2.

    Returns
    -------
    3-tuple
        Force along the synthetic wind V_deck = V_wind - V_ship [N].

    References
    ----------
    Winch paper, section 2.1.5, Eq. 12 and Fig. 6.
    """
    vx = wind_speed * math.cos(wind_direction) - ship_speed
    vy = wind_speed * math.sin(wind_direction)
    v = math.sqrt(vx * vx + vy * vy)
    if v == 0.0 or area == 0.0:
        return (0.0, 0.0, 0.0)
    if law == WIND_LAW_WINCH_PAPER:
        q = 1676.0 * area * (v / 100.0) ** 2
    else:
        q = 0.5 * air_density * drag_coefficient * area * v * v
    return (q * vx / v, q * vy / v, 0.0)
