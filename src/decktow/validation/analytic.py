"""Analytic validation set: decktow's own outputs beside closed-form results.

Every ``decktow`` value in the rows is measured from a decktow run (the numba kernel, through
:func:`decktow.model.compile.compile_model` and :func:`decktow.simulate.run_kernel`, or the kernel's
``rk4`` on a hand-built one-body model); every ``closed_form`` value comes from one of the documented
closed-form functions below, evaluated with the run's own scenario parameters. Nothing is fitted.

Groups (the headings of :func:`analytic_markdown`):

1. Static gear loads: the winch paper's aircraft and the rod paper's tractor settled on a calm,
   level deck against two-axle statics (lever rule, wheel masses below the struts).
2. Strut-tire natural frequencies: wheel hop and the body modes of a kicked, lightly damped run
   (spectrum peaks) against the closed-form wheel-hop frequency and a 9-DOF linearisation.
3. Free rigid body: a torque-free tumbling body (energy and angular momentum conserved, rates
   against Euler's equations), an axisymmetric body (closed-form precession) and free fall.
4. Capstan ratio: the tight-to-loose tension ratio of a slipping capstan against Euler-Eytelwein.

Usage::

    from decktow.validation.analytic import analytic_rows, analytic_markdown
    rows = analytic_rows()            # about 10 s on the 2-core development machine
    text = analytic_markdown(rows)    # a markdown section for docs/validation.md

Row keys: ``group``, ``quantity``, ``element``, ``decktow``, ``closed_form``, ``unit``,
``relative_difference``, ``tolerance``, ``pass``, ``note``. A row passes when
``relative_difference <= tolerance`` (both finite). ``relative_difference`` is
``|decktow - closed_form| / |closed_form|`` unless the row's note names another normalisation
(rows whose closed form is zero, e.g. a conserved quantity's drift, are normalised by the scale
the note gives). Tolerances are those of the existing validation tests (tests/validation/ and
tests/physics/), converted to the row's normalisation where a test uses an absolute one.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import scipy.linalg as sl

__all__ = [
    "GRAVITY",
    "GROUPS",
    "analytic_rows",
    "analytic_markdown",
    "lever_rule_gear_loads",
    "wheel_hop_frequency",
    "gear_parameters",
    "linear_9dof_matrices",
    "linear_9dof_modes",
    "rotational_energy",
    "inertial_angular_momentum",
    "axisymmetric_body_rates",
    "free_fall",
    "euler_eytelwein_ratio",
    "spectrum_peak",
]

GRAVITY = 9.80665  # the kernel's gravity (model/compile.py) [m/s^2]

GROUP_STATIC = "Static gear loads"
GROUP_MODES = "Strut-tire natural frequencies"
GROUP_FREE = "Free rigid body"
GROUP_CAPSTAN = "Capstan ratio"
GROUPS = (GROUP_STATIC, GROUP_MODES, GROUP_FREE, GROUP_CAPSTAN)

_CALM = [
    "ship.roll.amplitude=0",
    "ship.pitch.amplitude=0",
    "ship.heave.amplitude=0",
    "ship.speed=0",
    "wind.speed=0",
]


# ============================================================================ closed forms


def lever_rule_gear_loads(body_mass, wheel_mass, x_front, x_rear, n_front, n_rear, gravity=GRAVITY):
    """Static strut and tire loads of a body on two axles on a level deck (lever rule).

    The body (mass m, CG at x = 0) stands on a front axle at x_f with n_f gears and a rear axle at
    x_r < 0 with n_r gears, each axle's gears placed symmetrically about the CG's vertical plane,
    so the loads are statically determinate. Each wheel (mass m_w) hangs below its strut: the strut
    carries the body's share only, the tire that plus its wheel's weight:

        S_f = m g (-x_r) / (x_f - x_r) / n_f          [N]  strut force of a front gear
        S_r = m g   x_f  / (x_f - x_r) / n_r          [N]  strut force of a rear gear
        F_n = S + m_w g                               [N]  tire normal force of that gear

    Symbols: m [kg] body mass without wheels, m_w [kg] wheel mass, g [m/s^2] gravity, x_f, x_r [m]
    axle positions ahead of the CG (body x), n_f, n_r [-] gears per axle.

    Parameters
    ----------
    body_mass, wheel_mass : float
        m, m_w [kg].
    x_front, x_rear : float
        x_f > 0 > x_r [m].
    n_front, n_rear : int
        Gears on each axle.
    gravity : float
        g [m/s^2].

    Returns
    -------
    dict
        ``strut_front``, ``strut_rear``, ``tire_front``, ``tire_rear`` [N] per gear.

    References
    ----------
    Lever rule: equilibrium of a rigid body, sum F_z = 0 and sum M_y = 0 (e.g. Meriam & Kraige,
    Engineering Mechanics: Statics, ch. 3). Geometry and masses: winch paper Table 1 (nose gear
    6.6 m ahead of the main axle, CG 2 m ahead of it, 13,000 kg, 150 kg wheels: S = 38.63 kN nose,
    44.43 kN each main, docs/assumptions.md "Mass and CG"); rod paper Table 5 and
    docs/assumptions.md "Tractor geometry" (4000 kg, axles 2.0 m ahead and 0.37 m behind the CG).
    """
    wheelbase = x_front - x_rear
    weight = body_mass * gravity
    strut_front = weight * (-x_rear) / wheelbase / n_front
    strut_rear = weight * x_front / wheelbase / n_rear
    return {
        "strut_front": strut_front,
        "strut_rear": strut_rear,
        "tire_front": strut_front + wheel_mass * gravity,
        "tire_rear": strut_rear + wheel_mass * gravity,
    }


def wheel_hop_frequency(strut_stiffness, tire_stiffness, wheel_mass):
    """Wheel-hop natural frequency of a wheel between its strut and tire springs [Hz].

    With the body held still (it is 30-90 times heavier than a wheel), the wheel mass m_w moves
    between the strut spring k_s (Eq. 8) and the tire spring k_z (Eq. 9), which act in parallel
    on it:

        f_hop = (1 / 2 pi) sqrt((k_s + k_z) / m_w)    [Hz]

    Symbols: k_s [N/m] strut stiffness, k_z [N/m] tire vertical stiffness, m_w [kg] wheel mass.

    References
    ----------
    Winch paper Eqs. 8-9 and Tables 1-2 (k_s = 8.8e5 / 3.7e5 N/m, k_z = 2.8e6 N/m, m_w = 150 kg:
    24.93 Hz nose, 23.14 Hz main). The unsprung-mass ("wheel hop") resonance of a quarter-car
    model: T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE 1992, ch. 5 (Ride).
    """
    return math.sqrt((strut_stiffness + tire_stiffness) / wheel_mass) / (2.0 * math.pi)


def gear_parameters(aircraft, gravity=GRAVITY):
    """Parameters of the linearised aircraft on its gears, from a scenario's aircraft table.

    Returns a dict of SI arrays: ``m`` [kg] fuselage mass, ``I`` [kg m^2] principal inertia,
    ``xs``, ``ys`` [m] gear positions from the CG, ``ks`` [N/m] strut stiffness, ``kz`` [N/m] tire
    stiffness, ``mw`` [kg] wheel mass, ``S`` [N] static strut loads (three-gear statics: sum S = m g,
    sum S y = 0, sum S x = 0) and ``a`` [m] height of each wheel centre relative to the CG at the
    static state (negative: below), a = R - (S + m_w g) / k_z - h_cg.

    References
    ----------
    Winch paper Tables 1-2; docs/assumptions.md "Mass and CG" (CG height is the parked height).
    """
    xs = np.array([g.position[0] for g in aircraft.gears], dtype=float)
    ys = np.array([g.position[1] for g in aircraft.gears], dtype=float)
    ks = np.array([g.strut_stiffness for g in aircraft.gears], dtype=float)
    kz = np.array([g.tire.vertical_stiffness for g in aircraft.gears], dtype=float)
    mw = np.array([g.wheel_mass for g in aircraft.gears], dtype=float)
    radius = np.array([g.tire.radius for g in aircraft.gears], dtype=float)
    m = float(aircraft.mass)
    S = np.linalg.solve(np.vstack([np.ones(len(xs)), ys, xs]), [m * gravity, 0.0, 0.0])
    a = radius - (S + mw * gravity) / kz - aircraft.cg_height
    return dict(m=m, I=np.array(aircraft.inertia, dtype=float), xs=xs, ys=ys, ks=ks, kz=kz, mw=mw, S=S, a=a)


def linear_9dof_matrices(p, strut_damping=None, tire_damping=None):
    """Mass and stiffness matrices M, K of the aircraft on three gears, small motion about static;
    with ``strut_damping`` c_s and ``tire_damping`` c_z [N s/m] (arrays, one per gear) also the
    damping matrix: then returns M, C, K.

    Generalised coordinates q = (X, Y, Z [m], phi, theta, psi [rad], d1_1, d1_2, d1_3 [m]): CG
    displacement, small rotations about the body x, y, z axes, strut strokes. From Lagrange's
    equations with

        T = 1/2 m |V|^2 + 1/2 w.I w + sum_j 1/2 m_w |v_j|^2,   v_j = V + w x (x_j, y_j, a_j) + e_z dd1_j/dt
        U = sum_j [1/2 k_s d1_j^2 + 1/2 k_z (Z + y_j phi - x_j theta + d1_j)^2 - 1/2 S_j |a_j| (phi^2 + theta^2)]

    (the last term: a tilted body lifts its wheels by |a| (phi^2 + theta^2) / 2 against the strut
    preload S_j, an inverted-pendulum geometric stiffness). Undamped natural frequencies solve
    det(K - (2 pi f)^2 M) = 0.

    Symbols: m [kg], I [kg m^2] (Ixx, Iyy, Izz), m_w [kg], k_s, k_z [N/m], S_j [N] static strut load,
    (x_j, y_j) [m] gear position, a_j [m] wheel-centre height relative to the CG (see
    :func:`gear_parameters`). The dampers act like the springs: c_s on dd1_j/dt, c_z on the wheel
    centre's vertical speed.

    References
    ----------
    Winch paper Eqs. 8-9 (strut and tire springs), Tables 1-2; small oscillations about
    equilibrium: H. Goldstein, C. Poole, J. Safko, Classical Mechanics, 3rd ed., ch. 6. The same
    linearisation is used by tests/validation/test_gear_modes.py.
    """
    n = 9
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    damped = strut_damping is not None or tire_damping is not None
    cs = np.zeros(3) if strut_damping is None else np.asarray(strut_damping, dtype=float)
    cz = np.zeros(3) if tire_damping is None else np.asarray(tire_damping, dtype=float)
    M[0, 0] = M[1, 1] = M[2, 2] = p["m"]
    M[3, 3], M[4, 4], M[5, 5] = p["I"]
    for j in range(3):
        x, y, a = p["xs"][j], p["ys"][j], p["a"][j]
        J = np.zeros((3, n))  # wheel-centre velocity = J qdot
        J[0, 0], J[0, 4], J[0, 5] = 1.0, a, -y
        J[1, 1], J[1, 3], J[1, 5] = 1.0, -a, x
        J[2, 2], J[2, 3], J[2, 4], J[2, 6 + j] = 1.0, y, -x, 1.0
        M += p["mw"][j] * J.T @ J
        K[6 + j, 6 + j] += p["ks"][j]
        C[6 + j, 6 + j] += cs[j]
        K += p["kz"][j] * np.outer(J[2], J[2])
        C += cz[j] * np.outer(J[2], J[2])
        K[3, 3] -= p["S"][j] * abs(a)
        K[4, 4] -= p["S"][j] * abs(a)
    return (M, C, K) if damped else (M, K)


def linear_9dof_modes(p):
    """Natural frequencies [Hz] and mode shapes of :func:`linear_9dof_matrices`, free motions dropped.

    Returns
    -------
    freqs : ndarray (6,)
        Ascending: heave, roll, pitch (the body modes, in this order for the winch paper's
        aircraft), then the three wheel-hop modes.
    shapes : ndarray (9, 6)
        M-normalised eigenvectors (columns), coordinates as in :func:`linear_9dof_matrices`.

    References
    ----------
    See :func:`linear_9dof_matrices`.
    """
    M, K = linear_9dof_matrices(p)
    ev, vec = sl.eigh(K, M)
    f = np.sqrt(np.clip(ev, 0.0, None)) / (2.0 * math.pi)
    keep = f > 1e-6  # surge, sway and yaw have no restoring force (frictionless, vertical springs)
    return f[keep], vec[:, keep]


def rotational_energy(inertia, omega):
    """Rotational kinetic energy E = 1/2 w.I w [J] of a body with principal inertia I [kg m^2] and
    body rates w [rad/s] (array (..., 3)). Torque-free: dE/dt = 0.

    References
    ----------
    Goldstein, Poole, Safko, Classical Mechanics, 3rd ed., section 5.6 (torque-free motion).
    """
    return 0.5 * np.sum(np.asarray(inertia) * np.asarray(omega) ** 2, axis=-1)


def inertial_angular_momentum(rotation, inertia, omega):
    """Angular momentum about the CG in the inertial frame, H = R I w [kg m^2/s].

    R (..., 3, 3) body-to-inertial rotation, I [kg m^2] principal inertia, w [rad/s] body rates.
    Torque-free: the vector H is constant (a stronger check than |H| and E, which are also
    invariants of the wrong-signed Euler equations I dw/dt = +w x I w).

    References
    ----------
    Goldstein, Poole, Safko, Classical Mechanics, 3rd ed., sections 5.5-5.6.
    """
    return np.einsum("...ij,...j->...i", rotation, np.asarray(inertia) * np.asarray(omega))


def axisymmetric_body_rates(omega0, transverse_inertia, axial_inertia, t):
    """Body rates [rad/s] of a torque-free axisymmetric body (I_1 = I_2 = I_t, I_3), closed form.

    Euler's equations I_t dw_1/dt = (I_t - I_3) w_2 w_3, I_t dw_2/dt = (I_3 - I_t) w_3 w_1,
    I_3 dw_3/dt = 0 give

        w_3 = w_3(0),   w_1 + i w_2 = (w_1(0) + i w_2(0)) exp(i Omega t),
        Omega = (I_3 - I_t) w_3 / I_t                 [rad/s]

    the body-frame precession of w about the symmetry axis. Symbols: I_t, I_3 [kg m^2], w_k [rad/s]
    body rates, t [s].

    Returns
    -------
    omega : ndarray (len(t), 3)
        [rad/s].
    precession_rate : float
        Omega [rad/s].

    References
    ----------
    Goldstein, Poole, Safko, Classical Mechanics, 3rd ed., section 5.6 (force-free motion of a
    symmetrical rigid body); Landau & Lifshitz, Mechanics, 3rd ed., section 36.
    """
    w1, w2, w3 = omega0
    rate = (axial_inertia - transverse_inertia) * w3 / transverse_inertia
    t = np.asarray(t, dtype=float)
    z = (w1 + 1j * w2) * np.exp(1j * rate * t)
    return np.column_stack([z.real, z.imag, np.full_like(t, w3)]), rate


def free_fall(t, gravity=GRAVITY):
    """Height z = -g t^2 / 2 [m] and vertical speed v_z = -g t [m/s] of a body released at rest at
    z = 0, t [s], g [m/s^2]. Fixed-step RK4 integrates this quadratic exactly.

    References
    ----------
    Newton's second law with constant gravity (any mechanics text, e.g. Goldstein ch. 1).
    """
    t = np.asarray(t, dtype=float)
    return -0.5 * gravity * t * t, -gravity * t


def euler_eytelwein_ratio(friction, wrap_angle):
    """Capstan tension ratio at slip, T_1 / T_2 = exp(mu alpha) [-] (Euler-Eytelwein).

    Integrating dF / F = mu d alpha over the wrap: the tight side holds at most T_1 = T_2 exp(mu alpha)
    before the rope slips. Symbols: T_1 [N] tight-side (rope) tension, T_2 [N] loose-side (tail)
    tension, mu [-] rope-groove friction coefficient, alpha [rad] wrap angle.

    References
    ----------
    Winch paper section 2.1.2 (1), Eqs. 5-6 (mu = 0.5). Belt friction: Meriam & Kraige, Engineering
    Mechanics: Statics, "Flexible belts" (T_2 = T_1 e^(mu beta)).
    """
    return math.exp(friction * wrap_angle)


def spectrum_peak(x, dt, fmin, fmax):
    """Frequency [Hz] of the largest spectral peak of the samples x (step dt [s]) in (fmin, fmax).

    Hann-windowed, 16x zero-padded FFT with parabolic interpolation of the log magnitude (the
    measurement of tests/validation/test_gear_modes.py). A measurement, not a closed form: its
    resolution before interpolation is 1 / (N dt) [Hz] for N samples.

    References
    ----------
    F. J. Harris, On the use of windows for harmonic analysis with the discrete Fourier transform,
    Proc. IEEE 66(1), 1978 (Hann window); J. O. Smith, Spectral Audio Signal Processing, W3K 2011,
    "Quadratic interpolation of spectral peaks".
    """
    x = np.asarray(x, dtype=float) - np.mean(x)
    nfft = 16 * len(x)
    X = np.abs(np.fft.rfft(x * np.hanning(len(x)), nfft))
    f = np.fft.rfftfreq(nfft, dt)
    band = np.nonzero((f > fmin) & (f < fmax))[0]
    i = band[np.argmax(X[band])]
    la, lb, lc = np.log(X[i - 1 : i + 2])
    return float((i + 0.5 * (la - lc) / (la - 2 * lb + lc)) * (f[1] - f[0]))


# ============================================================================ running decktow


def _row(group, quantity, element, decktow, closed_form, unit, tolerance, note="", relative_difference=None):
    decktow = float(decktow)
    closed_form = float(closed_form)
    if relative_difference is None:
        relative_difference = abs(decktow - closed_form) / abs(closed_form)
    relative_difference = float(relative_difference)
    ok = bool(np.isfinite(decktow) and np.isfinite(relative_difference) and relative_difference <= tolerance)
    return {
        "group": group,
        "quantity": quantity,
        "element": element,
        "decktow": decktow,
        "closed_form": closed_form,
        "unit": unit,
        "relative_difference": relative_difference,
        "tolerance": float(tolerance),
        "pass": ok,
        "note": note,
    }


def _run(scenario, y0=None):
    """Compile and run a scenario (optionally from another initial state); (model, Dataset)."""
    from ..model.compile import compile_model
    from ..result import build_dataset
    from ..simulate import run_kernel

    model = compile_model(scenario)
    if y0 is not None:  # frozen like compile_model's y0: the kernel's cached signature, no recompilation
        y0 = np.array(y0, dtype=float)
        y0.setflags(write=False)
        model = dataclasses.replace(model, y0=y0)
    rec, rec_state, ns, status, element, t_stop = run_kernel(model)
    if status != 0:
        raise RuntimeError(
            f"{scenario.name}: run stopped at t = {t_stop} s, status {status}, {model.element_name(element)}"
        )
    ds = build_dataset(model, scenario, rec, rec_state, ns, complete=True, message="complete")
    return model, ds


def _winch_aircraft_calm(*overrides, initial_state, duration, time_step, output_step, keep_winches=False):
    """The three-winch preset's aircraft on a motionless deck, no wind, no path (and no ropes unless
    ``keep_winches``); tests/validation/conftest.calm_scenario."""
    import decktow

    ov = _CALM + [
        f"duration={float(duration)!r}",
        f'initial_state="{initial_state}"',
        f"time_step={float(time_step)!r}",
        f"output_step={float(output_step)!r}",
        *overrides,
    ]
    if not any(o.startswith("traction_start=") for o in overrides):
        ov.append("traction_start=0")
    sc = decktow.load_scenario("three-winch", overrides=ov)
    update = {"path": None} if keep_winches else {"winches": [], "path": None}
    return sc.model_copy(update=update)


def _axles(gears):
    """Front and rear axle x [m] and the gears of each (front: the largest x)."""
    xs = np.array([g.position[0] for g in gears])
    x_front, x_rear = xs.max(), xs.min()
    front = [g for g in gears if g.position[0] == x_front]
    rear = [g for g in gears if g.position[0] == x_rear]
    if len(front) + len(rear) != len(gears):
        raise ValueError("lever rule: every gear must be on the front or the rear axle")
    for axle in (front, rear):
        if abs(sum(g.position[1] for g in axle)) > 1e-9:
            raise ValueError("lever rule: each axle's gears must be symmetric about the CG plane")
    return x_front, x_rear, front, rear


def _static_rows(body, gear_force, tire_fn, gear_names, tire_names, where, tolerance, note):
    """Strut and tire rows of one body: measured vs :func:`lever_rule_gear_loads`."""
    wheel_masses = {g.wheel_mass for g in body.gears}
    if len(wheel_masses) != 1:
        raise ValueError("lever rule: one wheel mass per body")
    mw = wheel_masses.pop()
    x_front, x_rear, front, _ = _axles(body.gears)
    n_front = len(front)
    loads = lever_rule_gear_loads(body.mass, mw, x_front, x_rear, n_front, len(body.gears) - n_front)
    rows = []
    for j, gear in enumerate(body.gears):
        axle = "front" if gear.position[0] == x_front else "rear"
        rows.append(
            _row(
                GROUP_STATIC,
                f"strut force, {where}",
                gear_names[j],
                gear_force[j],
                loads[f"strut_{axle}"],
                "N",
                tolerance,
                note,
            )
        )
    for j, gear in enumerate(body.gears):
        axle = "front" if gear.position[0] == x_front else "rear"
        tire_note = "strut share + wheel weight m_w g; " + note
        rows.append(
            _row(
                GROUP_STATIC,
                f"tire normal force, {where}",
                tire_names[j],
                tire_fn[j],
                loads[f"tire_{axle}"],
                "N",
                tolerance,
                tire_note,
            )
        )
    rows.append(
        _row(
            GROUP_STATIC,
            f"sum of strut forces, {where}",
            body.name,
            np.sum(gear_force),
            body.mass * GRAVITY,
            "N",
            1e-4,
            "closed form m g (the wheels hang below the struts)",
        )
    )
    rows.append(
        _row(
            GROUP_STATIC,
            f"sum of tire normal forces, {where}",
            body.name,
            np.sum(tire_fn),
            (body.mass + mw * len(body.gears)) * GRAVITY,
            "N",
            1e-3,
            "closed form (m + n m_w) g",
        )
    )
    return rows


def static_gear_load_rows(fast=False):
    """Group 1: the settled aircraft (winch preset) and tractor (rod preset) vs two-axle statics."""
    import decktow

    rows = []
    # -- the winch paper's aircraft: from 'touching' (struts extended, tires just touching) it settles
    settle = 4.0 if fast else 5.0
    sc = _winch_aircraft_calm(initial_state="touching", duration=settle, time_step=1e-3, output_step=0.01)
    _, ds = _run(sc)
    last = ds.isel(time=-1)
    start = float(np.abs(ds.gear_force.isel(time=0).values).max())
    note = f"settled {settle:g} s from 'touching' (strut loads {start:.2g} N at t = 0); test_static_loads: rel 0.01"
    rows += _static_rows(
        sc.aircraft,
        last.gear_force.values,
        last.tire_force.sel(direction="vertical").values,
        [str(g) for g in ds.gear.values],
        [str(t) for t in ds.tire.values],
        "winch aircraft",
        0.01,
        note,
    )

    # -- the rod paper's tractor: calm, from 'touching', drive holding still before traction_start
    duration, hold = (6.0, 5.0) if fast else (8.0, 7.0)
    ov = [
        "sea_state=0",
        "wind.speed=0",
        'initial_state="touching"',
        f"duration={duration!r}",
        f"traction_start={hold!r}",
        f"steady_start={hold!r}",
        "time_step=0.001",
        "output_step=0.01",
    ]
    sc = decktow.load_scenario("rod-traction", overrides=ov)
    _, ds = _run(sc)
    before = ds.sel(time=ds.time[ds.time < hold - 1e-9][-1])  # last sample with the drive holding still
    t_read = float(before.time)
    idx = [i for i, b in enumerate(ds.gear_body.values) if b == sc.tractors[0].name]
    bar = float(before.towbar_force.sel(tow_bar=sc.tow_bars[0].name, component="axial"))
    note = (
        f"settled {t_read:g} s from 'touching', tow bar attached (axial force {bar:.2g} N then), drive "
        "holding still; test_rod_traction checks the t = 0 static start at rel 1e-6"
    )
    rows += _static_rows(
        sc.tractors[0],
        before.gear_force.values[idx],
        before.tire_force.sel(direction="vertical").values[idx],
        [str(ds.gear.values[i]) for i in idx],
        [str(ds.tire.values[i]) for i in idx],
        "rod tractor",
        0.01,
        note,
    )
    return rows


_KICK = {  # initial velocities added to the static state (tests/validation/test_gear_modes.py)
    "aircraft.vz": 0.02,  # [m/s]
    "aircraft.wx": 0.01,  # [rad/s]
    "aircraft.wy": 0.005,
    "gear_1.strut_rate": 0.05,  # [m/s]
    "gear_2.strut_rate": 0.05,
}


def natural_frequency_rows(fast=False):
    """Group 2: spectrum peaks of a kicked, lightly damped, frictionless run vs closed forms."""
    from ..model.compile import compile_model

    duration, dt, out = (20.0, 1e-3, 2e-3) if fast else (40.0, 1e-3, 2e-3)
    gears = ("gear_1", "gear_2", "gear_3")
    ov = []
    for g in gears:
        p = f"aircraft.gears.{g}."
        ov += [
            p + "strut_damping=1",
            p + "tire.vertical_damping=1",
            p + "tire.friction_longitudinal=0",
            p + "tire.friction_lateral=0",
        ]
    sc = _winch_aircraft_calm(*ov, initial_state="static", duration=duration, time_step=dt, output_step=out)
    model = compile_model(sc)
    y0 = model.y0.copy()
    for name, value in _KICK.items():
        y0[model.state_names.index(name)] = value
    _, ds = _run(sc, y0)
    if ds.off_ground.values.any():
        raise RuntimeError("natural frequencies: a tire left the deck, the motion is not linear")
    measured = {
        "heave": spectrum_peak(ds.cg_position.sel(axis="z").values, out, 0.2, 10.0),
        "roll": spectrum_peak(ds.euler_angles.sel(axis="x").values, out, 0.2, 10.0),
        "pitch": spectrum_peak(ds.euler_angles.sel(axis="y").values, out, 2.5, 10.0),  # upper heave-pitch mode
    }
    p = gear_parameters(sc.aircraft)
    freqs, shapes = linear_9dof_modes(p)
    run = (
        f"{duration:g} s kicked run, dt {dt * 1e3:g} ms, damping 1 N s/m, friction 0, "
        f"resolution 1/T = {1 / duration:.3g} Hz before interpolation"
    )
    rows = []
    for k, (name, signal) in enumerate((("heave", "CG height"), ("roll", "roll angle"), ("pitch", "pitch angle"))):
        note = f"closed form: 9-DOF linearisation; {run}; test_gear_modes: rel 1e-3"
        rows.append(
            _row(
                GROUP_MODES,
                f"{name} mode frequency ({signal} spectrum)",
                "aircraft",
                measured[name],
                freqs[k],
                "Hz",
                1e-3,
                note,
            )
        )
    wheel = shapes[6:9, 3:]  # strut-stroke components of the three wheel modes
    for j, g in enumerate(gears):
        hop = spectrum_peak(ds.gear_force.sel(gear=g).values, out, 10.0, 100.0)
        cf = wheel_hop_frequency(p["ks"][j], p["kz"][j], p["mw"][j])
        note = "closed form sqrt((k_s + k_z) / m_w) / 2 pi, body held still; test_gear_modes: rel 0.01"
        rows.append(_row(GROUP_MODES, "wheel-hop frequency (strut force spectrum)", g, hop, cf, "Hz", 0.01, note))
        f9 = freqs[3 + int(np.argmax(np.abs(wheel[j])))]  # the wheel mode with this strut's largest stroke
        note = "closed form: 9-DOF wheel mode of this gear (body coupling); test_gear_modes: rel 2e-3"
        rows.append(_row(GROUP_MODES, "wheel-hop frequency vs the 9-DOF mode", g, hop, f9, "Hz", 2e-3, note))
    return rows


def free_body_model(inertia, gravity, mass=13_000.0):
    """One rigid body, no gears, winches, paths, tow bars or drives; motionless ship, no wind.

    The model arrays of model/compile.py built by hand (a scenario cannot switch gravity off), with
    the arrays frozen as compile_model freezes them (same numba signature: no recompilation). Used
    here and by tests/validation/test_torque_free_body.py.
    """
    from ..physics import layout as L
    from ..physics import ship as S

    glob = np.zeros(L.G_NPARAM)
    glob[L.G_GRAVITY] = gravity
    ship = np.zeros(S.SHIP_NPARAM)
    for period in (S.SHIP_ROLL_PERIOD, S.SHIP_PITCH_PERIOD, S.SHIP_HEAVE_PERIOD):
        ship[period] = 10.0  # amplitudes are 0; periods must be finite
    bf = np.zeros((1, L.B_NF))
    bf[0, L.B_MASS] = mass
    bf[0, L.B_IXX : L.B_IZZ + 1] = inertia
    bi = np.zeros((1, L.B_NI), dtype=np.int64)
    from ..model.compile import bare_arrays

    return bare_arrays(glob=glob, ship=ship, body_f=bf, body_i=bi)


def _run_free_body(inertia, omega0, gravity, duration, dt, stride):
    """States (samples, 13) and sample times of one body released at rest at the origin."""
    from ..physics import layout as L
    from ..physics.integrate import rk4
    from ..simulate import allocate_for

    nsteps = int(round(duration / dt))
    ns = nsteps // stride + 1
    y0 = np.zeros(L.BODY_NSTATE)
    y0[3] = 1.0  # identity attitude
    y0[10:13] = omega0
    y0.setflags(write=False)  # as compile_model's y0: the same cached kernel signature
    work, out, rec, rec_state = allocate_for({"body": 1}, nstate=L.BODY_NSTATE, nsamples=ns)
    nsamp, status, _, _ = rk4(free_body_model(inertia, gravity), y0, 0.0, dt, nsteps, stride, work, out, rec, rec_state)
    if status != L.STATUS_OK or nsamp != ns:
        raise RuntimeError(f"free body: run stopped (status {status}, {nsamp} of {ns} samples)")
    return rec_state, np.arange(ns) * dt * stride


TABLE1_INERTIA = (18_000.0, 32_666.7, 50_666.7)  # winch paper Table 1 [kg m^2]


def free_body_rows(fast=False):
    """Group 3: torque-free tumbling, an axisymmetric body and free fall, through the kernel's RK4."""
    from scipy.integrate import solve_ivp

    from ..physics.frames import quat_to_matrix

    dt, stride = 1e-3, 10
    duration = 5.0 if fast else 10.0
    rows = []
    # -- tumbling: Table 1 inertia, spun mostly about the intermediate axis, gravity 0
    omega0 = (0.3, 0.5, -0.2)
    states, t = _run_free_body(TABLE1_INERTIA, omega0, 0.0, duration, dt, stride)
    w = states[:, 10:13]
    R = np.array([np.array(quat_to_matrix(*q)).reshape(3, 3) for q in states[:, 3:7]])
    energy = rotational_energy(TABLE1_INERTIA, w)
    H = inertial_angular_momentum(R, TABLE1_INERTIA, w)
    h0 = np.linalg.norm(H[0])
    run = f"Table 1 inertia, w0 = {omega0} rad/s, {duration:g} s at dt {dt * 1e3:g} ms"
    e_drift = float(np.max(np.abs(energy / energy[0] - 1.0)))
    rows.append(
        _row(
            GROUP_FREE,
            "rotational energy drift max|E/E0 - 1|",
            "tumbling body",
            e_drift,
            0.0,
            "1",
            1e-8,
            f"closed form: conserved; E0 = {energy[0]:.6g} J; {run}; test_torque_free_body: 1e-8",
            relative_difference=e_drift,
        )
    )
    h_drift = float(np.max(np.abs(np.linalg.norm(H, axis=1) / h0 - 1.0)))
    rows.append(
        _row(
            GROUP_FREE,
            "angular momentum magnitude drift max| |H|/|H0| - 1 |",
            "tumbling body",
            h_drift,
            0.0,
            "1",
            1e-8,
            f"closed form: conserved; |H0| = {h0:.6g} kg m^2/s; test_torque_free_body: 1e-8",
            relative_difference=h_drift,
        )
    )
    v_drift = float(np.max(np.linalg.norm(H - H[0], axis=1)) / h0)
    rows.append(
        _row(
            GROUP_FREE,
            "inertial angular momentum vector drift max|H - H0|/|H0|",
            "tumbling body",
            v_drift,
            0.0,
            "1",
            1e-8,
            "closed form: H = R I w constant; test_torque_free_body: 1e-8",
            relative_difference=v_drift,
        )
    )
    swings = bool(w[:, 1].min() < -0.3 < 0.3 < w[:, 1].max())

    def euler(_t, om):
        Ix, Iy, Iz = TABLE1_INERTIA
        return [(Iy - Iz) * om[1] * om[2] / Ix, (Iz - Ix) * om[2] * om[0] / Iy, (Ix - Iy) * om[0] * om[1] / Iz]

    sol = solve_ivp(euler, (0.0, t[-1]), omega0, t_eval=t, rtol=1e-12, atol=1e-14, method="DOP853")
    err = float(np.max(np.abs(sol.y.T - w)))
    w0n = float(np.linalg.norm(omega0))
    rows.append(
        _row(
            GROUP_FREE,
            "body rates vs Euler's equations, max|w - w_ref|",
            "tumbling body",
            err,
            0.0,
            "rad/s",
            1e-9 / w0n,
            f"reference: Euler's equations integrated by scipy DOP853 (rtol 1e-12); relative to |w0| = "
            f"{w0n:.4g} rad/s; test_torque_free_body: 1e-9 rad/s; w_y changes sign (tumbles): {swings}",
            relative_difference=err / w0n,
        )
    )

    # -- axisymmetric variant: I_1 = I_2 = Ixx of Table 1, I_3 = Izz, closed-form body-frame precession
    axi = (TABLE1_INERTIA[0], TABLE1_INERTIA[0], TABLE1_INERTIA[2])
    omega0 = (0.3, 0.1, 0.4)
    states, t = _run_free_body(axi, omega0, 0.0, duration, dt, stride)
    w = states[:, 10:13]
    w_cf, rate = axisymmetric_body_rates(omega0, axi[0], axi[2], t)
    phase = np.unwrap(np.arctan2(w[:, 1], w[:, 0]))
    measured_rate = float(np.polyfit(t, phase, 1)[0])  # least-squares slope of the phase of w_1 + i w_2
    rows.append(
        _row(
            GROUP_FREE,
            "body-frame precession rate of (w_1, w_2)",
            "axisymmetric body",
            measured_rate,
            rate,
            "rad/s",
            1e-9,
            f"closed form (I_3 - I_t) w_3 / I_t; I = {axi} kg m^2, w0 = {omega0} rad/s; decktow: slope "
            "of the unwrapped phase of w_1 + i w_2",
        )
    )
    err = float(np.max(np.linalg.norm(w - w_cf, axis=1)))
    w0n = float(np.linalg.norm(omega0))
    rows.append(
        _row(
            GROUP_FREE,
            "body rates vs closed form, max|w - w_cf|",
            "axisymmetric body",
            err,
            0.0,
            "rad/s",
            1e-9 / w0n,
            f"relative to |w0| = {w0n:.4g} rad/s; tolerance 1e-9 rad/s as the Euler-equation test",
            relative_difference=err / w0n,
        )
    )

    # -- free fall with gravity: z = -g t^2 / 2 (RK4 exact on a quadratic)
    fall = 2.0
    states, t = _run_free_body(TABLE1_INERTIA, (0.3, 0.5, -0.2), GRAVITY, fall, dt, 100)
    z_cf, v_cf = free_fall(t)
    rows.append(
        _row(
            GROUP_FREE,
            f"free-fall height at t = {fall:g} s",
            "falling body",
            states[-1, 2],
            z_cf[-1],
            "m",
            1e-10 / abs(z_cf[-1]),
            "closed form -g t^2 / 2; relative difference: max over the run of |z - z_cf| / |z_cf(end)|; "
            "test_torque_free_body: 1e-10 m",
            relative_difference=np.max(np.abs(states[:, 2] - z_cf)) / abs(z_cf[-1]),
        )
    )
    rows.append(
        _row(
            GROUP_FREE,
            f"free-fall speed at t = {fall:g} s",
            "falling body",
            states[-1, 9],
            v_cf[-1],
            "m/s",
            1e-11 / abs(v_cf[-1]),
            "closed form -g t; relative difference: max over the run of |v - v_cf| / |v_cf(end)|; "
            "test_torque_free_body: 1e-11 m/s",
            relative_difference=np.max(np.abs(states[:, 9] - v_cf)) / abs(v_cf[-1]),
        )
    )
    return rows


def capstan_rows(fast=False):
    """Group 4: the three baseline winches made to slip; rope tension at slip over the tail tension.

    The braked aircraft is kicked aft (the front rope reaches its capstan's capacity) and, in a second
    run, forward (the rear ropes do); each winch is judged in the run where it slips longer. One aft kick
    made all three slip with the 16 mm rope (the rear ropes on the rebound); the stiffer 22 mm rope
    (docs/assumptions.md, "Rope sizing") rebounds to 70 kN of their 80 kN capacity, so each side gets its
    own kick.
    """
    from ..model.compile import compile_model

    duration, hold = (2.0, 1.98) if fast else (3.0, 2.98)
    sc = _winch_aircraft_calm(
        "traction_start=" + repr(hold),
        initial_state="static",
        duration=duration,
        time_step=1e-3,
        output_step=2e-3,
        keep_winches=True,
    )
    model = compile_model(sc)
    runs = []
    for kick in (-3.0, 3.0):  # [m/s] aft: the front rope to capacity; forward: the rear ropes
        y0 = model.y0.copy()
        y0[model.state_names.index("aircraft.vx")] = kick
        _, ds = _run(sc, y0)
        braked = ds.time < hold  # drums braked before traction_start: the capstan must hold or slip
        runs.append((kick, ds.rope_tension.where(braked, drop=True), ds.capstan_slip.where(braked, drop=True)))
    rows = []
    for w in sc.winches:
        kick, tension, slip = max(runs, key=lambda r: int(r[2].sel(winch=w.name).sum()))
        T = tension.sel(winch=w.name).values
        s = slip.sel(winch=w.name).values.astype(bool)
        T2 = w.capstan.tail_tension
        cf = euler_eytelwein_ratio(w.capstan.friction, w.capstan.wrap_angle)
        at_slip = float(T[s].max() / T2) if s.any() else float("nan")
        spread = float(np.ptp(T[s]) / T2) if s.any() else float("nan")
        rows.append(
            _row(
                GROUP_CAPSTAN,
                "T1/T2 at slip (rope tension / tail tension)",
                w.name,
                at_slip,
                cf,
                "1",
                1e-12,
                f"mu = {w.capstan.friction:g}, alpha = {math.degrees(w.capstan.wrap_angle):g} deg, "
                f"T2 = {T2:g} N; drum braked, aircraft kicked to {kick:g} m/s; slipping in {int(s.sum())} "
                f"samples (2 ms), spread of T/T2 over them {spread:.2g}; test_winch: rel 1e-13",
            )
        )
        grip = float(T[~s].max() / T2)
        rows.append(
            _row(
                GROUP_CAPSTAN,
                "largest T1/T2 while gripping (bound)",
                w.name,
                grip,
                cf,
                "1",
                1e-12,
                "closed form: upper bound; relative difference signed, grip / bound - 1 (<= 0 passes)",
                relative_difference=grip / cf - 1.0,
            )
        )
    return rows


def analytic_rows(fast: bool = False) -> list[dict]:
    """All rows of the four groups, in :data:`GROUPS` order.

    Parameters
    ----------
    fast : bool
        Shorter runs (settling 4 s instead of 5 s, the ringing run 20 s instead of 40 s, the free
        body 5 s instead of 10 s, the capstan 2 s instead of 3 s): the same checks, for tests.

    Returns
    -------
    list of dict
        Keys ``group, quantity, element, decktow, closed_form, unit, relative_difference, tolerance,
        pass, note``.
    """
    rows = []
    for build in (static_gear_load_rows, natural_frequency_rows, free_body_rows, capstan_rows):
        rows += build(fast)
    return rows


# ============================================================================ markdown

_GROUP_TEXT = {
    GROUP_STATIC: (
        "The winch paper's aircraft (Table 1: 13,000 kg, nose gear 4.6 m ahead of the CG, main gears 2 m "
        "behind it, 150 kg wheels) on a calm, level deck with no wind, ropes or path, released from "
        "'touching' (struts extended, tires just touching) and settled; and the rod paper's tractor "
        "(Table 5, 4000 kg, axles 2.0 m ahead and 0.37 m behind the CG, docs/assumptions.md) settled the "
        "same way in the calm `rod-traction` scenario, the drive holding still. Each wheel hangs below its "
        "strut, so the strut carries the body's share and the tire that plus the wheel's weight (lever "
        "rule): S_f = m g (-x_r) / (x_f - x_r) / n_f, S_r = m g x_f / (x_f - x_r) / n_r, F_n = S + m_w g "
        "(`lever_rule_gear_loads`; rigid-body equilibrium, e.g. Meriam & Kraige, Statics, ch. 3)."
    ),
    GROUP_MODES: (
        "The aircraft parked at its static state with every strut and tire damping set to 1 N s/m and the "
        "tire friction to 0, kicked (heave, roll and pitch rates, two strut rates) and left to ring; "
        "frequencies are the peaks of Hann-windowed, zero-padded spectra (parabolic interpolation). Wheel "
        "hop, the wheel between its strut and tire springs with the body held still: f = sqrt((k_s + k_z) "
        "/ m_w) / 2 pi (winch paper Eqs. 8-9; quarter-car unsprung resonance, Gillespie, Fundamentals of "
        "Vehicle Dynamics, ch. 5). Body modes: the undamped eigenfrequencies det(K - w^2 M) = 0 of a 9-DOF "
        "Lagrangian linearisation (surge, sway, heave, roll, pitch, yaw, three strut strokes) with the "
        "wheel masses on their struts and the preloaded gears' geometric stiffness -S |a| "
        "(`linear_9dof_matrices`; Goldstein, Classical Mechanics, ch. 6)."
    ),
    GROUP_FREE: (
        "One rigid body through the kernel's RK4 and right-hand side, with no gears, ropes or wind and "
        "gravity 0 (a model tuple built by hand, as tests/validation/test_torque_free_body.py does). "
        "Torque-free, E = 1/2 w.I w and the inertial angular momentum H = R I w are constant (Goldstein, "
        "Classical Mechanics, 3rd ed., 5.5-5.6); the Table 1 body spun mostly about its intermediate "
        "axis tumbles, and its rates are compared with Euler's equations integrated independently. For an "
        "axisymmetric body (I_1 = I_2 = I_t) Euler's equations have the closed form w_3 = const, "
        "w_1 + i w_2 = (w_1 + i w_2)(0) exp(i Omega t), Omega = (I_3 - I_t) w_3 / I_t "
        "(`axisymmetric_body_rates`). With gravity on, z = -g t^2 / 2 (`free_fall`)."
    ),
    GROUP_CAPSTAN: (
        "The three baseline winches of the `three-winch` preset (mu = 0.5, two turns, alpha = 720 deg, "
        "tail tension T2 = 150 N) with their drums braked, the aircraft on a calm deck kicked aft at 3 m/s "
        "(the front rope reaches the capstan's capacity and slips, flag `capstan_slip`) and, in a second "
        "run, forward at 3 m/s (the rear ropes do); each winch is judged in the run where it slips longer. "
        "Euler-Eytelwein: the tight side holds at most T1 = T2 exp(mu alpha), "
        "T1/T2 = exp(2 pi) = 535.49 (winch paper Eqs. 5-6; Meriam & Kraige, Statics, flexible belts). "
        "decktow clamps the rope tension at that capacity while slipping, so the T1/T2 rows check the "
        "capacity and the clamp; the bound rows check that no gripping sample exceeds it."
    ),
}


def _fmt(x):
    if not np.isfinite(x):
        return str(x)
    if x == 0.0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.6e}"
    return f"{x:.7g}"


def analytic_markdown(rows) -> str:
    """A markdown section: per group a paragraph (closed form, equation, source) and its table."""
    npass = sum(r["pass"] for r in rows)
    out = [
        "## Analytic checks",
        "",
        "Each value decktow computes beside its closed form, generated by "
        "`decktow.validation.analytic.analytic_rows()` (every decktow value measured from a run, every "
        "closed form from the documented functions of that module with the run's own parameters). "
        "*rel. diff.* is |decktow - closed form| / |closed form| unless the note says otherwise; a row "
        f"passes when it is at most the tolerance, taken from the existing validation tests. {npass} of "
        f"{len(rows)} rows pass.",
        "",
    ]
    for number, group in enumerate(GROUPS, start=1):
        group_rows = [r for r in rows if r["group"] == group]
        if not group_rows:
            continue
        out += [f"### {number}. {group}", "", _GROUP_TEXT[group], ""]
        out += [
            "| quantity | element | decktow | closed form | unit | rel. diff. | tolerance | pass | note |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for r in group_rows:
            quantity, note = (str(r[k]).replace("|", "\\|") for k in ("quantity", "note"))
            out.append(
                f"| {quantity} | {r['element']} | {_fmt(r['decktow'])} | {_fmt(r['closed_form'])} | "
                f"{r['unit']} | {r['relative_difference']:.2e} | {r['tolerance']:.1e} | "
                f"{'yes' if r['pass'] else '**no**'} | {note} |"
            )
        out.append("")
    return "\n".join(out)


def main() -> None:  # pragma: no cover - a convenience for `python -m decktow.validation.analytic`
    import sys

    t0 = time.perf_counter()
    rows = analytic_rows(fast="--fast" in sys.argv)
    print(analytic_markdown(rows))
    print(f"<!-- {len(rows)} rows, {sum(r['pass'] for r in rows)} pass, {time.perf_counter() - t0:.1f} s -->")


if __name__ == "__main__":  # pragma: no cover
    main()
