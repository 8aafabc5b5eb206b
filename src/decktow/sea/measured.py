"""Measured deck motion: read a CSV or NetCDF record and resample it onto the motion table's grid.

File layout
-----------
CSV: a header with ``time_s, surge_m, sway_m, heave_m, roll_deg, pitch_deg, yaw_deg`` (any order;
lines starting with ``#`` are comments) and optionally all six rate columns ``surge_m_per_s,
sway_m_per_s, heave_m_per_s, roll_deg_per_s, pitch_deg_per_s, yaw_deg_per_s``; one row per
sample. Angles may be given in radians instead (``roll_rad``, ``roll_rad_per_s``, ...). The values
are the motion of the point the record was taken at (the deck origin), in
decktow's axes (x forward, y port, z up; roll, pitch, yaw right-hand about +x, +y, +z).
NetCDF: one dimension ``time_s`` (a coordinate in s) and data variables with the same names as
the CSV columns.

Rules (each refusal is a ``ValueError`` naming the file, the column, the row and the rule)
---------------------------------------------------------------------------------------
1. Every value is a finite number.
2. time_s strictly increases.
3. The record covers the required span [t0, t0 + (n - 1) dt].
4. The sampling resolves the motion: the largest sample interval h_max must not exceed
   ``min(0.5 s, Tz_min / 10)``, with Tz_min the shortest mean zero-crossing period of the six
   records, ``2 pi std(x) / std(dx/dt)`` (dx/dt from the record's own interpolant). Ten samples
   per mean period keep the quintic spline's error of a sine below 1e-4 (the spline error is
   of order (omega h)^6 / 720, 8e-5 at omega h = 2 pi / 10); the 0.5 s cap (a 1 Hz Nyquist
   frequency, six samples per 3 s period, the shortest ship motion of interest) stops a slow-looking
   record from being accepted when it is an alias of a faster one. The rule does not use dt: the
   interpolant is smooth at any dt, and a record sampled more finely than the simulation step is
   resampled (its spline read at the stage times). That the step follows the record's motion is the
   model's rule (``decktow.model.compile.check_time_step``: Tz_min at least 10 steps; docs/sea.md).

Resampling: at the record's own sample times the samples themselves (and the given rates); between
them, without rates, a quintic interpolating spline (``scipy.interpolate.make_interp_spline``,
k = 5, not-a-knot) per column; the rate columns of the table are its derivative, so values and
rates are consistent and the acceleration (its second derivative) is continuous. With rate
columns, the cubic Hermite spline through values and rates (``CubicHermiteSpline``), whose
derivative matches the given rates at every sample.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicHermiteSpline, make_interp_spline

from .files import load_netcdf, utf8_text

__all__ = [
    "MeasuredMotion",
    "read_measured",
    "resample",
    "measured_table",
    "write_measured_csv",
    "TIME",
    "MAX_INTERVAL",
]

TIME = "time_s"
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
_UNIT = ("m", "m", "m", "deg", "deg", "deg")
MAX_INTERVAL = 0.5  # [s]
SAMPLES_PER_PERIOD = 10


@dataclass(frozen=True)
class MeasuredMotion:
    """A measured motion record in SI: ``values`` (N, 6) [m, rad], ``rates`` (N, 6) [m/s, rad/s] or None."""

    time: np.ndarray
    values: np.ndarray
    rates: np.ndarray | None
    source: str = ""
    columns: dict = field(default_factory=dict)  # dof -> column name used


def _column_names(dof: int, header) -> tuple[str, float, str | None, float]:
    """(value column, factor to SI, rate column or None, rate factor) for ``dof``."""
    d = DOFS[dof]
    if dof < 3:
        return f"{d}_m", 1.0, f"{d}_m_per_s", 1.0
    if f"{d}_deg" in header:
        return f"{d}_deg", math.pi / 180.0, f"{d}_deg_per_s", math.pi / 180.0
    return f"{d}_rad", 1.0, f"{d}_rad_per_s", 1.0


def _from_columns(src: str, header, get, rows) -> MeasuredMotion:
    if TIME not in header:
        raise ValueError(f"{src}: no column {TIME!r} (columns: {', '.join(header)})")
    t = get(TIME)
    vals, rates, cols = [], [], {}
    have_rates = []
    for i in range(6):
        vc, vf, rc, rf = _column_names(i, header)
        if vc not in header:
            alt = f"{DOFS[i]}_deg or {DOFS[i]}_rad" if i >= 3 else vc
            raise ValueError(f"{src}: no column {alt!r}; a record needs {TIME} and all six motions")
        vals.append(get(vc) * vf)
        cols[DOFS[i]] = vc
        have_rates.append(rc in header)
        if rc in header:
            rates.append(get(rc) * rf)
    if any(have_rates) and not all(have_rates):
        missing = [_column_names(i, header)[2] for i in range(6) if not have_rates[i]]
        raise ValueError(f"{src}: rate columns must be all six or none; missing {missing}")
    values = np.stack(vals, axis=1)
    rate_arr = np.stack(rates, axis=1) if all(have_rates) else None
    for name, arr in [(TIME, t[:, None])] + [(cols[d], values[:, [i]]) for i, d in enumerate(DOFS)]:
        bad = np.argwhere(~np.isfinite(arr))
        if bad.size:
            r = bad[0][0]
            raise ValueError(
                f"{src}: column {name}, row {rows[r]}: {float(arr[r, 0])!r} is not finite (rule: finite values)"
            )
    if rate_arr is not None:
        bad = np.argwhere(~np.isfinite(rate_arr))
        if bad.size:
            r, c = bad[0]
            name = _column_names(int(c), header)[2]
            raise ValueError(f"{src}: column {name}, row {rows[r]}: not finite (rule: finite values)")
    if t.size < 6:
        raise ValueError(f"{src}: {t.size} samples; at least 6 are needed for the quintic spline")
    dtt = np.diff(t)
    bad = np.flatnonzero(dtt <= 0.0)
    if bad.size:
        r = bad[0] + 1
        raise ValueError(
            f"{src}: column {TIME}, row {rows[r]}: {float(t[r])!r} s is not greater than the row before "
            f"({float(t[r - 1])!r} s) (rule: time strictly increasing)"
        )
    return MeasuredMotion(t, values, rate_arr, src, cols)


def read_measured(path) -> MeasuredMotion:
    """Read a measured motion record (CSV or NetCDF, module docstring) and check rules 1-2."""
    path = Path(path)
    src = str(path)
    if path.suffix.lower() == ".nc":
        ds = load_netcdf(path, f"a measured record: a NetCDF file with a {TIME!r} coordinate (docs/sea.md)")
        if TIME not in ds.coords and TIME not in ds:
            raise ValueError(f"{src}: no coordinate {TIME!r}")
        header = [TIME] + [str(v) for v in ds.data_vars]
        for v in ds.data_vars:
            if ds[v].dims != (TIME,):
                raise ValueError(f"{src}: variable {v!r} has dims {ds[v].dims}; expected ({TIME!r},)")

        def get(name):
            return np.asarray(ds[name].values, dtype=float)

        rows = list(range(ds.sizes[TIME]))  # NetCDF rows count from 0 (index along time_s)
        return _from_columns(src, header, get, rows)
    with utf8_text(path) as fh:
        lines = [(i + 1, ln) for i, ln in enumerate(fh) if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise ValueError(f"{src}: empty file")
    recs = list(csv.reader([ln for _, ln in lines]))
    header = [h.strip() for h in recs[0]]
    body = recs[1:]
    rows = [n for n, _ in lines[1:]]  # file line numbers
    index = {h: j for j, h in enumerate(header)}

    def get(name):
        j = index[name]
        out = np.empty(len(body))
        for r, rec in enumerate(body):
            try:
                out[r] = float(rec[j])
            except (IndexError, ValueError):
                cell = rec[j] if j < len(rec) else ""
                raise ValueError(f"{src}: column {name}, row {rows[r]}: {cell!r} is not a number") from None
        return out

    return _from_columns(src, header, get, rows)


def _tz(t: np.ndarray, x: np.ndarray, dx: np.ndarray) -> float:
    sx = float(np.std(x))
    sv = float(np.std(dx))
    return 2.0 * math.pi * sx / sv if sv > 0 and sx > 0 else math.inf


def resample(rec: MeasuredMotion, t0: float, dt: float, n: int, report: dict | None = None) -> np.ndarray:
    """The record on the table grid ``t0 + j dt``, j = 0..n-1: (n, 12) float64, SI.

    Columns as :data:`decktow.sea.synthesis.MOTION_COLUMNS`: surge, sway, heave [m], roll, pitch,
    yaw [rad], then their rates [m/s, rad/s]. Checks rules 3-4 (module docstring). A grid row at one
    of the record's sample times (within 1e-6 dt) holds that sample itself (and its rates, when the
    record has them), not the spline's value there: the replay is the record at its own times.
    ``report``: when given, filled with ``shortest_period_s`` (Tz_min of rule 4), ``shortest_period_column``,
    ``min_interval_s`` and ``max_interval_s`` (the record's sample intervals).
    """
    src = rec.source
    t = rec.time
    t_end = t0 + (n - 1) * dt
    if t[0] > t0 + 1e-9 * max(1.0, abs(t0)):
        raise ValueError(
            f"{src}: column {TIME}, first row: the record starts at {float(t[0])!r} s, after the required start "
            f"{float(t0)!r} s (rule: the record covers the run)"
        )
    if t[-1] < t_end - 1e-9 * max(1.0, abs(t_end)):
        raise ValueError(
            f"{src}: column {TIME}, last row: the record ends at {float(t[-1])!r} s, before the required end "
            f"{float(t_end)!r} s (rule: the record covers the run)"
        )
    if rec.rates is not None:
        splines = [CubicHermiteSpline(t, rec.values[:, i], rec.rates[:, i]) for i in range(6)]
    else:
        splines = [make_interp_spline(t, rec.values[:, i], k=5) for i in range(6)]
    derivs = [s.derivative() for s in splines]
    h = np.diff(t)
    hmax_i = int(np.argmax(h))
    hmax = float(h[hmax_i])
    tz = []
    for i in range(6):
        dx = rec.rates[:, i] if rec.rates is not None else derivs[i](t)
        tz.append(_tz(t, rec.values[:, i], dx))
    i_min = int(np.argmin(tz))
    limit = min(MAX_INTERVAL, tz[i_min] / SAMPLES_PER_PERIOD)
    if hmax > limit:
        raise ValueError(
            f"{src}: column {TIME}, row {hmax_i + 2}: sample interval {hmax:.6g} s > {limit:.6g} s "
            f"(rule: at most min({MAX_INTERVAL} s, Tz/{SAMPLES_PER_PERIOD}); the shortest mean period is "
            f"{tz[i_min]:.4g} s, column {rec.columns[DOFS[i_min]]})"
        )
    if report is not None:
        report.update(
            shortest_period_s=float(tz[i_min]),
            shortest_period_column=rec.columns[DOFS[i_min]],
            min_interval_s=float(h.min()),
            max_interval_s=hmax,
        )
    tg = t0 + np.arange(int(n)) * dt
    tg = np.clip(tg, t[0], t[-1])
    out = np.empty((tg.size, 12))
    for i in range(6):
        out[:, i] = splines[i](tg)
        out[:, 6 + i] = derivs[i](tg)
    # the rows at the record's own sample times: the samples themselves
    j = np.rint((t - t0) / dt)
    inside = (j >= 0) & (j < tg.size)
    k = np.flatnonzero(inside)
    rows = j[k].astype(np.int64)
    on = np.abs(tg[rows] - t[k]) <= 1e-6 * dt
    k, rows = k[on], rows[on]
    out[rows, :6] = rec.values[k]
    if rec.rates is not None:
        out[rows, 6:] = rec.rates[k]
    return out


def measured_table(path, t0: float, dt: float, n: int, report: dict | None = None) -> np.ndarray:
    """:func:`read_measured` then :func:`resample`: (n, 12) float64 on ``t0 + j dt``."""
    return resample(read_measured(path), t0, dt, n, report)


def write_measured_csv(path, time, values, rates=None, *, overwrite: bool = False) -> None:
    """Write a record in the CSV layout (angles in deg), atomically; ``values``, ``rates`` (N, 6) SI [m,
    rad]. An existing ``path`` is replaced only with ``overwrite``."""
    from ..io import atomic_write_text, refuse_existing

    refuse_existing(path, overwrite)
    t = np.asarray(time, dtype=float)
    v = np.asarray(values, dtype=float)
    cols = [TIME] + [f"{d}_{u}" for d, u in zip(DOFS, _UNIT, strict=True)]
    f = np.array([1.0, 1.0, 1.0, 180.0 / math.pi, 180.0 / math.pi, 180.0 / math.pi])
    data = [t[:, None], v * f]
    if rates is not None:
        cols += [f"{d}_{u}_per_s" for d, u in zip(DOFS, _UNIT, strict=True)]
        data.append(np.asarray(rates, dtype=float) * f)
    arr = np.concatenate(data, axis=1)
    lines = [",".join(cols)] + [",".join(repr(float(x)) for x in row) for row in arr]
    atomic_write_text(path, "\n".join(lines) + "\n")
