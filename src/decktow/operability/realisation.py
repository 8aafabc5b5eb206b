"""One realisation: re-seed a condition's compiled model, run the kernel, keep only the metrics.

The fast path of an operability study. Per condition a worker validates the scenario and compiles the
model once; per realisation it only rebuilds the ship's motion table for the new ``sea.seed`` (with
the RAO read once per worker) and swaps it into the model's arrays, runs the kernel and judges its
sample buffers as numpy arrays (:func:`decktow.result.run_arrays`) with
:func:`decktow.analysis.criteria.verdict` (the same verdict as ``summary.json``'s, which judges the
Dataset of the same arrays). Nothing is written per realisation unless its time series is kept
(``--keep-timeseries``). The swap is used only when the new table leaves the model's initial state
unchanged (the table's first row, the deck at t = 0, is the same: with ``sea.ramp`` > 0 it is zero);
otherwise the realisation is compiled in full. Tests check that both give the same numbers bit for bit.
"""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Any

import numpy as np

from ..analysis.criteria import declared_limits

__all__ = [
    "criteria_of",
    "realisation_scenario",
    "realisation_model",
    "judge",
    "evaluate",
    "run_realisation",
    "utilisations",
    "LOAD_METRICS",
]

_LIMITS = declared_limits()  # the verdict's criteria, declared by the element blocks (elements)
OFF_DECK = "off_deck_time_s"  # metric: when a body's CG first left the deck's plan (decktow.elements.geometry)
OVERTURNING = "overturning"  # the run stopped on a safety event: overturned or a hard point through the deck
ANY = "any"

#: per-realisation extremes fitted with a Gumbel law: metric prefix -> (minima?, unit), from the
#: blocks' limits (``Limit.metric`` with ``fit``)
LOAD_METRICS = {
    lim.metric: (lim.compare == "below", lim.unit)
    for lim in _LIMITS
    if lim.metric and lim.fit and lim.compare in ("above", "below")
}


def criteria_of(scenario) -> list[str]:
    """The criteria judged for a scenario: each limit it sets (verdict names), each domain criterion of
    an element it has, each automatic break it has (a rope's breaking load, a tow bar's shear pin, a chain
    at its rated load: the verdict's ``rope_breaking_load``, ...), overturning, and any."""
    from ..analysis.criteria import BREAKS, limits_from_scenario
    from ..model.events import automatic

    lim = limits_from_scenario(scenario)
    out = []
    for d in _LIMITS:
        if d.scope != "run":  # a yearly limit: judged on the study's yearly damage (operability.fatigue)
            continue
        if d.compare == "domain":  # on for a scenario with elements of its table
            on = bool(getattr(scenario, d.table, None))
        else:
            on = lim.get(d.key) is False if d.compare == "flagged" else d.key in lim and (not d.rated or lim[d.key])
        if on and d.criterion not in out:
            out.append(d.criterion)
    breaks = [BREAKS[e["trigger"]][0] for e in automatic(scenario)]  # the breaks themselves, whatever their names
    return out + list(dict.fromkeys(breaks)) + [OVERTURNING, ANY]


def realisation_scenario(scenario, seed: int):
    """The condition's scenario with ``sea.seed = seed`` (no re-validation: only the seed changes)."""
    return scenario.model_copy(update={"sea": scenario.sea.model_copy(update={"seed": int(seed)})})


def realisation_model(model, scenario, rao=None, plan=None):
    """``model`` (compiled for the same scenario with another seed) with the ship table of ``scenario``'s
    seed; None when the swap would change the initial state (then compile in full). ``rao``, ``plan``:
    the condition's ``ship_rao`` and ``sea_plan`` (decktow.elements.ship), computed once for all
    its seeds (the same table bit for bit as without them)."""
    from ..elements.ship import sea_motion_table, stage_grid

    half, n = stage_grid(scenario)
    table, meta = sea_motion_table(scenario, half, n, rao=rao, plan=plan)
    old = model.arrays.ship_table
    if table.shape != old.shape or not np.array_equal(table[0], old[0]):
        return None
    table.setflags(write=False)  # frozen like every model array (and the same numba type: no recompiling)
    return dataclasses.replace(model, arrays=model.arrays._replace(ship_table=table), sea=meta)


def _nanmax(x) -> float:
    """The largest sample, NaN samples left out; NaN when none is left."""
    x = np.asarray(x, dtype=float)
    if not x.size:
        return math.nan
    m = float(np.max(x))  # NaN only when a sample is NaN: then the slower nanmax
    if m == m:
        return m
    return float(np.nanmax(x)) if not np.all(np.isnan(x)) else math.nan


_TRANSFORMS = {None: lambda x: x, "abs": np.abs, "neg": np.negative}


def metrics(ds) -> dict[str, float]:
    """Per-realisation extremes (floats, NaN when not computable), ``<metric>.<element>``, of a run's
    :class:`~decktow.analysis.arrays.RunArrays` (or its Dataset, read through one): each declared
    limit's ``metric`` over every element of its output (an output without an element dimension: the
    element ``aircraft``), and when each body's CG first left the deck's plan."""
    from ..analysis.arrays import RunArrays

    a = ds if isinstance(ds, RunArrays) else RunArrays.from_dataset(ds)
    out: dict[str, float] = {}
    time = a.time
    dt = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    for lim in _LIMITS:
        if not lim.metric or lim.output not in a:
            continue
        if lim.compare == "total":  # one value of the whole run per element (the fatigue damage)
            dims, values = a.select(lim.output)
            for label, v in zip(a.labels(dims[0]), np.atleast_1d(values).tolist(), strict=True):
                out[f"{lim.metric}.{label}"] = float(v)
            continue
        select, f = dict(lim.select), _TRANSFORMS[lim.transform]
        dims = [d for d in a.var(lim.output).dims if d != "time" and d not in select]
        series = a.columns(lim.output, dims[0], **select) if dims else [("aircraft", a.series(lim.output, **select))]
        for label, x in series:
            if lim.compare == "above":
                out[f"{lim.metric}.{label}"] = _nanmax(f(x))
            elif lim.compare == "below":
                out[f"{lim.metric}.{label}"] = -_nanmax(-f(x))
            else:  # a flag: its flagged time
                out[f"{lim.metric}.{label}"] = float(np.count_nonzero(x > 0)) * dt
    # when a body's CG first left the deck's plan: only for a body that left it (realisations.parquet has
    # NaN for the others), so that a record holds no NaN that a read-back record would not equal
    from ..analysis.arrays import deck_exits

    for label, _, hit in deck_exits(a):
        out[f"{OFF_DECK}.{label}"] = hit[0]
    return out


#: the outputs the verdict (analysis/criteria.py) and :func:`metrics` read: a realisation builds only
#: these: every declared limit's output, and the CG tracks checked against the deck's plan
VERDICT_OUTPUTS = frozenset({lim.output for lim in _LIMITS} | {"cg_position", "tractor_position"})


def utilisations(checks: list[dict]) -> dict[str, float]:
    """How much of each limit a realisation used, ``{"<criterion>.<element>": utilisation}``, from its
    verdict's ``checks`` (:func:`decktow.analysis.criteria.utilisation`: peak / limit; for a minimum the
    share of the start reserve used). A broken limit without a finite ratio (a limit of 0 s of sideslip or
    lift-off exceeded, a margin below its limit from the start) is ``inf``; a check without a utilisation
    that passed (none known) is left out, so that a record holds no NaN (a read-back record equals it)."""
    out: dict[str, float] = {}
    for c in checks:
        u = c["utilisation"]
        if u is None:
            if c["passed"]:
                continue
            u = math.inf
        key = f"{c['criterion']}.{c['element']}"
        out[key] = max(out.get(key, -math.inf), float(u))
    return out


def judge(model, scenario, kernel_out, full: bool = False, events=None):
    """A kernel run's outputs as numpy arrays (:func:`decktow.result.run_arrays`: only
    :data:`VERDICT_OUTPUTS` unless ``full``, the attributes of ``decktow.simulate``'s Dataset, with
    ``events``' log, the :class:`decktow.model.events.Schedule` the kernel ran, as its ``events``
    attribute) and their :func:`~decktow.analysis.criteria.verdict`, the same function that judges a
    Dataset (a rope that parted at its breaking load is a violation). Returns (arrays, verdict, run
    status, message)."""
    from ..analysis.criteria import verdict
    from ..result import run_arrays
    from ..simulate import run_outcome

    rec, rec_state, ns, status, element, t_stop = kernel_out
    complete, message, attrs = run_outcome(model, status, element, t_stop)
    only = None if full else VERDICT_OUTPUTS
    arrays = run_arrays(model, scenario, rec, rec_state, ns, complete=complete, message=message, only=only)
    arrays.attrs.update(attrs)
    if events is not None:
        arrays.attrs["events"] = json.dumps(events.log)
    run_status = attrs["run_status"]
    return arrays, verdict(arrays, {}), run_status, message


def evaluate(
    model, scenario, kernel_out, criteria: list[str], full: bool = False, events=None
) -> tuple[dict[str, Any], Any]:
    """The realisation's record (status, judged, the violated criteria, the metrics, the utilisation of
    each criterion and element: :func:`utilisations`; the time of each event that fired,
    ``{name: time [s]}``, from ``events``, the :class:`decktow.model.events.Schedule` the kernel ran; {}
    for a scenario without events, none when a scenario with events was run without its schedule) and,
    with ``full``, its Dataset with every output as ``decktow
    run`` writes it (else None).

    The verdict and the metrics are computed on the kernel's sample buffers as numpy arrays
    (:func:`judge`); no Dataset is built unless it is kept."""
    from ..model.events import fired, scheduled
    from ..result import SAFETY_STOPS

    arrays, v, run_status, message = judge(model, scenario, kernel_out, full, events)
    judged = run_status != "diverged"
    hit = {c["criterion"] for c in v["violations"]}
    if run_status in SAFETY_STOPS:  # the safety stops (a diverged run is not judged)
        hit.add(OVERTURNING)
    violated = {}
    for c in criteria:
        if not judged:
            violated[c] = None
        elif c == ANY:
            violated[c] = bool(v["violations"])
        else:
            violated[c] = c in hit
    record = {
        "status": run_status,
        "judged": judged,
        "final_time_s": float(arrays.time[-1]) if arrays.time.size else 0.0,
        "violated": violated,
        "metrics": metrics(arrays),
        "utilisation": utilisations(v["checks"]) if judged else {},
    }
    if events is not None or not scheduled(scenario):  # a scenario with events run without them: not recorded
        record["events"] = fired(events.log) if events is not None else {}
    if not judged:
        record["message"] = message
    if not full:
        return record, None
    from ..provenance import provenance

    ds = arrays.to_dataset()
    ds.attrs.update(provenance(scenario))  # a kept realisation says where it came from, as a run does
    if events is not None:  # its rope_intact, tow_bar_intact, tie_down_attached flags, as a run's
        from ..simulate import event_flags

        event_flags(ds, scenario, events)
    return record, ds


def run_realisation(model, scenario, seed: int, criteria: list[str], rao=None, full: bool = False, plan=None):
    """Simulate realisation ``seed`` of a condition whose compiled ``model`` and validated ``scenario``
    (any seed) are given. Returns (record, Dataset or None); ``full``: the Dataset with every output.
    ``rao``, ``plan``: see :func:`realisation_model`."""
    from ..model.compile import compile_model
    from ..model.events import schedule_for
    from ..simulate import run_kernel

    sc = realisation_scenario(scenario, seed)
    m = realisation_model(model, sc, rao, plan)
    if m is None:
        m = compile_model(sc)
    events = schedule_for(m)  # None without events: the kernel runs as before, bit for bit
    record, ds = evaluate(m, sc, run_kernel(m, events=events), criteria, full, events)
    return {"seed": int(seed), **record}, ds
