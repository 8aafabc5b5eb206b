"""Explicit-RK4 stability limit of the wheel-spin mode, and the preset's time step.

A parked wheel's spin Omega is held by the tire's longitudinal damper c_x and by the rolling
resistance of physics/tire.spin_acceleration, whose sign is regularised as x / sqrt(x^2 + v0^2),
x = Omega R, v0 = 0.01 m/s. Linearised at Omega = 0:

    J dOmega/dt = -R^2 (c_x + mu_r Fn / v0) Omega     ->  lambda = R^2 (c_x + mu_r Fn / v0) / J

Classical RK4 is stable on the negative real axis for |lambda| dt <= 2.785. With Table 2 tires
(R = 0.28 m, c_x = 1e4 N s/m, J = 7 kg m^2, mu_r = 0.02) and a main tire's static load Fn = 45.9 kN,
lambda = 1140 1/s: dt <= 2.44 ms. Above it the parked aircraft does not stay parked: the discrete
map settles on a spurious fixed point in which the aircraft creeps at constant speed while the tires
push it with a net longitudinal force (Newton's second law violated; measured at 4 ms: 2.3 mm/s
with sum F_x = 118 N on a 13.45 t aircraft that does not decelerate).
"""

from __future__ import annotations

import numpy as np
import pytest

import decktow

G = 9.80665
V0 = 0.01  # [m/s] regularisation speed hard-coded in physics/tire.spin_acceleration


def rk4_real_axis_limit():
    """|z| where the RK4 amplification 1 + z + z^2/2 + z^3/6 + z^4/24 leaves the unit disc (z < 0)."""
    roots = np.roots([1 / 24, 1 / 6, 1 / 2, 1.0])  # (R(z) - 1) / z = 0
    real = [r.real for r in roots if abs(r.imag) < 1e-12]
    return -min(real)


def spin_mode_rate(sc):
    """Largest |lambda| [1/s] of the aircraft's wheel-spin modes when parked (statics of Table 1)."""
    ac = sc.aircraft
    xs = np.array([g.position[0] for g in ac.gears])
    ys = np.array([g.position[1] for g in ac.gears])
    S = np.linalg.solve(np.vstack([np.ones(3), ys, xs]), [ac.mass * G, 0.0, 0.0])
    rates = []
    for g, s in zip(ac.gears, S, strict=True):
        t = g.tire
        fn = s + g.wheel_mass * G
        rates.append(t.radius**2 * (t.longitudinal_damping + t.rolling_resistance * fn / V0) / t.spin_inertia)
    return max(rates)


def dt_limit(sc):
    return rk4_real_axis_limit() / spin_mode_rate(sc)


def test_rk4_stability_constant():
    assert rk4_real_axis_limit() == pytest.approx(2.7853, abs=1e-4)


def _parked(calm, simulate_dataset, dt):
    sc = calm(initial_state="static", duration=10.0, time_step=dt, output_step=20 * dt)
    _, ds, status = simulate_dataset(sc)
    assert status == 0
    last = ds.isel(time=-1)
    vx = float(last.cg_velocity.sel(axis="x"))
    fx = float(last.tire_force.sel(direction="longitudinal").sum("tire"))
    return sc, vx, fx


def _preset():
    return decktow.load_scenario("three-winch")


def test_spin_mode_limit_is_2_44_ms():
    assert dt_limit(_preset()) == pytest.approx(2.443e-3, rel=2e-3)


@pytest.mark.parametrize("fraction", [0.5, 0.95])
def test_parked_aircraft_stays_at_rest_below_the_limit(calm, simulate_dataset, fraction):
    dt = fraction * dt_limit(_preset())
    _, vx, fx = _parked(calm, simulate_dataset, dt)
    print(f"dt = {dt * 1e3:.3f} ms: vx = {vx:.3e} m/s, sum Fx = {fx:.3e} N")
    assert abs(vx) < 1e-9
    assert abs(fx) < 1e-3


def test_parked_aircraft_creeps_above_the_limit(calm, simulate_dataset):
    """The closed-form limit is the kernel's: 10 % above it the parked aircraft drifts off."""
    dt = 1.1 * dt_limit(_preset())
    _, vx, fx = _parked(calm, simulate_dataset, dt)
    print(f"dt = {dt * 1e3:.3f} ms: vx = {vx:.3e} m/s, sum Fx = {fx:.3e} N")
    assert abs(vx) > 1e-5
    assert abs(fx) > 1.0


@pytest.mark.xfail(
    strict=True,
    reason=(
        "src/decktow/scenario/presets/three-winch.toml: time_step = '4 ms' exceeds the RK4 stability "
        "limit 2.44 ms of the wheel-spin mode (rolling resistance regularised with v0 = 0.01 m/s in "
        "physics/tire.py spin_acceleration); the scenario schema (Le 50 ms) does not check it"
    ),
)
def test_preset_time_step_within_the_spin_mode_limit():
    sc = _preset()
    print(f"preset time_step {sc.time_step * 1e3:.3f} ms, limit {dt_limit(sc) * 1e3:.3f} ms")
    assert sc.time_step <= dt_limit(sc)


@pytest.mark.xfail(
    strict=True,
    reason=(
        "at the preset's 4 ms step a parked aircraft on a calm deck creeps at ~2.3 mm/s with an "
        "unbalanced ~118 N longitudinal tire force (spurious RK4 fixed point, wheel-spin mode unstable)"
    ),
)
def test_parked_aircraft_stays_at_rest_at_the_preset_step(calm, simulate_dataset):
    _, vx, fx = _parked(calm, simulate_dataset, _preset().time_step)
    print(f"preset step: vx = {vx:.3e} m/s, sum Fx = {fx:.3e} N")
    assert abs(vx) < 1e-6
    assert abs(fx) < 1.0
