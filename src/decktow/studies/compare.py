"""Comparison across a study's cases: overlay figures and the table against the papers' numbers."""

from __future__ import annotations

import csv
import io
import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..cf import display_unit
from ..io import atomic_write_text
from .spec import FigureSpec, Study
from .store import TIMING_METRICS, read_case, result_paths, timings

__all__ = ["paper_comparison", "write_paper_comparison", "study_figures", "default_figures", "comparison_markdown"]


def _nested(value, element):
    """``value[element]``; a dotted element ``"tow_bar.longitudinal"`` reads the nested
    ``value["tow_bar"]["longitudinal"]`` (the form ``summary_rows`` flattens nested dicts to)."""
    if not isinstance(value, dict) or element in value or "." not in element:
        return value.get(element) if isinstance(value, dict) else None
    head, rest = element.split(".", 1)
    return _nested(value.get(head), rest)


def _leaves(value):
    """The numbers of a (nested) summary dict, depth first."""
    for v in value.values():
        if isinstance(v, dict):
            yield from _leaves(v)
        else:
            yield v


def _metric_value(summary: dict, metric: str, element, reduce: str = "max", index: int = 0, bound: int = 0):
    """One number from a case summary: ``summary[metric][element]`` (a dotted element such as
    ``tow_bar.longitudinal`` for the per-tow-bar dicts); a list of elements (or None: all) is reduced by
    max or sum; ``*_intervals_s`` gives interval ``index``'s start (bound 0) or end (1); ``event_time``,
    ``manoeuvre_start`` and ``manoeuvre_steady`` the time of an event or of the ship's manoeuvre, by name
    (the table's rows: :func:`decktow.studies.store.timings`; None when it did not happen)."""
    value = timings(summary)[metric] if metric in TIMING_METRICS else summary.get(metric)
    if value is None:
        return None
    if metric.endswith("_intervals_s"):
        iv = value.get(element, []) if isinstance(element, str) else []
        return iv[index][bound] if len(iv) > index else None
    if not isinstance(value, dict):
        return float(value)
    if isinstance(element, str):
        v = _nested(value, element)
        return None if v is None else float(v)
    picked = list(_leaves(value)) if element is None else [_nested(value, k) for k in element]
    vals = [float(v) for v in picked if v is not None]
    if not vals:
        return None
    return max(vals) if reduce == "max" else sum(vals)


def paper_comparison(study: Study, out: Path) -> list[dict[str, Any]]:
    """Rows ``quantity, paper, decktow, relative_difference`` (numbers) and trend rows
    (``paper`` = the statement, ``decktow`` = reproduced yes/no with the values)."""
    summaries = {}
    for c in study.cases:
        rec = read_case(out, c.name)
        summaries[c.name] = rec.get("summary") if rec and "summary" in rec else None
    rows = []
    for p in study.paper:
        s = summaries.get(p.case)
        v = None if s is None else _metric_value(s, p.metric, p.element, p.reduce, p.index, p.bound)
        if p.relative_to is not None:  # a relative change between two cases
            s0 = summaries.get(p.relative_to)
            v0 = None if s0 is None else _metric_value(s0, p.metric, p.element, p.reduce, p.index, p.bound)
            v = None if v is None or not v0 else v / v0 - 1.0
        rel = None if v is None or p.value == 0 else (v - p.value) / abs(p.value)
        rows.append(
            {
                "quantity": p.quantity,
                "paper": p.value,
                "decktow": v,
                "relative_difference": rel,
                "kind": "value",
                "source": p.source,
            }
        )
    for t in study.trend:
        vals = [
            None if summaries.get(c) is None else _metric_value(summaries[c], t.metric, t.element, t.reduce)
            for c in t.cases
        ]
        ok = None
        if all(v is not None for v in vals):
            pairs = list(zip(vals[:-1], vals[1:], strict=True))
            ok = all(b > a for a, b in pairs) if t.direction == "increasing" else all(b < a for a, b in pairs)
        shown = ", ".join(f"{c}: {'n/a' if v is None else f'{v:.4g}'}" for c, v in zip(t.cases, vals, strict=True))
        rows.append(
            {
                "quantity": t.statement,
                "paper": t.direction,
                "decktow": shown,
                "relative_difference": None,
                "kind": "trend",
                "reproduced": None if ok is None else ("yes" if ok else "no"),
                "source": t.source,
            }
        )
    return rows


def write_paper_comparison(study: Study, out: Path) -> list[dict[str, Any]]:
    rows = paper_comparison(study, out)
    cols = ["kind", "quantity", "paper", "decktow", "relative_difference", "reproduced", "source"]
    text = io.StringIO()
    w = csv.DictWriter(text, fieldnames=cols, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})
    atomic_write_text(Path(out) / "paper_comparison.csv", text.getvalue())
    return rows


def default_figures(ds) -> list[FigureSpec]:
    """One overlay figure per main metric, for a user's sweep."""
    figs = []
    if "rope_tension" in ds.data_vars:
        figs.append(
            FigureSpec(
                file="rope_tension.png", title="Rope tension by case", variables=["rope_tension"], panels="winch"
            )
        )
    if "towbar_force" in ds.data_vars:
        figs.append(
            FigureSpec(
                file="towbar_force.png", title="Tow-bar force by case", variables=["towbar_force"], panels="component"
            )
        )
    if "tire_force" in ds.data_vars:
        figs.append(
            FigureSpec(
                file="tire_lateral_force.png",
                title="Lateral tire force by case",
                variables=["tire_force"],
                select={"direction": "lateral"},
                panels="tire",
            )
        )
    if "gear_force" in ds.data_vars:
        figs.append(
            FigureSpec(file="gear_force.png", title="Strut force by case", variables=["gear_force"], panels="gear")
        )
    if "cg_velocity" in ds.data_vars:
        figs.append(
            FigureSpec(
                file="cg_velocity.png", title="Aircraft CG velocity by case", variables=["cg_velocity"], panels="axis"
            )
        )
    return figs


def study_figures(study: Study, out: Path, *, specs: list | None = None, folder: Path | None = None) -> list[Path]:
    """Draw the study's overlay figures (its [[figure]] rows, or :func:`default_figures`) into out/figures.

    ``specs`` replaces the figures drawn (e.g. ``"default"``: the main metrics' overlays, whatever the
    study's own rows); ``folder`` the folder they go to. Each panel draws the limits its quantity is
    judged against in the cases (:mod:`decktow.plots.limits`), a level that holds for some cases only
    labelled with their names.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import xarray as xr

    from ..plots.figures import LEGEND_OUTSIDE, PANEL_HEIGHT, PANEL_WIDTH, flag_offsets, save_figure
    from ..plots.limits import GID, dataset_lines, draw_limit_lines, merge_lines

    data = {}
    for c in study.cases:
        nc = result_paths(out, c.name)[0]
        if nc.is_file():
            with xr.open_dataset(nc, engine="h5netcdf", decode_times=False) as ds:
                data[c.name] = ds.load()
    if not data:
        return []
    if specs == "default" or not (specs or study.figure):
        specs = default_figures(next(iter(data.values())))
    specs = specs or study.figure
    folder = Path(folder) if folder is not None else Path(out) / "figures"
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for spec in specs:
        first = next(iter(data.values()))
        if any(v not in first.data_vars for v in spec.variables):
            continue
        if len(spec.variables) > 1:
            panels = [(v, {}) for v in spec.variables]
        elif spec.panels:
            da = first[spec.variables[0]].sel(spec.select) if spec.select else first[spec.variables[0]]
            if spec.panels not in da.dims:
                continue
            panels = [(spec.variables[0], {spec.panels: str(x)}) for x in da[spec.panels].values]
        else:
            panels = [(spec.variables[0], {})]
        fig, axes = plt.subplots(
            len(panels),
            1,
            sharex=True,
            squeeze=False,
            figsize=(PANEL_WIDTH, max(PANEL_HEIGHT * len(panels) + 0.6, 3.2)),
        )
        for ax, (var, extra) in zip(axes[:, 0], panels, strict=True):
            # 0/1 flags (sideslip, off_ground, ...): each case's step line offset so overlaps stay visible
            is_flag = first[var].dtype.kind in "iub" and first[var].attrs.get("units") == "1"
            offsets = iter(flag_offsets(len(data) * 8)) if is_flag else None
            limits = {}  # each case's limit levels of the panel (the cases may differ: a study of ratings)
            for case, ds in data.items():
                if var not in ds.data_vars:
                    continue
                da = ds[var]
                sel = {k: v for k, v in {**spec.select, **extra}.items() if k in da.dims}
                try:
                    da = da.sel(sel)
                except KeyError:
                    continue
                limits[case] = dataset_lines(ds, var, sel)
                # the element dimensions left after the selection (e.g. tow_bar): one line per element
                rest = [d for d in da.dims if d != "time"]
                da = da.transpose("time", *rest)
                y = np.asarray(da.values, dtype=float).reshape(da.sizes["time"], -1)
                combos = itertools.product(*(da[d].values for d in rest))
                elements = [", ".join(str(v) for v in combo) for combo in combos]
                for j, element in enumerate(elements):
                    label = case if len(elements) == 1 else f"{case} {element}"
                    if offsets is not None:
                        ax.plot(ds["time"].values, y[:, j] + next(offsets), label=label, lw=1.2, drawstyle="steps-post")
                    else:
                        ax.plot(ds["time"].values, y[:, j], label=label, linewidth=1.2)
            draw_limit_lines(ax, merge_lines(limits))  # a level not every case has names its cases
            units = display_unit(first[var].attrs.get("units", ""))
            label = spec.ylabel or " ".join(str(v) for v in extra.values()) or var
            ax.set_ylabel(f"{label} [{units}]" if units else label)
            ax.grid(True, alpha=0.4)
            if len(spec.variables) > 1:
                ax.set_title(first[var].attrs.get("long_name", var), fontsize="small")
        axes[0, 0].legend(**LEGEND_OUTSIDE)  # outside the data, by rule: with nine cases it is tall
        for ax in axes[1:, 0]:  # the cases are named once; a lower panel's legend names its limits
            drawn = [ln for ln in ax.get_lines() if str(ln.get_gid()).startswith(GID)]
            if drawn:
                ax.legend(handles=list({ln.get_label(): ln for ln in drawn}.values()), **LEGEND_OUTSIDE)
        axes[-1, 0].set_xlabel("time [s]")
        fig.suptitle(spec.title)
        written.append(save_figure(fig, folder / spec.file))
    return written


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    if isinstance(v, float):
        return f"{v:.5g}"
    return str(v)


def comparison_markdown(study: Study, rows: list[dict[str, Any]]) -> str:
    """The comparison rows of one study as a Markdown table."""
    lines = [
        f"### {study.name}",
        "",
        study.description,
        "",
        "| quantity | paper | decktow | relative difference / reproduced |",
        "|---|---|---|---|",
    ]
    for r in rows:
        q = str(r["quantity"]).replace("|", "\\|")
        if r["kind"] == "value":
            rel = "n/a" if r["relative_difference"] is None else f"{100 * r['relative_difference']:+.1f} %"
            if r["relative_difference"] is None and r["decktow"] is not None and r["decktow"] == r["paper"]:
                rel = "equal"
            lines.append(f"| {q} | {_fmt(r['paper'])} | {_fmt(r['decktow'])} | {rel} |")
        else:
            lines.append(f"| trend: {q} | {r['paper']} | {r['decktow']} | {r.get('reproduced') or 'n/a'} |")
    return "\n".join(lines) + "\n"
