"""A run's summary as a tidy table: one row per scalar, each with its unit.

summary.json nests its values (``{element: value}``, ``{element: {component: value}}``, ranges as
``[min, max]``, flagged intervals as ``[[t0, t1], ...]``) and names its units only in some keys. The
units come from the declarations: every summary entry is a :class:`decktow.elements.Summary` of an
:class:`decktow.elements.Output` whose ``units`` it keeps (or ``s`` for a time, ``1`` for a flag or a
count), so :func:`summary_unit` needs no table of its own. :func:`summary_records` flattens a summary
into rows ``{quantity, element, component, value, unit}``; ``decktow.read_summary`` gives them as a
pandas DataFrame, the verdict's checks included (``utilisation`` and ``peak`` per criterion and element).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

__all__ = ["summary_unit", "summary_records", "read_summary", "declared_summaries", "COLUMNS"]

COLUMNS = ["quantity", "element", "component", "value", "unit"]

#: the unit of a reduction's value when it is not the output's own
_REDUCTION_UNITS = {
    "time_of_max": "s",
    "time_of_min": "s",
    "flag_time": "s",
    "flag_intervals": "s",
    "first_flag_time": "s",
    "strikes": "s",
    "any_flag": "1",
    "flag_fraction": "1",
}

#: summary entries that come from the run's attributes, not from a declared output
_ATTRIBUTE_UNITS = {
    "complete": "1",
    "status": "",
    "overturned": "s",
    "final_time_s": "s",
    "format_version": "1",
}


_DECLARED: dict = {}  # the element modules' OUTPUTS (by identity) -> their summary entries


def declared_summaries() -> dict[str, tuple[str, str]]:
    """``{summary key: (output units, reduction)}`` of every declared summary entry; built once per set
    of the element modules' ``OUTPUTS`` declarations (a study's table asks per row; read only)."""
    from ..elements import BLOCKS

    key = tuple(id(blk.OUTPUTS) for blk in BLOCKS)
    found = _DECLARED.get(key)
    if found is None:
        found = {s.key: (o.units, s.reduction) for blk in BLOCKS for o in blk.OUTPUTS for s in o.summaries}
        _DECLARED.clear()
        _DECLARED[key] = found
    return found


def summary_unit(key: str, element: str | None = None, elements: list[str] | None = None) -> str:
    """The unit of a summary entry ``key`` (of one ``element``): its output's units, or ``s`` for a
    time and ``1`` for a flag, a ratio or a count, in the units decktow shows (``deg``, where results.nc
    spells ``degree``); an output of mixed comma-separated units (none since format version 4) gives the
    unit of ``element``, by its place in ``elements``."""
    if key in _ATTRIBUTE_UNITS:
        return _ATTRIBUTE_UNITS[key]
    found = declared_summaries().get(key)
    if found is None:
        return "1"
    units, reduction = found
    if reduction in _REDUCTION_UNITS:
        return _REDUCTION_UNITS[reduction]
    parts = [u.strip() for u in units.split(",")]
    if len(parts) > 1 and elements and element in elements and len(parts) == len(elements):
        return parts[elements.index(element)]
    return units


def scalar(v) -> float:
    """A summary value as a float: None -> NaN, a bool -> 0/1."""
    if v is None:
        return math.nan
    if isinstance(v, bool):
        return 1.0 if v else 0.0
    return float(v)


def _verdict_records(verdict: dict) -> list[dict[str, Any]]:
    n = float(len(verdict.get("violations", [])))
    rows = [_row("safe", "", "", scalar(verdict.get("safe")), "1"), _row("violations", "", "", n, "1")]
    for c in verdict.get("checks", []):
        rows.append(_row("utilisation", c["element"], c["criterion"], scalar(c["utilisation"]), "1"))
        rows.append(_row("peak", c["element"], c["criterion"], scalar(c["peak"]), c["unit"]))
    return rows


#: the units of a fatigue entry's numbers (analysis.fatigue); its text (curve, assumed) is left out
FATIGUE_UNITS = {"del_range": "N", "max_range": "N", "start_s": "s"}


def _fatigue_records(fatigue: dict) -> list[dict[str, Any]]:
    """One row per number of each fatigue element: quantity ``fatigue_<key>`` (``fatigue_damage``, ...)."""
    return [
        _row(f"fatigue_{k}", element, "", scalar(v), FATIGUE_UNITS.get(k, "1"))
        for element, entry in fatigue.items()
        for k, v in entry.items()
        if isinstance(v, int | float)
    ]


def _timed_records(key: str, entries: list) -> list[dict[str, Any]]:
    """``events``: one row ``event_time`` per applied event (element: its name, component: its action; one
    logged with a ``note``, not applied, has no row); ``manoeuvres``: ``manoeuvre_start`` and, once steady,
    ``manoeuvre_steady`` per manoeuvre [s]."""
    if key == "events":
        applied = [e for e in entries if "note" not in e]
        return [_row("event_time", str(e["name"]), str(e["action"]), scalar(e["time_s"]), "s") for e in applied]
    rows = [_row("manoeuvre_start", str(m["name"]), "", scalar(m["start_s"]), "s") for m in entries]
    return rows + [
        _row("manoeuvre_steady", str(m["name"]), "", scalar(m["steady_s"]), "s")
        for m in entries
        if m.get("steady_s") is not None
    ]


def _row(quantity: str, element: str, component: str, value: float, unit: str) -> dict[str, Any]:
    return {"quantity": quantity, "element": element, "component": component, "value": value, "unit": unit}


def _nested(key: str, value, reduction: str | None) -> list[tuple[str, str, Any]]:
    """(element, component, scalar) of one entry's value."""
    if isinstance(value, list):
        if reduction == "change":  # cg_displacement_m: [dx, dy, dz]
            return [("", axis, v) for axis, v in zip("xyz", value, strict=False)]
        return [("", str(i), v) for i, v in enumerate(value)]
    if not isinstance(value, dict):
        return [("", "", value)]
    out = []
    for element, v in value.items():
        if reduction == "range" and isinstance(v, list):
            out += [(element, "min", v[0]), (element, "max", v[1])]
        elif reduction == "flag_intervals" and isinstance(v, list):
            out += [
                (element, f"{i}.{end}", t)
                for i, iv in enumerate(v)
                for end, t in zip(("start", "end"), iv, strict=True)
            ]
        elif reduction in ("strikes", "snatch_peaks") and isinstance(v, list):
            out += [(element, str(i), t) for i, t in enumerate(v)]
        elif isinstance(v, dict):
            out += [(element, comp, x) for comp, x in v.items()]
        else:
            out.append((element, "", v))
    return out


def summary_records(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """The summary's scalars as rows ``{quantity, element, component, value, unit}``: the declared
        entries (ranges as ``min`` / ``max`` components, intervals as ``<i>.start`` / ``<i>.end``), the
        run's status entries, and the verdict (``safe`` 0/1, NaN when not judged; ``violations``, the
        count; per check ``utilisation`` [1] and ``peak`` with the criterion as the component; per fatigue
    element ``fatigue_damage``, ``fatigue_del_range`` [N], ...; each event's ``event_time`` and each
    manoeuvre's ``manoeuvre_start`` / ``manoeuvre_steady`` [s]). Text
        entries (``status``, ``warnings``) are left out; booleans are 0/1."""
    declared = declared_summaries()
    rows: list[dict[str, Any]] = []
    for key, value in summary.items():
        if key == "verdict":
            rows += _verdict_records(value)
            continue
        if key == "fatigue":
            rows += _fatigue_records(value)
            continue
        if key in ("events", "manoeuvres"):  # what happened and when: its time [s] per name
            rows += _timed_records(key, value)
            continue
        if key in ("status", "warnings", "format_version"):
            continue
        reduction = declared.get(key, (None, None))[1]
        parts = _nested(key, value, reduction)
        elements = list(value) if isinstance(value, dict) else None
        for element, component, v in parts:
            if isinstance(v, str):
                continue
            unit = summary_unit(key, element, elements)
            rows.append(_row(key, element, component, scalar(v), unit))
    return rows


def read_summary(source):
    """A run's summary as a tidy pandas DataFrame (:func:`summary_records`).

    Parameters
    ----------
    source : str, Path or dict
        A ``summary.json`` file, a run's output folder holding one, or a summary dict
        (``Result.summary``).

    Returns
    -------
    pandas.DataFrame
        Columns ``quantity``, ``element``, ``component``, ``value`` (float; NaN for a missing value) and
        ``unit``, one row per scalar: e.g. ``df.query("quantity == 'utilisation'")`` lists every
        judged criterion and element with how much of its limit the run used.
    """
    import pandas as pd

    if isinstance(source, dict):
        summary = source
    else:
        path = Path(source)
        if path.is_dir():
            path = path / "summary.json"
        summary = json.loads(path.read_text(encoding="utf-8"))
    return pd.DataFrame(summary_records(summary), columns=COLUMNS)
