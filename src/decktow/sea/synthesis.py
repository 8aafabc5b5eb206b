"""Irregular ship motion from a wave spectrum and RAOs: random-phase synthesis and spectral statistics.

The sea is a sum of K regular waves (components) in absolute frequency. Component k has the wave
frequency omega_k [rad/s], the heading beta_k [deg] (decktow convention), the amplitude a_k [m] and
the random phase eps_k [rad]; at the motion reference point its elevation is
``Re(a_k exp(i omega_e,k t + i eps_k))`` with the encounter frequency
``omega_e,k = omega_k - omega_k^2 U cos(beta_k) / g``, and it moves the ship by
``Re(H(omega_k, beta_k, U) a_k exp(i omega_e,k t + i eps_k))`` (decktow.sea.rao conventions).
omega_e,k may be zero or negative in following seas; nothing maps the spectrum onto omega_e, so
the multi-valued omega -> omega_e map needs no special case.

Components: the band [omega_lo, omega_hi] is cut into K equal bins of width d omega; omega_k is
drawn uniformly inside bin k (jitter: the record has no period, it never repeats); the amplitude
is ``a_k = sqrt(2 S(omega_k) d omega)`` or, with ``random_amplitudes``, Rayleigh distributed with
``E[a_k^2] = 2 S(omega_k) d omega``; eps_k is uniform in [0, 2 pi). With spreading (s > 0), beta_k =
mean heading + an offset drawn from the cos-2s distribution at the quantile
``u_k = frac(v_0 + k (sqrt(5) - 1) / 2 + (v_k - 1/2) / K)`` (a golden-ratio sequence in frequency
order with a random start and jitter), one direction per component: every run of neighbouring
frequencies spans the spreading evenly, which a random draw per component does not (with random
directions the S-175's pitch std in a spread sea was 10 % off its spectral value; docs/sea.md).
Everything comes from ``np.random.default_rng(seed)`` in a fixed order, so a seed gives the same
numbers bit for bit.

References
----------
Tucker, M. J., Challenor, P. G. and Carter, D. J. T. (1984), Numerical simulation of a random sea:
a common error and its effect upon wave group statistics, Applied Ocean Research 6(2) 118-122
(random amplitudes vs deterministic amplitudes).
DNV-RP-C205 (2010), section 3.3.2 (random-phase synthesis) and 3.5.8 (spreading).
Newman, J. N. (1977), *Marine Hydrodynamics*, section 6.17 (encounter frequency).
Rice, S. O. (1944), Mathematical analysis of random noise, Bell System Technical Journal 23, 282-332
(zero-upcrossing period ``2 pi sqrt(m0 / m2)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .encounter import G, encounter_frequency
from .rao import DOFS, RAO
from .spectra import TableSpectrum, spreading_quantile, spreading_weights

__all__ = [
    "MOTION_COLUMNS",
    "MotionComponents",
    "sea_components",
    "SeaPlan",
    "sea_plan",
    "draw_components",
    "resolved_components",
    "table_from_components",
    "hermite_ratio",
    "motion_table",
    "motion_at",
    "acceleration_at",
    "spectral_stats",
    "default_band",
]

_GOLDEN = 0.5 * (math.sqrt(5.0) - 1.0)

MOTION_COLUMNS = (
    "surge_m",
    "sway_m",
    "heave_m",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "surge_rate_m_per_s",
    "sway_rate_m_per_s",
    "heave_rate_m_per_s",
    "roll_rate_rad_per_s",
    "pitch_rate_rad_per_s",
    "yaw_rate_rad_per_s",
)


@dataclass(frozen=True)
class MotionComponents:
    """The K harmonic components of a ship motion (at the RAO's motion reference point).

    Attributes
    ----------
    omega : ndarray (K,)
        Wave frequency [rad/s].
    omega_e : ndarray (K,)
        Encounter frequency [rad/s] (may be <= 0 in following seas).
    heading : ndarray (K,)
        Wave heading [deg], decktow convention.
    amplitude : ndarray (K,)
        Wave amplitude a_k [m].
    phase : ndarray (K,)
        eps_k [rad].
    response : ndarray complex (K, 6)
        ``H_k a_k exp(i eps_k)``: surge, sway, heave [m], roll, pitch, yaw [rad]; the motion is
        ``Re(sum_k response_k exp(i omega_e,k t))``.
    reference_point : tuple
        The RAO's motion reference point [m] (x forward of Lpp/2, y port, z above baseline).
    meta : dict
        The sea description (spectrum, heading, spreading, speed, seed, band, RAO source).
    """

    omega: np.ndarray
    omega_e: np.ndarray
    heading: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    response: np.ndarray
    reference_point: tuple = (0.0, 0.0, 0.0)
    meta: dict = field(default_factory=dict)

    def elevation(self, times) -> np.ndarray:
        """Wave elevation [m] at the motion reference point at ``times`` [s]."""
        t = np.asarray(times, dtype=float)
        z = self.amplitude * np.exp(1j * self.phase)
        return np.real(np.exp(1j * np.multiply.outer(t, self.omega_e)) @ z)


def _spectrum_callable(spectrum):
    if callable(spectrum):
        return spectrum
    if isinstance(spectrum, tuple | list) and len(spectrum) == 2:
        return TableSpectrum(spectrum[0], spectrum[1], source="(omega, S) table")
    raise TypeError("spectrum must be a callable S(omega) [m^2 s] or an (omega, S) pair of arrays")


def default_band(spectrum, rao: RAO | None = None, lo_fraction: float = 5e-4, hi_fraction: float = 1e-3):
    """Frequency band [rad/s] for the components: the spectrum's energy quantiles, capped by the RAO.

    ``omega_lo`` leaves ``lo_fraction`` of m0 below it, ``omega_hi`` leaves ``hi_fraction`` above
    it, and is at most the RAO's highest tabulated frequency (H = 0 above it). A
    :class:`TableSpectrum` is searched within its own range.
    """
    spec = _spectrum_callable(spectrum)
    if isinstance(spec, TableSpectrum):
        w = np.linspace(max(spec.omega[0], 1e-4), spec.omega[-1], 20001)
    else:
        w = np.linspace(1e-3, 12.0, 24001)
    s = np.asarray(spec(w), dtype=float)
    if not np.all(np.isfinite(s)) or np.any(s < 0) or not np.any(s > 0):
        raise ValueError("spectrum: S(omega) must be finite, >= 0 and not zero everywhere on 0..12 rad/s")
    c = np.concatenate(([0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(w))))
    c /= c[-1]
    lo = float(np.interp(lo_fraction, c, w))
    hi = float(np.interp(1.0 - hi_fraction, c, w))
    if rao is not None:
        hi = min(hi, float(rao.omega[-1]))
    if not hi > lo:
        raise ValueError(f"component band {lo:.4g}..{hi:.4g} rad/s is empty (spectrum outside the RAO's frequencies)")
    return lo, hi


def sea_components(
    spectrum,
    rao: RAO,
    heading: float,
    speed: float = 0.0,
    spreading: float = 0.0,
    seed: int = 0,
    components: int = 300,
    band: tuple[float, float] | None = None,
    random_amplitudes: bool = False,
    g: float = G,
    outside: str = "nearest",
) -> MotionComponents:
    """Draw the K components of a sea and the ship's response to each (module docstring).

    Parameters
    ----------
    spectrum : callable or (omega, S)
        One-sided elevation spectrum S(omega) [m^2 s] of the wave frequency [rad/s], e.g.
        ``functools.partial(jonswap, hs=3.5, tp=9.0, gamma=3.3)``.
    rao : RAO
        The ship's transfer functions (decktow conventions).
    heading : float
        Mean wave heading beta [deg]: 180 head seas, 90 beam seas from starboard, 0 following.
    speed : float
        Ship speed U [m/s].
    spreading : float
        cos-2s exponent s [1]; 0 = long-crested.
    seed : int
        Seed of ``np.random.default_rng``.
    components : int
        K >= 200 (fewer make a record that looks periodic and misses the statistics).
    band : (float, float), optional
        [omega_lo, omega_hi] [rad/s]; default :func:`default_band`.
    random_amplitudes : bool
        Rayleigh amplitudes instead of deterministic ``sqrt(2 S d omega)``.
    """
    plan = sea_plan(spectrum, rao, heading, speed, spreading, components, band, random_amplitudes, g, outside)
    return draw_components(plan, seed)


@dataclass(frozen=True)
class SeaPlan:
    """What :func:`sea_components` computes without the seed: the checked inputs, the band and the RAO
    prepared at the ship speed. :func:`draw_components` draws a seed's components from it, with the same
    operations as :func:`sea_components` (which is ``draw_components(sea_plan(...), seed)``)."""

    spectrum: object
    rao: RAO
    response: object  # H(omega, heading) at the ship speed (RAO.interpolator)
    heading: float
    speed: float
    spreading: float
    components: int
    band: tuple[float, float]
    random_amplitudes: bool
    g: float


def sea_plan(
    spectrum,
    rao: RAO,
    heading: float,
    speed: float = 0.0,
    spreading: float = 0.0,
    components: int = 300,
    band: tuple[float, float] | None = None,
    random_amplitudes: bool = False,
    g: float = G,
    outside: str = "nearest",
) -> SeaPlan:
    """The seed-independent part of :func:`sea_components` (same parameters but the seed)."""
    K = int(components)
    if K < 200:
        raise ValueError(f"components = {K}: at least 200 (jittered) components are needed")
    for name, v in (("heading", heading), ("speed", speed), ("spreading", spreading)):
        if not math.isfinite(float(v)):
            raise ValueError(f"{name} = {v!r} is not finite")
    if spreading < 0:
        raise ValueError(f"spreading = {spreading!r}: must be >= 0")
    spec = _spectrum_callable(spectrum)
    lo, hi = band if band is not None else default_band(spec, rao)
    if not (0.0 < lo < hi):
        raise ValueError(f"band = ({lo}, {hi}): need 0 < omega_lo < omega_hi")
    response = rao.interpolator(speed, outside)
    return SeaPlan(spec, rao, response, heading, speed, spreading, K, (lo, hi), random_amplitudes, g)


def draw_components(plan: SeaPlan, seed: int) -> MotionComponents:
    """The components of :func:`sea_components` for ``seed``, from its seed-independent ``plan``."""
    K, (lo, hi), spec, heading, spreading = plan.components, plan.band, plan.spectrum, plan.heading, plan.spreading
    rng = np.random.default_rng(seed)
    jitter = rng.random(K)
    phase = rng.uniform(0.0, 2.0 * math.pi, K)
    v = rng.random(K)
    u_amp = rng.random(K)
    dw = (hi - lo) / K
    omega = lo + (np.arange(K) + jitter) * dw
    s = np.asarray(spec(omega), dtype=float)
    if not np.all(np.isfinite(s)) or np.any(s < 0):
        raise ValueError("spectrum: S(omega) must be finite and >= 0")
    var = 2.0 * s * dw
    amplitude = np.sqrt(-var * np.log1p(-u_amp)) if plan.random_amplitudes else np.sqrt(var)
    # direction quantiles: a golden-ratio sequence in frequency order (random start), so every run of
    # neighbouring frequencies spans the spreading evenly; jittered within +-1/(2K)
    u_dir = np.mod(v[0] + np.arange(K) * _GOLDEN + (v - 0.5) / K, 1.0)
    offsets = np.degrees(spreading_quantile(u_dir, spreading)) if spreading > 0 else np.zeros(K)
    beta = np.mod(float(heading) + offsets, 360.0)
    omega_e = encounter_frequency(omega, plan.speed, beta, plan.g)
    H = plan.response(omega, beta)
    response = H * (amplitude * np.exp(1j * phase))[:, None]
    rao = plan.rao
    meta = {
        "spectrum": repr(spec),
        "heading_deg": float(heading),
        "speed_m_per_s": float(plan.speed),
        "spreading_s": float(spreading),
        "seed": int(seed),
        "components": K,
        "band_rad_per_s": (lo, hi),
        "random_amplitudes": bool(plan.random_amplitudes),
        "rao": rao.name,
        "rao_source": rao.attrs.get("source", ""),
    }
    return MotionComponents(omega, omega_e, beta, amplitude, phase, response, rao.reference_point, meta)


def resolved_components(comp: MotionComponents, omega_max: float) -> tuple[MotionComponents, dict]:
    """The components whose encounter frequency a time step resolves, ``|omega_e| <= omega_max``, and
    what the others held: ``{"dropped": count, "fraction": (6,) their share of each motion's variance
    (sum |response|^2 / 2 over the dropped over all; 0 for a motion with no variance)}``. With nothing
    to drop ``comp`` itself is returned (the same table bit for bit)."""
    keep = np.abs(comp.omega_e) <= omega_max
    dropped = int(keep.size - np.count_nonzero(keep))
    if dropped == 0:
        return comp, {"dropped": 0, "fraction": np.zeros(len(DOFS))}
    var = 0.5 * np.abs(comp.response) ** 2
    total = var.sum(axis=0)
    fraction = np.divide(var[~keep].sum(axis=0), total, out=np.zeros(len(DOFS)), where=total > 0)
    kept = MotionComponents(
        comp.omega[keep],
        comp.omega_e[keep],
        comp.heading[keep],
        comp.amplitude[keep],
        comp.phase[keep],
        comp.response[keep],
        comp.reference_point,
        {**comp.meta, "dropped_components": dropped, "omega_e_max_rad_per_s": float(omega_max)},
    )
    return kept, {"dropped": dropped, "fraction": fraction}


def _exact(comp: MotionComponents, t0: float, dt: float, n: int, orders, chunk: int | None = None) -> np.ndarray:
    """Direct sums of the ``orders``-th derivatives at ``t0 + j dt``: (n, 6 len(orders)), chunked BLAS.

    Chunks of m rows (default about sqrt(n), which balances the m K cosines and sines of E against
    the C K exponentials of the chunk amplitudes); all chunks are one matrix product.
    """
    we = comp.omega_e
    A = comp.response
    coef = np.concatenate([A * ((1j * we) ** o)[:, None] for o in orders], axis=1)  # (K, q)
    q = coef.shape[1]
    m = int(chunk) if chunk else int(math.ceil(math.sqrt(n)))
    m = max(1, min(m, n))
    C = -(-n // m)
    arg = np.multiply.outer(np.arange(m) * dt, we)  # (m, K)
    E = np.concatenate((np.cos(arg), np.sin(arg)), axis=1)  # (m, 2K)
    tc = t0 + np.arange(C) * (m * dt)
    B = (np.exp(1j * np.multiply.outer(we, tc))[:, :, None] * coef[:, None, :]).reshape(we.size, C * q)
    out = E @ np.concatenate((B.real, -B.imag), axis=0)  # (m, C q): Re(E B) = cos Re(B) - sin Im(B)
    return out.reshape(m, C, q).transpose(1, 0, 2).reshape(C * m, q)[:n]


def _hermite_basis(s: np.ndarray) -> np.ndarray:
    """Quintic Hermite basis on [0, 1]: columns for f0, h f0', h^2 f0'', f1, h f1', h^2 f1''."""
    s2, s3 = s * s, s * s * s
    s4, s5 = s3 * s, s3 * s2
    return np.stack(
        (
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            0.5 * (s3 - 2.0 * s4 + s5),
        ),
        axis=1,
    )


def hermite_ratio(comp: MotionComponents, dt: float, n: int, rtol: float = 1e-10, max_ratio: int = 64) -> int:
    """Rows per interpolation interval R for :func:`table_from_components` (1 = direct sums).

    The quintic Hermite interpolant through f, f', f'' at both ends of an interval of length
    ``h = R dt`` errs by at most ``h^6 / 46080 max|f^(6)|`` (remainder ``f^(6)(xi) / 6!
    (t - t_i)^3 (t - t_i+1)^3``, and ``max (s (1 - s))^3 = 1/64``), with
    ``max|f^(6)| <= sum_k |A_k| |omega_e,k|^6``; for the rates one more factor |omega_e,k|. R is
    the largest integer <= ``max_ratio`` with both bounds <= ``rtol sum_k |A_k|`` for every dof
    (``sum_k |A_k|`` bounds the motion itself; for the rates the bound is taken relative to
    ``sum_k |A_k| max|omega_e|``).
    """
    w = np.abs(comp.omega_e)
    a = np.abs(comp.response)  # (K, 6)
    scale = a.sum(axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    wmax = max(float(w.max()), 1e-12)
    m6 = (a * (w**6)[:, None]).sum(axis=0) / scale
    m7 = (a * (w**7)[:, None]).sum(axis=0) / (scale * wmax)
    worst = float(np.maximum(m6, m7).max())
    for cand in range(int(max_ratio), 1, -1):
        if cand < n and (cand * dt) ** 6 / 46080.0 * worst <= rtol:
            return cand
    return 1


def table_from_components(
    comp: MotionComponents,
    t0: float,
    dt: float,
    n: int,
    method: str = "hermite",
    rtol: float = 1e-10,
    chunk: int | None = None,
) -> np.ndarray:
    """The motion table of ``comp`` at ``t0 + j dt``, j = 0..n-1: (n, 12) float64 (:data:`MOTION_COLUMNS`).

    ``method="direct"``: every row is the sum over the K components. The time axis is cut into C
    chunks of m rows; ``E[j, k] = exp(i omega_e,k j dt)`` is the same for every chunk and chunk c
    (start ``t_c``) has the amplitudes ``B_c[k] = exp(i omega_e,k t_c) [A_k, i omega_e,k A_k]``, so all
    chunks are one real matrix product ``[cos E, sin E] [Re B; -Im B]`` (BLAS), 4 n K 12 flops.

    ``method="hermite"`` (default): the same direct sums, of the motion and its first three
    derivatives, on every R-th row only (R from :func:`hermite_ratio` for ``rtol``); on the rows
    between, the quintic Hermite interpolant of the values (through f, f', f'' at the two
    neighbouring nodes) and of the rates (through f', f'', f'''). Node rows are the direct sums;
    every other row is within ``rtol sum_k |A_k|`` of them (a proven bound; the tests measure it).
    The interpolation weights depend only on a row's place in its interval, so all rows are one
    small matrix product (inner dimension 6 instead of K).
    """
    n = int(n)
    if n < 1 or not (dt > 0) or not math.isfinite(t0):
        raise ValueError(f"table: need n >= 1 (got {n}), dt > 0 (got {dt}) and a finite t0 (got {t0})")
    if method not in ("hermite", "direct"):
        raise ValueError(f"method = {method!r}: 'hermite' or 'direct'")
    R = hermite_ratio(comp, dt, n, rtol) if method == "hermite" else 1
    if R == 1:
        return np.ascontiguousarray(_exact(comp, t0, dt, n, (0, 1), chunk))
    h = R * dt
    ni = -(-(n - 1) // R)  # intervals
    D = _exact(comp, t0, h, ni + 1, (0, 1, 2, 3), chunk)  # (ni + 1, 24): f, f', f'', f'''
    W = _hermite_basis(np.arange(R) / R)  # (R, 6)
    f = D[:, 0:12]  # values, rates
    d1 = D[:, 6:18] * h  # h (rates, accelerations)
    d2 = D[:, 12:24] * (h * h)  # h^2 (accelerations, jerks)
    nodes = np.stack((f[:-1], d1[:-1], d2[:-1], f[1:], d1[1:], d2[1:]), axis=2)  # (ni, 12, 6)
    out = np.empty((ni * R + 1, 12))
    # (ni 12, 6) @ (6, R) -> [interval, column, row in interval], then swapped into the table's layout
    vals = nodes.reshape(ni * 12, 6) @ W.T
    out[:-1].reshape(ni, R, 12)[...] = vals.reshape(ni, 12, R).transpose(0, 2, 1)
    out[-1] = f[-1]
    return out[:n]


def motion_table(
    sea,
    rao: RAO | None = None,
    *,
    heading: float = 180.0,
    speed: float = 0.0,
    spreading: float = 0.0,
    seed: int = 0,
    components: int = 300,
    t0: float = 0.0,
    dt: float,
    n: int,
    band: tuple[float, float] | None = None,
    random_amplitudes: bool = False,
    method: str = "hermite",
    rtol: float = 1e-10,
) -> np.ndarray:
    """Ship motion at the motion reference point on a time grid: (n, 12) float64.

    Columns (:data:`MOTION_COLUMNS`): surge, sway, heave [m], roll, pitch, yaw [rad] (decktow axes:
    x forward, y port, z up; right-hand rotations about +x, +y, +z), then their time derivatives
    [m/s, rad/s], at times ``t0 + j dt``, j = 0..n-1. For RK4 with step h, ``dt = h / 2`` puts
    every stage time on a row.

    ``sea`` is either a spectrum (callable S(omega) [m^2 s] or (omega, S)), with ``rao`` and the
    keyword arguments of :func:`sea_components`, or a :class:`MotionComponents` (then ``rao`` and
    the sea keywords are ignored). Linear superposition: the angles are small rotations, the
    translations small displacements of the reference point in the frame moving at the mean speed.
    """
    if isinstance(sea, MotionComponents):
        comp = sea
    else:
        if rao is None:
            raise ValueError("motion_table: a spectrum needs an RAO")
        comp = sea_components(sea, rao, heading, speed, spreading, seed, components, band, random_amplitudes)
    return table_from_components(comp, t0, dt, n, method, rtol)


def motion_at(comp: MotionComponents, times, order: int = 0, block: int = 8192) -> np.ndarray:
    """The ``order``-th time derivative (0, 1, 2, 3) of the six motions at ``times`` [s]: (N, 6).

    ``Re(sum_k (i omega_e,k)^order response_k exp(i omega_e,k t))``, summed directly: for evenly
    spaced times (outputs) by the chunked products of :func:`table_from_components` (method
    "direct"), otherwise in blocks of exponentials. Units [m, rad] / s^order.
    """
    if order not in (0, 1, 2, 3):
        raise ValueError(f"order = {order!r}: 0 (motion), 1 (rate), 2 (acceleration) or 3")
    t = np.asarray(times, dtype=float).ravel()
    if t.size > 64:
        step = (t[-1] - t[0]) / (t.size - 1)
        if step > 0 and np.all(np.abs(np.diff(t) - step) <= 1e-9 * step):
            return np.ascontiguousarray(_exact(comp, float(t[0]), float(step), t.size, (order,)))
    coef = comp.response * ((1j * comp.omega_e) ** order)[:, None]
    out = np.empty((t.size, 6))
    for i in range(0, t.size, block):
        e = np.exp(1j * np.multiply.outer(t[i : i + block], comp.omega_e))
        out[i : i + block] = np.real(e @ coef)
    return out


def acceleration_at(comp: MotionComponents, times) -> np.ndarray:
    """Accelerations [m/s^2, rad/s^2] of surge, sway, heave, roll, pitch, yaw at ``times`` [s]: (N, 6)."""
    return motion_at(comp, times, order=2)


def spectral_stats(
    spectrum,
    rao: RAO,
    heading: float,
    speed: float = 0.0,
    spreading: float = 0.0,
    omega=None,
    directions: int = 181,
    g: float = G,
    outside: str = "nearest",
) -> dict:
    """Spectral standard deviation and zero-upcrossing period of each motion.

    ``m_n = integral integral omega_e^n |H(omega, beta)|^2 S(omega) D(beta - beta_mean) d beta d omega``
    over the wave frequency, with ``omega_e`` the encounter frequency, so m2 and Tz are those of the
    motion as the ship feels it (encounter domain) even where omega -> omega_e is multi-valued.
    ``std = sqrt(m0)``, ``Tz = 2 pi sqrt(m0 / m2)`` (Rice 1944).

    Parameters
    ----------
    omega : ndarray, optional
        Integration grid [rad/s]; default 8001 points from 1e-3 rad/s to the RAO's highest frequency
        (trapezoidal rule; 20001 points change the S-175's and the supply vessel's values by < 1e-5).
    directions : int
        Number of directions over +-90 deg for spreading (weights :func:`spreading_weights`).

    Returns
    -------
    dict
        ``{dof: {"std": sqrt(m0) [m or rad], "tz": Tz [s], "m0": m0, "m2": m2}}`` for :data:`DOFS`.
    """
    spec = _spectrum_callable(spectrum)
    w = np.linspace(1e-3, float(rao.omega[-1]), 8001) if omega is None else np.asarray(omega, dtype=float)
    s = np.asarray(spec(w), dtype=float)
    if spreading > 0:
        off = np.linspace(-90.0, 90.0, int(directions))
        wts = spreading_weights(off, spreading)
        keep = wts > 0
        off, wts = off[keep], wts[keep]
    else:
        off, wts = np.zeros(1), np.ones(1)
    acc0 = np.zeros((w.size, 6))
    acc2 = np.zeros((w.size, 6))
    for o, wt in zip(off, wts, strict=True):
        beta = np.mod(float(heading) + o, 360.0)
        H = rao.on_grid(w, beta, speed, outside=outside)
        resp = (H.real**2 + H.imag**2) * (wt * s)[:, None]
        we = encounter_frequency(w, speed, beta, g)
        acc0 += resp
        acc2 += resp * (we**2)[:, None]
    m0 = np.trapezoid(acc0, w, axis=0)
    m2 = np.trapezoid(acc2, w, axis=0)
    out = {}
    for i, d in enumerate(DOFS):
        tz = 2.0 * math.pi * math.sqrt(m0[i] / m2[i]) if m2[i] > 0 else math.nan
        out[d] = {"std": math.sqrt(m0[i]), "tz": tz, "m0": float(m0[i]), "m2": float(m2[i])}
    return out
