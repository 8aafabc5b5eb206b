"""Fatigue per operation and per year of an operability study with a scatter table (docs/fatigue.md).

Each realisation keeps each fatigue element's Miner damage (``fatigue_damage.<element>`` in
realisations.parquet). With ``[scatter] operations_per_year``, the moves of a year are spread over the
sea states as the scatter table's probabilities (and the headings' weights); a cell whose condition is
no-go is left out (that move is not done), an undecided one is kept. Per element:

- damage per operation ``D_op = sum_cells p w mean(D)`` over the operable cells, ``mean(D)`` the mean
  over the condition's realisations; its 95 % interval ``D_op +- 1.96 sqrt(sum_conditions (W s /
  sqrt(n))^2)``, W the weight of the cells a condition stands for, s its realisations' standard
  deviation (the conditions' means independent; NaN when a condition has one realisation);
- damage per year ``D_year = operations_per_year x D_op``, life in years ``1 / D_year`` and in
  operations ``1 / D_op``;
- by sea state: each cell's share of ``D_op``;
- with ``limits.design_life`` (and ``limits.design_fatigue_factor``, DFF, default 1): the utilisation
  ``D_year x design_life x DFF`` (1 uses the whole life; also at the interval's upper end) and
  whether it passed (<= 1).
"""

from __future__ import annotations

import json
import math

import numpy as np

from .scatter import scatter_cells

__all__ = ["FATIGUE_COLUMNS", "fatigue_rows"]

PREFIX = "fatigue_damage."
Z95 = 1.959963984540054


def _damages(study, records) -> dict[str, dict[str, tuple[float, float, int]]]:
    """{condition: {element: (mean, standard error, realisations)}} of the judged realisations (the
    standard error NaN for one realisation: no interval from one sample)."""
    out = {}
    for c in study.conditions:
        rs = [records[c.key][i] for i in sorted(records[c.key])]
        per: dict[str, list[float]] = {}
        for r in rs:
            if not r["judged"]:
                continue
            for k, v in r["metrics"].items():
                if k.startswith(PREFIX) and math.isfinite(v):
                    per.setdefault(k[len(PREFIX) :], []).append(float(v))
        out[c.name] = {
            e: (float(np.mean(v)), float(np.std(v, ddof=1) / math.sqrt(len(v))) if len(v) > 1 else math.nan, len(v))
            for e, v in per.items()
        }
    return out


def _inverse(d: float) -> float:
    """1 / a damage: a life (inf for no damage)."""
    return 1.0 / d if d > 0.0 else math.inf


YEAR_S = 365.25 * 86400.0  # a (Julian) year [s]: the unit of limits.design_life


def _design(study) -> tuple[float | None, float]:
    """(limits.design_life [years] or None, limits.design_fatigue_factor or 1) of the study's base scenario."""
    lim = study.conditions[0].scenario.limits
    life = getattr(lim, "design_life", None)
    dff = getattr(lim, "design_fatigue_factor", None)
    return (None if life is None else life / YEAR_S), (1.0 if dff is None else float(dff))


def fatigue_rows(study, records, rows) -> tuple[list[dict], list[dict]]:
    """(one row per combination of the other keys and fatigue element: damage per operation and per
    year with their 95 % intervals, life in years and operations, the share of the year not done;
    one row per scatter cell and element: its damage per operation's share) or ([], []) without
    ``[scatter] operations_per_year`` or fatigue damages."""
    from .realisation import ANY

    if study.scatter is None or study.scatter.operations_per_year is None or study.scatter_table is None:
        return [], []
    ops = float(study.scatter.operations_per_year)
    decision = {r["condition"]: r["decision"] for r in rows if r["criterion"] == ANY}
    damage = _damages(study, records)
    elements = sorted({e for d in damage.values() for e in d})
    if not elements:
        return [], []
    totals: dict = {}
    cells = []
    others = [k for k in study.keys if k not in ("sea.hs", "sea.tp", "sea.heading")]
    for fixed, sea_cells in scatter_cells(study, study.scatter_table):  # as envelope.operability maps them
        t = totals.setdefault(json.dumps(fixed, sort_keys=True), {"fixed": fixed, "skipped": 0.0, "weights": {}})
        for hs, tp, heading, w, name in sea_cells:
            if name is None or decision[name] == "no-go":
                t["skipped"] += w
                continue
            t["weights"][name] = t["weights"].get(name, 0.0) + w  # a condition's cells share its mean
            for e in elements:
                mean = damage[name].get(e, (math.nan, 0.0, 0))[0]
                cells.append({**fixed, "hs_m": hs, "tp_s": tp, "heading_deg": None if heading is None else
                              math.degrees(heading), "element": e, "condition": name, "weight": w,
                              "damage_per_operation": w * mean})  # fmt: skip
    life, dff = _design(study)
    out = []
    for t in totals.values():
        for e in elements:
            parts = [(w, damage[name].get(e, (math.nan, 0.0, 0))) for name, w in t["weights"].items()]
            d = float(sum(w * m for w, (m, _, _) in parts))
            half = Z95 * math.sqrt(sum((w * se) ** 2 for w, (_, se, _) in parts))
            design = {}
            if life is not None:  # the damage of the design life x the factor: 1 uses the whole life
                u, u_high = ops * d * life * dff, ops * (d + half) * life * dff
                design = {"design_life_years": life, "design_fatigue_factor": dff, "utilisation": u,
                          "utilisation_ci_high": u_high, "passed": bool(u <= 1.0)}  # fmt: skip
            out.append(
                {
                    **t["fixed"],
                    "element": e,
                    "damage_per_operation": d,
                    "ci_low": max(0.0, d - half),
                    "ci_high": d + half,
                    "damage_per_year": ops * d,
                    "year_ci_low": ops * max(0.0, d - half),
                    "year_ci_high": ops * (d + half),
                    "life_years": _inverse(ops * d),
                    "life_years_ci_low": _inverse(ops * (d + half)),
                    "life_years_ci_high": _inverse(ops * max(0.0, d - half)),
                    "life_operations": _inverse(d),
                    "life_operations_ci_low": _inverse(d + half),
                    "life_operations_ci_high": _inverse(max(0.0, d - half)),
                    "not_done_share": t["skipped"],
                    **design,
                }
            )
    totals_of = {(json.dumps({k: r[k] for k in others}, sort_keys=True), r["element"]): r for r in out}
    for c in cells:
        total = totals_of[(json.dumps({k: c[k] for k in others}, sort_keys=True), c["element"])]["damage_per_operation"]
        c["share"] = c["damage_per_operation"] / total if total > 0 else math.nan
    return out, cells


def report_lines(yearly: list[dict]) -> list[str]:
    """report.md's fatigue section: per element the damage per operation and per year with their 95 %
    intervals, the life, and what the yearly sum leaves out."""
    if not yearly:
        return []
    skipped = max(r["not_done_share"] for r in yearly)
    lines = [
        "## Fatigue per operation and per year",
        "",
        "Miner damage of each fatigue element (docs/fatigue.md), the realisations' mean per condition weighted by "
        "the scatter table and the headings; 95 % intervals from the conditions' means. Conditions that are no-go, "
        f"and sea states no condition covers, are left out of the yearly sum (those moves are not done): "
        f"{100.0 * skipped:.1f} % of the operations. fatigue.csv and fatigue_by_sea_state.csv have every number.",
        "",
        "| element | damage / operation [95 % CI] | damage / year | life [years] | life [operations] [95 % CI] "
        "| design |",
        "|---|---|---|---|---|---|",
    ]
    for r in yearly:
        keys = "".join(f"{v} " for k, v in r.items() if k not in FATIGUE_COLUMNS)
        design = "" if "utilisation" not in r else f"{'passed' if r['passed'] else 'FAILED'} ({r['utilisation']:.3g})"
        lines.append(
            f"| {keys}{r['element']} | {r['damage_per_operation']:.3g} [{r['ci_low']:.3g}, {r['ci_high']:.3g}] | "
            f"{r['damage_per_year']:.3g} | {r['life_years']:.4g} | {r['life_operations']:.4g} "
            f"[{r['life_operations_ci_low']:.3g}, {r['life_operations_ci_high']:.3g}] | {design} |"
        )
    return lines + [""]


#: fatigue.csv's columns besides the condition keys
FATIGUE_COLUMNS = {
    "element", "damage_per_operation", "ci_low", "ci_high", "damage_per_year", "year_ci_low", "year_ci_high",
    "life_years", "life_operations", "not_done_share", "life_years_ci_low", "life_years_ci_high",
    "life_operations_ci_low", "life_operations_ci_high", "design_life_years", "design_fatigue_factor", "utilisation",
    "utilisation_ci_high", "passed",
}  # fmt: skip

FIGURE = "fatigue_by_sea_state.png"
_CELL_KEYS = {"hs_m", "tp_s", "heading_deg", "element", "condition", "weight", "damage_per_operation", "share"}


def fatigue_figure(cells: list[dict], folder) -> list:
    """``figures/fatigue_by_sea_state.png``: per element, the share of its damage per operation that each
    Hs class uses (stacked by Tp): which sea states use up the life. [] without cells."""
    from pathlib import Path

    from ..plots.figures import plt, save_figure

    if not cells:
        return []
    fixed = [k for k in cells[0] if k not in _CELL_KEYS]
    first = {k: cells[0][k] for k in fixed}
    cells = [c for c in cells if all(c[k] == v for k, v in first.items())]  # one combination of the other keys
    elements = list(dict.fromkeys(c["element"] for c in cells))
    hs = sorted({c["hs_m"] for c in cells})
    tps = sorted({c["tp_s"] for c in cells})
    fig, ax = plt.subplots(figsize=(7.0, 1.2 + 0.35 * len(elements) * len(hs) ** 0.5 + 2.0))
    width = 0.8 / len(hs)
    for k, h in enumerate(hs):
        left = np.zeros(len(elements))
        for tp in tps:
            share = np.array(
                [sum(c["share"] for c in cells if c["element"] == e and c["hs_m"] == h and c["tp_s"] == tp)
                 for e in elements]
            )  # fmt: skip
            y = np.arange(len(elements)) + (k - (len(hs) - 1) / 2) * width
            ax.barh(y, 100.0 * share, width, left=100.0 * left, label=f"Hs <= {h:g} m, Tp {tp:g} s")
            left += share
    ax.set_yticks(np.arange(len(elements)), elements, fontsize="small")
    ax.set_xlabel("share of the damage per operation [%]")
    where = ", ".join(f"{k} = {v}" for k, v in first.items())
    ax.set_title("Fatigue damage by sea state (no-go sea states left out)" + (f"\n{where}" if where else ""))
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    path = Path(folder) / FIGURE
    save_figure(fig, path)
    return [path]
