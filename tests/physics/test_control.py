"""decktow.physics.control.pid: u = kp e + ki int e + kd de/dt (winch paper Eq. 23), filtered
derivative and anti-windup clamping."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from decktow.physics.control import pid

SETTINGS = settings(deadline=None, max_examples=300)

err = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)
state = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)
gain = st.floats(min_value=0.0, max_value=1e5, allow_nan=False)
tf = st.floats(min_value=1e-3, max_value=1.0, allow_nan=False)


@SETTINGS
@given(err, state, state, gain, gain, gain, tf)
def test_pid_unsaturated_output_and_rates(e, integral, filtered, kp, ki, kd, Tf):
    limit = 1e300  # never saturates
    u, di, df = pid(e, integral, filtered, kp, ki, kd, Tf, limit)
    deriv = (e - filtered) / Tf
    assert u == pytest.approx(kp * e + ki * integral + kd * deriv, rel=1e-12, abs=1e-9)
    assert di == e
    assert df == pytest.approx(deriv, rel=1e-14)


@SETTINGS
@given(err, state, state, gain, gain, gain, tf, st.floats(min_value=1.0, max_value=1e5))
def test_pid_output_clamped_with_anti_windup(e, integral, filtered, kp, ki, kd, Tf, limit):
    raw = kp * e + ki * integral + kd * (e - filtered) / Tf
    u, di, _ = pid(e, integral, filtered, kp, ki, kd, Tf, limit)
    assert abs(u) <= limit
    if raw > limit:
        assert u == limit
        assert di == (0.0 if e > 0 else e)  # integration stops only while it would wind up further
    elif raw < -limit:
        assert u == -limit
        assert di == (0.0 if e < 0 else e)
    else:
        assert u == pytest.approx(raw, rel=1e-12, abs=1e-9)
        assert di == e


def test_pid_numbers():
    # kp = 2e4 N s/m, ki = 1e4 N/m (preset front winch), e = 0.5 m/s, integral 1.2 m, no kd
    u, di, df = pid(0.5, 1.2, 0.5, 2e4, 1e4, 0.0, 0.05, 6e4)
    assert (u, di, df) == pytest.approx((22_000.0, 0.5, 0.0))
    # saturated at 60 kN: output clamped, integral frozen
    u, di, _ = pid(3.0, 1.2, 3.0, 2e4, 1e4, 0.0, 0.05, 6e4)
    assert (u, di) == (6e4, 0.0)


def test_filtered_derivative_of_a_ramp():
    """e = r t: the filter state obeys df/dt = (e - f)/Tf, so de/dt_filtered = r (1 - exp(-t/Tf))."""
    r, Tf, kd = 2.0, 0.05, 1.0

    def rhs(t, y):
        _, _, df = pid(r * t, 0.0, y[0], 0.0, 0.0, kd, Tf, 1e300)
        return [df]

    ts = np.linspace(0.0, 0.3, 31)
    sol = solve_ivp(rhs, (0.0, 0.3), [0.0], t_eval=ts, rtol=1e-10, atol=1e-12)
    for t, f in zip(ts, sol.y[0], strict=True):
        u, _, _ = pid(r * t, 0.0, f, 0.0, 0.0, kd, Tf, 1e300)
        assert u == pytest.approx(kd * r * (1 - math.exp(-t / Tf)), abs=1e-7)


def test_pi_speed_loop_reaches_set_point_and_anti_windup_limits_overshoot():
    """Mass m driven by a PI force toward speed v_s: closed loop m v' = u(v_s - v). With ki the
    steady-state error is zero; a saturated start with anti-windup overshoots less than without.
    Fixed-step RK4 in plain Python (a clamp makes the right-hand side non-smooth)."""
    m, vs, kp, ki, limit = 13_000.0, 5 / 3.6, 2e4, 1e4, 3e3
    h, n = 0.01, 20_000  # 200 s

    def rhs(y, windup):
        v, integral = y
        e = vs - v
        u, di, _ = pid(e, integral, e, kp, ki, 0.0, 0.05, limit)
        if windup:  # reference: same clamp, integrator never stopped
            di = e
        return np.array([u / m, di])

    histories = {}
    for windup in (False, True):
        y = np.zeros(2)
        v = np.empty(n + 1)
        v[0] = 0.0
        for i in range(n):
            k1 = rhs(y, windup)
            k2 = rhs(y + 0.5 * h * k1, windup)
            k3 = rhs(y + 0.5 * h * k2, windup)
            k4 = rhs(y + h * k3, windup)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            v[i + 1] = y[0]
        histories[windup] = v
    assert histories[False][-1] == pytest.approx(vs, rel=1e-4)
    overshoot_aw = histories[False].max() - vs  # measured 0.024 m/s
    overshoot_windup = histories[True].max() - vs  # measured 0.98 m/s
    assert overshoot_windup > 5 * max(overshoot_aw, 1e-6)
    assert overshoot_aw < 0.1
