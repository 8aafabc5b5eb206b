"""Deck surfaces: friction zones on the deck, looked up at each tire's contact point.

A zone is a simple polygon in deck axes with its friction: absolute coefficients (mu_x, mu_y), or a
factor on each tire's own. The tire uses the last zone (in scenario order) whose polygon holds its
contact point; outside every zone its own coefficients. The gear stage (physics/gear.py) calls
:func:`contact_friction` where the tire's friction is read.
"""

from __future__ import annotations

from ._jit import _JIT, _STAGE, njit
from .frames import matTvec, matvec, vadd, vsub

# zones: friction values (absolute, or factors on the tire's own) and the polygon's bounding box [m]
DSF_MUX, DSF_MUY, DSF_XMIN, DSF_XMAX, DSF_YMIN, DSF_YMAX = range(6)
DSF_N = 6
DSI_MODE, DSI_NPTS = 0, 1  # DSI_MODE: SURFACE_ABSOLUTE or SURFACE_FACTOR; DSI_NPTS: polygon vertex count
DSI_N = 2
SURFACE_ABSOLUTE, SURFACE_FACTOR = 0, 1
OUTSIDE = -1  # the zone index of a contact point outside every zone


@njit(**_JIT)
def point_in_polygon(points, npts, x, y):
    """True when the deck point (x, y) [m] lies inside the polygon ``points[:npts]`` (deck axes [m]).

    Crossing-number (even-odd) test: a horizontal ray from the point to +x crosses the boundary an
    odd number of times. Each edge counts for the half-open interval of y between its ends, so a point
    on a shared edge of two zones that tile the deck lies in exactly one of them (points on the left
    and bottom edges of an axis-aligned rectangle are inside, on the right and top edges outside).

    References
    ----------
    Shimrat, M. (1962), Algorithm 112: Position of point relative to polygon, Comm. ACM 5(8) 434;
    Haines, E. (1994), Point in polygon strategies, Graphics Gems IV, 24-46.
    """
    inside = False
    j = npts - 1
    for i in range(npts):
        xi, yi = points[i, 0], points[i, 1]
        xj, yj = points[j, 0], points[j, 1]
        if (yi > y) != (yj > y):
            if x < xi + (y - yi) * (xj - xi) / (yj - yi):
                inside = not inside
        j = i
    return inside


@njit(**_JIT)
def zone_at(x, y, deck_surface_f, deck_surface_i, deck_surface_points):
    """Index of the last zone whose polygon holds the deck point (x, y) [m], or OUTSIDE (-1)."""
    for k in range(deck_surface_f.shape[0] - 1, -1, -1):  # the last zone wins: search from the end
        f = deck_surface_f[k]
        if f[DSF_XMIN] <= x <= f[DSF_XMAX] and f[DSF_YMIN] <= y <= f[DSF_YMAX]:
            if point_in_polygon(deck_surface_points[k], deck_surface_i[k, DSI_NPTS], x, y):
                return k
    return OUTSIDE


@njit(**_JIT)
def surface_friction(x, y, mux, muy, deck_surface_f, deck_surface_i, deck_surface_points):
    """Friction coefficients (mu_x, mu_y) [-] of a tire at deck point (x, y) [m], and the zone index.

    ``mux``, ``muy``: the tire's own coefficients, returned outside every zone (zone OUTSIDE). Inside
    zone k: its absolute coefficients (SURFACE_ABSOLUTE), or the tire's own times its factors
    (SURFACE_FACTOR).
    """
    k = zone_at(x, y, deck_surface_f, deck_surface_i, deck_surface_points)
    if k == OUTSIDE:
        return mux, muy, OUTSIDE
    f = deck_surface_f[k]
    if deck_surface_i[k, DSI_MODE] == SURFACE_FACTOR:
        return mux * f[DSF_MUX], muy * f[DSF_MUY], k
    return f[DSF_MUX], f[DSF_MUY], k


@njit(**_STAGE)
def contact_friction(p, contact, deck, mux, muy, surfaces):
    """The friction coefficients (mu_x, mu_y) [-] and zone of a tire at its contact point ``contact`` (body
    axes, from the CG [m]) of the body whose pose block is ``p`` (body.POSE_N columns): the tire's own
    ``mux``, ``muy`` and OUTSIDE when the model has no zones, else :func:`surface_friction` at the point in
    deck axes, ``Rs^T (r + R c - O_d)``. ``deck``: the right-hand side's deck tuple (Rs, Os, Vs, ws, Od, n);
    ``surfaces``: (deck_surface_f, deck_surface_i, deck_surface_points)."""
    zone_f, zone_i, zone_points = surfaces
    if zone_f.shape[0] == 0:
        return mux, muy, OUTSIDE
    R = (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8])
    at = matTvec(deck[0], vsub(vadd((p[9], p[10], p[11]), matvec(R, contact)), deck[4]))
    return surface_friction(at[0], at[1], mux, muy, zone_f, zone_i, zone_points)
