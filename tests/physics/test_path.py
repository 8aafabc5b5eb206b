"""decktow.physics.path against closed forms (winch paper section 2.4, Eqs. 25-27) and pure pursuit.

References: the Bernstein basis from math.comb, de Casteljau's algorithm for the curve point, the
hodograph n (P_{i+1} - P_i) for the derivative, finite differences, and Coulter's pure-pursuit law
delta = atan(2 l sin(alpha) / L_d).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from decktow.physics.path import bernstein, bezier_point, path_progress_rate, pursuit_steer_angle

SETTINGS = settings(deadline=None, max_examples=200)

unit = st.floats(min_value=0.0, max_value=1.0, allow_nan=False)
coord = st.floats(min_value=-100.0, max_value=100.0, allow_nan=False)
PAPER = np.array([[0.0, 0.0], [20.0, 10.0], [30.0, -10.0], [60.0, 0.0]])  # Fig. 10 / section 2.4


def control_points(min_pts=2, max_pts=11):
    return st.integers(min_value=min_pts, max_value=max_pts).flatmap(
        lambda n: st.lists(st.tuples(coord, coord), min_size=n, max_size=n).map(lambda p: np.array(p, dtype=float))
    )


def de_casteljau(P, u):
    """Independent curve point by repeated linear interpolation."""
    Q = np.array(P, dtype=float)
    while len(Q) > 1:
        Q = (1 - u) * Q[:-1] + u * Q[1:]
    return Q[0]


@SETTINGS
@given(st.integers(min_value=1, max_value=10), unit)
def test_bernstein_partition_of_unity(n, u):
    total = sum(bernstein(i, n, u) for i in range(n + 1))
    assert total == pytest.approx(1.0, abs=1e-12)


@SETTINGS
@given(st.integers(min_value=1, max_value=10), st.data(), unit)
def test_bernstein_closed_form(n, data, u):
    """Eq. 26 with the binomial coefficient n! / (i! (n - i)!)."""
    i = data.draw(st.integers(min_value=0, max_value=n))
    assert bernstein(i, n, u) == pytest.approx(math.comb(n, i) * u**i * (1 - u) ** (n - i), rel=1e-12, abs=1e-300)
    assert bernstein(i, n, u) >= 0.0


def test_paper_cubic_eq27():
    """Eq. 27: p3(t) = (1-t)^3 P0 + 3 t (1-t)^2 P1 + 3 t^2 (1-t) P2 + t^3 P3, at t = 0.5."""
    t = 0.5
    want = (1 - t) ** 3 * PAPER[0] + 3 * t * (1 - t) ** 2 * PAPER[1] + 3 * t**2 * (1 - t) * PAPER[2] + t**3 * PAPER[3]
    x, y, _, _ = bezier_point(PAPER, 4, t)
    np.testing.assert_allclose((x, y), want, atol=1e-12)
    np.testing.assert_allclose((x, y), (26.25, 0.0), atol=1e-12)  # (7.5 + 11.25 + 7.5, 3.75 - 3.75)


@SETTINGS
@given(control_points(), unit)
def test_bezier_point_matches_de_casteljau(P, u):
    x, y, _, _ = bezier_point(P, len(P), u)
    scale = 1 + np.abs(P).max()
    np.testing.assert_allclose((x, y), de_casteljau(P, u), atol=1e-10 * scale)


@SETTINGS
@given(control_points())
def test_bezier_endpoints_and_end_tangents(P):
    n = len(P) - 1
    x0, y0, dx0, dy0 = bezier_point(P, len(P), 0.0)
    x1, y1, dx1, dy1 = bezier_point(P, len(P), 1.0)
    scale = 1 + np.abs(P).max()
    np.testing.assert_allclose((x0, y0), P[0], atol=1e-12 * scale)
    np.testing.assert_allclose((x1, y1), P[-1], atol=1e-12 * scale)
    np.testing.assert_allclose((dx0, dy0), n * (P[1] - P[0]), atol=1e-10 * scale * n)
    np.testing.assert_allclose((dx1, dy1), n * (P[-1] - P[-2]), atol=1e-10 * scale * n)


@SETTINGS
@given(control_points(), st.floats(min_value=1e-3, max_value=1 - 1e-3))
def test_bezier_derivative_matches_finite_difference(P, u):
    h = 1e-6
    _, _, dx, dy = bezier_point(P, len(P), u)
    xp, yp, _, _ = bezier_point(P, len(P), u + h)
    xm, ym, _, _ = bezier_point(P, len(P), u - h)
    scale = (1 + np.abs(P).max()) * len(P) ** 2
    np.testing.assert_allclose((dx, dy), ((xp - xm) / (2 * h), (yp - ym) / (2 * h)), atol=1e-6 * scale)


@SETTINGS
@given(control_points(), st.floats(min_value=0.0, max_value=2.0))
def test_bezier_extension_is_linear_along_end_tangents(P, s):
    n = len(P) - 1
    scale = (1 + np.abs(P).max()) * n
    x, y, dx, dy = bezier_point(P, len(P), 1.0 + s)
    np.testing.assert_allclose((x, y), P[-1] + s * n * (P[-1] - P[-2]), atol=1e-10 * scale)
    np.testing.assert_allclose((dx, dy), n * (P[-1] - P[-2]), atol=1e-10 * scale)
    x, y, dx, dy = bezier_point(P, len(P), -s)
    np.testing.assert_allclose((x, y), P[0] - s * n * (P[1] - P[0]), atol=1e-10 * scale)
    np.testing.assert_allclose((dx, dy), n * (P[1] - P[0]), atol=1e-10 * scale)


# ----------------------------------------------------------------------------- progress and steering

LINE = np.array([[0.0, 0.0], [60.0, 0.0]])  # straight path along deck x, |P'| = 60 m


def test_progress_rate_on_a_straight_line():
    """du/dt = (v . P' + gain (p - P(u)) . P') / |P'|^2: 1.5 m/s along a 60 m line is 0.025 1/s."""
    assert path_progress_rate(LINE, 2, 0.5, 30.0, 3.0, 1.5, 0.7, 5.0) == pytest.approx(1.5 / 60.0, rel=1e-12)
    # the body 1 m ahead of the nearest-point estimate pulls u forward at gain/|P'| per metre
    assert path_progress_rate(LINE, 2, 0.5, 31.0, 0.0, 0.0, 0.0, 5.0) == pytest.approx(5.0 / 60.0, rel=1e-12)


def test_pursuit_zero_when_target_straight_ahead():
    delta, cross = pursuit_steer_angle(LINE, 2, 0.2, 12.0, 0.0, 1.0, 0.0, 8.0, 6.6, math.radians(60))
    assert delta == pytest.approx(0.0, abs=1e-15)
    assert cross == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("offset", [1.0, -1.0, 2.5, -2.5])
def test_pursuit_sign_and_closed_form(offset):
    """Body on the line, heading turned by -+gamma: the target 8 m ahead on the line is at angle
    alpha = +-gamma to the left/right; delta = atan(2 l sin(alpha) / L_d); cross-track left positive."""
    lookahead, wheelbase = 8.0, 6.6
    # body displaced sideways by `offset` (left positive) with heading along x: target lies to the
    # right for a left offset, so the steer is negative (clockwise), and vice versa
    delta, cross = pursuit_steer_angle(LINE, 2, 0.25, 15.0, offset, 1.0, 0.0, lookahead, wheelbase, math.radians(60))
    alpha = math.atan2(-offset, lookahead)
    assert delta == pytest.approx(math.atan(2 * wheelbase * math.sin(alpha) / lookahead), rel=1e-12)
    assert math.copysign(1.0, delta) == -math.copysign(1.0, offset)
    assert cross == pytest.approx(offset, rel=1e-12)


def test_pursuit_heading_error_left_turn():
    """On the line, heading 10 deg to the right of the path: the target is to the left, steer left (+)."""
    g = math.radians(10.0)
    delta, _ = pursuit_steer_angle(LINE, 2, 0.25, 15.0, 0.0, math.cos(g), -math.sin(g), 8.0, 6.6, math.radians(60))
    assert delta > 0
    assert delta == pytest.approx(math.atan(2 * 6.6 * math.sin(g) / 8.0), rel=1e-12)


def test_pursuit_clamped_and_target_behind():
    # heading opposite to the path: the target is behind, steer fully (clamped) toward it
    delta, _ = pursuit_steer_angle(LINE, 2, 0.25, 15.0, 0.5, -1.0, 0.0, 8.0, 6.6, math.radians(30))
    assert abs(delta) == pytest.approx(math.radians(30), rel=1e-14)
    # sharp left target, small clamp
    delta, _ = pursuit_steer_angle(LINE, 2, 0.25, 15.0, -6.0, 1.0, 0.0, 8.0, 6.6, math.radians(20))
    assert delta == pytest.approx(math.radians(20), rel=1e-14)
