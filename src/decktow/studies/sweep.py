"""A study's sweep figures (``[[sweep]]``): each case's governing loads against one of its grid keys.

Each panel reduces one output of every case's time series (``results/<case>.nc``) to one number, its
largest sample, its smallest or its largest magnitude over the elements left after ``select``, over the
whole run or from the case's first event on (``window = "after_event"``: the loads after a rope parts or
a tractor stops; in a case in which no event happened, from its ship manoeuvre's start: the loads of the
turn; the whole run when it has neither: :func:`window_start`; such a point is marked apart in the figure, and
each row of :func:`sweep_table` says where its window started). The number is drawn against the case's
value of the grid key ``x`` (in SI, read from the case's scenario), one line per value of the grid key
``lines``; a case whose verdict is unsafe is ringed red, and the limits the output is judged against in
the cases are drawn as in the overlays.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.arrays import run_events, run_manoeuvres
from ..scenario.overrides import parse_value
from .spec import Study, SweepPanel, SweepSpec
from .store import read_case, result_paths

__all__ = ["sweep_figures", "sweep_table", "panel_value", "grid_value", "window_start", "window_origin"]


def window_start(ds) -> float | None:
    """Where a case's ``after_event`` window starts [s]: its first event (an ``[[events]]`` entry or an
    automatic break, the first of its events log); in a case without one (no event in its scenario, or
    none that fired), the start of its ship manoeuvre (``[ship.manoeuvre]``, when the run reached it);
    None, the whole run, when the case has neither."""
    return window_origin(ds)[0]


def window_origin(ds) -> tuple[float | None, str]:
    """``(start [s] or None, what started it)`` of a case's ``after_event`` window (:func:`window_start`):
    ``"event"``, ``"manoeuvre"`` (no event happened: the turn's start) or ``"run"`` (neither: the whole run)."""
    events = run_events(ds)
    if events:
        return float(events[0]["time_s"]), "event"
    starts = [float(m["start_s"]) for m in run_manoeuvres(ds)]
    return (min(starts), "manoeuvre") if starts else (None, "run")


#: how a point of an ``after_event`` panel whose case had no event is drawn over its line's marker, and its
#: legend entry: (marker, size, legend label) by what started the window instead
FALLBACK_MARKS = {
    "manoeuvre": ("s", 9, "no event happened: from the ship manoeuvre's start"),
    "run": ("D", 9, "no event happened: over the whole run"),
}


def panel_value(ds, panel: SweepPanel) -> float | None:
    """One case's number of a panel (see the module docstring); None when the case lacks the output, the
    selection or a finite sample in the window."""
    if panel.variable not in ds.data_vars:
        return None
    da = ds[panel.variable]
    try:
        da = da.sel({k: v for k, v in panel.select.items() if k in da.dims})
    except KeyError:
        return None
    t = np.asarray(ds["time"].values, dtype=float)
    keep = np.ones(t.shape, dtype=bool)
    start = window_start(ds) if panel.window == "after_event" else None
    if start is not None:
        keep = t >= start - 1e-9
    x = np.asarray(da.transpose("time", ...).values, dtype=float)[keep]
    x = x[np.isfinite(x)]
    if not x.size:
        return None
    if panel.reduce == "max":
        return float(x.max())
    if panel.reduce == "min":
        return float(x.min())
    return float(np.abs(x).max())


def _at(obj, parts: list[str]):
    """The value at a dotted key of a validated scenario (list items by name or index), or None."""
    for part in parts:
        if isinstance(obj, list):
            named = [item for item in obj if getattr(item, "name", None) == part]
            obj = named[0] if named else (obj[int(part)] if part.isdigit() and int(part) < len(obj) else None)
        else:
            obj = getattr(obj, part, None)
        if obj is None:
            return None
    return obj


def grid_value(case, key: str) -> tuple[float | None, str]:
    """(the case's value of grid key ``key`` in SI, or None when it is not a number; its text as the study
    gives it)."""
    text = ""
    for assignment in case.overrides:
        k, _, v = assignment.partition("=")
        if k.strip() == key:
            text = str(parse_value(v))
    value = _at(case.scenario, key.split("."))
    number = float(value) if isinstance(value, int | float) and not isinstance(value, bool) else None
    return number, text


def sweep_table(study: Study, out: Path, spec: SweepSpec, data: dict) -> list[dict[str, Any]]:
    """One row per case with a time series: ``case``, ``x`` (SI or None), ``x_text``, ``line`` (its label),
    ``values`` (one per panel, None where missing), ``safe`` (the case's verdict), and ``window_start`` [s]
    and ``window_from`` (``"event"``, ``"manoeuvre"`` or ``"run"``): where the ``after_event`` panels'
    window starts in the case and what started it (:func:`window_origin`; a ``"run"`` panel reduces the
    whole run whatever these say)."""
    others = [k for k in study.grid if k != spec.x] if spec.lines is None else [spec.lines]
    rows = []
    for case in study.cases:
        ds = data.get(case.name)
        if ds is None:
            continue
        x, x_text = grid_value(case, spec.x)
        line = ", ".join(f"{k.split('.')[-1]} {grid_value(case, k)[1]}" for k in others) or "cases"
        record = read_case(out, case.name) or {}
        safe = ((record.get("summary") or {}).get("verdict") or {}).get("safe")
        values = [panel_value(ds, p) for p in spec.panels]
        start, origin = window_origin(ds)
        rows.append(
            {"case": case.name, "x": x, "x_text": x_text, "line": line, "values": values, "safe": safe}
            | {"window_start": start, "window_from": origin}
        )
    return rows


def _load(study: Study, out: Path) -> dict:
    import xarray as xr

    data = {}
    for c in study.cases:
        nc = result_paths(out, c.name)[0]
        if nc.is_file():
            with xr.open_dataset(nc, engine="h5netcdf", decode_times=False) as ds:
                data[c.name] = ds.load()
    return data


def sweep_figures(study: Study, out: Path, folder: Path | None = None) -> list[Path]:
    """Draw the study's ``[[sweep]]`` figures into ``out/figures`` (or ``folder``); [] without any, or
    without a case's time series."""
    if not study.sweep:
        return []
    data = _load(study, Path(out))
    if not data:
        return []
    folder = Path(folder) if folder is not None else Path(out) / "figures"
    folder.mkdir(parents=True, exist_ok=True)
    return [_figure(study, Path(out), spec, data, folder) for spec in study.sweep]


def _figure(study: Study, out: Path, spec: SweepSpec, data: dict, folder: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..cf import display_unit
    from ..plots.figures import LEGEND_OUTSIDE, PANEL_HEIGHT, PANEL_WIDTH, save_figure
    from ..plots.limits import dataset_lines, draw_limit_lines, merge_lines

    rows = sweep_table(study, out, spec, data)
    numeric = all(r["x"] is not None for r in rows)
    texts = list(dict.fromkeys(r["x_text"] for r in rows))  # a key that is no number: its values in order
    fig, axes = plt.subplots(
        len(spec.panels), 1, sharex=True, squeeze=False, figsize=(PANEL_WIDTH, PANEL_HEIGHT * len(spec.panels) + 0.8)
    )
    for k, (ax, panel) in enumerate(zip(axes[:, 0], spec.panels, strict=True)):
        unsafe_drawn, fallback_drawn = False, set()
        for line in dict.fromkeys(r["line"] for r in rows):
            pts = [r for r in rows if r["line"] == line and r["values"][k] is not None]
            pts.sort(key=lambda r: r["x"] if numeric else texts.index(r["x_text"]))
            xs = [r["x"] if numeric else texts.index(r["x_text"]) for r in pts]
            ys = [r["values"][k] for r in pts]
            ax.plot(xs, ys, marker="o", markersize=4, linewidth=1.3, label=line)
            bad = [(x, y) for x, y, r in zip(xs, ys, pts, strict=True) if r["safe"] is False]
            if bad:
                label = None if unsafe_drawn else "verdict unsafe (a limit broken)"
                ax.plot(*zip(*bad, strict=True), "o", markersize=9, mfc="none", mec="tab:red", mew=1.5, label=label)
                unsafe_drawn = True
            if panel.window == "after_event":
                for origin, (marker, size, label) in FALLBACK_MARKS.items():
                    other = [(x, y) for x, y, r in zip(xs, ys, pts, strict=True) if r["window_from"] == origin]
                    if other:
                        label = None if origin in fallback_drawn else label
                        ax.plot(*zip(*other, strict=True), marker, markersize=size, mfc="none", mec="0.3", label=label)
                        fallback_drawn.add(origin)
        limits = {}
        for name, ds in data.items():
            if panel.variable in ds.data_vars:
                sel = {d: v for d, v in panel.select.items() if d in ds[panel.variable].dims}
                limits[name] = dataset_lines(ds, panel.variable, sel)
        drawn = [v[k] for r in rows for v in (r["values"],) if v[k] is not None]
        if panel.reduce != "max_abs" and drawn:  # a magnitude has no sign to draw a signed limit at
            draw_limit_lines(ax, _facing(merge_lines(limits), panel.reduce, drawn))
        first = next(iter(data.values()))
        units = display_unit(first[panel.variable].attrs.get("units", "")) if panel.variable in first else ""
        what = panel.label or f"{panel.reduce} {panel.variable}"
        ax.set_title(what, fontsize="small", loc="left")
        ax.set_ylabel(f"[{units}]" if units else "")
        ax.grid(True, alpha=0.4)
        ax.legend(**LEGEND_OUTSIDE)
    bottom = axes[-1, 0]
    if not numeric:
        bottom.set_xticks(range(len(texts)), texts)
    unit = _unit_of(texts)
    bottom.set_xlabel(f"{spec.x} [{unit or 'SI unit'}]" if numeric else spec.x)
    fig.suptitle(spec.title)
    return save_figure(fig, folder / spec.file)


def _facing(lines: list, reduce: str, values: list[float]) -> list:
    """The limits a panel's numbers run towards: above the least of them for a largest value (``max``),
    below the largest for a smallest (``min``); a peak tension is not drawn against a compression limit."""
    if reduce == "max":
        return [ln for ln in lines if ln.value >= min(values)]
    return [ln for ln in lines if ln.value <= max(values)]


def _unit_of(texts: list[str]) -> str:
    """The SI unit the x values are drawn in, named after their texts' unit where that is a plain SI one
    (``"15 s"`` -> s, ``"1.5 m/s"`` -> m/s); else ''."""
    units = {t.split(maxsplit=1)[1] for t in texts if len(t.split(maxsplit=1)) == 2}
    si = {"s", "m", "m/s", "m/s^2", "m/s**2", "N", "kg", "rad"}
    return next(iter(units)) if len(units) == 1 and next(iter(units)) in si else ""
