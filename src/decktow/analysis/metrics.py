"""Safety metrics of a traction run, computed from the result Dataset.

The Dataset contract (names users' scripts rely on):

- coordinate ``time`` [s] and element coordinates ``winch``, ``gear``, ``tire``, ``direction``
  (``longitudinal``, ``lateral``, ``vertical``), ``axis`` (``x``, ``y``, ``z``), ``dof``;
- data variables ``rope_tension`` (time, winch) [N], ``gear_force`` (time, gear) [N],
  ``tire_force`` (time, tire, direction) [N], ``tire_deflection`` (time, tire, direction) [m],
  ``sideslip`` / ``off_ground`` (time, tire) 0/1, ``capstan_slip`` (time, winch) 0/1,
  ``cg_position`` (time, axis) [m], ``cg_velocity``, ``euler_angles``, ``deck_motion``;
- rod systems: ``towbar_force`` (time, tow_bar, component) [N], ``towbar_length``, ``towbar_angle``
  (time, tow_bar), ``tractor_position``, ``tractor_velocity``, ``tractor_euler_angles`` (time, tractor,
  axis), ``tractor_speed``, ``drive_force`` (time, drive) [m/s], [N]; the ``tire`` and ``gear``
  coordinates then also hold the tractors', and ``tire_body`` / ``gear_body`` name each one's body;
- attributes ``format_version``, ``traction_start_s``, ``steady_start_s``, ``complete``, ``status``,
  ``scenario_name``, ``limits`` (JSON of the resolved ``[limits]``, SI; read by the verdict).

Element dimensions (``winch``, ``gear``, ``tire``, ``tractor``, ``tow_bar``, ``drive``, ``path``) are
present whenever the scenario has that element type, also with a single element (format version 2;
in version 1 ``tractor``, ``tow_bar`` and ``drive`` existed only with several elements).

Any variable may be absent (a tractor scenario has no ropes): the metrics that need it are then
omitted, never filled with zeros.

References
----------
../shared/papers/000_6729f3d8dd7ea967.txt, section 3: peak front rope force (Fig. 12), landing gear
force range after the self-balance stage (Fig. 13a), centroid displacement (Fig. 14a), maximum lateral
tire deformation and force (Figs. 20, 21), sideslip and off-ground intervals (Figs. 22, 23).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["FORMAT_VERSION", "intervals", "summary"]

#: Version of the output contract (README.md, "Output contract"), in the Dataset's ``format_version``
#: attribute and in the summary. 2: element dimensions are present even for one element.
FORMAT_VERSION = 3

TIME = "time"


def intervals(time: np.ndarray, flag: np.ndarray) -> list[list[float]]:
    """Contiguous intervals in which a 0/1 flag is set.

    Parameters
    ----------
    time : numpy.ndarray
        Sample times, 1-D, increasing [s].
    flag : numpy.ndarray
        Flag per sample, same shape as `time`; a sample is flagged when its value is > 0 (i.e. 1).

    Returns
    -------
    list of list of float
        One ``[t0, t1]`` pair per run of consecutive flagged samples [s], in time order. ``t0`` is the
        time of the first flagged sample of the run and ``t1`` the time of its last flagged sample, so
        a run of a single sample gives ``t0 == t1`` and the intervals are *not* widened by the output
        interval (use :func:`summary`'s ``*_time_s`` for durations). Empty list when no sample is
        flagged.

    Raises
    ------
    ValueError
        If `time` and `flag` are not 1-D arrays of the same length.

    Examples
    --------
    >>> intervals(np.array([0.0, 0.1, 0.2, 0.3, 0.4]), np.array([1, 0, 1, 1, 0]))
    [[0.0, 0.0], [0.2, 0.3]]
    """
    t = np.asarray(time, dtype=float)
    f = np.asarray(flag)
    if t.ndim != 1 or f.shape != t.shape:
        raise ValueError(f"time and flag must be 1-D of the same length, got {t.shape} and {f.shape}")
    on = np.zeros(t.size + 2, dtype=np.int8)
    on[1:-1] = f > 0
    edges = np.diff(on)
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1) - 1
    return [[float(t[i0]), float(t[i1])] for i0, i1 in zip(starts, ends, strict=True)]


def _finite_or_none(value: float) -> float | None:
    """``float(value)``, or None when it is NaN or infinite (keeps the summary strict JSON)."""
    v = float(value)
    return v if math.isfinite(v) else None


def _element_dim(da: xr.DataArray) -> str:
    """Name of the single non-time dimension of `da`."""
    others = [d for d in da.dims if d != TIME]
    if len(others) != 1:
        raise ValueError(f"{da.name!r}: expected exactly one dimension besides time, got {da.dims}")
    return others[0]


def _labels(da: xr.DataArray, dim: str) -> list[str]:
    """Coordinate values of `dim` as strings (indices when the dimension has no coordinate)."""
    return [str(v) for v in da[dim].values]


def _per_element(da: xr.DataArray):
    """Yield ``(label, samples along time)`` for each element of a (time, element) array."""
    dim = _element_dim(da)
    da = da.transpose(TIME, dim)
    values = np.asarray(da.values, dtype=float)
    for j, label in enumerate(_labels(da, dim)):
        yield label, values[:, j]


def _nanmax(x: np.ndarray) -> float | None:
    """Largest finite-comparable value, ignoring NaN; None when empty or all NaN."""
    if x.size == 0 or np.all(np.isnan(x)):
        return None
    return _finite_or_none(np.nanmax(x))


def _component(ds: xr.Dataset, name: str, direction: str) -> xr.DataArray | None:
    """``ds[name].sel(direction=direction)`` or None when the variable or direction is missing."""
    if name not in ds.data_vars or "direction" not in ds[name].dims:
        return None
    if "direction" not in ds[name].coords or direction not in ds[name]["direction"].values:
        return None
    return ds[name].sel(direction=direction, drop=True)


def _output_interval(time: np.ndarray) -> float:
    """Output sampling interval [s]: the median sample spacing, 0 for fewer than two samples."""
    if time.size < 2:
        return 0.0
    return float(np.median(np.diff(time)))


def _steady_mask(ds: xr.Dataset, time: np.ndarray) -> np.ndarray | None:
    """Samples of the steady stage, ``time >= steady_start_s``; None when the attribute is missing or
    no sample lies there."""
    start = ds.attrs.get("steady_start_s")
    if start is None or not math.isfinite(float(start)):
        return None
    mask = time >= float(start) - 1e-9
    return mask if mask.any() else None


def _towbar_metrics(force: xr.DataArray, steady: np.ndarray | None) -> dict[str, Any]:
    """Peak |force| and steady-stage amplitude (half the peak-to-peak) per tow bar and component,
    ``{tow_bar: {component: value}}``."""
    peaks: dict[str, dict[str, float | None]] = {}
    amps: dict[str, dict[str, float | None]] = {}
    for bar in force["tow_bar"].values:
        p, a = peaks.setdefault(str(bar), {}), amps.setdefault(str(bar), {})
        for label, x in _per_element(force.sel(tow_bar=bar, drop=True)):
            p[label] = _nanmax(np.abs(x))
            if steady is not None:
                xs = x[steady]
                a[label] = None if np.all(np.isnan(xs)) else _finite_or_none(0.5 * (np.nanmax(xs) - np.nanmin(xs)))
    out: dict[str, Any] = {"max_abs_towbar_force_N": peaks}
    if steady is not None:
        out["towbar_force_amplitude_N"] = amps
    return out


_REDUCTIONS = {
    "max": lambda time, x, dt: _nanmax(x),
    "max_abs": lambda time, x, dt: _nanmax(np.abs(x)),
    "min": lambda time, x, dt: None if _nanmax(-x) is None else -_nanmax(-x),
    "significant_amplitude": lambda time, x, dt: None if np.all(np.isnan(x)) else _finite_or_none(2.0 * np.nanstd(x)),
    "time_of_min": lambda time, x, dt: None if np.all(np.isnan(x)) else float(time[int(np.nanargmin(x))]),
    "strikes": lambda time, x, dt: [a for a, _ in intervals(time, x <= 0.0)],  # start of each touch
    "flag_time": lambda time, x, dt: float(np.count_nonzero(x > 0)) * dt,
    "flag_intervals": lambda time, x, dt: intervals(time, x),
    "first_flag_time": lambda time, x, dt: _first_flag_time(time, x),
}


def _first_flag_time(time: np.ndarray, flag: np.ndarray) -> float | None:
    """Time of the first flagged sample [s], or None when no sample is flagged."""
    on = np.flatnonzero(np.asarray(flag) > 0)
    return float(time[on[0]]) if on.size else None


def declared_summaries(ds: xr.Dataset, time: np.ndarray, dt: float) -> dict[str, Any]:
    """The summary entries that element blocks declare with their outputs (``Output.summaries``).

    Each is a dict {element: value} over the output's element dimension; an output the run lacks
    gives no entry.
    """
    from ..model.elements import BLOCKS

    out: dict[str, Any] = {}
    for blk in BLOCKS:
        for o in blk.OUTPUTS:
            if o.name not in ds.data_vars:
                continue
            for reduction, key, _ in o.summaries:
                out[key] = {label: _REDUCTIONS[reduction](time, x, dt) for label, x in _per_element(ds[o.name])}
    return out


def body_tracks(a) -> list[tuple[str, str, np.ndarray]]:
    """(body label, what, (n, 2) CG positions x, y in deck axes [m]) of the aircraft and every tractor of a
    run's :class:`~decktow.analysis.arrays.RunArrays` (the bodies whose variables it has)."""
    tracks = []
    if "cg_position" in a:
        xy = np.column_stack([a.series("cg_position", axis="x"), a.series("cg_position", axis="y")])
        tracks.append(("aircraft", "the aircraft's CG", xy))
    if "tractor_position" in a:
        ys = dict(a.columns("tractor_position", "tractor", axis="y"))
        for t, x in a.columns("tractor_position", "tractor", axis="x"):
            tracks.append((t, f"the CG of tractor {t}", np.column_stack([x, ys[t]])))
    return tracks


def deck_exits(a) -> list[tuple[str, str, tuple]]:
    """(body label, what, :func:`decktow.model.geometry.first_exit`) of each body whose CG leaves the deck's
    plan (the run's ``deck_plan`` attribute, :mod:`decktow.model.geometry`); [] without a plan."""
    if not a.attrs.get("deck_plan") or a.time.size == 0:
        return []
    from ..model.geometry import first_exit

    poly = [tuple(q) for q in json.loads(a.attrs["deck_plan"])]
    out = []
    for label, what, xy in body_tracks(a):
        hit = first_exit(poly, a.time, xy[:, 0], xy[:, 1])
        if hit is not None:
            out.append((label, what, hit))
    return out


def _off_deck_tracks(ds: xr.Dataset) -> list[str]:
    """A message for each body whose CG leaves the deck's plan: when, where, and how far out it gets."""
    from ..model.geometry import OFF_SHIP
    from .arrays import RunArrays

    a = RunArrays.from_dataset(ds)
    text = ds.attrs.get("deck_plan_source", "the deck's plan")
    return [
        f"{what} leaves {text} at t = {t:.2f} s at ({x:.1f}, {y:.1f}) m, up to {far:.1f} m outside: {OFF_SHIP}"
        for _, what, (t, x, y, far) in deck_exits(a)
    ]


def summary(ds: xr.Dataset) -> dict[str, Any]:
    """Safety metrics of one run, as a JSON-serialisable dict of plain Python values.

    Parameters
    ----------
    ds : xarray.Dataset
        Result Dataset following the contract in the module docstring.

    Returns
    -------
    dict
        Keys (each omitted when its source variable or attribute is absent):

        - ``max_rope_tension_N`` : {winch: float} peak of ``rope_tension`` [N].
        - ``time_of_max_rope_tension_s`` : {winch: float} time of that peak (first one on ties) [s].
        - ``max_abs_lateral_tire_force_N`` : {tire: float} peak of ``|tire_force|`` lateral [N].
        - ``max_abs_lateral_tire_deflection_m`` : {tire: float} peak of ``|tire_deflection|``
          lateral [m].
        - ``gear_force_range_N`` : {gear: [min, max]} of ``gear_force`` over ``time >=
          traction_start_s``, i.e. after the self-balance (settling) stage; over all samples when the
          attribute is missing or no sample lies there [N].
        - ``sideslip_intervals_s``, ``sliding_intervals_s``, ``off_ground_intervals_s`` : {tire: [[t0,
          t1], ...]} as returned by :func:`intervals` [s] (sideslip: lateral demand above mu_y Fn;
          sliding: in any direction).
        - ``sideslip_time_s``, ``sliding_time_s``, ``off_ground_time_s`` : {tire: float} number of flagged samples times
          the output interval (median sample spacing) [s].
        - ``cg_displacement_m`` : [dx, dy, dz] last minus first sample of ``cg_position``, in the
          order of the ``axis`` coordinate [m].
        - ``max_rope_tension_steady_N`` : {winch: float} peak rope tension over the steady stage
          (the winch paper's "traction stage" after the start surge) [N].
        - ``max_abs_cg_velocity_m_s`` : {axis: float} peak |cg_velocity| per deck axis [m/s].
        - ``max_abs_lateral_tire_force_steady_N`` : {tire: float} the same peak over the steady stage,
          ``time >= steady_start_s`` (rod paper section 4.3 quotes steady-stage peaks) [N].
        - ``warnings`` : [str] what of the run lies off the ship's deck (:mod:`decktow.model.geometry`):
          winch or tie-down deck fittings (attribute ``geometry_warnings``) and bodies whose CG leaves
          the deck's plan (attribute ``deck_plan``, with when and where): the run is outside the
          model's domain there; and what of the sea's motion is not used as given (attribute
          ``sea_warnings``: a measured record under a ramp, components the step does not resolve).
          Omitted when there is none.
        - ``max_abs_towbar_force_N`` : {tow_bar: {component: float}} peak |towbar_force| per tow bar
          and component (``longitudinal``, ``lateral`` in the towed body's axes, ``axial``) [N].
        - ``towbar_force_amplitude_N`` : same keys, half the peak-to-peak over the steady stage [N].
        - ``tractor_speed_steady_range_m_s`` : {drive: [min, max]} of ``tractor_speed`` over the
          steady stage, per drive (a drive is named after its tractor) [m/s].
        - ``capstan_slip`` : {winch: bool} whether the rope slipped on the capstan at any sample.
        - ``complete`` : bool, from the ``complete`` attribute.
        - ``status`` : str, ``complete``, ``overturned``, ``deck_penetration`` or ``diverged`` (attribute
          ``run_status``).
        - ``overturned`` : {body: float or None} time of the overturn stop [s] (attributes
          ``overturned_body``, ``overturned_time_s``).
        - ``min_stability_margin``, ``time_of_min_stability_margin_s`` : {body: float} (declared by the body
          block), ``hard_point_strikes`` : {hard_point: [t, ...]} start of each touch [s] (hard-point block).
        - ``final_time_s`` : float, last sample time [s].
        - ``format_version`` : int, :data:`FORMAT_VERSION` (always present).
        - ``verdict`` : the run judged against the limits in the ``limits`` attribute
          (:func:`decktow.analysis.criteria.verdict`): ``safe``, ``violations``, ``not_evaluated``,
          ``limits_source`` (always present).

        Peaks and ranges ignore NaN samples; a value that cannot be computed (all NaN, no samples) is
        None, so the dict stays strict JSON.
    """
    out: dict[str, Any] = {"format_version": FORMAT_VERSION}
    time = np.asarray(ds[TIME].values, dtype=float)

    if "rope_tension" in ds.data_vars:
        peaks: dict[str, float | None] = {}
        times: dict[str, float | None] = {}
        for label, x in _per_element(ds["rope_tension"]):
            peaks[label] = _nanmax(x)
            times[label] = None if peaks[label] is None else float(time[int(np.nanargmax(x))])
        out["max_rope_tension_N"] = peaks
        out["time_of_max_rope_tension_s"] = times

    for name, key in (
        ("tire_force", "max_abs_lateral_tire_force_N"),
        ("tire_deflection", "max_abs_lateral_tire_deflection_m"),
    ):
        lateral = _component(ds, name, "lateral")
        if lateral is not None:
            out[key] = {label: _nanmax(np.abs(x)) for label, x in _per_element(lateral)}

    if "gear_force" in ds.data_vars:
        gear = ds["gear_force"]
        start = ds.attrs.get("traction_start_s")
        if start is not None:
            after = time >= float(start)
            if after.any():
                gear = gear.isel({TIME: np.flatnonzero(after)})
        ranges: dict[str, list[float | None]] = {}
        for label, x in _per_element(gear):
            if x.size == 0 or np.all(np.isnan(x)):
                ranges[label] = [None, None]
            else:
                ranges[label] = [_finite_or_none(np.nanmin(x)), _finite_or_none(np.nanmax(x))]
        out["gear_force_range_N"] = ranges

    dt = _output_interval(time)
    for name in ("sideslip", "sliding", "off_ground"):
        if name in ds.data_vars:
            runs: dict[str, list[list[float]]] = {}
            durations: dict[str, float] = {}
            for label, x in _per_element(ds[name]):
                runs[label] = intervals(time, x)
                durations[label] = float(np.count_nonzero(x > 0)) * dt
            out[f"{name}_intervals_s"] = runs
            out[f"{name}_time_s"] = durations

    if "cg_position" in ds.data_vars and ds.sizes.get(TIME, 0) > 0:
        cg = ds["cg_position"]
        cg = cg.transpose(TIME, _element_dim(cg))
        out["cg_displacement_m"] = [_finite_or_none(v) for v in (cg.values[-1] - cg.values[0])]

    steady = _steady_mask(ds, time)
    if "rope_tension" in ds.data_vars and steady is not None:
        out["max_rope_tension_steady_N"] = {label: _nanmax(x[steady]) for label, x in _per_element(ds["rope_tension"])}
    if "cg_velocity" in ds.data_vars:
        out["max_abs_cg_velocity_m_s"] = {label: _nanmax(np.abs(x)) for label, x in _per_element(ds["cg_velocity"])}
    lateral = _component(ds, "tire_force", "lateral")
    if lateral is not None and steady is not None:
        out["max_abs_lateral_tire_force_steady_N"] = {
            label: _nanmax(np.abs(x[steady])) for label, x in _per_element(lateral)
        }

    if "towbar_force" in ds.data_vars:
        out.update(_towbar_metrics(ds["towbar_force"], steady))

    if "tractor_speed" in ds.data_vars and steady is not None:
        speed_ranges: dict[str, list[float | None]] = {}
        for label, x in _per_element(ds["tractor_speed"]):
            v = x[steady]
            if np.all(np.isnan(v)):
                speed_ranges[label] = [None, None]
            else:
                speed_ranges[label] = [_finite_or_none(np.nanmin(v)), _finite_or_none(np.nanmax(v))]
        out["tractor_speed_steady_range_m_s"] = speed_ranges

    if "capstan_slip" in ds.data_vars:
        out["capstan_slip"] = {label: bool(np.any(x > 0)) for label, x in _per_element(ds["capstan_slip"])}

    out.update(declared_summaries(ds, time, dt))

    if "complete" in ds.attrs:
        out["complete"] = bool(int(ds.attrs["complete"]))
    if "run_status" in ds.attrs:
        out["status"] = str(ds.attrs["run_status"])
    if "body" in ds.coords:
        tipped = ds.attrs.get("overturned_body")
        out["overturned"] = {
            str(b): (float(ds.attrs["overturned_time_s"]) if str(b) == tipped else None) for b in ds["body"].values
        }

    if time.size > 0:
        out["final_time_s"] = float(time[-1])
    warnings = [str(w) for w in json.loads(ds.attrs.get("geometry_warnings") or "[]")] + _off_deck_tracks(ds)
    warnings += [str(w) for w in json.loads(ds.attrs.get("sea_warnings") or "[]")]  # a ramped record, a dropped tail
    if warnings:
        out["warnings"] = warnings

    from .criteria import verdict

    out["verdict"] = verdict(ds, out)
    return out
