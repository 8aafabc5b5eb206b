"""The simple-polygon predicate (deck outline, deck surface zones) is exact for the given floats: checked
against an oracle in exact rational arithmetic (the classic formulation, each product measured from the
shared corner), on hand-made polygons whose corners lie on one line in decimal but not in binary, true
folds, touching corners and thin slivers, and under every start and direction of the corner order."""

from __future__ import annotations

import math
import time

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from decktow.elements.deck_surface import MAX_VERTICES, polygon_problem
from decktow.elements.geometry import _crossing, polygon_crossing
from polygon_oracle import oracle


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
@pytest.mark.slow
def test_the_predicate_is_the_exact_one(points):
    expected = oracle(points)
    assert polygon_crossing(points) == expected
    assert {polygon_crossing(order) is None for order in _orders(points)} == {expected is None}


@pytest.mark.slow
def test_the_largest_zone_is_judged_in_under_five_seconds():
    """MAX_VERTICES corners, 998 of them on one line (every orientation among them is decided exactly,
    not by the floating filter): the slowest case, judged in seconds, not minutes (a deck outline or zone of
    more corners is refused by count); a 1000-corner circle is about three times faster."""
    assert MAX_VERTICES == 1000
    line = [(0.1 * k, 0.0) for k in range(998)] + [(99.7, 5.0), (0.0, 5.0)]
    _crossing.cache_clear()
    start = time.perf_counter()
    assert polygon_crossing(line) is None
    assert time.perf_counter() - start < 5.0  # 1.1 to 1.4 s on a shared 2-core machine at a load average of 3.7
    circle = [(30 * math.cos(a), 30 * math.sin(a)) for a in (2 * math.pi * k / 1000 for k in range(1000))]
    assert polygon_crossing(circle) is None
