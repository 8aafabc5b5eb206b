"""One realisation: re-seed a condition's compiled model, run the kernel, keep only the metrics.

The fast path of an operability study. Per condition a worker validates the scenario and compiles the
model once; per realisation it only rebuilds the ship's motion table for the new ``sea.seed`` (with
the RAO read once per worker) and swaps it into the model's arrays, runs the kernel, builds the
Dataset in memory and judges it with :func:`decktow.analysis.criteria.verdict` (the same verdict as
``summary.json``'s). Nothing is written per realisation unless its time series is kept
(``--keep-timeseries``). The swap is used only when the new table leaves the model's initial state
unchanged (the table's first row, the deck at t = 0, is the same: with ``sea.ramp`` > 0 it is zero);
otherwise the realisation is compiled in full. Tests check that both give the same numbers bit for bit.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..analysis.criteria import CRITERIA

__all__ = ["criteria_of", "realisation_scenario", "realisation_model", "evaluate", "run_realisation", "LOAD_METRICS"]

#: verdict criterion -> the [limits] key that switches it on (the verdict's own table, so that a new
#: limit of analysis.criteria is judged here too)
_LIMIT_CRITERIA = {criterion: key for criterion, (key, _unit) in CRITERIA.items()}
OVERTURNING = "overturning"  # the run stopped on a safety event: overturned or a hard point through the deck
ANY = "any"

#: per-realisation extremes fitted with a Gumbel law: metric prefix -> (minima?, unit)
LOAD_METRICS = {
    "max_rope_tension_N": (False, "N"),
    "max_towbar_tension_N": (False, "N"),
    "max_towbar_compression_N": (False, "N"),
    "max_tie_down_tension_N": (False, "N"),
    "max_strut_force_N": (False, "N"),
    "max_tire_load_N": (False, "N"),
    "min_stability_margin": (True, "N m"),
}


def criteria_of(scenario) -> list[str]:
    """The criteria judged for a scenario: each limit it sets (verdict names), overturning, and any."""
    from ..analysis.criteria import limits_from_scenario

    lim = limits_from_scenario(scenario)
    out = []
    for criterion, key in _LIMIT_CRITERIA.items():
        if key == "lift_off_allowed":
            if lim.get(key) is False:
                out.append(criterion)
        elif key in lim and (key != "tie_down_load" or lim[key]):
            out.append(criterion)
    return out + [OVERTURNING, ANY]


def realisation_scenario(scenario, seed: int):
    """The condition's scenario with ``sea.seed = seed`` (no re-validation: only the seed changes)."""
    return scenario.model_copy(update={"sea": scenario.sea.model_copy(update={"seed": int(seed)})})


def realisation_model(model, scenario, rao=None):
    """``model`` (compiled for the same scenario with another seed) with the ship table of ``scenario``'s
    seed; None when the swap would change the initial state (then compile in full)."""
    from ..model.elements.ship import sea_motion_table, stage_grid

    half, n = stage_grid(scenario)
    table, meta = sea_motion_table(scenario, half, n, rao=rao)
    old = model.arrays.ship_table
    if table.shape != old.shape or not np.array_equal(table[0], old[0]):
        return None
    table.setflags(write=False)  # frozen like every model array (and the same numba type: no recompiling)
    return dataclasses.replace(model, arrays=model.arrays._replace(ship_table=table), sea=meta)


def _nanmax(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.nanmax(x)) if x.size and not np.all(np.isnan(x)) else math.nan


def _columns(ds, var, dim, select=None):
    """(label, samples) per element of ``ds[var]`` along ``dim`` (after picking ``select`` {dim: label});
    plain numpy indexing: xarray's sel and transpose cost more than the reductions here."""
    da = ds[var]
    values = np.asarray(da.values, dtype=float)
    dims = list(da.dims)
    for d, label in (select or {}).items():
        k = dims.index(d)
        values = np.take(values, list(da[d].values).index(label), axis=k)
        dims.pop(k)
    values = np.moveaxis(values, [dims.index("time"), dims.index(dim)], [0, 1])
    for j, label in enumerate(da[dim].values):
        yield str(label), values[:, j]


def metrics(ds) -> dict[str, float]:
    """Per-realisation extremes (floats, NaN when not computable), ``<metric>.<element>``."""
    out: dict[str, float] = {}
    dv = ds.data_vars
    if "rope_tension" in dv:
        for label, x in _columns(ds, "rope_tension", "winch"):
            out[f"max_rope_tension_N.{label}"] = _nanmax(x)
    if "towbar_force" in dv:
        for label, x in _columns(ds, "towbar_force", "tow_bar", {"component": "axial"}):
            out[f"max_towbar_tension_N.{label}"] = _nanmax(x)
            out[f"max_towbar_compression_N.{label}"] = _nanmax(-x)
    if "tie_down_tension" in dv:
        for label, x in _columns(ds, "tie_down_tension", "tie_down"):
            out[f"max_tie_down_tension_N.{label}"] = _nanmax(x)
    if "gear_force" in dv:
        for label, x in _columns(ds, "gear_force", "gear"):
            out[f"max_strut_force_N.{label}"] = _nanmax(np.abs(x))
    if "tire_force" in dv:
        for label, x in _columns(ds, "tire_force", "tire", {"direction": "vertical"}):
            out[f"max_tire_load_N.{label}"] = _nanmax(x)
    if "stability_margin" in dv:
        for label, x in _columns(ds, "stability_margin", "body"):
            out[f"min_stability_margin.{label}"] = -_nanmax(-x)
    time = np.asarray(ds["time"].values, dtype=float)
    dt = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    for var in ("sideslip", "off_ground"):
        if var in dv:
            for label, x in _columns(ds, var, "tire"):
                out[f"{var}_time_s.{label}"] = float(np.count_nonzero(x > 0)) * dt
    if "euler_angles" in dv:
        for axis, name in (("x", "roll"), ("y", "pitch")):
            out[f"max_abs_relative_{name}_deg.aircraft"] = _nanmax(np.abs(ds["euler_angles"].sel(axis=axis).values))
    return out


#: the outputs the verdict (analysis/criteria.py) and :func:`metrics` read: a realisation builds only these
VERDICT_OUTPUTS = frozenset(
    {
        "rope_tension",
        "towbar_force",
        "tie_down_tension",
        "gear_force",
        "tire_force",
        "stability_margin",
        "sideslip",
        "sliding",
        "off_ground",
        "euler_angles",
        "tractor_euler_angles",
    }
)


def evaluate(model, scenario, kernel_out, criteria: list[str], full: bool = False) -> tuple[dict[str, Any], Any]:
    """The realisation's record (status, judged, the violated criteria, the metrics) and its Dataset
    (with ``full``: every output, as ``decktow run`` writes it; else only :data:`VERDICT_OUTPUTS`)."""
    from ..analysis.criteria import verdict
    from ..physics import layout as L
    from ..result import build_dataset
    from ..simulate import _STATUS_NAME, _STATUS_TEXT

    rec, rec_state, ns, status, element, t_stop = kernel_out
    complete = status == L.STATUS_OK
    message = (
        "complete"
        if complete
        else f"run stopped at t = {t_stop:.4f} s: {_STATUS_TEXT.get(status, status)} ({model.element_name(element)})"
    )
    only = None if full else VERDICT_OUTPUTS
    ds = build_dataset(model, scenario, rec, rec_state, ns, complete=complete, message=message, only=only)
    run_status = _STATUS_NAME.get(status, "diverged")
    ds.attrs["run_status"] = run_status
    if status == L.STATUS_OVERTURNED:
        ds.attrs["overturned_body"] = model.body_names[element % 1000]
        ds.attrs["overturned_time_s"] = float(t_stop)
    judged = run_status != "diverged"
    v = verdict(ds, {})
    hit = {c["criterion"] for c in v["violations"]}
    if any(c["criterion"] == "run_incomplete" and c["element"] != "diverged" for c in v["violations"]):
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
        "final_time_s": float(ds["time"].values[-1]) if ds.sizes["time"] else 0.0,
        "violated": violated,
        "metrics": metrics(ds),
    }
    if not judged:
        record["message"] = message
    return record, ds


def run_realisation(model, scenario, seed: int, criteria: list[str], rao=None, full: bool = False):
    """Simulate realisation ``seed`` of a condition whose compiled ``model`` and validated ``scenario``
    (any seed) are given. Returns (record, Dataset); ``full``: the Dataset with every output."""
    from ..model.compile import compile_model
    from ..simulate import run_kernel

    sc = realisation_scenario(scenario, seed)
    m = realisation_model(model, sc, rao)
    if m is None:
        m = compile_model(sc)
    record, ds = evaluate(m, sc, run_kernel(m), criteria, full)
    return {"seed": int(seed), **record}, ds
