"""An operability study's report: the envelope's decisions, the polar figures, the per-condition
probability table with its 95 % Wilson intervals, which criterion binds where, the scatter-weighted
operability, the extremes with their Gumbel and exceedance figures, and links to the reports of the
realisations whose time series were kept (``--keep-timeseries``).

Everything is read from the study's output folder (``operability.json``, ``conditions.csv``,
``extremes.csv``, ``operability.csv``, ``envelope.nc``, ``figures/``, ``timeseries/``), so
``decktow report DIR`` rebuilds the page from the files alone. Registered with
:func:`decktow.report.register_report` as the kind ``operability``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from ..io import atomic_write_text
from .files import load_dataset, read_csv, read_json, reading
from .page import Section, esc, figure_html, table_html

__all__ = ["is_operability", "operability_sections", "build_operability", "write_realisation_reports"]

INTS = ("violations", "realisations", "diverged", "n", "not_recorded", "not_evaluated", "over_limit", "fired")
FLOATS = ("probability", "ci_low", "ci_high", "mean", "std", "extreme", "mu", "beta", "most_probable")
FLOATS += ("p1e-2", "p1e-3", "ppcc", "operable_percent", "undecided_percent", "not_operable_percent")
FLOATS += ("limit", "median", "p90", "p99", "max", "fraction", "min_time_s", "median_time_s", "max_time_s")
DECISION_CLASS = {"go": "safe-cell", "no-go": "unsafe-cell", "undecided": "undecided-cell"}

CAPTIONS = {
    "envelope": "The envelope: each condition a cell coloured go (green), undecided (amber) or no-go (red), "
    "labelled with P(any violation) in the exposure; heading around (180 deg, head seas, at the bottom), "
    "the radial key outwards.",
    "exceedance": "Probability that the per-realisation extreme of {what} passes x in the exposure, one colour "
    "per condition: points empirical (Gringorten positions), lines the Gumbel fit. Read off the load "
    "exceeded with a given probability.",
    "gumbel": "Gumbel probability plot of {what}: the sorted extremes against the reduced variate; points on "
    "their line (PPCC near 1, in the legend) mean the Gumbel fit holds and its tail can be trusted.",
}


def is_operability(folder: Path) -> bool:
    return (Path(folder) / "operability.json").is_file() and (Path(folder) / "conditions.csv").is_file()


def _read_csv(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    rows = read_csv(path)
    with reading(path):  # a number that does not parse: the file named
        for r in rows:
            for k in INTS:
                if k in r:
                    r[k] = int(r[k]) if r[k] != "" else 0
            for k in FLOATS:
                if k in r:
                    r[k] = float(r[k]) if r[k] != "" else math.nan
    return rows


def _pct(x: float) -> str:
    return "n/a" if not math.isfinite(x) else f"{100 * x:.1f}"


def _p_ci(r: dict) -> str:
    if not r["realisations"]:
        return "n/a"
    return f"{_pct(r['probability'])} % [{_pct(r['ci_low'])}, {_pct(r['ci_high'])}]"


def _decision(d: str) -> str:
    return f'<span class="{DECISION_CLASS.get(d, "")}">{esc(d)}</span>'


def _envelope_attrs(folder: Path) -> dict:
    path = folder / "envelope.nc"
    if not path.is_file():
        return {}
    import xarray as xr

    with reading(path), xr.open_dataset(path, engine="h5netcdf", decode_times=False) as ds:
        return dict(ds.attrs)


def _by_condition(rows: list[dict]) -> dict[str, list[dict]]:
    by: dict[str, list[dict]] = {}
    for r in rows:
        by.setdefault(r["condition"], []).append(r)
    return by


def _key_columns(rows: list[dict]) -> list[str]:
    """The condition-key columns of conditions.csv (between ``condition`` and ``criterion``)."""
    if not rows:
        return []
    cols = list(rows[0])
    return cols[cols.index("condition") + 1 : cols.index("criterion")]


#: the unit suffixes of conditions.csv's key columns (decktow.operability.spec.key_column), longest first
_SUFFIXES = (("_deg", "deg"), ("_m_s", "m/s"), ("_m", "m"), ("_s", "s"))


def _key_display(column: str, value) -> tuple[str, str]:
    """A condition-key column of conditions.csv for a reader: (header with its display unit, value in it):
    ``sea_heading_deg`` 90 -> ("sea_heading [deg]", "90"), ``sea_hs_m`` 3.0 -> ("sea_hs [m]", "3"); a
    folder written before the columns carried their unit: ``sea_heading`` 1.5708 [rad] -> ("sea_heading
    [deg]", "90"), ``sea_hs`` 3.0 -> ("sea_hs [m]", "3")."""
    from ..operability.spec import si_unit

    try:
        x = float(value)
    except (TypeError, ValueError):
        return column, str(value)
    for suffix, shown in _SUFFIXES:
        if column.endswith(suffix):
            return f"{column[: -len(suffix)]} [{shown}]", f"{x:.4g}" if shown == "deg" else f"{x:.6g}"
    unit = si_unit(column.split("_")[-1])  # the column is the key with "_" for "."
    if unit == "rad":
        return f"{column} [deg]", f"{math.degrees(x):.4g}"
    if unit in ("SI", "1"):
        return column, f"{x:.6g}"
    return f"{column} [{unit}]", f"{x:.6g}"


def condition_label(manifest: dict, condition: str, row: dict | None = None) -> str:
    """A condition's name for a reader: its keys by their short names with their values in display units
    ("Hs 3 m, heading 90 deg, rope safe working load 30 kN"); from conditions.csv's key columns of ``row``
    when the manifest lacks its keys; else its folder name."""
    from ..scenario.messages import format_bound, unit_at
    from ..scenario.schema import Scenario

    cond = manifest.get("conditions", {}).get(condition)
    try:
        pairs = json.loads(cond["key"]) if cond else []
    except (TypeError, ValueError, KeyError):
        pairs = []
    parts = []
    for key, value in pairs:
        name = SHORT_NAMES.get(key, key.split(".")[-1].replace("_", " "))
        if isinstance(value, int | float) and not isinstance(value, bool):
            parts.append(f"{name} {format_bound(value, unit_at(Scenario, tuple(key.split('.'))))}")
        else:
            parts.append(f"{name} {value}")
    if not parts and row is not None:
        for column in _key_columns([row]):
            head, value = _key_display(column, row[column])
            unit = head[len(column) :].strip(" []")
            parts.append(f"{column} {value}" + (f" {unit}" if unit else ""))
    return ", ".join(parts) or condition


#: the short names of condition keys in a condition's label (others: their last part)
SHORT_NAMES = {
    "sea.hs": "Hs",
    "sea.tp": "Tp",
    "sea.t1": "T1",
    "sea.heading": "heading",
    "sea.spreading": "spreading s",
    "wind.speed": "wind",
    "wind.direction": "wind toward",
    "ship.speed": "ship speed",
}


def _label_cell(labels: dict, name: str) -> str:
    """A condition's cell: its readable label, its folder name (conditions.csv's ``condition``) on hover."""
    return f'<span class="cond" title="{esc(name)}" data-condition="{esc(name)}">{esc(labels.get(name, name))}</span>'


def _scenario_of(manifest: dict, condition: str, seed):
    """A kept realisation's scenario rebuilt from operability.json (base, set, the condition's SI values,
    the realisation's sea seed); None when the base cannot be found from here (a study file's relative
    base): the realisation's report then draws what the results alone give."""
    from ..errors import ScenarioError
    from ..operability.realisation import realisation_scenario
    from ..scenario.load import load_scenario
    from ..studies.spec import toml_value

    ident = manifest.get("identity", {})
    cond = manifest.get("conditions", {}).get(condition)
    if not ident.get("base") or cond is None:
        return None
    overrides = [f"{k}={toml_value(v)}" for k, v in ident.get("set", {}).items()] + list(ident.get("extra", []))
    overrides += [f"{k}={toml_value(v)}" for k, v in json.loads(cond["key"])]
    try:
        sc = load_scenario(ident["base"], overrides).model_copy(update={"name": condition})
    except (ScenarioError, OSError, ValueError):
        return None
    if seed is None or sc.sea is None:
        return sc
    return realisation_scenario(sc, int(seed))


def write_realisation_reports(folder: Path) -> dict[str, list[tuple[str, Path]]]:
    """Write ``reports/<condition>/r<i>.html`` for every kept ``timeseries/<condition>/r<i>.nc``;
    return {condition: [(realisation, path), ...]}."""

    from ..analysis import summary as run_summary
    from ..result import with_provenance
    from .run import run_report_html

    folder = Path(folder)
    ts = folder / "timeseries"
    manifest = read_json(folder / "operability.json")
    out: dict[str, list[tuple[str, Path]]] = {}
    if not ts.is_dir():
        return out
    for cdir in sorted(p for p in ts.iterdir() if p.is_dir()):
        for nc in sorted(cdir.glob("r*.nc")):
            ds = load_dataset(nc)
            summ = with_provenance(run_summary(ds), ds.attrs)
            summ.setdefault("status", str(ds.attrs.get("run_status", "complete")))
            sc = _scenario_of(manifest, cdir.name, ds.attrs.get("sea_seed"))
            path = folder / "reports" / cdir.name / f"{nc.stem}.html"
            atomic_write_text(path, run_report_html(ds, summ, sc, None))
            out.setdefault(cdir.name, []).append((nc.stem, path))
    return out


def _links(folder: Path, kept: list[tuple[str, Path]]) -> str:
    return " ".join(f'<a href="{esc(p.relative_to(folder).as_posix())}">{esc(i)}</a>' for i, p in kept)


def _figure_what(stem: str) -> str:
    metric, _, element = stem.split("_", 1)[1].partition(".")
    return f"{metric.replace('_N', ' [N]').replace('_', ' ')} of {element}"


def operability_sections(folder: Path, realisation_reports: dict | None = None) -> list[Section]:
    """The sections of an operability study's report."""
    from ..operability.realisation import ANY
    from ..operability.report import not_go_reasons

    folder = Path(folder)
    rows = _read_csv(folder / "conditions.csv")
    by = _by_condition(rows)
    anyrows = {name: next(r for r in rs if r["criterion"] == ANY) for name, rs in by.items()}
    reasons = not_go_reasons(by, anyrows)
    links = realisation_reports or {}
    manifest = read_json(folder / "operability.json")
    labels = {name: condition_label(manifest, name, anyrows[name]) for name in by}
    sections = [
        _envelope_section(folder, anyrows, by, reasons),
        _conditions_section(folder, rows, by, anyrows, reasons, links, labels),
        _criteria_section(rows, by, labels),
        _utilisation_section(folder, labels),
        _events_section(folder, labels),
        _operable_section(folder),
        _fatigue_section(folder),
        _extremes_section(folder, labels),
        _kept_section(folder, links, labels),
        Section("meaning", "What these numbers are", MEANING),
    ]
    return [s for s in sections if s is not None]


#: the last section: what the probabilities are, and what they are not
MEANING = (
    "<p>The frequency with which the model, in random seas of the given spectrum, violates the scenario's "
    "limits within the exposure, with its sampling uncertainty. They are not the uncertainty of the model "
    "itself (tire, rope and RAO parameters, the sea spectrum's form): see docs/operability.md.</p>"
)


def _envelope_section(folder: Path, anyrows: dict, by: dict, reasons: dict) -> Section:
    """The envelope: the decisions, the rule, the diverged count, domain warnings, what keeps conditions from
    go, then the polar figures."""
    from ..operability.report import REASON_TEXT, reason_counts
    from ..operability.statistics import realisations_to_go

    manifest = read_json(folder / "operability.json")
    attrs = _envelope_attrs(folder)
    decisions = [r["decision"] for r in anyrows.values()]
    judged = sum(r["realisations"] for r in anyrows.values())
    diverged = sum(r["diverged"] for r in anyrows.values())
    acceptance = attrs.get("acceptance")
    exposure = attrs.get("exposure_s")
    ident = manifest.get("identity", {})
    figs = folder / "figures"
    text = (
        f"{len(anyrows)} conditions: {decisions.count('go')} go, {decisions.count('undecided')} undecided, "
        f"{decisions.count('no-go')} no-go"
    )
    body = f'<p class="verdict" id="verdict-text">{esc(text)}</p>'
    rule = (
        f"a condition is <b>go</b> when the upper bound of the 95 % Wilson interval of P(any violation in the "
        f"exposure) is below the acceptance {esc(f'{acceptance:g}' if acceptance is not None else '?')}, "
        "<b>no-go</b> when its lower bound is above it, <b>undecided</b> otherwise (more realisations decide it)."
    )
    body += (
        f"<p>Base {esc(ident.get('base', '?'))}, exposure "
        f"{esc(f'{exposure:g} s' if exposure is not None else '?')} (the scenario's duration), master seed "
        f"{esc(ident.get('seed', '?'))}; {rule}</p>"
        f'<p id="diverged-text">{judged + diverged} realisations, {diverged} diverged (neither safe nor unsafe: '
        "left out of the probabilities and counted per condition below).</p>"
    )
    warnings = json.loads(attrs.get("geometry_warnings") or "[]")
    if warnings:
        items = "".join(f"<li>{esc(w)}</li>" for w in warnings)
        body += (
            '<p class="unsafe-cell" id="domain-warnings">Outside the model\'s domain: the deck motion at these '
            f"points is the rigid ship's, extrapolated.</p><ul>{items}</ul>"
        )
    if reasons:
        items = ", ".join(f"{esc(REASON_TEXT.get(k, k))} in {v}" for k, v in reason_counts(reasons))
        body += f"<p>What keeps conditions from go (the criterion violated most often): {items}.</p>"
        if "none yet" in reasons.values() and acceptance is not None:
            body += (
                f"<p>A condition without a violation is go after {realisations_to_go(acceptance)} judged "
                f"realisations at acceptance {esc(f'{acceptance:g}')}.</p>"
            )
    envelopes = sorted(figs.glob("envelope*.png")) if figs.is_dir() else []
    body += "".join(figure_html(p, CAPTIONS["envelope"], alt=p.name) for p in envelopes) or (
        "<p>No envelope figure (the study ran with --no-figures).</p>"
    )
    return Section("envelope", "Envelope", body)


def _conditions_section(
    folder: Path, rows: list, by: dict, anyrows: dict, reasons: dict, links: dict, labels: dict
) -> Section:
    """The probability table, one row per condition (named by its keys and values), with its kept
    realisations' reports."""
    from ..operability.report import binding_criterion

    header = ["condition", "decision", "P(any) [95 % CI]", "binding criterion", "judged", "diverged", "kept"]
    table = []
    for name, r in anyrows.items():
        kept = links.get(name, [])
        link = _links(folder, kept) or "none kept"
        table.append(
            [
                _label_cell(labels, name),
                _decision(r["decision"]),
                esc(_p_ci(r)),
                esc(reasons.get(name) or binding_criterion(by[name])),
                str(r["realisations"]),
                str(r["diverged"]),
                link,
            ]
        )
    return Section(
        "conditions",
        "Probability of a violation per condition",
        "<p>P(any violation in the exposure) with its 95 % Wilson interval; judged realisations (safe or "
        "not) and diverged ones (left out); kept: the realisations whose time series were kept, each with its "
        "report. The same numbers as conditions.csv (a condition's name there on hover).</p>"
        + table_html(header, table, {2, 4, 5}, raw=True),
    )


def _criteria_section(rows: list, by: dict, labels: dict) -> Section:
    """Which criterion binds where: violations per criterion and condition, the binding one in bold."""
    from ..operability.realisation import ANY, OVERTURNING
    from ..operability.report import binding_criterion

    criteria = [c for c in dict.fromkeys(r["criterion"] for r in rows) if c != ANY]
    cells = []
    for name, rs in by.items():
        at = {r["criterion"]: r for r in rs}
        b = binding_criterion(rs)
        row = [_label_cell(labels, name)]
        for c in criteria:
            r = at.get(c)
            if r is None:
                row.append("")
                continue
            cell = esc(f"{r['violations']}/{r['realisations']}")
            if r["realisations"]:  # P on a line of its own: a column per criterion still fits the page
                cell += "<br>" + esc(f"({_pct(r['probability'])} %)")
            row.append(f"<b>{cell}</b>" if c == b else cell)
        cells.append(row)
    over = [n for n, rs in by.items() if any(r["criterion"] == OVERTURNING and r["violations"] for r in rs)]
    over_text = "; ".join(labels.get(n, n) for n in over)
    note = f"<p>Overturning or a deck strike in {len(over)} condition(s): {esc(over_text)}.</p>" if over else ""
    return Section(
        "criteria",
        "Which criterion binds where",
        "<p>Realisations violating each criterion of the verdict (violations / judged, P in per cent); the "
        "binding criterion of a condition, the one violated most often, in bold.</p>"
        + table_html(
            ["condition", *(c for c in criteria)],
            cells,
            set(range(1, len(criteria) + 1)),
            raw=True,
        )
        + note,
    )


def _utilisation_section(folder: Path, labels: dict) -> Section:
    """How close each limit came per condition: the distribution of each criterion's utilisation over the
    realisations (utilisation.csv), the governing ``any`` first, then by the 90 % quantile."""
    from ..operability.report import fmt_utilisation, utilisation_by_condition, utilisation_notes
    from ..plots.limits import fmt_limit

    path = folder / "utilisation.csv"
    rows = _read_csv(path)
    if not rows:
        return Section(
            "utilisation",
            "Utilisation of the limits",
            "<p>No utilisation.csv in this folder (a study written by an earlier decktow): run the study into a "
            "new --out to see how close each limit came.</p>",
        )
    cells = []
    for condition, items in utilisation_by_condition(rows).items():
        for r, element in items:
            quantiles = []
            for k in ("median", "p90", "p99", "max"):
                over = r[k] > 1.0  # NaN compares False
                text = esc(fmt_utilisation(r[k]))
                quantiles.append(f'<span class="unsafe-cell">{text}</span>' if over else text)
            limit = fmt_limit(r["limit"], r["limit_unit"]) if math.isfinite(r["limit"]) else ""
            cells.append(
                [
                    _label_cell(labels, condition),
                    esc(r["criterion"]),
                    *quantiles,
                    str(r["over_limit"]),
                    str(r["n"]),
                    esc(element),
                    esc(limit),
                ]
            )
    header = ["condition", "criterion", "median", "90 %", "99 %", "largest", "over 1", "n", "closest element"]
    notes = "".join(f"<p>{esc(n).replace('`', '')}</p>" for n in utilisation_notes(rows))
    return Section(
        "utilisation",
        "Utilisation of the limits",
        notes + table_html([*header, "limit"], cells, {2, 3, 4, 5, 6, 7, 9}, raw=True),
    )


def _events_section(folder: Path, labels: dict) -> Section | None:
    """Per condition and event: in how many realisations it fired and when (events.csv); None for a study
    without events."""
    from ..operability.report import event_notes, fmt_fired, fmt_time, fmt_trigger

    rows = _read_csv(folder / "events.csv")
    if not rows:
        return None
    cells = [
        [_label_cell(labels, r["condition"]), esc(r["event"]), esc(f"{r['element']}: {r['action']}")]
        + [esc(fmt_trigger(r["trigger"])), esc(fmt_fired(r))]
        + [esc(fmt_time(r[k])) for k in ("min_time_s", "median_time_s", "max_time_s")]
        for r in rows
    ]
    header = ["condition", "event", "element: action", "trigger", "fired", "earliest", "median", "latest"]
    notes = "".join(f"<p>{esc(n)}</p>" for n in event_notes(rows))
    return Section("events", "Events per condition", notes + table_html(header, cells, {4, 5, 6, 7}, raw=True))


def _operable_section(folder: Path) -> Section | None:
    """The scatter-weighted operability (operability.csv), None without a scatter table."""
    oper = _read_csv(folder / "operability.csv")
    if not oper:
        return None
    okeys = [k for k in oper[0] if not k.endswith("_percent")]
    orows = [
        [
            *(o[k] for k in okeys),
            f"{o['operable_percent']:.1f}",
            f"{o['undecided_percent']:.1f}",
            f"{o['not_operable_percent']:.1f}",
        ]
        for o in oper
    ]
    n = len(okeys)
    return Section(
        "operability",
        "Percentage of time operable",
        "<p>The scatter table's sea states (and the heading distribution) weighted by the decision of the "
        "condition that covers them: the share of time go, undecided and no-go.</p>"
        + table_html([*okeys, "operable %", "undecided %", "not operable %"], orows, {n, n + 1, n + 2}),
    )


def _fatigue_section(folder: Path) -> Section | None:
    """Damage per operation and per year and the life of each fatigue element (fatigue.csv), None without."""
    rows = read_csv(folder / "fatigue.csv") if (folder / "fatigue.csv").is_file() else []
    if not rows:
        return None

    def g(r, k, fmt=".3g"):
        return format(float(r[k]), fmt) if r.get(k, "") != "" else ""

    from ..operability.fatigue import FATIGUE_COLUMNS

    keys = [k for k in rows[0] if k not in FATIGUE_COLUMNS]
    body = [
        [*(r[k] for k in keys), r["element"], f"{g(r, 'damage_per_operation')} [{g(r, 'ci_low')}, {g(r, 'ci_high')}]",
         g(r, "damage_per_year"), g(r, "life_years", ".4g"),
         f"{g(r, 'life_operations', '.4g')} [{g(r, 'life_operations_ci_low')}, {g(r, 'life_operations_ci_high')}]",
         "" if r.get("passed", "") == "" else f"{'passed' if r['passed'] == 'True' else 'FAILED'} "
         f"({g(r, 'utilisation')})"]
        for r in rows
    ]  # fmt: skip
    head = [*keys, "element", "damage / operation [95 % CI]", "damage / year", "life [years]", "life [operations]"]
    left_out = 100.0 * max(float(r["not_done_share"]) for r in rows)
    return Section(
        "fatigue",
        "Fatigue per operation and per year",
        "<p>Miner damage of each fatigue element, the realisations' mean per condition weighted by the scatter "
        f"table and the headings (docs/fatigue.md). No-go conditions are left out of the yearly sum (those moves "
        f"are not done): {left_out:.1f} % of the operations. fatigue_by_sea_state.csv: each sea state's share.</p>"
        + table_html([*head, "design life"], body, set(range(len(keys) + 1, len(keys) + 5))),
    )


def _extremes_section(folder: Path, labels: dict | None = None) -> Section | None:
    """The worst most probable extreme of each load over the conditions and the extremes' figures; None
    without either."""
    extremes = _read_csv(folder / "extremes.csv")
    figs = folder / "figures"
    body = ""
    if extremes:
        seen: dict[tuple, dict] = {}
        for e in extremes:
            k = (e["metric"], e["element"])
            if not math.isfinite(e["most_probable"]):
                continue
            if k not in seen:
                seen[k] = e
            elif (e["kind"] == "min") == (e["most_probable"] < seen[k]["most_probable"]):
                seen[k] = e
        erows = [_extreme_cells(e, labels or {}) for e in seen.values()]
        body += (
            "<p>Gumbel fits (maximum likelihood) of the per-realisation extremes; the worst most probable extreme "
            "of each load over the conditions (extremes.csv has every condition), with the limit its element is "
            "judged against; a fitted value beyond it (for a minimum: below) in red.</p>"
            + table_html(
                ["metric", "element", "condition", "most probable", "exceeded w.p. 1e-2", "1e-3"]
                + ["limit", "beyond the limit", "PPCC", "n"],
                erows,
                {3, 4, 5, 8, 9},
                raw=True,
            )
            + _beyond_html(extremes, labels or {})
        )
    for kind in ("exceedance", "gumbel"):
        for p in sorted(figs.glob(f"{kind}_*.png")) if figs.is_dir() else []:
            body += figure_html(p, CAPTIONS[kind].format(what=_figure_what(p.stem)), alt=p.name)
    return Section("extremes", "Extremes", body) if body else None


def _extreme_cells(e: dict, labels: dict) -> list[str]:
    """One row of the extremes table (HTML cells): the fitted values, those beyond the limit in red, the limit
    with its criterion, which fitted values lie beyond it."""
    from ..operability.report import QUANTILE_TEXT
    from ..plots.limits import fmt_limit

    beyond = str(e.get("beyond_limit") or "").split()
    limit = e.get("limit", math.nan)
    limited = isinstance(limit, float) and math.isfinite(limit)
    fitted = []
    for q in ("most_probable", "p1e-2", "p1e-3"):
        text = esc(fmt_limit(e[q], e.get("unit", "")) if math.isfinite(e[q]) else "n/a")
        fitted.append(f'<span class="unsafe-cell">{text}</span>' if q in beyond else text)
    return [
        esc(e["metric"]),
        esc(e["element"]),
        _label_cell(labels, e["condition"]),
        *fitted,
        f"{esc(fmt_limit(limit, e.get('unit', '')))}<br>{_wrappable(e.get('limit_criterion', ''))}"
        if limited
        else "none",
        esc(", ".join(QUANTILE_TEXT[q] for q in beyond)) if beyond else ("none" if limited else ""),
        esc(f"{e['ppcc']:.3f}"),
        str(e["n"]),
    ]


def _wrappable(name: str) -> str:
    """A snake_case name that may wrap after its "_" (a narrow table cell)."""
    return esc(name).replace("_", "_<wbr>")


def _beyond_html(extremes: list[dict], labels: dict) -> str:
    """Every condition's fitted extremes beyond their limit (extremes.csv ``beyond_limit``), as report.md
    lists them (:func:`decktow.operability.report.beyond_limit_lines`), each condition by its readable name."""
    from ..operability.report import beyond_limit_lines

    named = [{**e, "condition": labels.get(e["condition"], e["condition"])} for e in extremes]
    lines = [ln for ln in beyond_limit_lines(named) if ln]
    items = [ln[2:] for ln in lines if ln.startswith("- ")]
    head = " ".join(ln for ln in lines if not ln.startswith("- ")).replace("**", "")
    out = f'<p id="beyond-limit">{esc(head)}</p>'
    return out + ("<ul>" + "".join(f"<li>{esc(i)}</li>" for i in items) + "</ul>" if items else "")


def _kept_section(folder: Path, links: dict, labels: dict) -> Section | None:
    """The kept realisations' reports, None when none was kept."""
    if not links:
        return None
    items = "".join(f"<li>{_label_cell(labels, name)}: {_links(folder, kept)}</li>" for name, kept in links.items())
    return Section(
        "timeseries",
        "Kept realisations",
        "<p>The first realisations of each condition kept with --keep-timeseries, each with its own report "
        f"(verdict, top-view animation, figures):</p><ul>{items}</ul>",
    )


def build_operability(folder: Path, case_reports: bool = True):
    """(title, subtitle, sections) of an operability study's folder; ``case_reports``: also write the
    kept realisations' reports."""
    folder = Path(folder)
    manifest = read_json(folder / "operability.json")
    links = write_realisation_reports(folder) if case_reports else {}
    name = manifest.get("name", folder.name)
    n = len(manifest.get("conditions", {}))
    return (
        f"decktow operability: {name}",
        f"{n} conditions in {folder.name}/",
        operability_sections(folder, links),
    )
