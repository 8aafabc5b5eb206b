"""Limits and the verdict: a run's Dataset judged against the scenario's ``[limits]``.

The limits reach the Dataset as the attribute ``limits`` (JSON, SI units, resolved by
:func:`limits_from_scenario` in ``result.build_dataset``), so that a ``results.nc`` carries what it
was judged against and :func:`verdict` needs nothing but the Dataset (and its summary). The
criteria and their definitions: docs/criteria.md, "Limits and the verdict".

A verdict is data::

    {"safe": bool,
     "violations": [{"criterion", "element", "time_s", "value", "limit", "unit"}, ...],
     "not_evaluated": [{"criterion", "reason"}, ...],
     "limits_source": {criterion: where the limit came from}}

``time_s`` is the first sample at which the limit is exceeded, ``value`` the worst value over the
run. A run that did not complete (diverged, overturned, deck penetration) is never safe: it gets the
violation ``run_incomplete`` with its status. Nothing is skipped silently: a criterion (or one element
of it) that has a limit but no data to judge (no output, no element of the body it applies to, only NaN
samples, a summary value of None) is listed in ``not_evaluated`` with the reason; a Dataset without the
``limits`` attribute (nothing to judge against) gets ``safe = None`` and a ``limits`` entry there, and
one without the ``complete`` attribute a ``run_incomplete`` entry.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from .arrays import RunArrays

__all__ = ["CRITERIA", "limits_from_scenario", "verdict"]

TIME = "time"

#: Criterion -> (the [limits] key it reads, unit of value and limit in the verdict).
CRITERIA = {
    "rope_safe_working_load": ("rope_safe_working_load", "N"),
    "towbar_tension": ("towbar_tension", "N"),
    "towbar_compression": ("towbar_compression", "N"),
    "strut_force": ("strut_force", "N"),
    "tire_load": ("tire_load", "N"),
    "tractor_tire_load": ("tractor_tire_load", "N"),
    "tie_down_load": ("tie_down_load", "N"),
    "min_stability_margin": ("min_stability_margin", "N m"),  # the force-angle margin's unit (stability_margin)
    "max_sideslip_time": ("max_sideslip_time", "s"),
    "max_sliding_time": ("max_sliding_time", "s"),
    "lift_off": ("lift_off_allowed", "s"),
    "max_relative_roll": ("max_relative_roll", "deg"),
    "max_relative_pitch": ("max_relative_pitch", "deg"),
}

_KEYS = (
    "rope_safe_working_load",
    "towbar_tension",
    "towbar_compression",
    "strut_force",
    "tire_load",
    "tractor_tire_load",
    "min_stability_margin",
    "max_sideslip_time",
    "max_sliding_time",
    "lift_off_allowed",
    "max_relative_roll",
    "max_relative_pitch",
)


def limits_from_scenario(scenario) -> dict[str, Any]:
    """The scenario's limits resolved to plain JSON values [SI]: ``{key: value}`` for the keys set,
    ``tie_down_load`` as ``{chain: N}`` (each chain's ``rated_load`` unless ``[limits]`` sets one for
    all), ``aircraft`` (the body the aircraft criteria apply to) and ``source`` {key: where from}."""
    lim = scenario.limits
    out: dict[str, Any] = {"aircraft": scenario.aircraft.name, "source": {}}
    for key in _KEYS:
        v = getattr(lim, key)
        if v is not None:
            out[key] = bool(v) if isinstance(v, bool) else float(v)
            out["source"][key] = f"limits.{key}"
    if scenario.tie_downs:
        if lim.tie_down_load is not None:
            out["tie_down_load"] = {c.name: float(lim.tie_down_load) for c in scenario.tie_downs}
            out["source"]["tie_down_load"] = "limits.tie_down_load"
        else:
            out["tie_down_load"] = {c.name: float(c.rated_load) for c in scenario.tie_downs}
            out["source"]["tie_down_load"] = "tie_downs.*.rated_load"
    elif lim.tie_down_load is not None:
        out["tie_down_load"] = {}
        out["source"]["tie_down_load"] = "limits.tie_down_load"
    return out


def _f(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def _first_time(time: np.ndarray, over: np.ndarray) -> float | None:
    idx = np.flatnonzero(over)
    return float(time[idx[0]]) if idx.size else None


def _aircraft_only(ds: RunArrays, dim: str, aircraft: str | None) -> list[str] | None:
    """Labels of `dim` (gear / tire) that belong to the aircraft; None: all (no body coordinate)."""
    body = ds.coord(f"{dim}_body")
    if body is None or aircraft is None:
        return None
    return [e for e, b in zip(ds.labels(dim), body, strict=True) if str(b) == aircraft]


def _other_bodies(ds: RunArrays, dim: str, aircraft: str | None) -> list[str]:
    """Labels of `dim` (gear / tire) that belong to a body other than the aircraft (the tractors')."""
    body = ds.coord(f"{dim}_body")
    if body is None or aircraft is None or ds.coord(dim) is None:
        return []
    return [e for e, b in zip(ds.labels(dim), body, strict=True) if str(b) != aircraft]


class _Judge:
    """Collects the violations and the criteria that could not be evaluated."""

    def __init__(self, time: np.ndarray):
        self.time = time
        self.violations: list[dict[str, Any]] = []
        self.not_evaluated: list[dict[str, str]] = []

    def missing(self, criterion: str, reason: str) -> None:
        self.not_evaluated.append({"criterion": criterion, "reason": reason})

    def judgeable(self, criterion: str, element: str, x: np.ndarray) -> bool:
        """False (and a ``not_evaluated`` entry) when `x` has no finite sample to judge."""
        if x.size and np.isfinite(x).any():
            return True
        self.missing(criterion, f"{element}: no finite sample (all NaN or empty)")
        return False

    def above(self, criterion: str, element: str, x: np.ndarray, limit: float, unit: str) -> None:
        """Violation when any sample of `x` is above `limit` (NaN samples ignored; all NaN: not evaluated)."""
        if not self.judgeable(criterion, element, x):
            return
        over = x > limit  # NaN samples compare False
        if over.any():
            self.add(criterion, element, _first_time(self.time, over), _f(np.nanmax(x)), limit, unit)

    def below(self, criterion: str, element: str, x: np.ndarray, limit: float, unit: str) -> None:
        if not self.judgeable(criterion, element, x):
            return
        under = x < limit  # NaN samples compare False
        if under.any():
            self.add(criterion, element, _first_time(self.time, under), _f(np.nanmin(x)), limit, unit)

    def add(self, criterion, element, time_s, value, limit, unit) -> None:
        self.violations.append(
            {
                "criterion": criterion,
                "element": element,
                "time_s": time_s,
                "value": value,
                "limit": None if limit is None else float(limit),
                "unit": unit,
            }
        )


def _per_element_limit(j: _Judge, ds, criterion, var, dim, limit, unit, *, only=None, transform=None) -> None:
    if var not in ds:
        j.missing(criterion, f"the run has no {var!r} output")
        return
    if only is not None and not only:
        j.missing(criterion, f"no {dim} of the body it applies to in the run")
        return
    for label, x in ds.columns(var, dim):
        if only is not None and label not in only:
            continue
        j.above(criterion, label, x if transform is None else transform(x), limit, unit)


def _tire_load(j: _Judge, ds: RunArrays, criterion: str, limit: float, only) -> None:
    """The normal tire force of the tires in `only` (None: all) against `limit`."""
    if "tire_force" not in ds:
        j.missing(criterion, "the run has no 'tire_force' output")
        return
    if only is not None and not only:
        j.missing(criterion, "no tire of the body it applies to in the run")
        return
    for label, x in ds.columns("tire_force", "tire", direction="vertical"):
        if only is None or label in only:
            j.above(criterion, label, x, limit, "N")


def _stability(j: _Judge, ds: RunArrays, summary: dict, limit: float) -> None:
    """The stability margin (defined with the overturning outputs, docs/criteria.md) against its minimum."""
    unit = CRITERIA["min_stability_margin"][1]
    if "stability_margin" in ds:
        da = ds.var("stability_margin")
        unit = str(da.attrs.get("units", unit))
        dim = next(d for d in da.dims if d != TIME)
        for label, x in ds.columns("stability_margin", dim):
            j.below("min_stability_margin", label, x, limit, unit)
        return
    mins = summary.get("min_stability_margin")
    if isinstance(mins, dict) and mins:
        at = summary.get("time_of_min_stability_margin_s") or {}
        for body, v in mins.items():
            if v is None or not math.isfinite(float(v)):
                j.missing("min_stability_margin", f"{body}: the summary's minimum is missing (None or not finite)")
            elif v < limit:
                j.add("min_stability_margin", body, at.get(body), float(v), limit, unit)
        return
    j.missing("min_stability_margin", "the run has no stability margin output")


def _flag_time(j: _Judge, ds: RunArrays, criterion: str, var: str, dt: float, limit: float, only) -> None:
    """Accumulated time of a 0/1 tire flag (``sideslip``, ``sliding``) against `limit` [s]."""
    if var not in ds:
        j.missing(criterion, f"the run has no {var!r} output")
        return
    if only is not None and not only:
        j.missing(criterion, "no tire of the aircraft in the run")
        return
    for label, x in ds.columns(var, "tire"):
        if only is not None and label not in only:
            continue
        if not j.judgeable(criterion, label, x):
            continue
        accumulated = np.cumsum(x > 0) * dt
        over = accumulated > limit + 1e-9
        if over.any():
            j.add(criterion, label, _first_time(j.time, over), float(accumulated[-1]), limit, "s")


def _lift_off(j: _Judge, ds: RunArrays, dt: float, only) -> None:
    if "off_ground" not in ds:
        j.missing("lift_off", "the run has no 'off_ground' output")
        return
    if only is not None and not only:
        j.missing("lift_off", "no tire of the aircraft in the run")
        return
    for label, x in ds.columns("off_ground", "tire"):
        if only is not None and label not in only:
            continue
        if not j.judgeable("lift_off", label, x):
            continue
        flag = x > 0
        if flag.any():
            j.add("lift_off", label, _first_time(j.time, flag), float(np.count_nonzero(flag)) * dt, 0.0, "s")


def _attitude(j: _Judge, ds: RunArrays, criterion: str, axis: str, limit_rad: float, aircraft: str) -> None:
    """|roll| or |pitch| relative to the deck of every body (the Dataset holds the angles in deg)."""
    limit = math.degrees(limit_rad)
    found = False
    if "euler_angles" in ds:
        found = True
        j.above(criterion, aircraft, np.abs(ds.series("euler_angles", axis=axis)), limit, "deg")
    if "tractor_euler_angles" in ds:
        found = True
        for label, x in ds.columns("tractor_euler_angles", "tractor", axis=axis):
            j.above(criterion, label, np.abs(x), limit, "deg")
    if not found:
        j.missing(criterion, "the run has no 'euler_angles' output")


def verdict(ds, summary: dict | None = None) -> dict[str, Any]:
    """Judge a run against the limits in its ``limits`` attribute (see the module docstring).

    Parameters
    ----------
    ds : xarray.Dataset or decktow.analysis.arrays.RunArrays
        The run's result Dataset (``metrics`` module contract), with the attribute ``limits`` (JSON of
        :func:`limits_from_scenario`); without it only the run's completeness is judged and ``safe`` is
        None unless the run is incomplete (not judged; ``not_evaluated`` says why). Or the same
        outputs as numpy arrays (:class:`RunArrays`, e.g. straight from the kernel's buffers): the
        Dataset is judged through that view, so both give the same verdict.
    summary : dict, optional
        The run's summary (``analysis.summary``): the stability margin's minimum is read there when
        the Dataset has no ``stability_margin`` variable.

    Returns
    -------
    dict
        ``safe`` (True, False, or None when the Dataset has no limits to judge against and completed),
        ``violations``, ``not_evaluated``, ``limits_source`` (plain JSON values).
    """
    summary = summary or {}
    if not isinstance(ds, RunArrays):
        ds = RunArrays.from_dataset(ds)
    raw = ds.attrs.get("limits")
    limits = json.loads(raw) if isinstance(raw, str) and raw else {}
    time = ds.time
    dt = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    j = _Judge(time)
    aircraft = limits.get("aircraft")
    judged = isinstance(raw, str) and bool(raw)
    if not judged:
        j.missing("limits", "the Dataset has no 'limits' attribute: no limit was checked")

    if "complete" not in ds.attrs:
        j.missing("run_incomplete", "the Dataset has no 'complete' attribute: whether the run completed is unknown")
    elif not int(ds.attrs["complete"]):
        status = str(ds.attrs.get("status", "incomplete"))
        j.add("run_incomplete", status, float(time[-1]) if time.size else None, None, None, "")

    gears = _aircraft_only(ds, "gear", aircraft)
    tires = _aircraft_only(ds, "tire", aircraft)
    if "rope_safe_working_load" in limits:
        swl = limits["rope_safe_working_load"]
        _per_element_limit(j, ds, "rope_safe_working_load", "rope_tension", "winch", swl, "N")
    for key, sign in (("towbar_tension", 1.0), ("towbar_compression", -1.0)):
        if key not in limits:
            continue
        if "towbar_force" not in ds:
            j.missing(key, "the run has no 'towbar_force' output")
            continue
        for label, x in ds.columns("towbar_force", "tow_bar", component="axial"):
            j.above(key, label, sign * x, limits[key], "N")
    if "strut_force" in limits:
        _per_element_limit(
            j, ds, "strut_force", "gear_force", "gear", limits["strut_force"], "N", only=gears, transform=np.abs
        )
    if "tire_load" in limits:
        _tire_load(j, ds, "tire_load", limits["tire_load"], tires)
    if "tractor_tire_load" in limits:
        _tire_load(j, ds, "tractor_tire_load", limits["tractor_tire_load"], _other_bodies(ds, "tire", aircraft))
    if "tie_down_load" in limits:
        rated = limits["tie_down_load"]
        if "tie_down_tension" in ds:
            present = set(ds.labels("tie_down"))
            for label, x in ds.columns("tie_down_tension", "tie_down"):
                if label in rated:
                    j.above("tie_down_load", label, x, rated[label], "N")
            for chain in sorted(set(rated) - present):
                j.missing("tie_down_load", f"{chain}: the chain has no 'tie_down_tension' column")
        elif rated:
            j.missing("tie_down_load", "the run has no 'tie_down_tension' output")
    if "min_stability_margin" in limits:
        _stability(j, ds, summary, limits["min_stability_margin"])
    if "max_sideslip_time" in limits:
        _flag_time(j, ds, "max_sideslip_time", "sideslip", dt, limits["max_sideslip_time"], tires)
    if "max_sliding_time" in limits:
        _flag_time(j, ds, "max_sliding_time", "sliding", dt, limits["max_sliding_time"], tires)
    if limits.get("lift_off_allowed") is False:
        _lift_off(j, ds, dt, tires)
    for key, axis in (("max_relative_roll", "x"), ("max_relative_pitch", "y")):
        if key in limits:
            _attitude(j, ds, key, axis, limits[key], aircraft or "aircraft")

    safe = not j.violations if (judged or j.violations) else None
    return {
        "safe": safe,
        "violations": j.violations,
        "not_evaluated": j.not_evaluated,
        "limits_source": dict(limits.get("source", {})),
    }
