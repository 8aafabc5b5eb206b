"""An oracle for the simple-polygon predicate (decktow.elements.geometry.polygon_crossing), in exact rational
arithmetic on the given floats and in the classic formulation (each fold measured from the shared corner), for
the tests to judge it by."""

from __future__ import annotations

from fractions import Fraction


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _within(a, b, c):
    return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])


def _meet(p, q, r, s) -> bool:
    d1, d2, d3, d4 = _cross(r, s, p), _cross(r, s, q), _cross(p, q, r), _cross(p, q, s)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True
    ends = ((d1, r, s, p), (d2, r, s, q), (d3, p, q, r), (d4, p, q, s))
    return any(d == 0 and _within(a, b, c) for d, a, b, c in ends)


def oracle(points):
    """polygon_crossing's answer in Fractions of the floats: the first zero-length edge, else the first pair
    of non-neighbours that meet, or neighbours on one line whose far ends lie on the same side of the
    shared corner (they fold back)."""
    pts = [(Fraction(x), Fraction(y)) for x, y in points]
    n = len(pts)
    for i in range(n):
        if pts[i] == pts[(i + 1) % n]:
            return (i, i)
    for i in range(n):
        p, q = pts[i], pts[(i + 1) % n]
        for j in range(i + 1, n):
            r, s = pts[j], pts[(j + 1) % n]
            if j == i + 1 or (i == 0 and j == n - 1):
                c, a, b = (q, p, s) if j == i + 1 else (p, q, r)
                if _cross(c, a, b) == 0 and (a[0] - c[0]) * (b[0] - c[0]) + (a[1] - c[1]) * (b[1] - c[1]) > 0:
                    return (i, j)
            elif _meet(p, q, r, s):
                return (i, j)
    return None
