"""An operability study's outputs: tables, envelope.nc, figures and report.md, all written atomically.

Layout of ``--out``::

    operability.json                 the study's identity, decktow's fingerprint, the conditions (--resume)
    realisations/<hash>/<i>.json     batch files: every finished realisation's record
    timeseries/<condition>/r<i>.nc   with --keep-timeseries N: the first N realisations' Datasets
    conditions.parquet, .csv         one row per condition and criterion
    realisations.parquet             one row per realisation: seed, status, violations, extremes
    extremes.parquet, .csv           the Gumbel fit of the extremes per condition, metric and element
    utilisation.parquet, .csv        the utilisation of each limit per condition: median, 90 %, 99 % quantiles
    events.parquet, .csv             with events: per condition and event, how many realisations had it fire, when
    operability.csv                  with a [scatter]: the percentage of time operable
    envelope.nc                      the decisions and probabilities over the condition axes
    figures/                         polar envelopes, exceedance curves, Gumbel plots
    report.md                        what decides the envelope
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from ..io import atomic_write_bytes, atomic_write_text, write_netcdf
from .envelope import condition_rows, event_rows, extreme_rows, operability, utilisation_rows, values_of
from .spec import key_column, short_key

__all__ = ["write_outputs", "realisation_rows", "write_table", "envelope_dataset", "DECISION_CODE"]

DECISION_CODE = {"go": 1, "undecided": 0, "no-go": -1}


def realisation_rows(study, records) -> list[dict]:
    from .realisation import criteria_of

    rows = []
    metric_names = sorted({m for c in study.conditions for r in records[c.key].values() for m in r["metrics"]})
    # how much of each limit each realisation used: the criterion's largest over its elements, then each
    # element's (NaN: not evaluated, or a record without utilisation: a batch file not as this decktow writes it)
    used = sorted({k for c in study.conditions for r in records[c.key].values() for k in r.get("utilisation", {})})
    largest = list(dict.fromkeys(k.partition(".")[0] for k in used))
    from ..model.events import scheduled

    events = list(dict.fromkeys(e["name"] for c in study.conditions for e in scheduled(c.scenario)))
    for c in study.conditions:
        criteria = criteria_of(c.scenario)
        for i in sorted(records[c.key]):
            r = records[c.key][i]
            row = {
                "condition": c.name,
                **values_of(study, c),
                "realisation": int(i),
                "seed": int(r["seed"]),
                "status": r["status"],
                "judged": bool(r["judged"]),
            }
            for crit in criteria:
                v = r["violated"].get(crit)
                row[f"violated_{crit}"] = None if v is None else bool(v)
            for m in metric_names:
                row[m] = float(r["metrics"].get(m, math.nan))
            u = r.get("utilisation")
            for crit in largest:
                v = [x for k, x in (u or {}).items() if k.partition(".")[0] == crit]
                row[f"utilisation_{crit}"] = max(v) if v else math.nan
            row["utilisation_any"] = max(u.values()) if u else math.nan
            for k in used:
                row[f"utilisation_{k}"] = float((u or {}).get(k, math.nan))
            if events:  # when each event fired (NaN: it did not, or the record has none: events_recorded)
                fired = r.get("events")
                row["events_recorded"] = fired is not None
                for name in events:
                    row[f"event_{name}_time_s"] = float((fired or {}).get(name, math.nan))
            rows.append(row)
    return rows


def _arrow_table(rows: list[dict]):
    import pyarrow as pa

    if not rows:
        return pa.table({})
    columns = list(rows[0])
    for r in rows[1:]:
        for k in r:
            if k not in columns:
                columns.append(k)
    data = {}
    for col in columns:
        vals = [r.get(col) for r in rows]
        sample = next((v for v in vals if v is not None), None)
        if isinstance(sample, bool):
            typ = pa.bool_()
        elif isinstance(sample, int):
            typ = pa.int64()
        elif isinstance(sample, float):
            typ = pa.float64()
            vals = [math.nan if v is None else v for v in vals]
        else:
            typ = pa.string()
            vals = [None if v is None else str(v) for v in vals]
        data[col] = pa.array(vals, type=typ)
    return pa.table(data)


def _csv_value(v):
    """A cell of a CSV table: a float as repr (exact), NaN empty, an infinity ``inf`` / ``-inf`` (a
    utilisation of a broken limit of 0: Python's and pandas' float() read it)."""
    if isinstance(v, float):
        return repr(float(v)) if not math.isnan(v) else ""
    return v


def write_table(rows: list[dict], parquet: Path | None, csv_path: Path | None) -> None:
    """Write rows as Parquet and/or CSV (floats as repr: exact), atomically."""
    if parquet is not None:
        import pyarrow.parquet as pq

        buf = io.BytesIO()
        pq.write_table(_arrow_table(rows), buf)
        atomic_write_bytes(parquet, buf.getvalue())
    if csv_path is not None:
        text = io.StringIO()
        fields = list(rows[0]) if rows else []
        w = csv.DictWriter(text, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv_value(v) for k, v in r.items()})
        atomic_write_text(csv_path, text.getvalue())


def envelope_dataset(study, rows, extremes):
    """The decisions, probabilities and extremes on the condition axes (one dimension per key)."""
    import xarray as xr

    from ..cf import CONVENTIONS, cf_unit, label_long_name

    dims = [short_key(k) for k in study.keys]
    coords, seen_si = {}, {}
    for k, d in zip(study.keys, dims, strict=True):
        seen = []
        for c in study.conditions:
            v = c.si[k]
            v = json.dumps(v) if isinstance(v, list) else v
            if v not in seen:
                seen.append(v)
        _, unit, factor = key_column(k)  # the units the report shows: angles in degrees
        shown = [v * factor if isinstance(v, float) else v for v in seen]
        attrs = {"long_name": k} if isinstance(seen[0], str) else {"long_name": k, "units": cf_unit(unit or "1")}
        coords[d], seen_si[d] = (d, shown, attrs), seen
    shape = [len(coords[d][1]) for d in dims]
    criteria = list(dict.fromkeys(r["criterion"] for r in rows))
    pos = {}
    for c in study.conditions:
        at = []
        for k, d in zip(study.keys, dims, strict=True):
            v = json.dumps(c.si[k]) if isinstance(c.si[k], list) else c.si[k]
            at.append(seen_si[d].index(v))
        pos[c.name] = tuple(at)

    def grid(dtype, fill):
        return np.full([len(criteria), *shape], fill, dtype=dtype)

    arrays = {name: grid(float, np.nan) for name in ("probability", "ci_low", "ci_high")}
    counts = {name: grid(np.int64, -1) for name in ("violations", "realisations", "diverged")}
    decision = grid(np.int8, 0)
    for r in rows:
        at = (criteria.index(r["criterion"]), *pos[r["condition"]])
        for name in arrays:
            arrays[name][at] = r[name]
        for name in counts:
            counts[name][at] = r[name]
        decision[at] = DECISION_CODE[r["decision"]]
    data = {}
    cdims = ["criterion", *dims]
    data["probability"] = (cdims, arrays["probability"], {"units": "1", "long_name": "P(violation in the exposure)"})
    data["ci_low"] = (cdims, arrays["ci_low"], {"units": "1", "long_name": "95 % Wilson interval, lower bound"})
    data["ci_high"] = (cdims, arrays["ci_high"], {"units": "1", "long_name": "95 % Wilson interval, upper bound"})
    for name in counts:
        data[name] = (cdims, counts[name], {"units": "1", "long_name": f"number of {name}"})
    data["decision"] = (
        cdims,
        decision,
        {
            "long_name": "go / undecided / no-go",
            "flag_values": np.array([1, 0, -1], dtype=np.int8),
            "flag_meanings": "go undecided no-go",
        },
    )
    names = list(dict.fromkeys(f"{e['metric']}.{e['element']}" for e in extremes))
    unit_of = {f"{e['metric']}.{e['element']}": cf_unit(e.get("unit") or "1") for e in extremes}
    # one unit per variable when every extreme shares it; else each extreme's unit in extreme_unit
    units = {"units": unit_of[names[0]]} if names and len(set(unit_of.values())) == 1 else {}
    if names:
        for q, long in (
            ("most_probable", "most probable extreme in the exposure (Gumbel mode)"),
            ("p1e-2", "extreme exceeded with probability 1e-2 in the exposure (Gumbel)"),
            ("p1e-3", "extreme exceeded with probability 1e-3 in the exposure (Gumbel)"),
            ("ppcc", "Gumbel probability-plot correlation coefficient"),
        ):
            a = np.full([len(names), *shape], np.nan)
            for e in extremes:
                a[(names.index(f"{e['metric']}.{e['element']}"), *pos[e["condition"]])] = e[q]
            unit = {"units": "1"} if q == "ppcc" else units
            data[f"extreme_{q.replace('-', '_')}"] = (["extreme", *dims], a, {"long_name": long, **unit})
        coords["extreme"] = ("extreme", names, {"long_name": label_long_name("extreme")})
        coords["extreme_unit"] = ("extreme", [unit_of[n] for n in names], {"long_name": "unit of the extreme"})
    coords["criterion"] = ("criterion", criteria, {"long_name": label_long_name("criterion")})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(
        {
            "title": f"decktow operability study {study.name}",
            "base": study.base,
            "acceptance": study.acceptance,
            "master_seed": study.seed,
            "exposure_s": float(study.conditions[0].scenario.duration),
            "decision_rule": "go: ci_high < acceptance; no-go: ci_low > acceptance; else undecided (criterion 'any')",
            "Conventions": CONVENTIONS,
            **_provenance(),
        }
    )
    return ds


def _provenance() -> dict:
    """envelope.nc's CF ``history`` and ``source``, with the date, decktow's version and the command line."""
    from datetime import UTC, datetime

    from ..provenance import command_line, decktow_version

    version, cmd = decktow_version(), command_line()
    date = datetime.now(UTC).replace(microsecond=0).isoformat().replace("+00:00", "Z")
    return {
        "date_created": date,
        "decktow_version": version,
        "command_line": cmd,
        "history": f"{date}: {cmd} (decktow {version})",
        "source": f"decktow {version} (https://github.com/decktow/decktow; docs/operability.md)",
    }


def write_outputs(study, out: Path, records, *, figures: bool = True, warnings=None) -> dict:
    out = Path(out)
    rows = condition_rows(study, records)
    extremes = extreme_rows(study, records)
    paths = {
        "conditions": out / "conditions.parquet",
        "conditions_csv": out / "conditions.csv",
        "realisations": out / "realisations.parquet",
        "extremes": out / "extremes.parquet",
        "extremes_csv": out / "extremes.csv",
        "utilisation": out / "utilisation.parquet",
        "utilisation_csv": out / "utilisation.csv",
        "envelope": out / "envelope.nc",
        "report": out / "report.md",
    }
    write_table(rows, paths["conditions"], paths["conditions_csv"])
    write_table(realisation_rows(study, records), paths["realisations"], None)
    write_table(extremes, paths["extremes"], paths["extremes_csv"])
    used = utilisation_rows(study, records)
    write_table(used, paths["utilisation"], paths["utilisation_csv"])
    fired = event_rows(study, records)
    if fired:  # per condition and event: how many realisations had it fire, and when
        paths["events"], paths["events_csv"] = out / "events.parquet", out / "events.csv"
        write_table(fired, paths["events"], paths["events_csv"])
    oper = operability(study, rows)
    if oper:
        paths["operability"] = out / "operability.csv"
        write_table(oper, None, paths["operability"])
    from .fatigue import fatigue_figure, fatigue_rows

    yearly, by_cell = fatigue_rows(study, records, rows)
    if yearly:  # damage per operation and per year (no-go cells left out: those moves are not done)
        paths["fatigue"], paths["fatigue_by_sea_state"] = out / "fatigue.csv", out / "fatigue_by_sea_state.csv"
        write_table(yearly, None, paths["fatigue"])
        write_table(by_cell, None, paths["fatigue_by_sea_state"])
    if warnings is None:  # what of the study lies off the ship's deck (decktow.elements.geometry)
        from .report import study_warnings

        warnings = study_warnings(study, records)
    env = envelope_dataset(study, rows, extremes)
    if warnings:  # for report.html, which reads the folder's files
        env.attrs["geometry_warnings"] = json.dumps(warnings)
    write_netcdf(env, paths["envelope"])
    drawn = []
    if figures:
        from .figures import study_figures

        drawn = study_figures(study, out / "figures", rows, records, extremes)
        drawn += fatigue_figure(by_cell, out / "figures")
        paths["figures"] = out / "figures"
    from .report import report_text

    text = report_text(study, rows, extremes, oper, drawn, warnings, used, fatigue=yearly, events=fired)
    atomic_write_text(paths["report"], text)
    return paths
