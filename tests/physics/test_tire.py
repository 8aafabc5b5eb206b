"""decktow.physics.tire against closed forms (winch paper section 2.1.3, Eqs. 9-10 and L_y,max).

Vertical: unilateral spring-damper Fn = max(0, kz d2 + cz dd2/dt) for d2 > 0, else 0.
Horizontal: spring-damper in series with a Coulomb slider of capacity mu Fn.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from decktow.physics.tire import ROLLING_SIGN_SPEED, spin_acceleration, stick_slip, tire_normal_force

SETTINGS = settings(deadline=None, max_examples=300)

# Table 2 magnitudes and a wide margin around them
stiff = st.floats(min_value=1e3, max_value=1e8, allow_nan=False)
damp = st.floats(min_value=1.0, max_value=1e6, allow_nan=False)
damp0 = st.floats(min_value=0.0, max_value=1e6, allow_nan=False)
defl = st.floats(min_value=-0.1, max_value=0.1, allow_nan=False)
vel = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)

KZ, CZ = 2.8e6, 2.8e4  # Table 2
K, C = 1.0e6, 1.0e4  # Table 2 lateral/longitudinal


# ----------------------------------------------------------------------------- vertical (Eq. 9)


@SETTINGS
@given(st.floats(min_value=-1.0, max_value=0.0), vel, stiff, damp0)
def test_normal_force_zero_without_compression(d2, rate, k, c):
    assert tire_normal_force(d2, rate, k, c) == 0.0


@SETTINGS
@given(st.floats(min_value=-0.5, max_value=0.5), vel, stiff, damp0)
def test_normal_force_never_negative(d2, rate, k, c):
    assert tire_normal_force(d2, rate, k, c) >= 0.0


@SETTINGS
@given(st.floats(min_value=1e-6, max_value=0.2), vel, stiff, damp0)
def test_normal_force_is_spring_damper_when_pushing(d2, rate, k, c):
    f = k * d2 + c * rate
    expected = f if f > 0 else 0.0
    assert tire_normal_force(d2, rate, k, c) == pytest.approx(expected, rel=1e-14, abs=1e-9)


def test_normal_force_table2_static_load():
    # 45.9 kN on a Table 2 tire compresses it by 16.4 mm (closed form d = F / kz)
    d = 45_900.0 / KZ
    assert tire_normal_force(d, 0.0, KZ, CZ) == pytest.approx(45_900.0, rel=1e-14)
    # unloading faster than kz/cz * d: the damper would pull, the tire lets go instead
    assert tire_normal_force(d, -1.01 * KZ / CZ * d, KZ, CZ) == 0.0


# ----------------------------------------------------------------------------- horizontal (Eq. 10)


@SETTINGS
@given(defl, vel, stiff, damp, st.floats(min_value=1.0, max_value=10.0))
def test_stick_slip_inside_the_cap_is_spring_damper(d, v, k, c, margin):
    trial = k * d + c * v
    capacity = abs(trial) * margin  # at or above the demand
    force, rate, sliding = stick_slip(d, v, k, c, capacity)
    assert force == pytest.approx(-trial, rel=1e-14, abs=1e-9)
    assert rate == v
    assert sliding == 0.0


@SETTINGS
@given(defl, vel, stiff, damp, st.floats(min_value=0.0, max_value=0.999))
def test_stick_slip_outside_the_cap_slides_at_capacity(d, v, k, c, fraction):
    trial = k * d + c * v
    assume(abs(trial) > 1e-6)
    capacity = abs(trial) * fraction  # below the demand
    force, rate, sliding = stick_slip(d, v, k, c, capacity)
    assert abs(force) == pytest.approx(capacity, rel=1e-14, abs=1e-12)
    # the force opposes the deflection demand
    assert force * trial <= 0.0
    # the deflection rate keeps the spring-damper exactly at the cap: k d + c rate = +-capacity
    assert k * d + c * rate == pytest.approx(math.copysign(capacity, trial), rel=1e-9, abs=1e-6 * max(1.0, k * abs(d)))
    assert sliding == 1.0


@SETTINGS
@given(defl, stiff, damp, st.floats(min_value=1.0, max_value=2e5), st.sampled_from([1.0, -1.0]))
def test_stick_slip_is_continuous_across_the_switch(d, k, c, capacity, side):
    """At the slip velocity where k d + c v = +-capacity, both branches give the same force and rate."""
    v_switch = (side * capacity - k * d) / c
    eps = 1e-9 * max(1.0, abs(v_switch))
    f_in, r_in, s_in = stick_slip(d, v_switch - side * eps, k, c, capacity)
    f_out, r_out, s_out = stick_slip(d, v_switch + side * eps, k, c, capacity)
    assert (s_in, s_out) == (0.0, 1.0)
    assert f_in == pytest.approx(f_out, abs=1e-6 * capacity + 2 * c * eps)
    assert r_in == pytest.approx(r_out, abs=4 * eps + 1e-12 * abs(v_switch))
    assert f_out == pytest.approx(-side * capacity, rel=1e-12)


@SETTINGS
@given(defl, vel, stiff, damp)
def test_zero_capacity_gives_zero_force(d, v, k, c):
    force, rate, _ = stick_slip(d, v, k, c, 0.0)
    assert force == 0.0
    # a free (unloaded) tire relaxes its deflection: k d + c rate = 0
    assert k * d + c * rate == pytest.approx(0.0, abs=1e-9 * max(1.0, k * abs(d)))


@SETTINGS
@given(st.floats(min_value=-0.5, max_value=0.0), vel, defl, vel)
def test_lifted_tire_has_no_horizontal_force(d2, d2rate, d, v):
    fn = tire_normal_force(d2, d2rate, KZ, CZ)
    force, _, _ = stick_slip(d, v, K, C, 0.5 * fn)
    assert fn == 0.0 and force == 0.0


@SETTINGS
@given(defl, st.floats(min_value=1e3, max_value=1e5), st.floats(min_value=0.05, max_value=1.0))
def test_sideslip_flag_is_paper_ly_max_criterion(d, fn, mu):
    """At zero slip velocity the tire slides iff |L_y| > L_y,max = mu_y Fn / k_ty."""
    ly_max = mu * fn / K
    assume(abs(abs(d) - ly_max) > 1e-12)
    _, _, sliding = stick_slip(d, 0.0, K, C, mu * fn)
    assert sliding == (1.0 if abs(d) > ly_max else 0.0)


def test_stick_slip_numbers():
    # 5 mm deflection, 0.1 m/s slip, 20 kN cap: 5000 + 1000 N inside the cap
    assert stick_slip(0.005, 0.1, K, C, 20_000.0) == pytest.approx((-6000.0, 0.1, 0.0))
    # 30 mm at rest with 20 kN cap: slides; rate = (20000 - 30000) / 1e4 = -1 m/s
    assert stick_slip(0.03, 0.0, K, C, 20_000.0) == pytest.approx((-20_000.0, -1.0, 1.0))


# ----------------------------------------------------------------------------- wheel spin


@SETTINGS
@given(st.floats(min_value=-5e4, max_value=5e4), st.floats(min_value=0.0, max_value=1e5))
def test_spin_acceleration_from_longitudinal_force_at_standstill(fx, fn):
    """Omega = 0: no rolling resistance, J dOmega/dt = -R Fx (a forward deck force spins it backward)."""
    R, J = 0.28, 7.0
    acc = spin_acceleration(fx, fn, 0.0, R, 0.02, J)
    assert acc == pytest.approx(-R * fx / J, rel=1e-14, abs=1e-12)
    if fx > 1e-6:
        assert acc < 0
    elif fx < -1e-6:
        assert acc > 0


@SETTINGS
@given(st.floats(min_value=-200.0, max_value=200.0), st.floats(min_value=1.0, max_value=1e5))
def test_rolling_resistance_opposes_spin(omega, fn):
    R, J, mu_r = 0.28, 7.0, 0.02
    assume(abs(omega) > 1e-9)
    acc = spin_acceleration(0.0, fn, omega, R, mu_r, J)
    assert acc * omega < 0
    x = omega * R
    v0 = ROLLING_SIGN_SPEED  # regularised sign
    expected = -mu_r * fn * R / J * x / math.sqrt(x * x + v0**2)
    assert acc == pytest.approx(expected, rel=1e-12)
    assert abs(acc) <= mu_r * fn * R / J * (1 + 1e-15)


def test_forward_slip_spins_the_wheel_forward():
    """A tire dragged forward without spin: deck force backward (stick_slip), so dOmega/dt > 0."""
    fx, _, _ = stick_slip(0.0, 1.0, K, C, 20_000.0)
    assert fx < 0
    assert spin_acceleration(fx, 40_000.0, 0.0, 0.28, 0.02, 7.0) > 0
