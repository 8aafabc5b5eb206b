"""The wheel-deck contact on its own: slip velocities, lever arm, reactions on body and wheel."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from decktow.physics.contact import (
    heading_angle,
    rolling_axes,
    slip_velocities,
    steered_heading,
    wheel_contact,
    wheel_loads,
)

TIRE = dict(kx=1e6, cx=1e4, mux=0.5, ky=1e6, cy=1e4, muy=0.5, mur=0.02, jw=1.5)
N_UP = (0.0, 0.0, 1.0)
ZERO = (0.0, 0.0, 0.0)


def _contact(
    fn, vrel, omega=ZERO, normal=N_UP, height=0.3, spin=0.0, heading=(1.0, 0.0, 0.0), dlx=0.0, dly=0.0, ellipse=0.0
):
    t = TIRE
    tire = (t["kx"], t["cx"], t["mux"], t["ky"], t["cy"], t["muy"], t["mur"], t["jw"], ellipse)
    return wheel_contact(fn, vrel, omega, normal, height, spin, heading, dlx, dly, tire)


def test_rolling_axes_are_an_orthonormal_frame_in_the_deck_plane():
    n = np.array([0.1, -0.2, 1.0]) / np.linalg.norm([0.1, -0.2, 1.0])
    e_roll, e_lat = (np.array(v) for v in rolling_axes((1.0, 0.3, 0.2), tuple(n)))
    assert np.dot(e_roll, n) == pytest.approx(0.0, abs=1e-15)
    assert np.dot(e_lat, n) == pytest.approx(0.0, abs=1e-15)
    assert np.linalg.norm(e_roll) == pytest.approx(1.0, rel=1e-15)
    assert np.cross(n, e_roll) == pytest.approx(e_lat, abs=1e-15)  # right-handed: lateral is left


def test_pure_rolling_has_no_longitudinal_slip():
    # wheel centre moving forward at 2 m/s, spinning at v / h: the contact point is at rest on the deck
    h = 0.3
    sx, sy = slip_velocities((2.0, 0.0, 0.0), ZERO, N_UP, h, 2.0 / h, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert sx == pytest.approx(0.0, abs=1e-15) and sy == 0.0


def test_the_lever_arm_is_the_loaded_height_not_the_radius():
    # the same spin at two wheel heights: slip differs by (h1 - h2) Omega, so h is the rolling radius
    spin = 5.0
    s1, _ = slip_velocities((1.0, 0.0, 0.0), ZERO, N_UP, 0.30, spin, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    s2, _ = slip_velocities((1.0, 0.0, 0.0), ZERO, N_UP, 0.28, spin, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert s2 - s1 == pytest.approx((0.30 - 0.28) * spin, rel=1e-12)


def test_body_rotation_moves_the_contact_point():
    # body rolling about x at w: the contact point h below the wheel centre moves at -(w x n) h = +w h along y
    w, h = 0.5, 0.3
    _, sy = slip_velocities(ZERO, (w, 0.0, 0.0), N_UP, h, 0.0, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert sy == pytest.approx(w * h, rel=1e-15)


def test_sticking_tire_opposes_its_deflection_and_sliding_tire_is_capped():
    fx, fy, dlx_rate, dly_rate, sx, sy, _, _, _ = _contact(1e4, ZERO, dlx=1e-3, dly=-2e-3)
    assert (fx, fy) == pytest.approx((-1e3, 2e3), rel=1e-12)  # -k delta, within mu Fn = 5 kN
    assert (sx, sy) == (0.0, 0.0) and (dlx_rate, dly_rate) == (0.0, 0.0)
    fx, fy, _, _, sx, sy, _, _, _ = _contact(1e4, (0.0, 3.0, 0.0))  # sliding sideways at 3 m/s
    assert fy == pytest.approx(-0.5 * 1e4, rel=1e-15) and sy == 1.0
    assert fx == 0.0 and sx == 1.0  # sx: sliding in any direction (here sideways), sy: sideslip


def test_off_the_ground_carries_nothing():
    fx, fy, _, _, sx, sy, _, _, _ = _contact(0.0, (1.0, 1.0, 0.0), dlx=1e-3, dly=1e-3)
    assert fx == 0.0 and fy == 0.0 and sx == 1.0 and sy == 1.0


def test_spin_acceleration_from_the_longitudinal_force():
    # J dOmega/dt = -h Fx - rolling; at standstill (Omega = 0) the rolling term is 0
    h = 0.3
    fx, _, _, _, _, _, spin_acc, _, _ = _contact(1e4, ZERO, height=h, dlx=1e-3)
    assert spin_acc == pytest.approx(-h * fx / TIRE["jw"], rel=1e-12)


vec = st.tuples(*(st.floats(-2.0, 2.0) for _ in range(3)))


@settings(max_examples=200, deadline=None)
@given(
    rho=vec,
    heading=st.floats(-1.0, 1.0),
    tilt=st.floats(-0.3, 0.3),
    fx=st.floats(-5e3, 5e3),
    fy=st.floats(-5e3, 5e3),
    fn=st.floats(0.0, 5e4),
    torque=st.floats(-2e3, 2e3),
    h=st.floats(0.1, 0.5),
)
def test_body_and_wheel_reactions_add_up_to_the_contact_force_at_the_contact_point(
    rho, heading, tilt, fx, fy, fn, torque, h
):
    """Moment about the CG: body part (wheel_loads) + wheel spin part (-h Fx + T about e_lat) equals
    the contact force acting at the contact point rho - h n, independently computed; the drive's
    torque T and its reaction -T cancel."""
    n = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    e_roll, e_lat = rolling_axes((math.cos(heading), math.sin(heading), 0.0), tuple(n))
    f_b, m_b = wheel_loads(rho, e_roll, e_lat, tuple(n), fx, fy, fn, h, torque)
    e_roll, e_lat = np.array(e_roll), np.array(e_lat)
    force = fx * e_roll + fy * e_lat + fn * n
    assert np.array(f_b) == pytest.approx(force, rel=1e-12, abs=1e-9)
    wheel_torque = (-h * fx + torque) * e_lat  # what the spin equation receives (J dOmega/dt about e_lat)
    contact = np.array(rho) - h * n
    expected = np.cross(contact, force)
    assert np.array(m_b) + wheel_torque == pytest.approx(expected, rel=1e-9, abs=1e-6)


def test_steered_heading_turns_x_about_a_vertical_strut():
    e = steered_heading((0.0, 0.0, 1.0), math.cos(0.3), math.sin(0.3))
    assert e == pytest.approx((math.cos(0.3), math.sin(0.3), 0.0), rel=1e-15)
    assert heading_angle(N_UP, e) == pytest.approx(0.3, rel=1e-14)


def test_the_friction_ellipse_caps_the_resultant_where_independent_caps_do_not():
    # sliding both ways at once: independent caps give mu Fn in each direction (resultant sqrt(2) mu Fn),
    # the ellipse gives mu Fn in all, along the trial direction
    fn = 1e4
    fx, fy, _, _, sx, sy, _, _, _ = _contact(fn, (1.0, 1.0, 0.0))
    assert math.hypot(fx, fy) == pytest.approx(math.sqrt(2.0) * 0.5 * fn, rel=1e-12) and sx == sy == 1.0
    fx, fy, _, _, sx, sy, _, _, _ = _contact(fn, (1.0, 1.0, 0.0), ellipse=1.0)
    assert math.hypot(fx, fy) == pytest.approx(0.5 * fn, rel=1e-12) and sx == sy == 1.0
    assert fx == pytest.approx(fy, rel=1e-12) and fx < 0.0


def test_inside_the_ellipse_the_tire_sticks_as_with_independent_caps():
    for dlx, dly in ((1e-3, -2e-3), (3e-3, 3e-3), (0.0, 4.9e-3)):  # trial resultant 2.2, 4.2, 4.9 kN < 5 kN
        a = _contact(1e4, ZERO, dlx=dlx, dly=dly)
        b = _contact(1e4, ZERO, dlx=dlx, dly=dly, ellipse=1.0)
        assert a[:6] == b[:6] and b[4] == b[5] == 0.0


def test_an_elliptic_tire_at_its_limit_carries_the_point_of_the_ellipse():
    # mu_x = 0.5, mu_y = 0.5 here: with mu_y = 0.25 the ellipse has half the lateral axis
    from decktow.physics.tire import friction_ellipse

    cap_x, cap_y = 5e3, 2.5e3
    fx, fy, rx, ry, slide, _ = friction_ellipse(4e-3, 4e-3, 0.0, 0.0, 1e6, 1e4, 1e6, 1e4, cap_x, cap_y)
    assert (fx / cap_x) ** 2 + (fy / cap_y) ** 2 == pytest.approx(1.0, rel=1e-12) and slide == 1.0
    assert fx / fy == pytest.approx(1.0, rel=1e-12)  # along the trial force (4 kN, 4 kN)
    # each spring-damper carries its share: k d + c dd/dt = -F
    assert 1e6 * 4e-3 + 1e4 * rx == pytest.approx(-fx, rel=1e-12)
    assert 1e6 * 4e-3 + 1e4 * ry == pytest.approx(-fy, rel=1e-12)


def test_no_friction_one_way_leaves_the_other_way_its_friction():
    """mu_x = 0 (the schema allows it) must not remove the lateral force: each way is its own slider."""
    from decktow.physics.tire import friction_ellipse, stick_slip

    fx, fy, rx, ry, slide, _ = friction_ellipse(0.0, 1e-3, 0.0, 0.0, 1e6, 1e4, 1e6, 1e4, 0.0, 5000.0)
    assert fy == pytest.approx(stick_slip(1e-3, 0.0, 1e6, 1e4, 5000.0)[0]) == pytest.approx(-1000.0)
    assert fx == 0.0 and ry == 0.0 and slide == 0.0


@pytest.mark.parametrize("ellipse", [0.0, 1.0])
def test_a_lengthwise_skid_slides_without_sideslip(ellipse):
    """A wheel skidding along its rolling direction (a braked or driven wheel at mu_x Fn) slides, but
    sideslip (the lateral demand alone above mu_y Fn, the paper's L_y > L_y,max) is not set."""
    fn = 1e4
    _, _, _, _, sliding, sideslip, _, _, _ = _contact(fn, (1.0, 0.0, 0.0), dly=1e-3, ellipse=ellipse)
    assert (sliding, sideslip) == (1.0, 0.0)
    # lateral slip only: both flags (sideslip implies sliding)
    _, _, _, _, sliding, sideslip, _, _, _ = _contact(fn, (0.0, 1.0, 0.0), ellipse=ellipse)
    assert (sliding, sideslip) == (1.0, 1.0)


def test_ellipse_flags_at_a_few_points():
    """friction_ellipse: sliding when (T_x/C_x)^2 + (T_y/C_y)^2 > 1, sideslip when |T_y| > C_y (hand values)."""
    from decktow.physics.tire import friction_ellipse

    k, c, cap = 1e6, 1e4, 5e3  # T = k d with zero slip velocity
    cases = {  # (d_x, d_y) [m] -> (sliding, sideslip)
        (3e-3, 3e-3): (0.0, 0.0),  # r2 = 0.72: sticks
        (4e-3, 4e-3): (1.0, 0.0),  # r2 = 1.28: slides diagonally, |T_y| = 4 kN < 5 kN
        (6e-3, 0.0): (1.0, 0.0),  # lengthwise skid
        (1e-3, 5.5e-3): (1.0, 1.0),  # |T_y| = 5.5 kN > 5 kN
        (0.0, -5.01e-3): (1.0, 1.0),
    }
    for (dx, dy), flags in cases.items():
        out = friction_ellipse(dx, dy, 0.0, 0.0, k, c, k, c, cap, cap)
        assert out[4:] == flags, (dx, dy, out)
