"""Where a scenario's deck points lie on its ship: a point off the deck is flagged, never used silently.

The model has no deck edge: a winch's deck fitting, a tie-down's deck fitting or the path may lie
anywhere in deck axes, and the deck motion there is the rigid ship's motion extrapolated to that point.
A point off the ship is outside the model's domain (the fitting does not exist; its motion, and so the
rope's or chain's stretch, is that of a point in the air). This module finds such points:

- the deck's plan is ``ship.deck_outline`` when the scenario gives it (the user's deck edges, deck axes);
- otherwise, for a ship with particulars (a packaged or user RAO set that gives them, or
  ``[ship.particulars]``), the hull between perpendiculars seen from above: the rectangle
  ``|x_s| <= Lpp / 2``, ``|y_s| <= B / 2`` in ship axes from midships, moved into deck axes through the
  motion reference point's place ``(x_ref, y_ref)`` (from midships on the centre line) and ``ship.spot``
  (the deck origin from the reference point): ``x_deck = x_s - x_ref - spot_x``,
  ``y_deck = y_s - y_ref - spot_y``. The rectangle is
  larger than the deck nearly everywhere (no taper at the bow, no superstructure); only a stern overhang
  aft of the aft perpendicular, a few metres at most, can lie outside it. A point well outside it is off
  the ship (the message gives how far); a point inside may still be off a real deck (give
  ``ship.deck_outline`` then);
- the papers' harmonic motion and a measured record name no ship: nothing is checked.

Checked when the model is compiled: every element's ``deck_point`` (any scenario list whose items have
one: winches, tie-downs; :func:`off_deck_points`, results.nc attribute ``geometry_warnings``); after the
run, the bodies' CG tracks (:func:`first_exit`, on the plan that results.nc keeps as ``deck_plan``;
``decktow.analysis.metrics.summary``). The findings go to summary.json (``warnings``), the CLI and the
reports.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = [
    "ship_plan_of",
    "deck_plan",
    "off_deck_points",
    "outside",
    "distance",
    "first_exit",
    "signed_distance",
    "contact_points",
    "polygon_crossing",
    "PLAN_KEYS",
    "OFF_SHIP",
]

#: what every off-deck warning says of the point (fittings here, CG tracks in analysis and operability)
OFF_SHIP = "the deck motion there is the rigid ship's, extrapolated to a point off the ship"

#: the ship's plan in a model's sea description (results.nc attributes): Lpp, beam [m] and the motion
#: reference point's place from midships on the centre line, forward and to port [m]
PLAN_KEYS = ("ship_lpp_m", "ship_beam_m", "ship_reference_x_m", "ship_reference_y_m")


def ship_plan_of(rao) -> dict:
    """``PLAN_KEYS`` of a RAO set (:class:`decktow.sea.rao.RAO`), or {} when it gives no usable Lpp or beam
    (absent, not a plain positive number: a user file's free-text particulars are not read as numbers)."""
    p = rao.particulars or {}
    try:
        lpp, beam = float(p.get("lpp_m", 0.0) or 0.0), float(p.get("beam_m", 0.0) or 0.0)
        ref_x, ref_y = float(rao.reference_point[0]), float(rao.reference_point[1])
    except (TypeError, ValueError, IndexError):
        return {}
    if not all(np.isfinite((lpp, beam, ref_x, ref_y))) or not (lpp > 0.0 and beam > 0.0):
        return {}
    return dict(zip(PLAN_KEYS, (lpp, beam, ref_x, ref_y), strict=True))


def deck_plan(sc, ship: dict | None = None):
    """(polygon of [x, y] in deck axes [m], its description) or None (module docstring).

    ``ship``: a dict holding ``PLAN_KEYS`` (a model's ``sea`` description, or :func:`ship_plan_of`).
    """
    if sc.ship.deck_outline:
        return [tuple(map(float, q)) for q in sc.ship.deck_outline], "the deck outline (ship.deck_outline)"
    ship = ship or {}
    if not all(k in ship for k in PLAN_KEYS):
        return None
    lpp, beam, xref, yref = (float(ship[k]) for k in PLAN_KEYS)
    sx, sy = float(sc.ship.spot[0]), float(sc.ship.spot[1])
    x0, x1 = -0.5 * lpp - xref - sx, 0.5 * lpp - xref - sx
    y0, y1 = -0.5 * beam - yref - sy, 0.5 * beam - yref - sy
    text = (
        f"the ship's hull between perpendiculars (Lpp {lpp:g} m x B {beam:g} m: deck x {x0:.1f} .. {x1:.1f} m, "
        f"y {y0:.1f} .. {y1:.1f} m)"
    )
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], text


def distance(poly, x, y) -> np.ndarray:
    """Distance [m] from the points (x, y) [m] (arrays or floats) to the polygon's boundary."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    best = np.full(np.broadcast(x, y).shape, np.inf)
    n = len(poly)
    for i in range(n):
        (xa, ya), (xb, yb) = poly[i], poly[(i + 1) % n]
        dx, dy = xb - xa, yb - ya
        L2 = dx * dx + dy * dy
        s = np.zeros_like(best) if L2 == 0.0 else np.clip(((x - xa) * dx + (y - ya) * dy) / L2, 0.0, 1.0)
        best = np.minimum(best, np.hypot(x - (xa + s * dx), y - (ya + s * dy)))
    return best


def outside(poly, x, y) -> np.ndarray:
    """Boolean mask: which of the points (x, y) [m] (arrays or floats) lie outside the polygon (the
    even-odd rule; a point on an edge is inside)."""
    shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
    x, y = (np.broadcast_to(np.asarray(v, dtype=float), shape).ravel() for v in (x, y))
    inside = np.zeros(x.shape, dtype=bool)
    n = len(poly)
    for i in range(n):
        (xa, ya), (xb, yb) = poly[i], poly[(i + 1) % n]
        if ya == yb:  # a horizontal edge: no crossing of the ray along +x
            continue
        inside ^= ((ya > y) != (yb > y)) & (x < xa + (y - ya) * (xb - xa) / (yb - ya))
    out = ~inside
    if out.any():  # the even-odd rule may put a point on an edge on either side: on an edge is inside
        out[out] = distance(poly, x[out], y[out]) > 1e-9
    return out.reshape(shape)


def signed_distance(poly, x, y) -> np.ndarray:
    """Distance [m] of the points (x, y) [m] inside the polygon's boundary: positive inside, negative
    outside (by how far), NaN where a point is not finite."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    out = np.full(np.broadcast(x, y).shape, np.nan)
    ok = np.isfinite(x) & np.isfinite(y)
    d = distance(poly, x[ok], y[ok])
    out[ok] = np.where(outside(poly, x[ok], y[ok]), -d, d)
    return out


def contact_points(position, angles, point) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) in deck axes [m] of a body point over time: ``position`` (n, 3) the CG in deck axes [m],
    ``angles`` (n, 3) its Cardan x-y-z angles relative to the deck [rad], ``point`` (3,) in body axes from
    the CG [m] (:func:`decktow.physics.frames.cardan_matrix`'s rotation, its first two rows)."""
    r, q, w = (np.asarray(angles, dtype=float)[:, k] for k in range(3))
    px, py, pz = (float(v) for v in point)
    c1, s1, c2, s2, c3, s3 = np.cos(r), np.sin(r), np.cos(q), np.sin(q), np.cos(w), np.sin(w)
    x = c2 * c3 * px - c2 * s3 * py + s2 * pz
    y = (c1 * s3 + s1 * s2 * c3) * px + (c1 * c3 - s1 * s2 * s3) * py - s1 * c2 * pz
    p = np.asarray(position, dtype=float)
    return p[:, 0] + x, p[:, 1] + y


def first_exit(poly, time, x, y):
    """(time [s], x, y of the first sample outside the polygon, the largest distance outside [m]) or None.
    Samples that are not finite (a diverged run's last ones) are left out: they are no place."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    finite = np.isfinite(x) & np.isfinite(y)
    out = np.zeros(x.shape, dtype=bool)
    out[finite] = outside(poly, x[finite], y[finite])
    if not out.any():
        return None
    i = int(np.argmax(out))
    worst = float(distance(poly, x[out], y[out]).max())
    return float(np.asarray(time)[i]), float(x[i]), float(y[i]), worst


def off_deck_points(sc, ship: dict | None = None) -> list[str]:
    """Messages for every deck point of ``sc`` outside its deck's plan (:func:`deck_plan`); [] when all
    lie on it or there is no plan to check against."""
    found = deck_plan(sc, ship)
    if found is None:
        return []
    poly, text = found
    out = []
    for kind in type(sc).model_fields:  # every list of elements with a ship-fixed deck_point (winches, tie-downs)
        items = getattr(sc, kind)
        if not isinstance(items, list):
            continue
        for item in items:
            if getattr(item, "deck_point", None) is None:
                continue
            x, y = float(item.deck_point[0]), float(item.deck_point[1])
            if outside(poly, x, y):
                d = float(distance(poly, x, y))
                out.append(
                    f"{kind}.{item.name}.deck_point ({x:.1f}, {y:.1f}) m lies {d:.1f} m outside {text}: {OFF_SHIP}"
                )
    return out


#: Shewchuk's bound on the rounding error of a floating orientation determinant (J. R. Shewchuk, "Adaptive
#: precision floating-point arithmetic and fast robust geometric predicates", 1997: ``ccwerrboundA``): when
#: ``|det| > (3 + 16 eps) eps (|t1| + |t2|)``, eps = 2**-53, the rounded det has the exact one's sign
_ERR = (3.0 + 16.0 * 2.0**-53) * 2.0**-53
#: an absolute margin far above what underflow can take from the two products (2**-1075 each)
_UNDER = 2.0**-1000


class _Corners:
    """A polygon's corners as floats, and (built when first needed) as integers on one binary scale, so that
    an orientation the floating filter cannot decide is computed exactly."""

    def __init__(self, points: tuple):
        p = np.asarray(points, dtype=float)
        self.x, self.y, self._exact = p[:, 0], p[:, 1], None

    def exact(self):
        if self._exact is None:  # every float is m / 2**k exactly; one common 2**k makes them all integers
            ratios = [v.as_integer_ratio() for v in (*map(float, self.x), *map(float, self.y))]
            scale = max(d for _, d in ratios)
            ints = np.array([m * (scale // d) for m, d in ratios], dtype=object)
            self._exact = ints[: len(self.x)], ints[len(self.x) :]
        return self._exact

    def orient(self, a, b, c) -> np.ndarray:
        """The exact sign of the turn a -> b -> c (1 left, -1 right, 0 on a line), elementwise over the
        corner indices a, b, c (ints or arrays): the floating determinant where its sign is proven by
        ``_ERR``, else integer arithmetic."""
        x, y = self.x, self.y
        ax, ay, bx, by, cx, cy = x[a], y[a], x[b], y[b], x[c], y[c]
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            t1, t2 = (bx - ax) * (cy - ay), (by - ay) * (cx - ax)
            det = t1 - t2
            sure = np.abs(det) > _ERR * (np.abs(t1) + np.abs(t2)) + _UNDER  # False where not finite
        out = np.sign(det)
        if not sure.all():
            k = np.flatnonzero(~sure)
            ia, ib, ic = (np.broadcast_to(v, sure.shape)[k] for v in (a, b, c))
            ex, ey = self.exact()
            d = (ex[ib] - ex[ia]) * (ey[ic] - ey[ia]) - (ey[ib] - ey[ia]) * (ex[ic] - ex[ia])
            out[k] = (d > 0).astype(float) - (d < 0).astype(float)
        return out


def _on_segment(ax, ay, bx, by, px, py):
    """p (on the line through a and b) lies within the segment's box, elementwise (float comparisons: exact)."""
    inside_x = (np.minimum(ax, bx) <= px) & (px <= np.maximum(ax, bx))
    return inside_x & (np.minimum(ay, by) <= py) & (py <= np.maximum(ay, by))


def polygon_crossing(points: list) -> tuple[int, int] | None:
    """The first pair of edges ``(i, j)`` (edge i joins point i to point i + 1, the last edge closes the
    polygon) that cross or touch although they are not neighbours, or neighbours that fold back onto each
    other; ``(i, i)`` for an edge of zero length (points i and i + 1 coincide); None for a simple polygon.

    Exact for the given floats: every orientation sign is that of the exact determinant (a floating filter
    with a proven error bound, integer arithmetic on the floats' exact values where the filter cannot
    decide), and the other tests are float comparisons; so the verdict does not depend on which corner is
    the origin of a product, nor on where the corner order starts. O(n^2), vectorised, and cached: a study
    validates the same outline once per case."""
    return _crossing(tuple((float(x), float(y)) for x, y in points))


@functools.lru_cache(maxsize=256)
def _crossing(points: tuple) -> tuple[int, int] | None:
    c = _Corners(points)
    x, y, n = c.x, c.y, len(points)
    nxt = (np.arange(n) + 1) % n
    same = np.flatnonzero((x == x[nxt]) & (y == y[nxt]))
    if same.size:
        return (int(same[0]), int(same[0]))
    for i in range(n):
        a, b = i, int(nxt[i])
        j = np.arange(i + 1, n)
        k = nxt[j]
        ax, ay, bx, by, cx, cy, dx, dy = x[a], y[a], x[b], y[b], x[j], y[j], x[k], y[k]
        o1, o2, o3, o4 = c.orient(a, b, j), c.orient(a, b, k), c.orient(j, k, a), c.orient(j, k, b)
        hit = (o1 * o2 < 0) & (o3 * o4 < 0)  # a proper crossing
        hit |= (o1 == 0) & _on_segment(ax, ay, bx, by, cx, cy)
        hit |= (o2 == 0) & _on_segment(ax, ay, bx, by, dx, dy)
        hit |= (o3 == 0) & _on_segment(cx, cy, dx, dy, ax, ay)
        hit |= (o4 == 0) & _on_segment(cx, cy, dx, dy, bx, by)
        # neighbours share one point: that touch is no crossing, unless they lie on one line and overlap
        # (the outline folds back on itself)
        fold_next = (o2 == 0) & (_on_segment(ax, ay, bx, by, dx, dy) | _on_segment(cx, cy, dx, dy, ax, ay))
        fold_last = (o1 == 0) & (_on_segment(ax, ay, bx, by, cx, cy) | _on_segment(cx, cy, dx, dy, bx, by))
        hit &= ~((j == i + 1) & ~fold_next) & ~((i == 0) & (j == n - 1) & ~fold_last)
        if hit.any():
            return (i, int(j[np.argmax(hit)]))
    return None
