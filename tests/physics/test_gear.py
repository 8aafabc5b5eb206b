"""decktow.physics.gear: the telescopic strut F = k_spring d1 + c_spring dd1/dt (winch paper Eq. 8)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from decktow.physics.gear import strut_force

SETTINGS = settings(deadline=None, max_examples=300)

stroke = st.floats(min_value=-0.5, max_value=0.5, allow_nan=False)
speed = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)
k = st.floats(min_value=0.0, max_value=1e7, allow_nan=False)
c = st.floats(min_value=0.0, max_value=1e6, allow_nan=False)
scale = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)


@SETTINGS
@given(stroke, speed, k, c)
def test_strut_force_is_spring_plus_damper(d1, dd1, ks, cs):
    assert strut_force(d1, dd1, ks, cs) == pytest.approx(ks * d1 + cs * dd1, rel=1e-14, abs=1e-9)


@SETTINGS
@given(stroke, speed, stroke, speed, scale, k, c)
def test_strut_force_is_linear(d1, dd1, d2, dd2, a, ks, cs):
    """Superposition and scaling hold in both directions (no unilateral clipping in the strut)."""
    f = lambda d, v: strut_force(d, v, ks, cs)  # noqa: E731
    tol = 1e-9 * (1 + ks + cs)
    assert f(d1 + d2, dd1 + dd2) == pytest.approx(f(d1, dd1) + f(d2, dd2), abs=tol)
    assert f(a * d1, a * dd1) == pytest.approx(a * f(d1, dd1), abs=10 * tol)
    assert f(-d1, -dd1) == pytest.approx(-f(d1, dd1), abs=tol)


def test_strut_force_table1_static_compressions():
    """Table 1 struts at the static loads m g 2/6.6 (nose) and m g 4.6/13.2 (each main)."""
    g = 9.80665
    nose, main = 13000 * g * 2 / 6.6, 13000 * g * 4.6 / 13.2
    assert strut_force(nose / 8.8e5, 0.0, 8.8e5, 1.5e4) == pytest.approx(38_632.26, abs=0.01)
    assert strut_force(main / 3.7e5, 0.0, 3.7e5, 4.9e4) == pytest.approx(44_427.10, abs=0.01)
    # damping only: 0.1 m/s of main strut closing speed adds 4.9 kN
    assert strut_force(0.0, 0.1, 3.7e5, 4.9e4) == pytest.approx(4900.0, rel=1e-14)
