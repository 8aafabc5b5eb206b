"""Wind load on a body at its CG (winch paper Eq. 12; rod paper's drag form as an option)."""

from __future__ import annotations

import math

from ._jit import _JIT, njit

WIND_LAW_WINCH_PAPER = 0
WIND_LAW_DRAG = 1
# a gust's columns of the run-wide parameters (ModelArrays.glob, after physics/system.py's own two): its
# start and end [s] (inf: none), peak added speed [m/s], rise [s], shape, direction (frame x, y components),
# and the steady synthetic wind V_wind - V_ship (frame x, y) [m/s] it adds to
GUST_START, GUST_END, GUST_SPEED, GUST_RISE, GUST_SHAPE, GUST_EX, GUST_EY, GUST_WIND_VX, GUST_WIND_VY = range(2, 11)
GUST_ONE_MINUS_COSINE, GUST_STEP = 0.0, 1.0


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


@njit(**_JIT)
def gust_speed(t, start, end, peak, rise, shape):
    """A gust's added wind speed [m/s] at time t [s]: a discrete "1-cosine" gust or a step.

    1-cosine: ``U/2 (1 - cos(pi tau / H))`` over the rise H from the start (tau = t - start), the peak U
    held until H before the end, and the mirror image down to zero at the end: with a duration of 2 H
    the discrete gust of CS-25.341(a) (its gust gradient H, ``U/2 (1 - cos(pi s / H))`` over 2 H) in
    time rather than distance. Step: U from the start to the end. Zero outside [start, end).

    References
    ----------
    EASA CS-25, 25.341(a), discrete gust design criteria (the 1-cosine gust shape). Not in either paper:
    docs/assumptions.md, "Events".
    """
    if t < start or t >= end:
        return 0.0
    if shape == GUST_STEP:
        return peak
    tau = min(t - start, end - t)
    if tau >= rise:
        return peak
    return 0.5 * peak * (1.0 - math.cos(math.pi * tau / rise))


@njit(**_JIT)
def gust_force(glob, t, coefficient):
    """Horizontal wind force [N] (frame x, y, 0) on a body during a gust: ``C |v| v`` with v the steady
    synthetic wind plus the gust's speed along its direction, ``C`` the body's wind coefficient
    (Q = C V^2 of its wind law, :func:`wind_force`)."""
    dv = gust_speed(t, glob[GUST_START], glob[GUST_END], glob[GUST_SPEED], glob[GUST_RISE], glob[GUST_SHAPE])
    vx = glob[GUST_WIND_VX] + dv * glob[GUST_EX]
    vy = glob[GUST_WIND_VY] + dv * glob[GUST_EY]
    q = coefficient * math.sqrt(vx * vx + vy * vy)
    return (q * vx, q * vy, 0.0)
