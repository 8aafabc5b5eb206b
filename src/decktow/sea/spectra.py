"""Wave spectra and directional spreading (DNV-RP-C205 section 3.5).

All spectra are one-sided wave-elevation spectra in angular frequency: S(omega) [m^2 s] with
``integral S d omega = m0 = sigma_zeta^2`` and, for the parametric forms, ``Hs = 4 sqrt(m0)``.

References
----------
DNV-RP-C205 (2010, rev. 2014), *Environmental conditions and environmental loads*, section 3.5.5
(Pierson-Moskowitz and JONSWAP spectra) and 3.5.8 (directional spreading).
ITTC (1978), *Report of the Seakeeping Committee*, 15th ITTC: the two-parameter spectrum.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from scipy.special import gammaln

__all__ = [
    "pierson_moskowitz",
    "bretschneider",
    "jonswap",
    "ittc",
    "read_spectrum_csv",
    "tabulated",
    "TableSpectrum",
    "spectral_moment",
    "cos2s",
    "spreading_weights",
    "spreading_quantile",
]


def _check_positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return value


def _parametric_args(hs, tp, gamma=None) -> tuple[float, float, float | None]:
    """The arguments of the Pierson-Moskowitz and JONSWAP spectra as floats, checked: ``gamma`` (when
    given) within 1..10, then ``hs`` and ``tp`` finite and > 0 (ValueError naming the first bad one)."""
    if gamma is not None:
        gamma = float(gamma)
        if not math.isfinite(gamma) or not 1.0 <= gamma <= 10.0:
            raise ValueError(f"gamma = {gamma!r}: must be within 1..10 (DNV-RP-C205 gives 1..7)")
    return _check_positive("hs", hs), _check_positive("tp", tp), gamma


def _pm(w: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """The Pierson-Moskowitz spectrum at ``w`` of checked arguments (:func:`pierson_moskowitz`)."""
    wp = 2.0 * math.pi / tp
    out = np.zeros_like(w)
    pos = w > 0.0
    wr = w[pos]
    out[pos] = 5.0 / 16.0 * hs**2 * wp**4 * wr**-5 * np.exp(-1.25 * (wr / wp) ** -4)
    return out


def pierson_moskowitz(omega, hs, tp):
    """Pierson-Moskowitz (Bretschneider, ISSC) spectrum.

    ``S(omega) = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega / omega_p)^-4)``,
    ``omega_p = 2 pi / Tp``.

    Parameters
    ----------
    omega : array_like
        Wave (absolute) angular frequency omega [rad/s]; values <= 0 give 0.
    hs : float
        Significant wave height Hs [m].
    tp : float
        Spectral peak period Tp [s].

    Returns
    -------
    ndarray
        S(omega) [m^2 s].

    References
    ----------
    DNV-RP-C205, section 3.5.5.1, Eq. 3.5.5.1 (the two-parameter Pierson-Moskowitz form, also
    called Bretschneider or ISSC spectrum).
    """
    hs, tp, _ = _parametric_args(hs, tp)
    return _pm(np.asarray(omega, dtype=float), hs, tp)


bretschneider = pierson_moskowitz


def jonswap(omega, hs, tp, gamma=3.3):
    """JONSWAP spectrum in the DNV-RP-C205 form.

    ``S_J(omega) = A_gamma S_PM(omega) gamma^exp(-0.5 ((omega - omega_p) / (sigma omega_p))^2)``

    with ``S_PM`` the Pierson-Moskowitz spectrum (:func:`pierson_moskowitz`), the normalising factor
    ``A_gamma = 1 - 0.287 ln(gamma)`` and the spectral width ``sigma = 0.07`` for
    ``omega <= omega_p``, ``0.09`` for ``omega > omega_p``. ``A_gamma`` is DNV's approximate
    normalisation: m0 / (Hs^2 / 16) = 1.000, 0.998, 1.002, 1.000 and 0.982 for gamma = 1, 2, 3.3, 5
    and 7 (measured, tests/sea/test_sea_spectra.py); gamma = 1 is Pierson-Moskowitz.

    Parameters
    ----------
    omega : array_like
        omega [rad/s].
    hs : float
        Hs [m].
    tp : float
        Tp [s].
    gamma : float
        Peak enhancement factor gamma [1]; DNV-RP-C205 gives 1 <= gamma <= 7 (3.3 the mean
        JONSWAP value).

    Returns
    -------
    ndarray
        S(omega) [m^2 s].

    References
    ----------
    DNV-RP-C205, section 3.5.5.2, Eqs. 3.5.5.2-3.5.5.3.
    """
    hs, tp, gamma = _parametric_args(hs, tp, gamma)
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    sigma = np.where(w <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    return (1.0 - 0.287 * math.log(gamma)) * _pm(w, hs, tp) * peak


def ittc(omega, hs, t1):
    """ITTC two-parameter spectrum (Hs, mean period T1).

    ``S(omega) = A omega^-5 exp(-B omega^-4)``, ``A = 173 Hs^2 / T1^4``, ``B = 691 / T1^4``
    (SI: Hs [m], T1 [s]), with ``T1 = 2 pi m0 / m1`` the mean period. It is the
    Pierson-Moskowitz spectrum with ``Tp = 1.296 T1``; ``m0 = A / (4 B) = 0.0626 Hs^2``.

    Parameters
    ----------
    omega : array_like
        omega [rad/s].
    hs : float
        Hs [m].
    t1 : float
        Mean (centroid) wave period T1 [s].

    Returns
    -------
    ndarray
        S(omega) [m^2 s].

    References
    ----------
    15th ITTC (1978), Seakeeping Committee report; DNV-RP-C205 section 3.5.5.1 (T1 = 0.772 Tp for
    Pierson-Moskowitz).
    """
    hs = _check_positive("hs", hs)
    t1 = _check_positive("t1", t1)
    w = np.asarray(omega, dtype=float)
    out = np.zeros_like(w)
    pos = w > 0.0
    wr = w[pos]
    out[pos] = 173.0 * hs**2 / t1**4 * wr**-5 * np.exp(-691.0 / t1**4 * wr**-4)
    return out


class TableSpectrum:
    """A tabulated spectrum S(omega), linear between points and zero outside the table.

    Callable: ``spec(omega) -> S [m^2 s]``. ``omega`` [rad/s] and ``s`` [m^2 s] are the table.
    """

    def __init__(self, omega, s, source: str = "table"):
        self.omega = np.asarray(omega, dtype=float)
        self.s = np.asarray(s, dtype=float)
        self.source = source
        _check_table(self.omega, self.s, source)

    def __call__(self, omega):
        return tabulated(omega, self.omega, self.s)

    def __repr__(self) -> str:
        w = self.omega
        return f"TableSpectrum({self.source!r}, {w.size} points, {w[0]:.4g}..{w[-1]:.4g} rad/s)"


def _check_table(omega: np.ndarray, s: np.ndarray, source: str, rows=None) -> None:
    rows = rows if rows is not None else list(range(1, omega.size + 1))
    if omega.ndim != 1 or omega.shape != s.shape:
        raise ValueError(f"{source}: omega and S must be 1-D arrays of the same length")
    if omega.size < 3:
        raise ValueError(f"{source}: {omega.size} rows; a spectrum table needs at least 3")
    for name, col in (("omega_rad_per_s", omega), ("s_m2_s", s)):
        bad = np.flatnonzero(~np.isfinite(col))
        if bad.size:
            raise ValueError(f"{source}: column {name}, row {rows[bad[0]]}: {col[bad[0]]!r} is not a finite number")
    bad = np.flatnonzero(omega < 0.0)
    if bad.size:
        raise ValueError(f"{source}: column omega_rad_per_s, row {rows[bad[0]]}: {omega[bad[0]]!r} < 0 rad/s")
    bad = np.flatnonzero(np.diff(omega) <= 0.0)
    if bad.size:
        i = bad[0] + 1
        raise ValueError(
            f"{source}: column omega_rad_per_s, row {rows[i]}: {omega[i]!r} is not greater than the row before "
            f"({omega[i - 1]!r}); frequencies must be strictly increasing"
        )
    bad = np.flatnonzero(s < 0.0)
    if bad.size:
        i = bad[0]
        raise ValueError(f"{source}: column s_m2_s, row {rows[i]}: {s[i]!r} < 0; a spectrum is never negative")
    if not np.any(s > 0.0):
        raise ValueError(f"{source}: column s_m2_s is zero everywhere; the table holds no wave energy")


def tabulated(omega, table_omega, table_s):
    """A spectrum table evaluated at ``omega`` [rad/s]: linear between points, 0 outside [m^2 s]."""
    return np.interp(np.asarray(omega, dtype=float), table_omega, table_s, left=0.0, right=0.0)


def read_spectrum_csv(path) -> TableSpectrum:
    """Read a spectrum table from a CSV file.

    Layout: a header line with the columns ``omega_rad_per_s`` (wave angular frequency [rad/s]) and
    ``s_m2_s`` (one-sided elevation spectrum [m^2 s]), in any order (other columns are ignored), then
    one row per frequency; lines starting with ``#`` are comments. Rules (refused with a
    ``ValueError`` naming the file, column, row and rule): at least 3 rows, every value a finite
    number, omega >= 0 and strictly increasing, S >= 0 and not zero everywhere. Rows are counted as
    file lines (the header is line 1 when there are no comments).

    Returns
    -------
    TableSpectrum
        Callable S(omega), linear between the rows and zero outside them.
    """
    path = Path(path)
    src = str(path)
    from .files import utf8_text

    with utf8_text(path) as fh:
        lines = [(i + 1, line) for i, line in enumerate(fh) if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise ValueError(f"{src}: empty file; expected a header omega_rad_per_s,s_m2_s and rows")
    reader = csv.reader([line for _, line in lines])
    header = [h.strip() for h in next(reader)]
    for col in ("omega_rad_per_s", "s_m2_s"):
        if col not in header:
            raise ValueError(f"{src}: line {lines[0][0]}: no column {col!r} in the header {header}")
    iw, is_ = header.index("omega_rad_per_s"), header.index("s_m2_s")
    omega, s, rows = [], [], []
    for (lineno, _), rec in zip(lines[1:], reader, strict=True):
        vals = []
        for name, j in (("omega_rad_per_s", iw), ("s_m2_s", is_)):
            try:
                vals.append(float(rec[j]))
            except (IndexError, ValueError):
                cell = rec[j] if j < len(rec) else ""
                raise ValueError(f"{src}: column {name}, row {lineno}: {cell!r} is not a number") from None
        omega.append(vals[0])
        s.append(vals[1])
        rows.append(lineno)
    omega_a, s_a = np.array(omega), np.array(s)
    _check_table(omega_a, s_a, src, rows)
    return TableSpectrum(omega_a, s_a, source=src)


def spectral_moment(omega, s, n: int = 0) -> float:
    """``m_n = integral omega^n S(omega) d omega`` by the trapezoidal rule on the grid ``omega``.

    Parameters
    ----------
    omega : ndarray
        Increasing grid [rad/s].
    s : ndarray
        S(omega) on the grid [m^2 s] (or a response spectrum).
    n : int
        Order of the moment.
    """
    w = np.asarray(omega, dtype=float)
    return float(np.trapezoid(w**n * np.asarray(s, dtype=float), w))


def _cos2s_norm(s: float) -> float:
    # Gamma(s + 1) / (sqrt(pi) Gamma(s + 1/2)), in logs for large s
    return math.exp(gammaln(s + 1.0) - gammaln(s + 0.5)) / math.sqrt(math.pi)


def cos2s(theta, s):
    """cos-2s directional spreading density about the mean direction [1/rad].

    ``D(theta) = Gamma(s + 1) / (sqrt(pi) Gamma(s + 1/2)) cos^(2 s)(theta)`` for
    ``|theta| <= pi/2``, 0 outside, so that ``integral D d theta = 1``. ``theta`` [rad] is the
    direction relative to the mean wave direction. This is DNV-RP-C205's ``cos^n`` with
    ``n = 2 s`` (DNV: n = 2-4 for wind sea, n >= 6 for swell). ``s = 0`` is long-crested in
    decktow (every component in the mean direction) and has no density: use
    :func:`spreading_weights`, which returns weight 1 on the mean direction.

    References
    ----------
    DNV-RP-C205, section 3.5.8.4, Eq. 3.5.8.4 (with n = 2 s).
    """
    s = float(s)
    if not math.isfinite(s) or s <= 0.0:
        raise ValueError(f"spreading s = {s!r}: the density needs s > 0 (s = 0 is long-crested)")
    th = np.asarray(theta, dtype=float)
    c = np.cos(th)
    return np.where(np.abs(th) <= 0.5 * math.pi, _cos2s_norm(s) * np.clip(c, 0.0, None) ** (2.0 * s), 0.0)


def spreading_weights(offsets_deg, s):
    """Discrete direction weights about the mean direction, summing to 1.

    Each direction ``offsets_deg[i]`` [deg] (relative to the mean, an evenly spaced grid) gets
    ``w_i = D(theta_i) / sum_j D(theta_j)`` with D from :func:`cos2s`. ``s = 0``
    (long-crested) gives weight 1 to the offset nearest 0 and 0 to all others.

    Returns
    -------
    ndarray
        Weights [1], ``sum = 1``.
    """
    off = np.asarray(offsets_deg, dtype=float)
    s = float(s)
    if not math.isfinite(s) or s < 0.0:
        raise ValueError(f"spreading s = {s!r}: must be >= 0")
    w = np.zeros(off.shape)
    if s == 0.0:
        w.flat[np.argmin(np.abs(off))] = 1.0
        return w
    d = cos2s(np.radians(off), s)
    total = d.sum()
    if total <= 0.0:
        raise ValueError("spreading_weights: no offset within +-90 deg of the mean direction")
    return d / total


def spreading_quantile(u, s):
    """Inverse of the cos-2s distribution function: offsets [rad] with cumulative probability ``u``.

    ``u`` in [0, 1]; ``s = 0`` gives 0 (long-crested). Computed from the CDF tabulated on 2001
    points over [-pi/2, pi/2] (exact at the ends and the centre, linear between).
    """
    u = np.asarray(u, dtype=float)
    s = float(s)
    if s == 0.0:
        return np.zeros_like(u)
    th = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 2001)
    d = cos2s(th, s)
    cdf = np.concatenate(([0.0], np.cumsum(0.5 * (d[1:] + d[:-1]) * np.diff(th))))
    cdf /= cdf[-1]
    return np.interp(u, cdf, th)
