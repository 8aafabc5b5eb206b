"""report.md: one page on what decides an operability study's envelope."""

from __future__ import annotations

import math
from pathlib import Path

from .fatigue import report_lines as fatigue_lines
from .realisation import ANY, OFF_DECK, OVERTURNING
from .statistics import realisations_to_go

__all__ = [
    "report_text",
    "binding_criterion",
    "not_go_reasons",
    "reason_counts",
    "study_warnings",
    "utilisation_by_condition",
    "utilisation_notes",
    "fmt_utilisation",
    "event_notes",
    "fmt_fired",
    "fmt_time",
    "fmt_trigger",
    "REASON_TEXT",
]

#: why a condition that is not go has no binding criterion (:func:`not_go_reasons`), in words
REASON_TEXT = {
    "none yet": "no violation (too few realisations to decide)",
    "nothing judged": "nothing judged (every realisation diverged)",
}


def binding_criterion(rows_of_condition: list[dict]) -> str:
    """The criterion (other than ``any``) with the most violations in a condition; ties by the name
    order of the verdict; "none" when nothing was violated."""
    best = None
    for r in rows_of_condition:
        if r["criterion"] == ANY or r["violations"] == 0:
            continue
        if best is None or r["violations"] > best["violations"]:
            best = r
    return "none" if best is None else best["criterion"]


def not_go_reasons(by: dict[str, list[dict]], anyrows: dict[str, dict]) -> dict[str, str]:
    """{condition: why it is not go} for every condition that is not go: its binding criterion, or
    "none yet" when nothing was violated in its judged realisations (more realisations decide it), or
    "nothing judged" when none was judged (every realisation diverged)."""
    out = {}
    for name, r in anyrows.items():
        if r["decision"] == "go":
            continue
        b = binding_criterion(by[name])
        out[name] = b if b != "none" else ("none yet" if r["realisations"] else "nothing judged")
    return out


def reason_counts(reasons: dict[str, str]) -> list[tuple[str, int]]:
    """(reason, number of conditions), the most frequent first (ties in order of appearance)."""
    counts: dict[str, int] = {}
    for why in reasons.values():
        counts[why] = counts.get(why, 0) + 1
    return sorted(counts.items(), key=lambda kv: -kv[1])


def _first_off_deck(record: dict) -> float | None:
    """The earliest time any body's CG left the deck's plan in a realisation's record, or None."""
    times = [v for k, v in record.get("metrics", {}).items() if k.startswith(OFF_DECK + ".") and math.isfinite(v)]
    return min(times) if times else None


def study_warnings(study, records: dict | None = None) -> list[str]:
    """What of the study lies off the ship's deck (decktow.elements.geometry): the scenarios' deck fittings
    (each message once; one that holds for some conditions only names them) and, from the realisations'
    ``records`` ({condition key: {index: record}}), each condition in which a body's CG left the deck's
    plan, in how many realisations and first when."""
    import json

    from ..elements.geometry import OFF_SHIP, off_deck_points, ship_plan_of
    from ..elements.ship import ship_rao

    plans: dict[str, dict] = {}
    found: dict[str, list[str]] = {}
    for c in study.conditions:
        sc = c.scenario
        key = json.dumps([sc.ship.rao, sc.ship.particulars.model_dump() if sc.ship.particulars else None])
        if key not in plans:
            plans[key] = ship_plan_of(ship_rao(sc)[0]) if sc.sea is not None and sc.sea.motion is None else {}
        for w in off_deck_points(sc, plans[key]):
            found.setdefault(w, []).append(c.name)
    n = len(study.conditions)
    out = [w if len(names) == n else f"{w} (conditions {', '.join(names)})" for w, names in found.items()]
    for c in study.conditions:
        recs = list((records or {}).get(c.key, {}).values())
        exits = [t for t in map(_first_off_deck, recs) if t is not None]
        if exits:
            out.append(
                f"condition {c.name}: a body's CG left the deck's plan in {len(exits)} of {len(recs)} realisations "
                f"(first at t = {min(exits):.2f} s; realisations.parquet, {OFF_DECK}.<body>): {OFF_SHIP}"
            )
    return out


#: the fitted values of an extremes row in words: exceeded (a minimum: undercut) with this probability
QUANTILE_TEXT = {"most_probable": "most probable", "p1e-2": "1-in-100", "p1e-3": "1-in-1000"}
MAX_BEYOND = 40  # lines of the list of fitted extremes beyond their limit


def _limit_cell(e: dict) -> str:
    limit = e.get("limit", math.nan)
    return f"{limit:.4g} ({e['limit_criterion']})" if isinstance(limit, float) and math.isfinite(limit) else "none"


def beyond_limit_lines(extremes: list[dict]) -> list[str]:
    """Which fitted extremes lie beyond the limit their element is judged against, every condition:
    "<condition>, <metric> <element>: fitted 1-in-100 96.7 kN, above the tire_load limit 89 kN"
    (``extreme_rows``' ``beyond_limit``), or that none does, or that no limit applies."""
    from ..plots.limits import fmt_limit

    limited = [e for e in extremes if math.isfinite(e.get("limit", math.nan))]
    if not limited:
        return ["No limit applies to these extremes.", ""]
    hits = [e for e in limited if e.get("beyond_limit")]
    if not hits:
        words = ", ".join(QUANTILE_TEXT.values())
        return [f"No fitted extreme ({words} in the exposure) lies beyond its limit in any condition.", ""]
    out = [
        f"**Fitted extremes beyond their limit** ({len(hits)} of {len(limited)} fits with a limit; for a minimum: "
        "below it; 1-in-100: exceeded with probability 1e-2 in the exposure):",
        "",
    ]
    for e in hits[:MAX_BEYOND]:
        word = "below" if e["kind"] == "min" else "above"
        fitted = ", ".join(f"{QUANTILE_TEXT[q]} {fmt_limit(e[q], e['unit'])}" for q in e["beyond_limit"].split())
        out.append(
            f"- {e['condition']}, {e['metric']} {e['element']}: fitted {fitted}, {word} the "
            f"{e['limit_criterion']} limit {fmt_limit(e['limit'], e['unit'])}"
        )
    if len(hits) > MAX_BEYOND:
        out.append(f"- ... and {len(hits) - MAX_BEYOND} more (extremes.csv, column beyond_limit)")
    return out + [""]


def fmt_utilisation(u: float) -> str:
    """A utilisation as a percentage (``62 %``); an infinite one (a limit of 0 broken) ``inf``; NaN ``n/a``."""
    if math.isnan(u):
        return "n/a"
    return "inf" if math.isinf(u) else f"{100.0 * u:.0f} %"


def _descending(u: float) -> float:
    return math.inf if math.isnan(u) else -u  # NaN last, inf first


def utilisation_by_condition(rows: list[dict]) -> dict[str, list[tuple[dict, str]]]:
    """{condition: [(criterion row, the element with the highest 90 % quantile), ...]} of utilisation.csv's
    rows (:func:`decktow.operability.envelope.utilisation_rows`): ``any`` (the governing limit of each
    realisation) first, then the criteria by their 90 % quantile, highest first."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["condition"], r["criterion"]), []).append(r)
    out: dict[str, list[tuple[dict, str]]] = {}
    for (condition, _), rs in groups.items():
        head = next(r for r in rs if r["scope"] == "criterion")
        elements = [r for r in rs if r["scope"] == "element" and not math.isnan(r["p90"])]
        top = min(elements, key=lambda r: _descending(r["p90"]), default=None)
        out.setdefault(condition, []).append((head, top["element"] if top else ""))
    for items in out.values():
        items.sort(key=lambda it: (it[0]["criterion"] != ANY, _descending(it[0]["p90"])))
    return out


def utilisation_notes(rows: list[dict]) -> list[str]:
    """What a reader must know to read the utilisation table: its definition, the quantiles', the
    realisations left out (records without utilisation: batch files not as this decktow writes them) and
    what ``inf`` means."""
    heads = [r for r in rows if r["scope"] == "criterion" and r["criterion"] == ANY]
    notes = [
        "Utilisation = peak / limit in each judged realisation (1: at the limit; for a minimum such as the "
        "stability margin, the share of its start reserve used), per criterion the largest over its elements, "
        "`any` the largest over every limit; median, 90 % and 99 % quantiles over the realisations (linear "
        "between order statistics), largest, how many went over 1, and n. A 99 % quantile of fewer than 100 "
        "realisations lies between the two largest values. utilisation.csv has every element."
    ]
    missing = sum(r["not_recorded"] for r in heads)
    if missing:
        total = sum(r["not_recorded"] + r["n"] + r["not_evaluated"] for r in heads)
        notes.append(
            f"{missing} of {total} judged realisations carry no utilisation: their batch files are not as this "
            "decktow writes them (--resume refuses those other decktow code computed, so they were edited); they "
            "are left out of these quantiles (column not_recorded). The same study run into a new --out records "
            "it for every realisation."
        )
    if any(math.isinf(r[q]) for r in rows for q in ("median", "p90", "p99", "max")):
        notes.append("inf: a limit of 0 (no sideslip or lift-off allowed) broken, which no finite ratio measures.")
    return notes


def _utilisation_lines(rows: list[dict]) -> list[str]:
    from ..plots.limits import fmt_limit

    lines = ["## Utilisation of the limits per condition", ""]
    lines += [n for note in utilisation_notes(rows) for n in (note, "")]
    lines += ["| condition | criterion | median | 90 % | 99 % | largest | over 1 | n | closest element | limit |"]
    lines += ["|---|---|---|---|---|---|---|---|---|---|"]
    for condition, items in utilisation_by_condition(rows).items():
        for r, element in items:
            q = " | ".join(fmt_utilisation(r[k]) for k in ("median", "p90", "p99", "max"))
            limit = fmt_limit(r["limit"], r["limit_unit"]) if math.isfinite(r["limit"]) else ""
            lines.append(
                f"| {condition} | {r['criterion']} | {q} | {r['over_limit']} | {r['n']} | {element} | {limit} |"
            )
    return lines + [""]


def fmt_fired(r: dict) -> str:
    """How many of a condition's realisations had an event fire (events.csv's row): ``3 of 20 (15 %)``."""
    if not r["n"]:
        return "n/a"
    return f"{r['fired']} of {r['n']} ({100.0 * r['fired'] / r['n']:.0f} %)"


#: an automatic break's trigger (decktow.model.events) in words
_AUTOMATIC = {"breaking_load": "its breaking load", "shear_load": "its shear pin", "rated_load": "its rated load"}


def fmt_trigger(trigger: str) -> str:
    """An event's trigger in a table: as the scenario gives it (``at 20 s``, ``when ...``), an automatic
    break's in words (``its breaking load (automatic)``)."""
    return f"{_AUTOMATIC[trigger]} (automatic)" if trigger in _AUTOMATIC else trigger


def fmt_time(t: float) -> str:
    """An event's time [s] in a table; empty when it never fired (NaN)."""
    return "" if math.isnan(t) else f"{t:.2f} s"


def event_notes(rows: list[dict]) -> list[str]:
    """What a reader must know to read the events table: what is counted and the realisations left out
    (records without events: batch files not as this decktow writes them)."""
    notes = [
        "Per condition, each event the scenario can fire (its [[events]] and automatic breaks: a rope at its "
        "breaking load, a tow bar's shear pin, a chain at its rated load): in how many judged realisations it "
        "fired, and the earliest, median and latest time it did. An event logged as not applied (its element had "
        "broken before, or its tractor was stopping already) did nothing and is not counted as fired. "
        "realisations.parquet has each realisation's time (event_<name>_time_s, NaN when it did not fire)."
    ]
    missing = {}
    for r in rows:
        missing.setdefault(r["condition"], (r["not_recorded"], r["not_recorded"] + r["n"]))
    lost = sum(m for m, _ in missing.values())
    if lost:
        total = sum(t for _, t in missing.values())
        notes.append(
            f"{lost} of {total} judged realisations carry no record of their events: their batch files are not "
            "as this decktow writes them (--resume refuses those other decktow code computed, so they were "
            "edited); they are left out of these counts (column not_recorded). The same study run into a new "
            "--out records them for every realisation."
        )
    return notes


def _event_lines(rows: list[dict]) -> list[str]:
    lines = ["## Events per condition", ""]
    lines += [n for note in event_notes(rows) for n in (note, "")]
    lines += ["| condition | event | element: action | trigger | fired | earliest | median | latest |"]
    lines += ["|---|---|---|---|---|---|---|---|"]
    for r in rows:
        times = " | ".join(fmt_time(r[k]) for k in ("min_time_s", "median_time_s", "max_time_s"))
        lines.append(
            f"| {r['condition']} | {r['event']} | {r['element']}: {r['action']} | {fmt_trigger(r['trigger'])} "
            f"| {fmt_fired(r)} "
            f"| {times} |"
        )
    return lines + [""]


def _p(r) -> str:
    if not r["realisations"]:
        return "n/a"
    return f"{100 * r['probability']:.1f} % [{100 * r['ci_low']:.1f}, {100 * r['ci_high']:.1f}]"


def report_text(study, rows, extremes, oper, figures, warnings=(), utilisation=(), fatigue=(), events=()) -> str:
    by: dict[str, list[dict]] = {}
    for r in rows:
        by.setdefault(r["condition"], []).append(r)
    anyrows = {name: next(r for r in rs if r["criterion"] == ANY) for name, rs in by.items()}
    decisions = [r["decision"] for r in anyrows.values()]
    total_runs = sum(r["realisations"] + r["diverged"] for r in anyrows.values())
    diverged = sum(r["diverged"] for r in anyrows.values())
    exposure = study.conditions[0].scenario.duration
    lines = [
        f"# Operability study {study.name}",
        "",
        f"Base `{study.base}`, exposure {exposure:g} s (the scenario's duration), master seed {study.seed}, "
        f"acceptance {study.acceptance:g}: a condition is **go** when the upper 95 % Wilson bound of P(any "
        "violation) is below it, **no-go** when the lower bound is above it, **undecided** otherwise.",
        "",
        f"{len(anyrows)} conditions, {total_runs} realisations ({diverged} diverged: neither safe nor unsafe, "
        f"left out of the probabilities): {decisions.count('go')} go, {decisions.count('undecided')} undecided, "
        f"{decisions.count('no-go')} no-go.",
        "",
    ]
    if warnings:
        lines += [
            "**Outside the model's domain** (the deck motion at these points is the rigid ship's, extrapolated):",
            "",
        ]
        lines += [f"- {w}" for w in warnings] + [""]
    reasons = not_go_reasons(by, anyrows)
    if reasons:
        text = ", ".join(f"{REASON_TEXT.get(k, f'`{k}`')} in {v}" for k, v in reason_counts(reasons))
        lines += [f"What keeps conditions from go (the criterion violated most often): {text}.", ""]
        if "none yet" in reasons.values():
            lines += [
                f"A condition without a violation is go after {realisations_to_go(study.acceptance)} judged "
                f"realisations at acceptance {study.acceptance:g} (the upper Wilson bound of 0/n is "
                "z^2 / (n + z^2)).",
                "",
            ]
    lines += ["| condition | decision | P(any) [95 % CI] | binding criterion | realisations | diverged |"]
    lines += ["|---|---|---|---|---|---|"]
    for name, r in anyrows.items():
        b = reasons.get(name) or binding_criterion(by[name])
        lines.append(f"| {name} | {r['decision']} | {_p(r)} | {b} | {r['realisations']} | {r['diverged']} |")
    lines.append("")
    over = [r for r in rows if r["criterion"] == OVERTURNING and r["violations"]]
    if over:
        lines += [f"Overturning or deck strikes occurred in {len(over)} condition(s): see conditions.csv.", ""]
    if utilisation:
        lines += _utilisation_lines(list(utilisation))
    if events:
        lines += _event_lines(list(events))
    if oper:
        lines += ["## Percentage of time operable (scatter table and heading distribution)", ""]
        keys = [k for k in oper[0] if not k.endswith("_percent")]
        head = keys + ["operable %", "undecided %", "not operable %"]
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for o in oper:
            cells = [str(o[k]) for k in keys] + [
                f"{o['operable_percent']:.1f}",
                f"{o['undecided_percent']:.1f}",
                f"{o['not_operable_percent']:.1f}",
            ]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += fatigue_lines(list(fatigue))  # damage per operation and per year (no section without)
    if extremes:
        lines += [
            "## Extremes (Gumbel, maximum likelihood, on the per-realisation extremes)",
            "",
            "The worst most probable extreme of each output over the conditions (the largest of a maximum, the "
            "smallest of a minimum; extremes.csv has all), and the values exceeded (for a minimum: undercut) "
            "with probability 1e-2 and 1e-3 in the exposure:",
            "",
            "| metric | element | condition | most probable | P 1e-2 | P 1e-3 | limit | PPCC | n |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        seen: dict[tuple, dict] = {}
        for e in extremes:
            k = (e["metric"], e["element"])
            if not math.isfinite(e["most_probable"]):
                continue
            worse = e["most_probable"] < seen[k]["most_probable"] if e["kind"] == "min" and k in seen else None
            if k not in seen or (worse if worse is not None else e["most_probable"] > seen[k]["most_probable"]):
                seen[k] = e
        for (metric, element), e in seen.items():
            lines.append(
                f"| {metric} | {element} | {e['condition']} | {e['most_probable']:.4g} | {e['p1e-2']:.4g} | "
                f"{e['p1e-3']:.4g} | {_limit_cell(e)} | {e['ppcc']:.3f} | {e['n']} |"
            )
        lines += [""] + beyond_limit_lines(extremes)
    if figures:
        lines += ["## Figures", ""] + [f"- `figures/{Path(f).name}`" for f in figures[:40]] + [""]
    lines += [
        "What these numbers are: the frequency with which the model, in random seas of the given spectrum, "
        "violates the scenario's limits within the exposure, with its sampling uncertainty. They are not the "
        "uncertainty of the model itself (tire, rope and RAO parameters, the sea spectrum's form): see "
        "docs/operability.md.",
        "",
    ]
    return "\n".join(lines)
