"""Telescopic landing-gear strut (winch paper section 2.1.3, Eq. 8)."""

from __future__ import annotations

import math

from ._jit import _JIT, _STAGE, njit
from .body import add_load, add_wheel
from .contact import brush_contact, heading_angle, steered_heading, wheel_contact, wheel_loads
from .deck_surface import contact_friction
from .drive import DF_SHARE, DI_STATE
from .frames import matTvec, vadd, vcross, vdot, vscale, vsub
from .tire import tire_normal_force

# gears (strut + wheel + tire) ---------------------------------------------------------------
(
    GF_X,
    GF_Y,
    GF_Z,
    GF_AX,
    GF_AY,
    GF_AZ,
    GF_KS,
    GF_CS,
    GF_MW,
    GF_R,
    GF_KZ,
    GF_CZ,
    GF_KX,
    GF_CX,
    GF_KY,
    GF_CY,
    GF_MUX,
    GF_MUY,
    GF_MUR,
    GF_JW,
    GF_ELLIPSE,  # 1.0: friction ellipse (resultant capped), 0.0: independent caps per direction (Eq. 10)
    GF_MODEL,  # tire model: 0.0 the paper's (Eqs. 9-10), 1.0 the brush model (tire.brush_tire)
    GF_SIDESLIP_DEFORMATION,  # 1.0: the flag `sideslip` is the deformation test, 0.0: the force test
    GF_BRUSH_CX,  # brush model: longitudinal slip stiffness at the nominal load [N]
    GF_BRUSH_CY,  # cornering stiffness at the nominal load [N/rad]
    GF_BRUSH_SX,  # longitudinal relaxation length [m]
    GF_BRUSH_SY,  # lateral relaxation length [m]
    GF_BRUSH_FZ0,  # nominal load [N]
    GF_BRUSH_QC,  # load sensitivity of the slip stiffnesses [-]
    GF_BRUSH_QMU,  # load sensitivity of the friction [-]
) = range(30)
GF_N = 30
GI_BODY, GI_STATE, GI_STEER_STATE, GI_STEER_BAR, GI_DRIVE = 0, 1, 2, 3, 4  # -1: not steered / not driven
GEAR_BRAKED = -2  # GI_DRIVE of a wheel whose parking brake is set (it does not spin); one branch for both
GI_N = 5
GEAR_STATES = ["strut_compression", "strut_rate", "deflection_x", "deflection_y", "spin"]
GEAR_NSTATE = len(GEAR_STATES)
# outputs per gear
(GO_STRUT, GO_FX, GO_FY, GO_FN, GO_DX, GO_DY, GO_DZ, GO_SIDESLIP, GO_OFFGROUND, GO_SLIDING, GO_STEER) = range(11)
GO_SURFACE, GO_MUX, GO_MUY = 11, 12, 13  # the deck surface zone at the contact point (-1: none), the friction used
GO_SIDESLIP_FORCE, GO_SIDESLIP_DEFORMATION = 14, 15  # both sideslip tests; GO_SIDESLIP is the chosen one
GO_N = 16
# work (Work.gear_h, Work.gear_contact)
GW_N = 1  # per gear: the wheel's axial right-hand side h_j
GC_N = 8  # per gear, body axes: contact point from the body CG (3), deck force on the tire (3), Fn, wheel height


@njit(**_JIT)
def strut_force(compression, compression_rate, stiffness, damping):
    """Axial strut force F = k_spring d1 + c_spring dd1/dt [N], compression positive.

    Parameters
    ----------
    compression : float
        d1, strut shortening from its extended length [m].
    compression_rate : float
        d d1 / dt [m/s].
    stiffness : float
        k_spring [N/m] (Table 1: 8.8e5 nose, 3.7e5 mains).
    damping : float
        c_spring [N s/m] (Table 1: 1.5e4 nose, 4.9e4 mains).

    Returns
    -------
    float
        Force pushing the wheel away from the fuselage [N]. Linear both ways: the strut is a
        structural member that also holds the wheel's weight when the tire is off the ground.

    References
    ----------
    Winch paper, section 2.1.3, Eq. 8.
    """
    return stiffness * compression + damping * compression_rate


# --- stage functions of the right-hand side (physics/system.py) -------------------------------------


@njit(**_STAGE)
def wheel_geometry(p, rho, axis, d1d, radius):
    """Wheel height above the deck plane, compression and contact-relative velocity (body axes).

    ``p`` is the wheel's body pose block (body.POSE_N columns). Returns (height, compression, vrel):
    the wheel centre's height above the deck plane h [m], the tire compression R - h [m] and the
    wheel-centre velocity minus the deck's at the contact point ``p_c = p_w - n h`` [m/s].
    """
    n_b = (p[21], p[22], p[23])
    w = (p[15], p[16], p[17])
    rO_b = (p[25], p[26], p[27])  # CG from the ship's rotation centre
    height = p[24] + vdot(n_b, rho)
    vw = vadd((p[34], p[35], p[36]), vadd(vcross(w, rho), vscale(axis, d1d)))
    pc_rel = vsub(vadd(rO_b, rho), vscale(n_b, height))
    vdeck = vadd((p[28], p[29], p[30]), vcross((p[31], p[32], p[33]), pc_rel))
    return height, radius - height, vsub(vw, vdeck)


@njit(**_STAGE)
def drive_share(y, j, gear_i, drive_f, drive_i, drive_sum, fn, height, mux):
    """Drive torque T = F h [N m] on driven wheel j: its share of F_q, capped by its traction mu_x Fn
    (``mux``: the friction coefficient at its contact point).

    Accumulates the available traction and the applied force of the wheel's drive in ``drive_sum``.
    """
    drv = gear_i[j, GI_DRIVE]
    cap = mux * fn
    fq = y[drive_i[drv, DI_STATE]] * drive_f[drv, DF_SHARE]
    if fq > cap:
        fq = cap
    elif fq < -cap:
        fq = -cap
    drive_sum[drv, 0] += cap
    drive_sum[drv, 1] += fq
    return fq * height


@njit(**_STAGE)
def wheel_heading(y, gear_i, j, axis, p, tow_bar_dir, last_ss, cd, sd):
    """Heading e_b (body axes) of wheel j and its steering angle [rad]: the body's x axis, turned about
    the strut by its path's steering state, or along its tow bar (rod paper section 3.3).

    Gears steered by one state (a steered axle) share the trigonometry: (last_ss, cd, sd) carry the
    last steering state's cosine and sine from gear to gear and are returned updated.
    """
    steer = 0.0
    e_b = (1.0, 0.0, 0.0)
    ss = gear_i[j, GI_STEER_STATE]
    if ss >= 0:
        steer = y[ss]
        if ss != last_ss:
            cd, sd = math.cos(steer), math.sin(steer)
            last_ss = ss
        e_b = steered_heading(axis, cd, sd)
    bar = gear_i[j, GI_STEER_BAR]
    if bar >= 0:  # a gear steered by its tow bar rolls along the bar
        R = (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8])
        e_b = matTvec(R, (tow_bar_dir[bar, 0], tow_bar_dir[bar, 1], tow_bar_dir[bar, 2]))
    return e_b, steer, last_ss, cd, sd


@njit(**_STAGE)
def wheel_on_strut(b, g, p, rho, axis, d1, d1d, f_b, m_b, body_matrix, body_rhs):
    """Add a wheel's contact loads, its weight and its strut-guided mass to its body's 6x6 system.

    Returns the strut force [N] (Eq. 8) and the wheel's axial right-hand side h_j [N] (body.add_wheel).
    """
    fs = strut_force(d1, d1d, g[GF_KS], g[GF_CS])
    mw = g[GF_MW]
    w = (p[15], p[16], p[17])
    g_b = (p[18], p[19], p[20])  # gravity in body axes
    wheel_ext = vadd(f_b, vscale(g_b, mw))
    bias = vadd(vcross(w, vcross(w, rho)), vscale(vcross(w, axis), 2.0 * d1d))
    h = vdot(axis, wheel_ext) - fs - mw * vdot(axis, bias)
    m_b = vadd(m_b, vcross(rho, vscale(g_b, mw)))  # the wheel's weight acts at its centre
    add_load(body_rhs[b], wheel_ext, m_b)
    add_wheel(body_matrix[b], body_rhs[b], mw, rho, axis, h, bias)
    return fs, h


@njit(**_STAGE)
def tire_law(g, tire, fn, vrel, omega, n_b, height, spin, e_b, dlx, dly):
    """The tire's horizontal law by its model (GF_MODEL): the paper's (Eq. 10, contact.wheel_contact) or the
    brush model (contact.brush_contact), both on the tire's 9-tuple ``tire`` (its friction coefficients
    included); ``g`` is the gear's parameter row (the model switch and the brush parameters). Returns (fx, fy,
    dlx_rate, dly_rate, sliding, sideslip_force, sideslip_deformation, spin_acc, e_roll, e_lat); the paper
    tire's deformation test is -1.0, left to the record (the state derivative does not need it)."""
    if g[GF_MODEL] == 0.0:
        fx, fy, dlx_rate, dly_rate, sliding, sideslip, spin_acc, e_roll, e_lat = wheel_contact(
            fn, vrel, omega, n_b, height, spin, e_b, dlx, dly, tire
        )
        return fx, fy, dlx_rate, dly_rate, sliding, sideslip, -1.0, spin_acc, e_roll, e_lat
    brush = (g[GF_BRUSH_CX], g[GF_BRUSH_CY], g[GF_BRUSH_SX], g[GF_BRUSH_SY], g[GF_BRUSH_FZ0])
    brush = brush + (g[GF_BRUSH_QC], g[GF_BRUSH_QMU])
    return brush_contact(fn, vrel, omega, n_b, height, spin, e_b, dlx, dly, tire, brush)


@njit(**_STAGE)
def record_gear(o, g, forces, flags, steer, zone, mux, muy):
    """One gear's outputs (its row of the record): forces (strut, fx, fy, fn, the deflections, the tire
    compression), flags (sliding, sideslip by the force test, by the deformation test: -1.0 for the paper tire,
    whose test L_y > mu_y Fn / k_y on the deflection alone is made here), the steering angle, the deck surface
    zone and the friction used. ``sideslip`` is the test GF_SIDESLIP_DEFORMATION chooses."""
    fs, fx, fy, fn, dlx, dly, comp = forces
    sliding, sideslip, ss_def = flags
    o[GO_STRUT], o[GO_FX], o[GO_FY], o[GO_FN] = fs, fx, fy, fn
    o[GO_DX], o[GO_DY], o[GO_DZ] = dlx, dly, (comp if comp > 0.0 else 0.0)
    if ss_def < 0.0:
        ss_def = 1.0 if abs(g[GF_KY] * dly) > muy * fn else 0.0
    o[GO_SIDESLIP_FORCE], o[GO_SIDESLIP_DEFORMATION] = sideslip, ss_def
    o[GO_SIDESLIP] = ss_def if g[GF_SIDESLIP_DEFORMATION] > 0.0 else sideslip
    o[GO_OFFGROUND], o[GO_SLIDING] = (1.0 if fn <= 0.0 else 0.0), sliding
    o[GO_STEER], o[GO_SURFACE], o[GO_MUX], o[GO_MUY] = steer, zone, mux, muy


@njit(**_STAGE)
def gear_stage(
    y,
    dy,
    gear_f,
    gear_i,
    drive_f,
    drive_i,
    pose,
    deck,
    surfaces,
    tow_bar_dir,
    drive_sum,
    body_matrix,
    body_rhs,
    gear_h,
    gear_contact,
    gear_out,
    record,
):
    """Struts (Eq. 8), tires (Eqs. 9-10), drive torques and bar steering of every gear, in body axes.

    Adds each wheel's loads and its strut-guided mass to its body's 6x6 system; stores the wheel's
    axial right-hand side in ``gear_h``. A braked wheel (``GI_DRIVE == GEAR_BRAKED``) does not spin: its brake
    carries the torque ``h Fx + mu_r Fn h`` that would spin it, and the body the reaction, as for the
    drive torque (a parking brake that does not slip; the tire still slides beyond mu_x Fn).
    Keeps each tire's contact point and force (body axes) in ``gear_contact`` for the tip-over stage.
    A tire uses the friction of the deck surface zone at its contact point (physics/deck_surface.py).
    Returns the index of a tire compressed beyond its radius, or -1.
    """
    culprit = -1
    last_ss, cd, sd = -1, 1.0, 0.0
    for j in range(gear_f.shape[0]):
        b = gear_i[j, GI_BODY]
        p = pose[b]
        n_b = (p[21], p[22], p[23])
        s = gear_i[j, GI_STATE]
        d1, d1d, dlx, dly, spin = y[s], y[s + 1], y[s + 2], y[s + 3], y[s + 4]
        g = gear_f[j]
        axis = (g[GF_AX], g[GF_AY], g[GF_AZ])
        rho = (g[GF_X] + axis[0] * d1, g[GF_Y] + axis[1] * d1, g[GF_Z] + axis[2] * d1)
        height, comp, vrel = wheel_geometry(p, rho, axis, d1d, g[GF_R])
        fn = tire_normal_force(comp, -vdot(n_b, vrel), g[GF_KZ], g[GF_CZ])
        if comp > g[GF_R]:
            culprit = j
        e_b, steer, last_ss, cd, sd = wheel_heading(y, gear_i, j, axis, p, tow_bar_dir, last_ss, cd, sd)
        contact = (rho[0] - n_b[0] * height, rho[1] - n_b[1] * height, rho[2] - n_b[2] * height)
        mux, muy, zone = contact_friction(p, contact, deck, g[GF_MUX], g[GF_MUY], surfaces)
        tire = (g[GF_KX], g[GF_CX], mux, g[GF_KY], g[GF_CY], muy, g[GF_MUR], g[GF_JW], g[GF_ELLIPSE])
        fx, fy, dlx_rate, dly_rate, sliding, sideslip, ss_def, spin_acc, e_roll, e_lat = tire_law(
            g, tire, fn, vrel, (p[15], p[16], p[17]), n_b, height, spin, e_b, dlx, dly
        )
        # torque through the axle: a drive's F h, or a set brake's (one branch for a free wheel: a per-wheel
        # division by J or a second branch cost the rod rhs 2-5 %, benchmarks/ab_kernel.py)
        axle_torque = 0.0
        if gear_i[j, GI_DRIVE] != -1:
            if gear_i[j, GI_DRIVE] == GEAR_BRAKED:  # the brake holds the wheel: it takes the wheel's torque
                axle_torque = -spin_acc * g[GF_JW]
                spin_acc = 0.0
            else:
                axle_torque = drive_share(y, j, gear_i, drive_f, drive_i, drive_sum, fn, height, mux)
                spin_acc += axle_torque / g[GF_JW]  # J dOmega/dt = T - h Fx - rolling
        f_b, m_b = wheel_loads(rho, e_roll, e_lat, n_b, fx, fy, fn, height, axle_torque)
        fs, gear_h[j, 0] = wheel_on_strut(b, g, p, rho, axis, d1, d1d, f_b, m_b, body_matrix, body_rhs)
        c = gear_contact[j]
        c[0], c[1], c[2] = contact
        c[3], c[4], c[5], c[6], c[7] = f_b[0], f_b[1], f_b[2], fn, height
        dy[s] = d1d
        dy[s + 2] = dlx_rate
        dy[s + 3] = dly_rate
        dy[s + 4] = spin_acc
        if record:
            if gear_i[j, GI_STEER_BAR] >= 0:
                steer = heading_angle(n_b, e_roll)
            forces, flags = (fs, fx, fy, fn, dlx, dly, comp), (sliding, sideslip, ss_def)
            record_gear(gear_out[j], g, forces, flags, steer, zone, mux, muy)
    return culprit


@njit(**_STAGE)
def strut_stage(y, dy, gear_f, gear_i, body_rhs, gear_h):
    """Strut accelerations dd1_j = h_j / m_j - axis_j . a - s_j . alpha after the body solves."""
    for j in range(gear_f.shape[0]):
        b = gear_i[j, GI_BODY]
        s = gear_i[j, GI_STATE]
        d1 = y[s]
        axis = (gear_f[j, GF_AX], gear_f[j, GF_AY], gear_f[j, GF_AZ])
        rho = (gear_f[j, GF_X] + axis[0] * d1, gear_f[j, GF_Y] + axis[1] * d1, gear_f[j, GF_Z] + axis[2] * d1)
        sj = vcross(rho, axis)
        acc_b = (body_rhs[b, 0], body_rhs[b, 1], body_rhs[b, 2])
        alpha = (body_rhs[b, 3], body_rhs[b, 4], body_rhs[b, 5])
        dy[s + 1] = gear_h[j, 0] / gear_f[j, GF_MW] - vdot(axis, acc_b) - vdot(sj, alpha)
