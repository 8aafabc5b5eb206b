"""Per-condition probabilities and decisions, extremes, and the percentage of time operable.

Definitions (docs/operability.md):

- ``realisations``: the realisations of a condition that were judged: complete runs, and runs stopped
  on a safety event (overturned, a hard point through the deck: a violation of ``overturning``);
  ``diverged``: those that stopped on a numerical failure (non-finite state, singular mass matrix) or
  raised: neither safe nor unsafe, left out of the probability and counted;
- ``probability`` = violations / realisations, with the 95 % Wilson interval ``ci_low``, ``ci_high``;
- ``decision`` (per criterion, the envelope uses ``any``): go when ``ci_high`` < acceptance, no-go
  when ``ci_low`` > acceptance, undecided otherwise.

Percentage of time operable: a scatter table gives the probability of each (Hs, Tp) cell, a heading
distribution that of each heading (both checked when the study is loaded: :mod:`.scatter`); each
(cell, heading) takes the decision of the grid condition with the nearest Tp and heading and the
smallest Hs at or above the cell's (a cell above the grid's largest Hs is no-go: not shown to be safe).
The weights of go, undecided and no-go sum to 1 for each combination of the other condition keys (wind,
speed).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .realisation import ANY, LOAD_METRICS
from .scatter import heading_weights, read_scatter, scatter_cells
from .statistics import decide, fit_extremes, sample_quantile, wilson_interval

__all__ = [
    "condition_rows",
    "extreme_rows",
    "utilisation_rows",
    "event_rows",
    "read_scatter",
    "heading_weights",
    "operability",
]


def condition_rows(study, records) -> list[dict]:
    """One row per condition and criterion (conditions in study order, criteria as judged)."""
    from .realisation import criteria_of

    rows = []
    for c in study.conditions:
        rs = [records[c.key][i] for i in sorted(records[c.key])]
        judged = [r for r in rs if r["judged"]]
        diverged = len(rs) - len(judged)
        for criterion in criteria_of(c.scenario):
            k = sum(1 for r in judged if r["violated"].get(criterion))
            n = len(judged)
            lo, hi = wilson_interval(k, n)
            rows.append(
                {
                    "condition": c.name,
                    **values_of(study, c),
                    "criterion": criterion,
                    "violations": k,
                    "realisations": n,
                    "diverged": diverged,
                    "probability": k / n if n else math.nan,
                    "ci_low": lo,
                    "ci_high": hi,
                    "decision": decide(lo, hi, study.acceptance),
                }
            )
    return rows


def values_of(study, c) -> dict:
    """The condition's values, one column per key named with its unit (:func:`decktow.operability.spec.key_column`:
    ``sea_hs_m``, ``sea_heading_deg``; angles in degrees, other values in SI; a list value as JSON text in SI)."""
    from .spec import key_column

    out = {}
    for k, v in c.si.items():
        column, _, factor = key_column(k)
        if isinstance(v, list):
            out[column] = json.dumps(v)
        else:
            out[column] = v * factor if isinstance(v, float) and factor != 1.0 else v
    return out


#: the fitted values compared with the limit (:func:`extreme_rows` ``beyond_limit``), in this order
QUANTILES = ("most_probable", "p1e-2", "p1e-3")


def _beyond(fit: dict, limit: float, minima: bool) -> str:
    """The fitted values (:data:`QUANTILES`) beyond ``limit`` (above it; for a minimum: below), space separated."""
    if not math.isfinite(limit):
        return ""
    return " ".join(q for q in QUANTILES if math.isfinite(fit[q]) and (fit[q] < limit if minima else fit[q] > limit))


def extreme_rows(study, records, method: str = "mle") -> list[dict]:
    """Per condition and load metric (and element): the Gumbel fit of the per-realisation extremes, the
    limit the element is judged against in the condition (``limit``, NaN when none; ``limit_criterion``)
    and which fitted values lie beyond it (``beyond_limit``: names of :data:`QUANTILES`, for a minimum
    those below it)."""
    from ..analysis.criteria import limits_from_scenario
    from ..plots.limits import element_bodies, metric_limits

    rows = []
    bodies: dict[str, dict] = {}  # per set of bodies: {element: body}
    for c in study.conditions:
        rs = [records[c.key][i] for i in sorted(records[c.key])]
        rs = [r for r in rs if r["judged"]]
        names = sorted({m for r in rs for m in r["metrics"]})
        limits = limits_from_scenario(c.scenario)
        key = json.dumps([b.model_dump(mode="json") for b in c.scenario.bodies])
        if key not in bodies and any(n.partition(".")[0] in LOAD_METRICS for n in names):
            bodies[key] = element_bodies(c.scenario)
        for name in names:
            metric, _, element = name.partition(".")
            if metric not in LOAD_METRICS:
                continue
            minima, unit = LOAD_METRICS[metric]
            x = np.array([r["metrics"].get(name, math.nan) for r in rs], dtype=float)
            fit = fit_extremes(x, minima=minima, method=method)
            lines = metric_limits(limits, metric, element, bodies[key].get(element))
            limit = min((ln.value for ln in lines), default=math.nan, key=lambda v: -v if minima else v)
            rows.append(
                {
                    "condition": c.name,
                    **values_of(study, c),
                    "metric": metric,
                    "element": element,
                    "unit": unit,
                    "kind": "min" if minima else "max",
                    **fit,
                    "limit": limit,
                    "limit_criterion": next((ln.criterion for ln in lines if ln.value == limit), ""),
                    "beyond_limit": _beyond(fit, limit, minima),
                }
            )
    return rows


#: the quantiles of the utilisation per condition (:func:`utilisation_rows`): column -> q
UTILISATION_QUANTILES = {"median": 0.5, "p90": 0.9, "p99": 0.99}


def _criterion_limits(scenario) -> dict[str, tuple[dict | float, str]]:
    """{criterion: (its limit in the verdict's unit, one value or {element: value}, unit)} of a scenario's
    resolved limits, as the verdict judges them (decktow.analysis.criteria: a ``flagged`` criterion's
    limit is 0 s, an angle's in degrees)."""
    from ..analysis.criteria import declared_limits, limits_from_scenario

    limits = limits_from_scenario(scenario)
    out: dict[str, tuple] = {}
    for lim in declared_limits():
        if lim.compare == "domain" or lim.scope != "run" or lim.key not in limits or lim.criterion in out:
            continue
        v = limits[lim.key]
        if lim.compare == "flagged":  # on when its key is false (no lift-off allowed)
            if v is not False:
                continue
            value = 0.0
        elif isinstance(v, dict):
            value = {k: float(x) for k, x in v.items()}
        elif isinstance(v, bool):
            continue
        else:
            value = math.degrees(v) if lim.in_degrees else float(v)
        out[lim.criterion] = (value, "s" if lim.compare in ("flagged", "flag_time") else lim.unit)
    return out


def _utilisation_row(values: list[float | None], recorded: int) -> dict:
    """The counts and quantiles of one criterion's (or element's) utilisation over a condition's judged
    realisations: ``values`` one per judged realisation (None: not evaluated in it), ``recorded`` how many
    of them carry a utilisation at all."""
    x = [v for v in values if v is not None]
    out = {"n": len(x), "not_recorded": len(values) - recorded, "not_evaluated": recorded - len(x)}
    out |= {name: sample_quantile(x, q) for name, q in UTILISATION_QUANTILES.items()}
    out["max"] = max(x) if x else math.nan
    out["over_limit"] = sum(1 for v in x if v > 1.0)
    return out


def _by_criterion(used: dict[str, float]) -> dict[str, dict[str, float]]:
    """A record's ``{"<criterion>.<element>": utilisation}`` as ``{criterion: {element: utilisation}}``."""
    out: dict[str, dict[str, float]] = {}
    for key, v in used.items():
        criterion, _, element = key.partition(".")
        out.setdefault(criterion, {})[element] = v
    return out


def utilisation_rows(study, records) -> list[dict]:
    """Per condition and criterion: the distribution of the utilisation of the limit (peak / limit, 1 at
    the limit; docs/operability.md) over the judged realisations, from each record's ``utilisation``
    (decktow.operability.realisation.utilisations). A row of ``scope = "criterion"`` (``element`` empty)
    takes in each realisation the largest utilisation over the criterion's elements (for ``any``: over
    every criterion), one of ``scope = "element"`` one element's. Columns: ``n`` (realisations with a
    value), ``not_recorded`` (judged realisations whose record has no utilisation: written by an earlier
    decktow and resumed), ``not_evaluated`` (the criterion was not evaluated in them), ``median``, ``p90``,
    ``p99`` (:func:`~decktow.operability.statistics.sample_quantile`), ``max``, ``over_limit`` (how many
    exceed 1), and the ``limit`` judged against with its ``limit_unit`` (NaN when the elements' limits
    differ)."""
    from .realisation import criteria_of

    rows = []
    for c in study.conditions:
        judged = [records[c.key][i] for i in sorted(records[c.key]) if records[c.key][i]["judged"]]
        recorded = sum(1 for r in judged if "utilisation" in r)
        per = [_by_criterion(r["utilisation"]) if "utilisation" in r else None for r in judged]
        limits = _criterion_limits(c.scenario)
        for criterion in criteria_of(c.scenario):
            if criterion != ANY and criterion not in limits:
                continue  # overturning: a safety stop, no limit to use a share of
            value, unit = limits.get(criterion, (math.nan, "1"))
            shared = set(value.values()) if isinstance(value, dict) else {value}
            base = {"condition": c.name, **values_of(study, c), "criterion": criterion}
            if criterion == ANY:
                mine, elements = [None if not u else {"": max(max(e.values()) for e in u.values())} for u in per], []
            else:
                mine = [None if u is None else u.get(criterion) for u in per]
                elements = sorted({e for u in mine if u for e in u})
            rows.append(
                base
                | {"scope": "criterion", "element": "", "unit": "1"}
                | _utilisation_row([max(u.values()) if u else None for u in mine], recorded)
                | {
                    "limit": shared.pop() if len(shared) == 1 else math.nan,
                    "limit_unit": unit if criterion != ANY else "",
                }
            )
            for e in elements:
                one = [None if not u else u.get(e) for u in mine]
                lim = value.get(e, math.nan) if isinstance(value, dict) else value
                rows.append(
                    base
                    | {"scope": "element", "element": e, "unit": "1"}
                    | _utilisation_row(one, recorded)
                    | {"limit": lim, "limit_unit": unit}
                )
    return rows


def event_rows(study, records) -> list[dict]:
    """Per condition and event its scenario can log (:func:`decktow.model.events.scheduled`: its
    ``[[events]]`` and automatic breaks), over the judged realisations: how many had it fire and when,
    from each record's ``events`` ({name: time [s]}). Columns: ``event``, ``element``, ``action``,
    ``trigger``, ``n`` (judged realisations that recorded their events), ``fired``, ``fraction`` (fired / n),
    ``not_recorded`` (judged realisations whose record has no events: a batch file not as this decktow
    writes it), ``min_time_s``, ``median_time_s`` (:func:`~decktow.operability.statistics.sample_quantile`),
    ``max_time_s`` (NaN when it never fired). [] for a study without events."""
    from ..model.events import scheduled

    rows = []
    for c in study.conditions:
        judged = [records[c.key][i] for i in sorted(records[c.key]) if records[c.key][i]["judged"]]
        recorded = [r["events"] for r in judged if "events" in r]
        for e in scheduled(c.scenario):
            times = [float(fired[e["name"]]) for fired in recorded if e["name"] in fired]
            n = len(recorded)
            rows.append(
                {"condition": c.name, **values_of(study, c), "event": e["name"]}
                | {k: e[k] for k in ("element", "action", "trigger")}
                | {"n": n, "fired": len(times), "fraction": len(times) / n if n else math.nan}
                | {"not_recorded": len(judged) - n, "min_time_s": min(times) if times else math.nan}
                | {"median_time_s": sample_quantile(times, 0.5), "max_time_s": max(times) if times else math.nan}
            )
    return rows


def operability(study, rows) -> list[dict]:
    """Percentage of time operable per combination of the condition keys other than sea.hs, sea.tp,
    sea.heading: the scatter-weighted share of go, undecided and no-go."""
    if study.scatter is None:
        return []
    table = study.scatter_table  # checked when the study file was loaded
    if table is None:  # a study built otherwise: read and checked now
        path = Path(study.scatter.table)
        if not path.is_absolute() and study.folder is not None:
            path = Path(study.folder) / path
        table = read_scatter(path, study.scatter.cells)
    decision = {r["condition"]: r["decision"] for r in rows if r["criterion"] == ANY}
    out = []
    for fixed, cells in scatter_cells(study, table):
        share = {"go": 0.0, "undecided": 0.0, "no-go": 0.0}
        for _, _, _, w, name in cells:  # a cell no condition covers: no-go
            share["no-go" if name is None else decision[name]] += w
        out.append(
            {
                **fixed,
                "operable_percent": float(100.0 * share["go"]),
                "undecided_percent": float(100.0 * share["undecided"]),
                "not_operable_percent": float(100.0 * share["no-go"]),
            }
        )
    return out
