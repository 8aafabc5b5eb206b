"""A parametric RAO from a few ship particulars (closed-form heave and pitch, 1-DOF roll).

Heave and pitch: the closed-form expressions of Jensen, Mansour and Olsen (2004) for a
homogeneously loaded box-shaped ship of length L, draught T and the beam reduced to ``B_eff = Cb B``
(same displacement as the real hull). Written here with complex phases in decktow's conventions
(:mod:`decktow.sea.rao`: x forward, y port, z up, pitch positive bow down, heading 180 deg head
seas, motion ``Re(H a exp(i omega_e t))`` for the elevation ``Re(a exp(i omega_e t))`` at
midship). With ``k = omega^2 / g``, ``Fn = U / sqrt(g L)``, ``q = k cos(beta)``, ``k_e = |q|``:

    alpha = 1 - Fn sqrt(k L) cos(beta)                    (= omega_e / omega)
    A     = 2 sin(k B_eff alpha^2 / 2) exp(-k T alpha^2)   (2-D radiated-wave amplitude ratio)
    kappa = exp(-k_e T)                                    (Smith correction)
    f     = (1 - k T) + i A^2 / (k B_eff |alpha|^3)        (|f| is JMO's f)
    eta   = 1 / ((1 - 2 k T alpha^2) + i sgn(alpha) A^2 / (k B_eff alpha^2))   (|eta| is JMO's eta)
    F     = kappa f (2 / (k_e L)) sin(k_e L / 2)
    G     = kappa f (24 / (k_e^2 L^3)) (sin(k_e L / 2) - (k_e L / 2) cos(k_e L / 2))
    heave = eta F                                          [m/m]
    pitch = i sgn(q) eta G                                 [rad/m]

The box's added mass is taken equal to its displaced mass per length (hence ``2 k T alpha^2`` =
omega_e^2 / omega_n^2 with omega_n^2 = g / (2 T)), its damping is
``b = rho g^2 A^2 / omega_e^3`` per length, and the exciting force per length is
``rho g B_eff (1 - k T) + i omega b`` times the elevation; F and G integrate it along the length
(``G`` about midship, so 24/L^3 = 2 / (L^3/12)). |heave| = |eta| F and |pitch| = |eta| G are JMO's
amplitudes; the phases are this module's reading of the same model. sgn(alpha) keeps the damping
term's sign right when omega_e < 0 (following seas). Long waves: heave -> 1, pitch -> i k cos(beta),
as in :mod:`decktow.sea.rao`.

Roll: one degree of freedom excited by the wave slope, not JMO's (their roll is not used here):

    roll = -i k sin(beta) mu / (1 - r^2 + 2 i zeta r),   r = omega_e / omega_roll,
    mu   = sinc(k B sin(beta) / 2) sinc(k L cos(beta) / 2),   sinc(x) = sin(x) / x,

with ``omega_roll = 2 pi / T_roll`` and zeta the roll damping ratio (equivalent linear); mu is the
wave slope averaged over the L x B waterplane (the beam factor, and the length factor of oblique
seas). The moment of the slope, Delta GM k zeta_a, and the restoring moment, Delta GM phi, have the
same GM, so GM enters only through T_roll; without a roll period it is estimated from GM by the IMO
formula ``T_roll = 2 C B / sqrt(GM)``, ``C = 0.373 + 0.023 B / T - 0.043 L / 100`` (IMO 2008 IS
Code, Part A, 2.3.4).

Surge and sway: the long-wave particle motion, ``-i cos(beta)`` and ``-i sin(beta)``, times
``exp(-k T / 2) sinc(k L cos(beta) / 2)`` (and ``sinc(k B sin(beta) / 2)`` for sway): a crude
decay, not from JMO; yaw is 0. The motion reference point is midship on the waterline, (0, 0, T).

References
----------
Jensen, J. J., Mansour, A. E. and Olsen, A. S. (2004), Estimation of ship motions using
closed-form expressions, Ocean Engineering 31(1), 61-85. (Implemented from the paper as recalled,
without a copy at hand; kappa, A, f, F, G and |eta| agree with the MSS toolbox's
``waveresponse345.m`` (Fossen, MIT), which uses B where JMO's box has the beam Cb B.)
IMO (2008), International Code on Intact Stability (2008 IS Code), Resolution MSC.267(85), Part A
2.3.4 (roll period).
Lloyd, A. R. J. M. (1989), *Seakeeping: Ship Behaviour in Rough Weather*, Ellis Horwood, chapter 9
(1-DOF roll excited by the effective wave slope).
"""

from __future__ import annotations

import math

import numpy as np

from .encounter import G
from .rao import RAO

__all__ = ["jmo_heave_pitch", "roll_one_dof", "imo_roll_period", "parametric_rao", "DEFAULT_OMEGA", "DEFAULT_HEADING"]

DEFAULT_OMEGA = np.linspace(0.05, 3.0, 296)
DEFAULT_HEADING = np.arange(0.0, 360.0, 5.0)


def _sinc(x):
    x = np.asarray(x, dtype=float)
    return np.sinc(x / math.pi)


def jmo_heave_pitch(omega, heading_deg, speed, length, beam, draught, block_coefficient, g: float = G):
    """Heave [m/m] and pitch [rad/m] complex transfer functions of Jensen, Mansour and Olsen (2004).

    Parameters
    ----------
    omega : array_like
        Wave frequency [rad/s].
    heading_deg : array_like
        beta [deg] (180 head seas), broadcast with omega.
    speed : float
        U [m/s].
    length, beam, draught : float
        L, B, T [m].
    block_coefficient : float
        Cb [1]; the box has the beam Cb B.

    Returns
    -------
    (heave, pitch) : complex ndarrays
        Module docstring formulas, pitch about midship (positive bow down).

    References
    ----------
    Jensen, Mansour and Olsen (2004), Ocean Engineering 31, 61-85 (heave and pitch of a box).
    """
    w, b = np.broadcast_arrays(np.asarray(omega, dtype=float), np.asarray(heading_deg, dtype=float))
    L, T = float(length), float(draught)
    Be = float(block_coefficient) * float(beam)
    k = w * w / g
    c = np.cos(np.radians(b))
    fn = float(speed) / math.sqrt(g * L)
    alpha = 1.0 - fn * np.sqrt(k * L) * c
    a2 = alpha * alpha
    aa = np.maximum(np.abs(alpha), 1e-9)
    A = 2.0 * np.sin(0.5 * k * Be * a2) * np.exp(-k * T * a2)
    with np.errstate(divide="ignore", invalid="ignore"):
        damp_f = np.where(k > 0, A * A / (k * Be * aa**3), 0.0)
        damp_e = np.where(k > 0, A * A / (k * Be * np.maximum(a2, 1e-18)), 0.0)
    f = (1.0 - k * T) + 1j * damp_f
    eta = 1.0 / ((1.0 - 2.0 * k * T * a2) + 1j * np.sign(alpha) * damp_e)
    q = k * c
    ke = np.abs(q)
    x = 0.5 * ke * L
    kappa = np.exp(-ke * T)
    F = kappa * f * _sinc(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        # (24 / (ke^2 L^3)) (sin x - x cos x) = (3 / L) (sin x - x cos x) / x^2 ... -> ke / 1 for small x
        g_sh = np.where(x > 1e-4, 24.0 / (ke * ke * L**3) * (np.sin(x) - x * np.cos(x)), ke * (1.0 - x * x / 10.0))
    Gp = kappa * f * g_sh
    return eta * F, 1j * np.sign(q) * eta * Gp


def imo_roll_period(length, beam, draught, gm) -> float:
    """IMO roll period estimate ``T = 2 C B / sqrt(GM)`` [s], ``C = 0.373 + 0.023 B/T - 0.043 L/100``.

    L, B, T, GM in metres (IMO 2008 IS Code Part A 2.3.4; the formula's sqrt(GM) is in metres).
    """
    C = 0.373 + 0.023 * float(beam) / float(draught) - 0.043 * float(length) / 100.0
    if not float(gm) > 0:
        raise ValueError(f"gm = {gm!r}: must be > 0 m")
    return 2.0 * C * float(beam) / math.sqrt(float(gm))


def roll_one_dof(omega, heading_deg, speed, length, beam, roll_period, roll_damping, g: float = G):
    """Roll [rad/m] of a 1-DOF oscillator excited by the waterplane-averaged wave slope (module docstring).

    ``roll = -i k sin(beta) mu / (1 - r^2 + 2 i zeta r)``, ``r = omega_e / (2 pi / T_roll)`` (signed),
    ``mu = sinc(k B sin(beta) / 2) sinc(k L cos(beta) / 2)``.

    References
    ----------
    Lloyd (1989), chapter 9; the long-wave limit -i k sin(beta) of :mod:`decktow.sea.rao`.
    """
    w, b = np.broadcast_arrays(np.asarray(omega, dtype=float), np.asarray(heading_deg, dtype=float))
    k = w * w / g
    br = np.radians(b)
    s, c = np.sin(br), np.cos(br)
    we = w - k * float(speed) * c
    r = we / (2.0 * math.pi / float(roll_period))
    mu = _sinc(0.5 * k * float(beam) * s) * _sinc(0.5 * k * float(length) * c)
    return -1j * k * s * mu / (1.0 - r * r + 2j * float(roll_damping) * r)


def parametric_rao(
    length: float,
    beam: float,
    draught: float,
    block_coefficient: float,
    gm: float,
    roll_period: float | None = None,
    roll_damping: float = 0.05,
    speed=0.0,
    omega=None,
    heading=None,
    g: float = G,
    name: str = "parametric",
) -> RAO:
    """An :class:`~decktow.sea.rao.RAO` from particulars (module docstring for every formula).

    Parameters
    ----------
    length, beam, draught : float
        Lpp, B, T [m].
    block_coefficient : float
        Cb [1], 0.3..1.
    gm : float
        Metacentric height GM [m] (gives T_roll by the IMO formula when ``roll_period`` is None).
    roll_period : float, optional
        Natural roll period T_roll [s].
    roll_damping : float
        Roll damping ratio zeta [1] (equivalent linear, 0.02-0.15 typical; 0.05 default).
    speed : float or sequence
        Ship speed(s) U [m/s] tabulated.
    omega, heading : ndarray, optional
        Grids [rad/s], [deg] (default 0.05..3.0 rad/s by 0.01, 0..355 deg by 5).
    """
    vals = {"length": length, "beam": beam, "draught": draught, "gm": gm, "roll_damping": roll_damping}
    for key, v in vals.items():
        if not math.isfinite(float(v)) or (float(v) <= 0 and key != "roll_damping") or float(v) < 0:
            raise ValueError(f"{key} = {v!r}: must be a finite number > 0")
    if not 0.3 <= float(block_coefficient) <= 1.0:
        raise ValueError(f"block_coefficient = {block_coefficient!r}: must be within 0.3..1")
    if roll_period is None:
        roll_period = imo_roll_period(length, beam, draught, gm)
    if not float(roll_period) > 0:
        raise ValueError(f"roll_period = {roll_period!r}: must be > 0 s")
    om = DEFAULT_OMEGA if omega is None else np.asarray(omega, dtype=float)
    hd = DEFAULT_HEADING if heading is None else np.asarray(heading, dtype=float)
    sp = np.atleast_1d(np.asarray(speed, dtype=float))
    W, Bh = np.meshgrid(om, hd)  # (nh, nf)
    out = np.zeros((sp.size, hd.size, om.size, 6), dtype=complex)
    k = W * W / g
    br = np.radians(Bh)
    for i, u in enumerate(sp):
        heave, pitch = jmo_heave_pitch(W, Bh, u, length, beam, draught, block_coefficient, g)
        roll = roll_one_dof(W, Bh, u, length, beam, roll_period, roll_damping, g)
        decay = np.exp(-0.5 * k * draught) * _sinc(0.5 * k * length * np.cos(br))
        out[i, :, :, 0] = -1j * np.cos(br) * decay
        out[i, :, :, 1] = -1j * np.sin(br) * decay * _sinc(0.5 * k * beam * np.sin(br))
        out[i, :, :, 2] = heave
        out[i, :, :, 3] = roll
        out[i, :, :, 4] = pitch
    particulars = {
        "name": name,
        "lpp_m": float(length),
        "beam_m": float(beam),
        "draught_m": float(draught),
        "block_coefficient": float(block_coefficient),
        "gm_m": float(gm),
        "roll_period_s": float(roll_period),
        "roll_damping_ratio": float(roll_damping),
        "g_m_s2": float(g),
    }
    attrs = {
        "source": "decktow.sea.parametric: Jensen, Mansour and Olsen (2004) heave and pitch, 1-DOF roll",
        "reference_point_note": "midship on the waterline",
    }
    return RAO(om, hd, sp, out, (0.0, 0.0, float(draught)), particulars, attrs)
