"""Limits and the verdict: a run's Dataset judged against the scenario's ``[limits]``.

The limits reach the Dataset as the attribute ``limits`` (JSON, SI units, resolved by
:func:`limits_from_scenario` in ``result.build_dataset``), so that a ``results.nc`` carries what it
was judged against and :func:`verdict` needs nothing but the Dataset (and its summary). The
criteria are declared by the element blocks (``LIMITS``, :class:`decktow.elements.Limit`);
their definitions: docs/criteria.md, "Limits and the verdict".

A verdict is data::

    {"safe": bool,
     "violations": [{"criterion", "element", "time_s", "value", "limit", "unit"}, ...],
     "not_evaluated": [{"criterion", "reason"}, ...],
     "limits_source": {criterion: where the limit came from},
     "checks": [{"criterion", "element", "peak", "limit", "unit", "utilisation", "time_s", "passed"}, ...]}

``time_s`` is the first sample at which the limit is exceeded, ``value`` the worst value over the run;
``violations`` are in time order. ``checks`` holds every criterion and element judged, passed or not,
highest utilisation first (:func:`utilisation`): how close each limit came, and when. A run that did not
complete (diverged, overturned, deck penetration) is never safe: it gets the violation
``run_incomplete`` with its status. Nothing is skipped silently: a criterion (or one element of it) that
has a limit but no data to judge (no output, no element of the body it applies to, only NaN samples, a
summary value of None) is listed in ``not_evaluated`` with the reason; a Dataset without the ``limits``
attribute (nothing to judge against) gets ``safe = None`` and a ``limits`` entry there, and one without
the ``complete`` attribute a ``run_incomplete`` entry.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from .arrays import RunArrays, deck_exits

__all__ = ["CRITERIA", "declared_limits", "limit_settings", "limits_from_scenario", "verdict"]

TIME = "time"


def declared_limits() -> list:
    """The element blocks' :class:`~decktow.elements.Limit` declarations in the order of the
    ``[limits]`` table's keys (the verdict's order), each key's in block and declaration order; the
    domain limits (no key) after them."""
    from ..scenario.schema import LIMIT_MODULES, Limits

    order = list(Limits.model_fields)
    found = [lim for blk in LIMIT_MODULES for lim in getattr(blk, "LIMITS", ())]
    return sorted(found, key=lambda lim: len(order) if lim.key is None else order.index(lim.key))


#: Criterion -> (the [limits] key it reads, unit of value and limit in the verdict).
CRITERIA = {lim.criterion: (lim.key, lim.unit) for lim in declared_limits()}


def limit_settings() -> set[str]:
    """The ``[limits]`` keys that are settings of how limits are judged (``sideslip_definition``), no limit:
    the element blocks' ``LIMIT_SETTINGS``."""
    from ..elements import BLOCKS

    return {key for blk in BLOCKS for key in getattr(blk, "LIMIT_SETTINGS", {})}


def limits_from_scenario(scenario) -> dict[str, Any]:
    """The scenario's limits resolved to plain JSON values [SI]: ``{key: value}`` for the keys set; a
    key with a rated default (``Limit.rated``, e.g. ``tie_down_load``) as ``{element: value}``, each
    element's rated value unless ``[limits]`` sets one for all; ``aircraft`` (the body the aircraft
    criteria apply to) and ``source`` {key: where from}; a setting (``sideslip_definition``) as its string."""
    lim = scenario.limits
    out: dict[str, Any] = {"aircraft": scenario.aircraft.name, "source": {}}
    rated = {d.key: d.rated for d in declared_limits() if d.rated}
    for key in type(lim).model_fields:
        v = getattr(lim, key)
        if key not in rated and v is not None:
            out[key] = v if isinstance(v, str) else bool(v) if isinstance(v, bool) else float(v)
            out["source"][key] = f"limits.{key}"
    if scenario.ship.deck_outline and "deck_edge_clearance" not in out:  # the deck's edge given: judged at 0 m
        out["deck_edge_clearance"] = 0.0
        out["source"]["deck_edge_clearance"] = "0 m: ship.deck_outline given (limits.deck_edge_clearance sets it)"
    for key, where in rated.items():
        table, field = where.split(".")
        elements, v = getattr(scenario, table), getattr(lim, key)
        if elements or v is not None:
            out[key] = {e.name: float(v if v is not None else getattr(e, field)) for e in elements}
            out["source"][key] = f"limits.{key}" if v is not None else f"{table}.*.{field}"
    return out


def _f(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def _first_time(time: np.ndarray, over: np.ndarray) -> float | None:
    idx = np.flatnonzero(over)
    return float(time[idx[0]]) if idx.size else None


def _bodies_elements(ds: RunArrays, dim: str, bodies: str | None, aircraft: str | None) -> list[str] | None:
    """Labels of `dim` (gear / tire) of the aircraft (``bodies = "aircraft"``) or of the other bodies
    (``"others"``), by the ``<dim>_body`` coordinate; None: all (no selection, or no body coordinate
    to select the aircraft's by)."""
    body = ds.coord(f"{dim}_body")
    if bodies is None or (bodies == "aircraft" and (body is None or aircraft is None)):
        return None
    if body is None or aircraft is None or ds.coord(dim) is None:
        return []
    same = bodies == "aircraft"
    return [e for e, b in zip(ds.labels(dim), body, strict=True) if (str(b) == aircraft) == same]


def utilisation(peak: float | None, limit: float, compare: str = "above", start: float | None = None) -> float | None:
    """How much of a limit a run used: 1 at the limit, above 1 beyond it.

    ``compare = "above"`` (a peak load, an accumulated time): ``peak / limit``; a limit of 0 (no sideslip
    allowed, no lift-off) gives 0 for a peak of 0 and None (no finite ratio: the limit is broken) for
    any other. ``"below"`` (a minimum, e.g. the stability margin): the share of the reserve above the
    limit at the start that the run used, ``(start - peak) / (start - limit)``: 0 when the minimum is
    the start value, 1 when it reaches the limit; None without a start value above the limit.
    """
    if peak is None or not math.isfinite(peak):
        return None
    if compare == "below":
        if start is None or not math.isfinite(start) or start <= limit:
            return None
        return max(0.0, (start - peak) / (start - limit))
    if limit > 0.0:
        return peak / limit
    return 0.0 if peak <= 0.0 else None


def _check_order(check: dict) -> tuple:
    """Sort key of ``checks``: broken limits first, then by utilisation, highest first."""
    u = check["utilisation"]
    return (check["passed"], -(u if u is not None else math.inf), check["criterion"], check["element"])


class _Judge:
    """Collects the violations, the checks and the criteria that could not be evaluated."""

    def __init__(self, time: np.ndarray):
        self.time = time
        self.violations: list[dict[str, Any]] = []
        self.not_evaluated: list[dict[str, str]] = []
        self.checks: list[dict[str, Any]] = []

    def check(self, criterion, element, peak, time_s, limit, unit, passed, compare="above", start=None) -> None:
        """One judged criterion and element: its peak (the largest value, or the smallest for a
        minimum), when it came, the limit and the :func:`utilisation`."""
        self.checks.append(
            {
                "criterion": criterion,
                "element": element,
                "peak": peak,
                "limit": float(limit),
                "unit": unit,
                "utilisation": utilisation(peak, float(limit), compare, start),
                "time_s": time_s,
                "passed": bool(passed),
            }
        )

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
        peak, at = _f(np.nanmax(x)), float(self.time[np.nanargmax(x)])
        if over.any():
            self.add(criterion, element, _first_time(self.time, over), peak, limit, unit)
        self.check(criterion, element, peak, at, limit, unit, not over.any())

    def below(self, criterion: str, element: str, x: np.ndarray, limit: float, unit: str) -> None:
        if not self.judgeable(criterion, element, x):
            return
        under = x < limit  # NaN samples compare False
        peak, at = _f(np.nanmin(x)), float(self.time[np.nanargmin(x)])
        if under.any():
            self.add(criterion, element, _first_time(self.time, under), peak, limit, unit)
        start = _f(x[np.flatnonzero(np.isfinite(x))[0]])
        self.check(criterion, element, peak, at, limit, unit, not under.any(), "below", start)

    def flags(self, criterion: str, element: str, x: np.ndarray, limit: float, dt: float, accumulate: bool) -> None:
        """A 0/1 flag: its accumulated time against ``limit`` [s] (``accumulate``), or any flagged
        sample (limit 0 s). The check's peak is the flagged time, its time the first flagged sample."""
        if not self.judgeable(criterion, element, x):
            return
        flag = x > 0
        total, first = float(np.count_nonzero(flag)) * dt, _first_time(self.time, flag)
        if accumulate:
            over = np.cumsum(flag) * dt > limit + 1e-9
            broken = bool(over.any())
            if broken:
                self.add(criterion, element, _first_time(self.time, over), total, limit, "s")
        else:
            limit, broken = 0.0, bool(flag.any())
            if broken:
                self.add(criterion, element, first, total, 0.0, "s")
        self.check(criterion, element, total, first, limit, "s", not broken)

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


_TRANSFORMS = {None: lambda x: x, "abs": np.abs, "neg": np.negative}


def _series(ds: RunArrays, lim, aircraft: str | None):
    """(element dimension or None, [(label, transformed samples)]) of a limit's output: an output
    without an element dimension is the aircraft's."""
    select = dict(lim.select)
    dims = [d for d in ds.var(lim.output).dims if d != TIME and d not in select]
    f = _TRANSFORMS[lim.transform]
    if not dims:
        return None, [(aircraft or "aircraft", f(ds.series(lim.output, **select)))]
    return dims[0], [(label, f(x)) for label, x in ds.columns(lim.output, dims[0], **select)]


#: why a run's verdict does not judge a yearly limit
YEARLY = (
    "a limit on a year of operations: judged by an operability study with a scatter table and "
    "[scatter] operations_per_year (docs/fatigue.md)"
)


def _total(j: _Judge, ds: RunArrays, lim, limit: float) -> None:
    """A limit on a value of the whole run per element (``compare = "total"``: the fatigue damage): no time."""
    dims, values = ds.select(lim.output)
    for label, v in zip(ds.labels(dims[0]), np.atleast_1d(values).tolist(), strict=True):
        if not math.isfinite(v):
            j.missing(lim.criterion, f"{label}: its {lim.output!r} is not finite")
            continue
        if v > limit:
            j.add(lim.criterion, label, None, v, limit, lim.unit)
        j.check(lim.criterion, label, v, None, limit, lim.unit, v <= limit)


def _judge(j: _Judge, ds: RunArrays, lim, limit, aircraft: str | None, dt: float) -> None:
    """One declared limit (:class:`~decktow.elements.Limit`) over the elements of its output."""
    if lim.compare == "total":
        _total(j, ds, lim, limit)
        return
    dim, series = _series(ds, lim, aircraft)
    only = None if dim is None else _bodies_elements(ds, dim, lim.bodies, aircraft)
    if only is not None and not only:
        j.missing(lim.criterion, f"no {dim} of the body it applies to in the run")
        return
    for label, x in series:
        if (only is not None and label not in only) or (lim.rated and label not in limit):
            continue
        value = limit[label] if lim.rated else math.degrees(limit) if lim.in_degrees else limit
        if lim.compare == "domain":
            flag = x > 0  # NaN samples compare False
            if flag.any():
                j.add(lim.criterion, label, _first_time(j.time, flag), float(np.count_nonzero(flag)) * dt, 0.0, "s")
        elif lim.compare == "above":
            j.above(lim.criterion, label, x, value, lim.unit)
        elif lim.compare == "below":
            j.below(lim.criterion, label, x, value, lim.unit)
        else:  # flag_time: accumulated against the limit; flagged: any flagged sample
            j.flags(lim.criterion, label, x, value, dt, lim.compare == "flag_time")
    for label in sorted(set(limit) - set(ds.labels(dim))) if lim.rated else ():
        j.missing(lim.criterion, f"{label}: the run's {lim.output!r} has no {dim} of that name")


def _from_summary(j: _Judge, lim, summary: dict, limit: float) -> bool:
    """A limit judged on the summary's minimum and its time (``Limit.from_summary``) when the Dataset
    lacks its output; False when the summary has no such entry either."""
    key, at_key = lim.from_summary
    values, at = summary.get(key), summary.get(at_key) or {}
    if not isinstance(values, dict) or not values:
        return False
    for element, v in values.items():
        if v is None or not math.isfinite(float(v)):
            j.missing(lim.criterion, f"{element}: the summary's minimum is missing (None or not finite)")
            continue
        broken = (v < limit) if lim.compare == "below" else (v > limit)
        if broken:
            j.add(lim.criterion, element, at.get(element), float(v), limit, lim.unit)
        j.check(lim.criterion, element, float(v), at.get(element), limit, lim.unit, not broken, lim.compare)
    return True


def _on(lim, limits: dict) -> bool:
    """Whether the run's limits switch the criterion on (a ``flagged`` one: its key false; a domain one:
    always, judged where the run has its output)."""
    if lim.compare == "domain":
        return True
    return limits.get(lim.key) is False if lim.compare == "flagged" else lim.key in limits


# an automatic break (the run's ``events`` attribute, model/events.py): trigger -> (criterion, load, limit)
BREAKS = {
    "breaking_load": ("rope_breaking_load", "tension_N", "breaking_load_N"),
    "shear_load": ("towbar_shear_load", "axial_load_N", "shear_load_N"),
    "rated_load": ("tie_down_breaking_load", "tension_N", "rated_load_N"),
}


def _event_breaks(j: _Judge, raw) -> None:
    """A rope parted by its breaking load, a tow bar by its shear pin or a chain at its rated load (the
    run's ``events`` attribute) is a violation (``rope_breaking_load``, ``towbar_shear_load``,
    ``tie_down_breaking_load``) at the time it broke; a break ordered by an event is no violation of a limit."""
    for e in json.loads(raw) if isinstance(raw, str) and raw else []:
        if e.get("trigger") in BREAKS:
            criterion, load, limit = BREAKS[e["trigger"]]
            label = e["element"].partition(".")[2]
            j.add(criterion, label, e["time_s"], e.get(load), e.get(limit), "N")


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
        ``violations`` (in time order), ``not_evaluated``, ``limits_source`` and ``checks`` (every
        criterion and element judged, broken first, then by utilisation; plain JSON values), and
        ``caveats`` when there are some (a run in an irregular sea is one realisation). A run with no
        violation whose fittings or CG track lie off the ship's deck is not judged safe: ``safe`` is
        None, each reason a ``domain`` entry of ``not_evaluated``.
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

    _event_breaks(j, ds.attrs.get("events"))
    for lim in declared_limits():  # a yearly limit: no run judges it
        if lim.scope == "year" and lim.key in limits:
            j.missing(lim.criterion, YEARLY)
    declared = [lim for lim in declared_limits() if lim.scope == "run" and _on(lim, limits)]
    for criterion in dict.fromkeys(lim.criterion for lim in declared):
        group = [lim for lim in declared if lim.criterion == criterion]
        present, first = [lim for lim in group if lim.output in ds], group[0]
        for lim in present:
            _judge(j, ds, lim, limits.get(lim.key), aircraft, dt)
        if (
            present
            or first.compare == "domain"
            or (first.from_summary and _from_summary(j, first, summary, limits[first.key]))
        ):
            continue
        if first.rated is None or limits[first.key]:  # a rated limit with no element: nothing to judge
            j.missing(criterion, f"the run has no {first.output!r} output")

    domain = _outside_domain(ds)
    for reason in domain:
        j.missing("domain", reason)
    safe = not j.violations if (judged or j.violations) else None
    if safe and domain:
        safe = None  # no violation, but outside the model's domain: not judged safe
    caveats = _caveats(ds)
    return {
        "safe": safe,
        "violations": sorted(j.violations, key=lambda v: math.inf if v["time_s"] is None else v["time_s"]),
        "not_evaluated": j.not_evaluated,
        "limits_source": dict(limits.get("source", {})),
        "checks": sorted(j.checks, key=_check_order),
        **({"caveats": caveats} if caveats else {}),
    }


def _outside_domain(ds: RunArrays) -> list[str]:
    """What of the run lies outside the model's domain: deck fittings off the ship's deck (the
    ``geometry_warnings`` attribute) and bodies whose CG leaves the deck's plan (``deck_plan``): the
    deck's motion there is the rigid ship's extrapolated, so no limit judged there says the move is safe."""
    out = [str(w) for w in json.loads(ds.attrs.get("geometry_warnings") or "[]")]
    for _, what, (t, x, y, far) in deck_exits(ds):
        out.append(f"{what} leaves the deck's plan at t = {t:.2f} s at ({x:.1f}, {y:.1f}) m, {far:.1f} m outside")
    return out


#: the caveat of a run in an irregular sea: its peaks are one sample
ONE_REALISATION = (
    "one realisation of a random sea (sea.seed = {seed}): its peaks are one sample of their distribution; "
    "`decktow operability` gives the probability of exceeding each limit in that sea state"
)


def _caveats(ds: RunArrays) -> list[str]:
    """What a reader must know to read the verdict: a run in an irregular sea is one realisation."""
    if ds.attrs.get("sea_kind") == "irregular":
        return [ONE_REALISATION.format(seed=ds.attrs.get("sea_seed", "?"))]
    return []
