"""The simple-polygon predicate (deck outline, deck surface zones) is exact for the given floats: checked
against an oracle in exact rational arithmetic (the classic formulation, each product measured from the
shared corner), on hand-made polygons whose corners lie on one line in decimal but not in binary, true
folds, touching corners and thin slivers, and under every start and direction of the corner order."""

from __future__ import annotations

import math
import time
from fractions import Fraction

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from decktow.elements.deck_surface import MAX_VERTICES, polygon_problem
from decktow.elements.geometry import _crossing, polygon_crossing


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


def _orders(points):
    """The polygon from every corner, both ways round."""
    for way in (points, points[::-1]):
        for k in range(len(way)):
            yield way[k:] + way[:k]


CASES = [
    # on one line in decimal, not in binary: (0, 0), (-0.3, 2.1), (-0.1, 0.7) turn by 3 / 2**56; a thin spike
    ([[0, 1.4], [0, 0], [-0.30000000000000004, 2.0999999999999996], [-0.1, 0.7]], None),
    ([[-0.1, 0.0], [0.1, -0.6], [-0.30000000000000004, 0.6], [0.30000000000000004, 0.6]], None),
    ([[-0.2, -1.4], [0.0, -0.7], [0.1, -2.0999999999999996], [-0.1, 0.7]], None),
    (
        [[0.0, 0.0], [-0.8999999999999999, 2.0999999999999996], [0.6, -1.4], [-0.3, 1.4], [0.6, 2.0999999999999996]],
        (2, 4),
    ),
    (
        [
            [-0.1, -0.1],
            [-0.30000000000000004, 0.1],
            [0.30000000000000004, -0.30000000000000004],
            [0.30000000000000004, 0.0],
            [0.0, -0.1],
        ],
        (1, 4),
    ),
    # true folds: the third corner goes back along the first edge (0.05 * 2 == 0.1 exactly in binary)
    ([[0, 0], [20, 0], [10, 0], [10, 10]], (0, 1)),
    ([[0, 0], [0.1, 0.1], [0.05, 0.05], [0, 1]], (0, 1)),
    ([[-1, 0], [0.1, 0.3], [0.4, 1.2], [0.2, 0.6], [-1, 1]], (1, 2)),
    # touching corners: corner 4 on edge 1; a corner on an edge at decimal coordinates exact in binary
    ([[0, 0], [20, 0], [20, 20], [10, 0], [0, 20]], (0, 2)),
    ([[0, 0], [0.2, 0.6], [1, 0], [0.1, 0.3], [-1, 1]], (0, 2)),
    ([[0, 0], [2, 0], [1, 1], [2, 2], [0, 2], [1, 1]], (1, 4)),  # two corners at one point
    # valid thin slivers: a corner 2**-40 m off the line of its neighbours, and a needle 1 um wide
    ([[0, 0], [1, 1], [0.5, 0.5 + 2.0**-40]], None),
    ([[0, 0], [100, 0], [100, 1e-6], [0.1, 1e-6]], None),
    # a bow tie
    ([[0, 0], [10, 10], [10, 0], [0, 10]], (0, 2)),
]


@pytest.mark.parametrize(("points", "expected"), CASES)
def test_hand_made_polygons_get_the_exact_answer(points, expected):
    assert oracle(points) == expected  # the oracle agrees with the hand reasoning
    assert polygon_crossing(points) == expected


@pytest.mark.parametrize(("points", "expected"), CASES)
def test_the_verdict_does_not_depend_on_where_the_corner_order_starts(points, expected):
    verdicts = {polygon_crossing(order) is None for order in _orders(points)}
    assert verdicts == {expected is None}
    problems = {polygon_problem(order) is None for order in _orders(points)}
    assert len(problems) == 1, points  # the zones' rule, too


def test_the_thin_spike_is_a_zone_and_the_fold_is_not():
    assert polygon_problem(CASES[0][0]) is None  # a simple polygon: not on one line in binary
    assert polygon_problem([[0, 0], [0.1, 0.1], [0.05, 0.05], [0, 1]]) == (
        "a simple polygon: edges 1 and 2 fold back along each other"
    )
    assert polygon_problem([[0, 0], [0.2, 0.6], [1, 0], [0.1, 0.3], [-1, 1]]) == (
        "a simple polygon: edges 1 and 3 cross or touch"
    )


_STEPS = st.sampled_from([(1.0, 1.0), (0.1, 0.7), (0.1, 0.3), (0.3, 0.7), (1 / 3, 0.7)])
_SCALES = st.sampled_from([1.0, 1.0, 1.0, 1e-300, 1e-160, 1e150, 1e307, 2.0**-1074])


@st.composite
def _polygons(draw):
    """Corners on a small grid of decimal steps (many on one line in decimal, some in binary), at scales
    that underflow or overflow the floating products, or anywhere within 1000 m."""
    n = draw(st.integers(3, 7))
    if draw(st.booleans()) and draw(st.booleans()):
        coord = st.floats(-1000.0, 1000.0, allow_nan=False)
        return [[draw(coord), draw(coord)] for _ in range(n)]
    (sx, sy), scale = draw(_STEPS), draw(_SCALES)
    k = st.integers(-3, 3)
    return [[draw(k) * sx * scale, draw(k) * sy * scale] for _ in range(n)]


@settings(max_examples=600, deadline=None)
@given(_polygons())
@example([[0.0, -0.8999999999999999], [-0.2, -0.3], [-0.30000000000000004, 0.0]])
@example([[-0.6, 1.4], [0.8999999999999999, -2.0999999999999996], [-0.8999999999999999, 2.0999999999999996]])
@example(
    [
        [0.1, 0.0],
        [-0.2, 0.30000000000000004],
        [-0.1, 0.2],
        [0.30000000000000004, 0.1],
        [-0.1, 0.1],
        [0.30000000000000004, 0.30000000000000004],
    ]
)
def test_the_predicate_is_the_exact_one(points):
    expected = oracle(points)
    assert polygon_crossing(points) == expected
    assert {polygon_crossing(order) is None for order in _orders(points)} == {expected is None}


def test_the_largest_zone_is_judged_in_well_under_a_second():
    """MAX_VERTICES corners, 998 of them on one line (every orientation among them is decided exactly,
    not by the floating filter): the slowest case; a 1000-corner circle is about three times faster."""
    assert MAX_VERTICES == 1000
    line = [(0.1 * k, 0.0) for k in range(998)] + [(99.7, 5.0), (0.0, 5.0)]
    _crossing.cache_clear()
    start = time.perf_counter()
    assert polygon_crossing(line) is None
    assert time.perf_counter() - start < 5.0  # about 0.8 s on one shared core
    circle = [(30 * math.cos(a), 30 * math.sin(a)) for a in (2 * math.pi * k / 1000 for k in range(1000))]
    assert polygon_crossing(circle) is None
