"""A study's output folder: one result per case, written atomically, and the long tables.

Layout of ``--out``::

    study.json              the study's cases, their overrides and decktow's code fingerprint (checked by --resume)
    results/<case>.nc       the case's Dataset          (written first; not with --no-timeseries)
    results/<case>.json     its status, summary, wall time (written last: the case is finished)
    results/<case>.error.json  a case that raised (no .json, status ``error``): rerun by --resume
    cases.parquet, cases.csv   long format: case, metric, element, value, unit, status (the case's, on every row);
                            when each event fired and the ship's manoeuvre began (:func:`timing_rows`)
    figures/, paper_comparison.csv   (built-in studies)
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..analysis.tidy import FATIGUE_UNITS
from ..analysis.tidy import scalar as _num
from ..io import atomic_write_bytes, atomic_write_text

__all__ = [
    "finished_cases",
    "summary_rows",
    "write_tables",
    "read_case",
    "case_status",
    "expected_timings",
    "timings",
    "COLUMNS",
    "FAILED",
    "TIMING_METRICS",
]

COLUMNS = ["case", "metric", "element", "value", "unit", "status"]

#: the statuses of a case that failed (exit 1 of ``decktow study``): a numerical failure, or the case raised
FAILED = ("diverged", "error")


#: the table's metrics of what happened and when [s], by name (:func:`timings`)
TIMING_METRICS = ("event_time", "manoeuvre_start", "manoeuvre_steady")


def expected_timings(scenario) -> dict[str, list[str]]:
    """The names a case of ``scenario`` has a time row for, whether or not they happen in its run:
    ``{"event_time": every event its run can log (its [[events]], then its automatic breaks:
    :func:`decktow.model.events.scheduled`), "manoeuvre_start" and "manoeuvre_steady": the ship's
    manoeuvre, when it has one}``."""
    from ..elements.manoeuvre import NAME
    from ..model.events import scheduled

    turns = [NAME] if getattr(scenario.ship, "manoeuvre", None) is not None else []
    return {"event_time": [e["name"] for e in scheduled(scenario)], "manoeuvre_start": turns, "manoeuvre_steady": turns}


def timings(summary: dict[str, Any], expected: dict[str, list[str]] | None = None) -> dict[str, dict[str, Any]]:
    """When things happened in a case, from its summary: ``{metric: {name: time [s] or None}}`` for
    :data:`TIMING_METRICS`. ``event_time``: each event's first applied time (an event logged with a
    ``note``, not applied because its element had broken or its tractor was stopping already, and one that
    did not fire: None);
    ``manoeuvre_start`` / ``manoeuvre_steady``: the ship's manoeuvre's start and the end of its ramp (None:
    the run ended before). ``expected`` (:func:`expected_timings`) names those that may not have happened,
    first and in its order; the names the summary has beyond them follow."""
    from ..model.events import fired

    expected = expected or {}
    events = summary.get("events") or []
    turns = {str(m["name"]): m for m in summary.get("manoeuvres") or []}
    happened = {
        "event_time": fired(events),
        "manoeuvre_start": {name: m.get("start_s") for name, m in turns.items()},
        "manoeuvre_steady": {name: m.get("steady_s") for name, m in turns.items()},
    }
    logged = {"event_time": [str(e["name"]) for e in events], "manoeuvre_start": list(turns)}
    logged["manoeuvre_steady"] = logged["manoeuvre_start"]
    out = {}
    for metric in TIMING_METRICS:
        names = dict.fromkeys([*expected.get(metric, []), *logged[metric]])
        out[metric] = {name: happened[metric].get(name) for name in names}
    return out


def summary_rows(
    case: str, summary: dict[str, Any], status: str | None = None, expected: dict[str, list[str]] | None = None
) -> list[dict[str, Any]]:
    """The long-format rows of one case's summary (intervals appear as their durations ``*_time_s``), each
    with the case's ``status`` (default: the summary's, :func:`case_status`); when each event fired and the
    ship's manoeuvre began and became steady, one row per name (:func:`timings`; NaN: it did not happen),
    the names of ``expected`` (:func:`expected_timings` of the case's scenario) included."""
    rows = []
    status = status or case_status({"summary": summary})

    from ..analysis.tidy import declared_summaries, summary_unit
    from ..result import SAFETY_STOPS

    elements: dict = {}  # the metric being added: its element labels (an output of mixed units names them)

    def add(metric, element, value, unit=None):
        unit = unit or summary_unit(metric, element, elements.get(metric))
        row = {"case": case, "metric": metric, "element": element, "value": _num(value), "unit": unit}
        rows.append({**row, "status": status})

    reduction = {key: r for key, (_, r) in declared_summaries().items()}
    for metric, value in summary.items():
        if metric.endswith("_intervals_s") or metric in ("final_time_s", "format_version", "provenance"):
            continue  # intervals: as sideslip_time_s / off_ground_time_s; the version and provenance are no metric
        if metric == "complete":
            add(metric, "", value, "1")
        elif metric == "verdict":  # the verdict as safe 0/1 (NaN: not judged) and the number of violations
            safe = value.get("safe")
            add("safe", "", None if safe is None else bool(safe), "1")
            add("violations", "", len(value.get("violations", [])), "1")
            for c in value.get("checks", []):  # how much of each limit the case used: <criterion>_utilisation
                add(f"{c['criterion']}_utilisation", c["element"], c["utilisation"], "1")
        elif reduction.get(metric) == "range":  # {element: [min, max]}: gear_force_min_N, gear_force_max_N
            for element, (lo, hi) in value.items():
                unit = summary_unit(metric, element)
                add(metric.replace("_range", "_min", 1), element, lo, unit)
                add(metric.replace("_range", "_max", 1), element, hi, unit)
        elif metric == "fatigue":  # {element: {damage, del_range, ...}}: fatigue_damage, fatigue_del_range, ...
            for element, entry in value.items():
                for k, v in entry.items():
                    if isinstance(v, int | float) and not isinstance(v, bool):
                        add(f"fatigue_{k}", element, v, FATIGUE_UNITS.get(k, "1"))
        elif metric == "warnings":  # what lies off the ship's deck (decktow.elements.geometry): their number
            add("warnings", "", len(value), "1")
        elif reduction.get(metric) == "strikes":  # {element: [times]}: the number of strikes
            for element, times in value.items():
                add(metric, element, len(times), "1")
        elif metric == "status":  # the status itself: the column of every row (write_tables)
            add("safety_stop", "", value in SAFETY_STOPS, "1")  # 1: overturned or deck penetration
        elif metric == "overturned":  # {body: time of the overturn stop [s], or None}
            for element, v in value.items():
                add(metric, element, v, "s")
        elif metric == "cg_displacement_m":
            for axis, v in zip("xyz", value, strict=True):
                add(metric, axis, v, "m")
        elif isinstance(value, dict):
            elements[metric] = list(value)
            for element, v in value.items():
                if isinstance(v, dict):  # per tow bar: {bar: {component: v}}
                    for comp, x in v.items():
                        add(metric, f"{element}.{comp}", x)
                else:
                    add(metric, element, v, "1" if isinstance(v, bool) else None)
        elif isinstance(value, int | float):
            add(metric, "", value)
    for metric, times in timings(summary, expected).items():  # the summary's events and manoeuvres (lists)
        for name, t in times.items():
            add(metric, name, t, "s")
    return rows


def result_paths(out: Path, case: str) -> tuple[Path, Path, Path]:
    r = Path(out) / "results"
    return r / f"{case}.nc", r / f"{case}.json", r / f"{case}.error.json"


def finished_cases(out: Path, timeseries: bool = True) -> set[str]:
    """Cases with a finished result: their .json (written after the .nc) exists, and their .nc unless the
    study keeps no time series."""
    r = Path(out) / "results"
    if not r.is_dir():
        return set()
    done = set()
    for j in r.glob("*.json"):
        if j.name.endswith(".error.json"):
            continue
        case = j.name[: -len(".json")]
        if not timeseries or (r / f"{case}.nc").is_file():
            done.add(case)
    return done


def read_case(out: Path, case: str) -> dict | None:
    _, j, e = result_paths(out, case)
    if j.is_file():
        return json.loads(j.read_text(encoding="utf-8"))
    if e.is_file():
        return json.loads(e.read_text(encoding="utf-8"))
    return None


def case_status(record: dict | None) -> str | None:
    """How a case ended, from its record (:func:`read_case`): the run's status (``complete``,
    ``overturned``, ``deck_penetration``, ``diverged``: summary.json's words), ``error`` for a case that
    raised; None without a record. Records written before the status was recorded: from the summary."""
    if record is None:
        return None
    if "error" in record:
        return "error"
    summary = record.get("summary", {})
    status = str(record.get("status") or summary.get("status") or "complete")
    complete = summary.get("complete", record.get("complete", True))
    return "diverged" if status == "complete" and not complete else status  # incomplete: not "complete"


def write_tables(out: Path, cases: list[str], expected: Callable[[str], dict] | None = None) -> list[dict[str, Any]]:
    """Write ``cases.parquet`` and ``cases.csv`` (atomically) from the cases' result files.

    Every row carries its case's ``status`` (:func:`case_status`). A case that failed (:data:`FAILED`)
    has a row ``metric = error`` with the first line of its message in ``element`` (the whole message
    and traceback: results/<case>.error.json or .json); a case stopped on a safety event has none: its
    metrics up to the stop are its result. ``expected(case)``: the names of its events and manoeuvre
    (:func:`expected_timings` of its scenario), so that one that did not happen has its NaN row; without
    it, the rows of those its summary logs."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows: list[dict[str, Any]] = []
    for case in cases:
        rec = read_case(out, case)
        if rec is None:
            continue
        status = case_status(rec)
        if status == "error":
            first = str(rec["error"]).strip().splitlines()[0] if str(rec["error"]).strip() else "error"
            message = first
        else:
            rows.extend(summary_rows(case, rec["summary"], status, expected(case) if expected else None))
            message = rec.get("message", "incomplete")
        if status in FAILED:
            rows.append(
                {"case": case, "metric": "error", "element": message, "value": math.nan, "unit": "", "status": status}
            )
    table = pa.table(
        {c: [r[c] for r in rows] for c in COLUMNS},
        schema=pa.schema(
            [
                ("case", pa.string()),
                ("metric", pa.string()),
                ("element", pa.string()),
                ("value", pa.float64()),
                ("unit", pa.string()),
                ("status", pa.string()),
            ]
        ),
    )
    buf = pa.BufferOutputStream()
    pq.write_table(table, buf)
    atomic_write_bytes(Path(out) / "cases.parquet", buf.getvalue().to_pybytes())
    text = io.StringIO()
    w = csv.DictWriter(text, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({**r, "value": "" if math.isnan(r["value"]) else repr(r["value"])})
    atomic_write_text(Path(out) / "cases.csv", text.getvalue())
    return rows
