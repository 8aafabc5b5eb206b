"""The closed forms of the analytic set: statics, natural frequencies, the free rigid body, the capstan.

Each function is the documented equation with its symbols, [units] and References; the rows of
:mod:`.statics` and :mod:`.dynamics` evaluate them with the run's own scenario parameters.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sl

GRAVITY = 9.80665  # the kernel's gravity (model/compile.py) [m/s^2]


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
