"""decktow.physics.wind: Q = 1676 S (V/100)^2 along the synthetic wind V_wind - V_ship (winch paper
Eq. 12, Fig. 6), or the drag law 1/2 rho Cd S V^2."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from decktow.physics.wind import WIND_LAW_DRAG, WIND_LAW_WINCH_PAPER, wind_force

SETTINGS = settings(deadline=None, max_examples=300)

speed = st.floats(min_value=0.0, max_value=40.0, allow_nan=False)
direction = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False)
ship = st.floats(min_value=0.0, max_value=15.0, allow_nan=False)
area = st.floats(min_value=0.1, max_value=100.0, allow_nan=False)


def test_paper_baseline_wind_load():
    """Section 3: V = 5 m/s, S = 32.04 m^2: Q = 1676 * 32.04 * 0.05^2 = 134.25 N, here a beam wind."""
    f = wind_force(5.0, math.pi / 2, 0.0, 32.04, 1.0, 1.225, WIND_LAW_WINCH_PAPER)
    assert f == pytest.approx((0.0, 134.2476, 0.0), abs=1e-3)


def test_ship_speed_adds_head_wind():
    """5 m/s beam wind on a ship making 5 m/s: synthetic wind (-5, 5) m/s, |V| = 5 sqrt 2."""
    f = np.array(wind_force(5.0, math.pi / 2, 5.0, 32.04, 1.0, 1.225, WIND_LAW_WINCH_PAPER))
    q = 1676.0 * 32.04 * (5 * math.sqrt(2) / 100) ** 2
    np.testing.assert_allclose(f, [-q / math.sqrt(2), q / math.sqrt(2), 0.0], rtol=1e-12)


@SETTINGS
@given(speed, direction, ship, area)
def test_winch_paper_law_magnitude_and_direction(V, psi, vs, S):
    vx, vy = V * math.cos(psi) - vs, V * math.sin(psi)
    v = math.hypot(vx, vy)
    f = np.array(wind_force(V, psi, vs, S, 1.0, 1.225, WIND_LAW_WINCH_PAPER))
    assert f[2] == 0.0
    assert np.linalg.norm(f) == pytest.approx(1676.0 * S * (v / 100.0) ** 2, rel=1e-12, abs=1e-12)
    if v > 1e-6:
        # parallel to and in the sense of the synthetic wind
        assert f[0] * vy - f[1] * vx == pytest.approx(0.0, abs=1e-9 * np.linalg.norm(f) * v + 1e-12)
        assert f[0] * vx + f[1] * vy >= 0.0


@SETTINGS
@given(speed, direction, ship, area, st.floats(0.1, 2.0), st.floats(0.5, 1.5))
def test_drag_law_magnitude(V, psi, vs, S, cd, rho):
    vx, vy = V * math.cos(psi) - vs, V * math.sin(psi)
    v = math.hypot(vx, vy)
    assume(v > 1e-6)
    f = np.array(wind_force(V, psi, vs, S, cd, rho, WIND_LAW_DRAG))
    assert np.linalg.norm(f) == pytest.approx(0.5 * rho * cd * S * v * v, rel=1e-12)
    np.testing.assert_allclose(f[:2] / np.linalg.norm(f), [vx / v, vy / v], atol=1e-9)


def test_no_relative_wind_no_force():
    # a 5 m/s wind from astern on a ship making 5 m/s: calm on deck
    assert wind_force(5.0, 0.0, 5.0, 32.04, 1.0, 1.225, WIND_LAW_WINCH_PAPER) == (0.0, 0.0, 0.0)
    assert wind_force(0.0, 1.0, 0.0, 32.04, 1.0, 1.225, WIND_LAW_DRAG) == (0.0, 0.0, 0.0)
    assert wind_force(10.0, 1.0, 0.0, 0.0, 1.0, 1.225, WIND_LAW_WINCH_PAPER) == (0.0, 0.0, 0.0)
