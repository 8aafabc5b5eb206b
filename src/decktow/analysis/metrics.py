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
Nan et al. 2025 (the winch paper), Aerospace 12(7):579, section 3: peak front rope force (Fig. 12), landing gear
force range after the self-balance stage (Fig. 13a), centroid displacement (Fig. 14a), maximum lateral
tire deformation and force (Figs. 20, 21), sideslip and off-ground intervals (Figs. 22, 23).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["FORMAT_VERSION", "REDUCTIONS", "intervals", "summary"]

#: Version of the output contract (docs/reference/outputs.md), in the Dataset's ``format_version``
#: attribute and in the summary. 2: element dimensions are present even for one element. 4: CF-1.10 (the
#: six deck and ship motions as translation and rotation variables, CF time, UDUNITS units).
FORMAT_VERSION = 4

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


def _nanmax(x: np.ndarray) -> float | None:
    """Largest finite-comparable value, ignoring NaN; None when empty or all NaN."""
    if x.size == 0 or np.all(np.isnan(x)):
        return None
    return _finite_or_none(np.nanmax(x))


def _nanmin(x: np.ndarray) -> float | None:
    """Smallest value, ignoring NaN; None when empty or all NaN."""
    return None if _nanmax(-x) is None else -_nanmax(-x)


def _time_of(time: np.ndarray, x: np.ndarray, arg) -> float | None:
    """Time of the sample ``arg`` (np.nanargmax, np.nanargmin) picks, the first on ties; None when empty or all NaN."""
    return None if x.size == 0 or np.all(np.isnan(x)) else float(time[int(arg(x))])


def _range(x: np.ndarray) -> list[float | None]:
    """``[min, max]`` ignoring NaN; ``[None, None]`` when empty or all NaN."""
    if x.size == 0 or np.all(np.isnan(x)):
        return [None, None]
    return [_finite_or_none(np.nanmin(x)), _finite_or_none(np.nanmax(x))]


def _first_flag_time(time: np.ndarray, flag: np.ndarray) -> float | None:
    """Time of the first flagged sample [s], or None when no sample is flagged."""
    on = np.flatnonzero(np.asarray(flag) > 0)
    return float(time[on[0]]) if on.size else None


def snatch_peaks(x: np.ndarray) -> list[float]:
    """The peak of each loaded run of a tension-only link that follows a slack one: the snatch loads.

    A sample is slack when its tension is <= 0 (NaN samples count as neither). Each maximal run of
    loaded samples (tension > 0) that starts right after a slack sample gives its largest tension [N],
    in time order: the load of the jerk when the link tightens again. A link that never goes slack,
    or is slack to the end, gives [].
    """
    x = np.asarray(x, dtype=float)
    loaded, slack = x > 0.0, x <= 0.0
    out, k, n = [], 1, x.size
    while k < n:
        if loaded[k] and slack[k - 1]:
            end = k
            while end < n and loaded[end]:
                end += 1
            out.append(float(np.max(x[k:end])))
            k = end
        else:
            k += 1
    return out


#: the reductions a :class:`decktow.elements.Summary` names: f(time, samples, output interval)
REDUCTIONS = {
    "max": lambda time, x, dt: _nanmax(x),
    "max_abs": lambda time, x, dt: _nanmax(np.abs(x)),
    "min": lambda time, x, dt: _nanmin(x),
    "time_of_max": lambda time, x, dt: None if _nanmax(x) is None else _time_of(time, x, np.nanargmax),
    "time_of_min": lambda time, x, dt: _time_of(time, x, np.nanargmin),
    "range": lambda time, x, dt: _range(x),
    "half_range": lambda time, x, dt: (
        None if np.all(np.isnan(x)) else _finite_or_none(0.5 * (np.nanmax(x) - np.nanmin(x)))
    ),
    "significant_amplitude": lambda time, x, dt: None if np.all(np.isnan(x)) else _finite_or_none(2.0 * np.nanstd(x)),
    "change": lambda time, x, dt: _finite_or_none(x[-1] - x[0]),
    "any_flag": lambda time, x, dt: bool(np.any(x > 0)),
    "strikes": lambda time, x, dt: [a for a, _ in intervals(time, x <= 0.0)],  # start of each touch
    "flag_time": lambda time, x, dt: float(np.count_nonzero(x > 0)) * dt,
    "flag_intervals": lambda time, x, dt: intervals(time, x),
    "first_flag_time": lambda time, x, dt: _first_flag_time(time, x),
    "flag_fraction": lambda time, x, dt: float(np.count_nonzero(x > 0)) / x.size if x.size else None,
    "snatch_peaks": lambda time, x, dt: snatch_peaks(x),
    "max_snatch": lambda time, x, dt: max(snatch_peaks(x), default=None),
}
_NEEDS_SAMPLES = {"change"}  # reductions whose entry a run without samples omits


def _output_interval(time: np.ndarray) -> float:
    """Output sampling interval [s]: the median sample spacing, 0 for fewer than two samples."""
    if time.size < 2:
        return 0.0
    return float(np.median(np.diff(time)))


def _windows(ds: xr.Dataset, time: np.ndarray) -> dict:
    """The samples of each summary window (:class:`decktow.elements.Summary`): a boolean mask,
    or None when the window has no sample (its entries are omitted)."""
    every = np.ones(time.size, dtype=bool)
    traction = every
    start = ds.attrs.get("traction_start_s")
    if start is not None and (time >= float(start)).any():
        traction = time >= float(start)
    steady = None
    start = ds.attrs.get("steady_start_s")
    if start is not None and math.isfinite(float(start)) and (time >= float(start) - 1e-9).any():
        steady = time >= float(start) - 1e-9
    return {None: every, "traction": traction, "steady": steady}


def _selected(da: xr.DataArray, select: tuple) -> xr.DataArray | None:
    """``da`` at the components of ``select`` ((dimension, label) pairs); None when it lacks one."""
    for dim, label in select:
        if dim not in da.dims or dim not in da.coords or label not in da[dim].values:
            return None
        da = da.sel({dim: label}, drop=True)
    return da


def _reduced(da: xr.DataArray, o, s, time: np.ndarray, mask: np.ndarray, dt: float):
    """The summary ``s`` of output ``o`` (its DataArray ``da``): {element: value}, nested per further
    dimension ({element: {component: value}}), or a list in element order (``s.as_list``)."""
    order = [d for d in (o.dim, o.component) if d in da.dims]
    dims = order + [d for d in da.dims if d != TIME and d not in order]
    if not dims:
        raise ValueError(f"{da.name!r}: expected a dimension besides time, got {da.dims}")
    da = da.transpose(TIME, *dims)
    values = np.asarray(da.values, dtype=float)[mask]
    t, fn = time[mask], REDUCTIONS[s.reduction]

    def per(v: np.ndarray, rest: list):
        labels = [str(x) for x in da[rest[0]].values]
        if len(rest) == 1:
            return {label: fn(t, v[:, j], dt) for j, label in enumerate(labels)}
        return {label: per(v[:, j], rest[1:]) for j, label in enumerate(labels)}

    out = per(values, dims)
    return list(out.values()) if s.as_list else out


def declared_summaries(ds: xr.Dataset, time: np.ndarray, dt: float) -> dict[str, Any]:
    """The summary entries the element blocks declare with their outputs (``Output.summaries``), in
    block and declaration order; an output the run lacks, a component it lacks or a window without
    samples gives no entry."""
    from ..elements import BLOCKS

    windows = _windows(ds, time)
    out: dict[str, Any] = {}
    for blk in BLOCKS:
        for o in blk.OUTPUTS:
            if o.name not in ds.data_vars:
                continue
            for s in o.summaries:
                da, mask = _selected(ds[o.name], s.select), windows[s.window]
                if da is None or mask is None or (s.reduction in _NEEDS_SAMPLES and not time.size):
                    continue
                out[s.key] = _reduced(da, o, s, time, mask, dt)
    return out


def _off_deck_tracks(ds: xr.Dataset) -> list[str]:
    """A message for each body whose CG leaves the deck's plan: when, where, and how far out it gets."""
    from ..elements.geometry import OFF_SHIP
    from .arrays import RunArrays, deck_exits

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
        ``format_version`` (:data:`FORMAT_VERSION`, always present); the entries the element blocks
        declare with their outputs (:class:`decktow.elements.Summary`, in block order; the output
        contract, docs/reference/outputs.md, lists them), each omitted when its output is absent; and
        from the attributes:

        - ``complete`` : bool; ``status`` : str, ``complete``, ``overturned``, ``deck_penetration`` or
          ``diverged`` (attribute ``run_status``);
        - ``overturned`` : {body: float or None} time of the overturn stop [s] (attributes
          ``overturned_body``, ``overturned_time_s``);
        - ``final_time_s`` : float, last sample time [s];
        - ``warnings`` : [str] what of the run lies off the ship's deck (:mod:`decktow.elements.geometry`):
          winch or tie-down deck fittings (attribute ``geometry_warnings``) and bodies whose CG leaves
          the deck's plan (attribute ``deck_plan``, with when and where): the run is outside the
          model's domain there; and what of the sea's motion is not used as given (attribute
          ``sea_warnings``: a measured record under a ramp, components the step does not resolve).
          Omitted when there is none;
        - ``verdict`` : the run judged against the limits in the ``limits`` attribute
          (:func:`decktow.analysis.criteria.verdict`): ``safe``, ``violations``, ``not_evaluated``,
          ``limits_source`` (always present).

        Peaks and ranges ignore NaN samples; a value that cannot be computed (all NaN, no samples) is
        None, so the dict stays strict JSON.
    """
    out: dict[str, Any] = {"format_version": FORMAT_VERSION}
    from .arrays import time_seconds

    time = time_seconds(ds)
    out.update(declared_summaries(ds, time, _output_interval(time)))
    from .fatigue import summary_entries

    fatigue = summary_entries(ds)
    if fatigue:  # each fatigue element's damage and damage-equivalent load (docs/fatigue.md)
        out["fatigue"] = fatigue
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

    if ds.attrs.get("events"):  # a run with events: what happened and when (simulate, model/events.py)
        out["events"] = json.loads(ds.attrs["events"])
    from .arrays import run_manoeuvres

    manoeuvres = [{k: v for k, v in m.items() if k != "label"} for m in run_manoeuvres(ds)]
    if manoeuvres:  # the ship's turn: when it began and became steady (not an [[events]] entry)
        out["manoeuvres"] = manoeuvres
    out["verdict"] = verdict(ds, out)
    return out


def six_dof(ds: xr.Dataset, which: str = "deck") -> xr.DataArray:
    """The six motions of the deck (``which="deck"``: ``deck_translation``, ``deck_rotation``) or of the ship
    (``"ship"``) as one (time, dof) array, dof = surge, sway, heave [m], roll, pitch, yaw [deg]: the layout of
    format version 3's ``deck_motion`` / ``ship_motion`` (mixed units: for a table or a figure, not for CF)."""
    if which not in ("deck", "ship"):
        raise ValueError(f"which = {which!r}: the rule is 'deck' or 'ship'")
    parts = [ds[f"{which}_{kind}"].rename({kind: "dof"}) for kind in ("translation", "rotation")]
    out = xr.concat(parts, dim="dof", coords="minimal", compat="override").rename(f"{which}_motion")
    return out.assign_attrs({"long_name": f"{which} motion (surge, sway, heave [m]; roll, pitch, yaw [deg])"})
