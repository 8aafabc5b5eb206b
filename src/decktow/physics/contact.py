"""Wheel-deck contact: slip velocities, tire forces with stick-slip, wheel spin, and the reactions.

Everything here is in the wheel's body axes. The contact point sits below the wheel centre along
the deck normal by the wheel's height above the deck plane h (the loaded radius, ``h = R - d2``);
the contact force acts there, so h is the lever arm of the tire force about the axle, in the
rolling kinematics (slip ``v - h Omega``) and in the torques alike. With this choice the tire's
moments on wheel and body add up and angular momentum is conserved exactly
(tests/validation/test_momentum_balance.py).

References
----------
Winch paper, section 2.1.3, Eqs. 9-10 (tire vertical and horizontal forces, Ly_max = mu_y Fn / k_y);
rod paper, section 3.3 (wheel steered by the tow bar) and 3.4 (rear-wheel drive).
"""

from __future__ import annotations

import math

from ._jit import _STAGE, njit
from .frames import vadd, vcross, vdot, vnorm, vscale, vsub
from .tire import brush_tire, friction_ellipse, spin_acceleration, stick_slip


@njit(**_STAGE)
def rolling_axes(heading, normal):
    """Unit rolling direction e_roll and lateral direction e_lat = n x e_roll in the deck plane.

    Parameters
    ----------
    heading : 3-tuple
        Wheel heading e_b (body axes) [-]: the body's x axis turned by the steering angle.
    normal : 3-tuple
        Unit deck normal n_b (body axes) [-].
    """
    e_roll = vsub(heading, vscale(normal, vdot(heading, normal)))
    e_roll = vscale(e_roll, 1.0 / vnorm(e_roll))
    return e_roll, vcross(normal, e_roll)


@njit(**_STAGE)
def slip_velocities(vrel, omega, normal, height, spin, e_roll, e_lat):
    """Longitudinal and lateral slip of the contact material point [m/s].

    Parameters
    ----------
    vrel : 3-tuple
        Wheel-centre velocity minus the deck's velocity at the contact point (body axes) [m/s].
    omega : 3-tuple
        Body angular velocity (body axes) [rad/s].
    normal : 3-tuple
        Unit deck normal (body axes) [-].
    height : float
        h, wheel centre above the deck plane (loaded radius) [m].
    spin : float
        Omega, wheel spin rate about its axle, rolling forward positive [rad/s].

    Returns
    -------
    slip_x, slip_y : float
        ``e_roll . v_s - h Omega`` and ``e_lat . v_s`` with ``v_s = v_rel - (omega x n) h``, the
        velocity of the contact material point without the spin [m/s].
    """
    vs = vsub(vrel, vscale(vcross(omega, normal), height))
    return vdot(e_roll, vs) - height * spin, vdot(e_lat, vs)


@njit(**_STAGE)
def wheel_contact(fn, vrel, omega, normal, height, spin, heading, dlx, dly, tire):
    """Tire horizontal forces (stick-slip, Eq. 10) and the wheel's spin acceleration without drive.

    Parameters
    ----------
    fn : float
        Tire normal force Fn [N] (Eq. 9).
    vrel, omega, normal, height, spin :
        As in :func:`slip_velocities`.
    heading : 3-tuple
        Wheel heading (body axes) [-].
    dlx, dly : float
        Tire longitudinal and lateral deflection states [m].
    tire : 9-tuple
        (k_x, c_x, mu_x, k_y, c_y, mu_y, mu_r, J, ellipse): tire stiffness [N/m] and damping [N s/m],
        friction coefficients [-] longitudinal and lateral, rolling resistance [-], the wheel's spin
        inertia [kg m^2], and 1.0 for the friction ellipse (resultant capped), 0.0 for the paper's
        independent caps.

    Returns
    -------
    tuple
        (fx, fy, dlx_rate, dly_rate, sliding, sideslip, spin_acc, e_roll, e_lat): forces along the
        rolling and lateral directions [N], deflection rates [m/s], the flags (1.0 when set): ``sliding``
        the tire slides in any direction (at the friction ellipse, or either cap of Eq. 10), ``sideslip``
        the lateral demand alone exceeds mu_y Fn (the winch paper's L_y > L_y,max, with either friction
        limit), spin acceleration [rad/s^2] and the two unit directions (body axes).
    """
    kx, cx, mux, ky, cy, muy, mur, jw, ellipse = tire
    e_roll, e_lat = rolling_axes(heading, normal)
    slip_x, slip_y = slip_velocities(vrel, omega, normal, height, spin, e_roll, e_lat)
    if ellipse > 0.0:  # the resultant limited by the friction ellipse (the default)
        fx, fy, dlx_rate, dly_rate, sliding, sideslip = friction_ellipse(
            dlx, dly, slip_x, slip_y, kx, cx, ky, cy, mux * fn, muy * fn
        )
    else:  # the winch paper's Eq. 10: each direction capped on its own
        fx, dlx_rate, slide_x = stick_slip(dlx, slip_x, kx, cx, mux * fn)
        fy, dly_rate, sideslip = stick_slip(dly, slip_y, ky, cy, muy * fn)
        sliding = slide_x if slide_x > sideslip else sideslip
    spin_acc = spin_acceleration(fx, fn, spin, height, mur, jw)
    return fx, fy, dlx_rate, dly_rate, sliding, sideslip, spin_acc, e_roll, e_lat


@njit(**_STAGE)
def brush_contact(fn, vrel, omega, normal, height, spin, heading, dlx, dly, tire, brush):
    """Tire horizontal forces of the brush model (physics/tire.brush_tire) and the spin acceleration.

    As :func:`wheel_contact`, with ``brush`` the model's 7-tuple (tire.brush_tire); of ``tire`` the brush
    model reads the dampings, the friction coefficients, mu_r and J (not k_x, k_y nor the ellipse switch: its
    resultant is on the friction ellipse by construction). The rolling speed is the contact point's velocity
    along the rolling direction, ``slip_x + h Omega``. Returns (fx, fy, dlx_rate, dly_rate, sliding,
    sideslip_force, sideslip_deformation, spin_acc, e_roll, e_lat).
    """
    kx, cx, mux, ky, cy, muy, mur, jw, ellipse = tire
    e_roll, e_lat = rolling_axes(heading, normal)
    slip_x, slip_y = slip_velocities(vrel, omega, normal, height, spin, e_roll, e_lat)
    fx, fy, dlx_rate, dly_rate, sliding, ss_force, ss_def = brush_tire(
        dlx, dly, slip_x, slip_y, slip_x + height * spin, fn, mux, muy, brush, cx, cy
    )
    spin_acc = spin_acceleration(fx, fn, spin, height, mur, jw)
    return fx, fy, dlx_rate, dly_rate, sliding, ss_force, ss_def, spin_acc, e_roll, e_lat


@njit(**_STAGE)
def wheel_loads(rho, e_roll, e_lat, normal, fx, fy, fn, height, drive_torque):
    """Force and moment about the body's CG of the deck's contact force on one wheel (body axes).

    Parameters
    ----------
    rho : 3-tuple
        Wheel centre from the body's CG (body axes) [m].
    e_roll, e_lat, normal : 3-tuple
        Rolling, lateral and normal unit directions (body axes) [-].
    fx, fy, fn : float
        Contact force components [N].
    height : float
        h, contact point below the wheel centre [m].
    drive_torque : float
        T, torque of the body on the wheel about e_lat through the axle [N m]: the drive's F h, or a set
        brake's; its reaction -T e_lat acts on the body.

    Returns
    -------
    f_b, m_b : 3-tuple
        Force [N] and moment [N m]. The force acts at the wheel centre rho; the lateral force at the
        contact point adds ``h fy e_roll``; the longitudinal force's moment about the axle goes to the
        wheel's spin (not to the body), and the drive's reaction ``-T e_lat`` to the body.
    """
    f_b = vadd(vadd(vscale(e_roll, fx), vscale(e_lat, fy)), vscale(normal, fn))
    m_b = vadd(vcross(rho, f_b), vsub(vscale(e_roll, height * fy), vscale(e_lat, drive_torque)))
    return f_b, m_b


@njit(**_STAGE)
def steered_heading(axis, cd, sd):
    """Body x axis turned about the strut axis by the angle whose cosine and sine are cd, sd (Rodrigues)."""
    ax_x = vcross(axis, (1.0, 0.0, 0.0))
    return (
        cd + axis[0] * axis[0] * (1.0 - cd) + sd * ax_x[0],
        axis[1] * axis[0] * (1.0 - cd) + sd * ax_x[1],
        axis[2] * axis[0] * (1.0 - cd) + sd * ax_x[2],
    )


@njit(**_STAGE)
def heading_angle(normal, e_roll):
    """Angle of the rolling direction from the body's x axis in the deck plane, left positive [rad]."""
    x_d = vsub((1.0, 0.0, 0.0), vscale(normal, normal[0]))
    return math.atan2(vdot(normal, vcross(x_d, e_roll)), vdot(x_d, e_roll))
