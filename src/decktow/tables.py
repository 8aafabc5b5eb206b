"""The summary table of a run (``decktow run`` prints it; the HTML report shows the same rows).

Built with rich; this module imports no other decktow module at import time but the element blocks
(for their declared summary rows), so the CLI and the report can both use it.
"""

from __future__ import annotations

from rich.markup import escape
from rich.table import Table

INTERVALS_WIDTH = 26  # characters of a cell of intervals; the rest is "(+N more)": one line at 80 columns


def _fmt_intervals(iv: list) -> str:
    if not iv:
        return "none"
    items = [f"{a:.2f}-{b:.2f}" for a, b in iv]
    n = 1
    while n < len(items):
        rest = len(items) - n - 1
        text = ", ".join(items[: n + 1]) + (f" (+{rest} more)" if rest else "")
        if len(text) > INTERVALS_WIDTH:
            break
        n += 1
    rest = len(items) - n
    return ", ".join(items[:n]) + (f" (+{rest} more)" if rest else "")


# what an event did, by element table and action, in the run's summary table (short: the value column
# does not wrap, and it shares an 80-column terminal with the longest element label)
_EVENT_WORDS = {
    ("winches", "break"): "rope parted",
    ("winches", "brake"): "drum braked",
    ("winches", "release"): "drum free",
    ("winches", "set"): "new set point",
    ("tractors", "stop"): "emergency stop",
    ("tractors", "set"): "new speed",
    ("tow_bars", "break"): "bar broke",
    ("tie_downs", "attach"): "hooked on",
    ("tie_downs", "release"): "released",
    ("tie_downs", "break"): "chain parted",
    ("aircraft", "brake"): "brake set",
    ("aircraft", "release"): "brake off",
    ("wind", "gust"): "gust",
}


def _event_rows(summary: dict) -> list[tuple[str, str, str]]:
    """What happened and when, in time order: each event (a rope parted, a tractor stopped) and each
    manoeuvre of the ship (a turn: its start and, after its ramp, when it is steady)."""
    rows = []
    for e in summary.get("events", []):
        what = _EVENT_WORDS.get((e["element"].partition(".")[0], e["action"]), e["action"])
        label = f"event {escape(e['name'])}"
        if "note" in e:  # not applied (its element had broken, its tractor was stopping already): its note says why
            what = "not applied"
            label += f" ({escape(str(e['note']).removeprefix('not applied: '))})"
        rows.append((e["time_s"], label, escape(e["element"]), f"{what} at {e['time_s']:.2f} s"))
    for m in summary.get("manoeuvres", []):
        label = f"manoeuvre {escape(m['name'])}: {escape(m['what'])}"
        steady = m.get("steady_s")
        if steady is not None and steady > m["start_s"]:
            value = f"from {m['start_s']:.2f} s, steady {steady:.2f} s"
        else:
            value = f"from {m['start_s']:.2f} s"
        rows.append((m["start_s"], label, escape(m["element"]), value))
    return [row[1:] for row in sorted(rows, key=lambda r: r[0])]


def _summary_table(summary: dict) -> Table:
    """Three columns that fit an 80-column terminal: the element and value cells never wrap (values
    are kept short), the quantity labels wrap between words when they must."""
    table = Table(title="decktow summary", show_lines=False)
    table.add_column("quantity", min_width=20)
    table.add_column("element", no_wrap=True)
    table.add_column("value", justify="right", no_wrap=True)
    _verdict_rows(table, summary.get("verdict"), summary.get("status"))
    for row in _event_rows(summary):
        table.add_row(*row)
    for winch, value in summary.get("max_rope_tension_N", {}).items():
        at = summary.get("time_of_max_rope_tension_s", {}).get(winch)
        table.add_row("max rope tension", winch, f"{value:,.1f} N at {at:.2f} s")
    for winch, slip in summary.get("capstan_slip", {}).items():
        if slip:
            table.add_row("capstan slip", winch, "[red]yes[/]")

    for key, label in (
        ("max_abs_towbar_force_N", "max |tow-bar force|"),
        ("towbar_force_amplitude_N", "tow-bar force amplitude (steady)"),
    ):
        for bar, components in summary.get(key, {}).items():  # {tow_bar: {component: value}}
            for comp, value in components.items():
                if value is not None:
                    table.add_row(label, f"{bar} {comp}", f"{value:,.1f} N")
    for drive, (lo, hi) in summary.get("tractor_speed_steady_range_m_s", {}).items():
        if lo is not None and hi is not None:
            table.add_row("tractor speed (steady)", f"{drive} min .. max", f"{lo:.3f} .. {hi:.3f} m/s")
    for tire, value in summary.get("max_abs_lateral_tire_force_N", {}).items():
        table.add_row("max |lateral tire force|", tire, f"{value:,.1f} N")
    for gear, (lo, hi) in summary.get("gear_force_range_N", {}).items():
        table.add_row("gear force range (traction)", gear, f"{lo:,.0f} .. {hi:,.0f} N")
    flags = (
        ("sideslip_intervals_s", "sideslip"),
        ("sliding_intervals_s", "sliding"),
        ("off_ground_intervals_s", "off ground"),
    )
    for key, label in flags:
        for tire, iv in summary.get(key, {}).items():
            table.add_row(escape(f"{label} [s]"), tire, _fmt_intervals(iv))  # escape: rich reads [s] as markup
    if "cg_displacement_m" in summary:
        dx, dy, dz = summary["cg_displacement_m"]
        table.add_row("CG displacement", "x, y, z", f"{dx:.2f}, {dy:.2f}, {dz:.3f} m")
    _declared_rows(table, summary)
    return table


def fatigue_table(summary: dict) -> Table | None:
    """The run's fatigue per element (summary.json ``fatigue``, docs/fatigue.md): Miner damage, the
    damage-equivalent load range and its reference cycles, the S-N curve (``*``: a kind's default curve
    or section, an assumption); None for a run without fatigue entries."""
    fatigue = summary.get("fatigue") or {}
    if not fatigue:
        return None
    table = Table(title="fatigue (Miner damage of the run, damage-equivalent load range)", show_lines=False)
    for name, justify in (("element", "left"), ("damage", "right"), ("DEL range", "right"), ("S-N curve", "left")):
        table.add_column(name, justify=justify, no_wrap=name != "S-N curve")
    assumed = False
    for name, f in fatigue.items():
        star = "*" if f.get("assumed") else ""
        assumed = assumed or bool(star)
        cycles = f"{f['del_reference_cycles']:.4g}"
        table.add_row(escape(name), f"{f['damage']:.3g}", f"{f['del_range']:,.0f} N @ {cycles}", f"{f['curve']}{star}")
    if assumed:
        table.caption = escape("* a default curve or section (assumed): set them in [fatigue]")
    return table


def _fmt_limit_value(value, unit: str) -> str:
    if value is None:
        return "n/a"
    if unit == "N":
        return f"{value / 1e3:,.1f} kN"
    if unit in ("s", "deg"):
        return f"{value:.2f} {unit}"
    return f"{value:.3g}" if unit in ("", "1") else f"{value:.3g} {unit}"


def _verdict_rows(table: Table, verdict: dict | None, status: str | None = None) -> None:
    """The verdict first: SAFE / NOT SAFE, then one row per violation (time, worst value, limit)."""
    if not verdict:
        return
    n = len(verdict.get("violations", []))
    domain = [x for x in verdict.get("not_evaluated", []) if x["criterion"] == "domain"]
    if verdict.get("safe") is None and not n:
        why = "outside the model's domain" if domain else "no limits"
        table.add_row("[bold yellow]verdict[/]", "", f"[bold yellow]NOT JUDGED[/] ({why})")
    elif verdict.get("safe"):
        table.add_row("[bold green]verdict[/]", "", "[bold green]SAFE[/]")
    else:
        table.add_row("[bold red]verdict[/]", "", f"[bold red]NOT SAFE[/] ({n} violation{'s' if n != 1 else ''})")
    for v in verdict.get("violations", []):
        at = "" if v.get("time_s") is None else f" from {v['time_s']:.2f} s"
        if v["criterion"] == "run_incomplete":  # the whole message is printed after the table
            what = status if status and status != "complete" else "stopped"
            table.add_row("  run incomplete", escape(what), f"[red]stopped{at.replace('from', 'at')}[/]")
            continue
        unit = v.get("unit", "")
        value, limit = _fmt_limit_value(v["value"], unit), _fmt_limit_value(v["limit"], unit)
        if unit and value.endswith(" " + unit.replace("N", "kN")) and limit.endswith(value.rsplit(" ", 1)[1]):
            value = value.rsplit(" ", 1)[0]  # "41.3 > limit 32.0 kN": the unit once
        sign = " < " if v["criterion"] in _minimum_criteria() else " > "
        text = f"{value}{sign}limit {limit}"
        table.add_row(f"  {v['criterion']}", escape(f"{v['element']}{at}"), f"[red]{escape(text)}[/]")
    _check_rows(table, verdict.get("checks", []))
    for item in verdict.get("not_evaluated", []):  # the reason is prose: in the column that wraps
        if item["criterion"] == "domain":  # the verdict row says it; the warnings below name each
            continue
        table.add_row(escape(f"  not evaluated: {item['criterion']} ({item['reason']})"), "", "n/a")


def _minimum_criteria() -> frozenset:
    """The criteria broken by a value below their limit (the stability margin, the deck-edge distance)."""
    from .analysis.criteria import declared_limits

    return frozenset(lim.criterion for lim in declared_limits() if lim.compare == "below")


GOVERNING = 5  # the passed checks shown, highest utilisation first
NEAR = 0.8  # a utilisation from which a passed check is shown in yellow


def format_utilisation(u: float | None) -> str:
    """A utilisation as a percentage (``62 %``); None (a zero limit broken, no start reserve): ``n/a``."""
    return "n/a" if u is None else f"{100.0 * u:.0f} %"


def _check_rows(table: Table, checks: list) -> None:
    """The governing checks: the passed ones closest to their limits (the broken ones are the
    violations above), each with its utilisation, peak, limit and time."""
    shown = [c for c in checks if c["passed"]][:GOVERNING]
    if not shown:
        return
    table.add_row("governing checks", "", "utilisation (peak / limit)")
    for c in shown:
        unit = c.get("unit", "")
        peak, limit = _fmt_limit_value(c["peak"], unit), _fmt_limit_value(c["limit"], unit)
        at = "" if c.get("time_s") is None else f" at {c['time_s']:.2f} s"
        u = c.get("utilisation")
        colour = "yellow" if u is not None and u >= NEAR else "green"
        text = f"{format_utilisation(u)} ({peak} / {limit})"
        table.add_row(f"  {c['criterion']}", escape(f"{c['element']}{at}"), f"[{colour}]{escape(text)}[/]")


def _unit_of(units: str, values: dict, element: str) -> str:
    """The unit of one element of an output with mixed units ("m, m, m, deg, deg, deg" for the six
    deck motions, in the order of its elements), else ``units``."""
    parts = [u.strip() for u in units.split(",")]
    keys = list(values)
    if len(parts) > 1 and len(parts) == len(keys) and element in keys:
        return parts[keys.index(element)]
    return units


def _declared_rows(table: Table, summary: dict) -> None:
    """Rows of the summary entries that element blocks declare with their outputs (Output.summaries)."""
    from .elements import BLOCKS

    for blk in BLOCKS:
        for o in blk.OUTPUTS:
            for declared in o.summaries:
                reduction, key, label = declared.reduction, declared.key, declared.label
                if label is None:
                    continue  # no declared row: one of the rows above, or none
                for element, value in summary.get(key, {}).items():
                    if reduction == "significant_amplitude" and value == 0.0:
                        continue  # a motion the run does not have (the papers' surge, sway, yaw)
                    if reduction == "flag_intervals":
                        text = _fmt_intervals(value)
                    elif reduction == "strikes":  # times [s] of each touch; none: no row
                        if not value:
                            continue
                        text = ", ".join(f"{t:.2f}" for t in value[:4]) + (" ..." if len(value) > 4 else "")
                    elif value is None:
                        text = "not reached" if reduction == "first_flag_time" else "n/a"
                    elif reduction in ("flag_time", "first_flag_time", "time_of_min"):
                        text = f"{value:.2f} s"
                    elif o.units == "1":
                        text = f"{value:.3f}"
                    elif reduction == "significant_amplitude":
                        text = f"{value:,.2f} {_unit_of(o.units, summary.get(key, {}), element)}"
                    else:
                        text = f"{value:,.1f} {_unit_of(o.units, summary.get(key, {}), element)}"
                    table.add_row(escape(label), element, text)


def comparison_table(title: str, rows: list[dict]) -> Table:
    """A study's comparison with the papers at 80 columns: the numbers never wrap; a trend's statement
    and its values go in the quantity column, which wraps between words."""
    table = Table(title=title)
    table.add_column("quantity", min_width=24)
    for col in ("paper", "decktow", "diff."):
        table.add_column(col, justify="right", no_wrap=True)
    for r in rows:
        if r["kind"] == "value":
            rel = "n/a" if r["relative_difference"] is None else f"{100 * r['relative_difference']:+.1f} %"
            dv = "n/a" if r["decktow"] is None else f"{r['decktow']:.5g}"
            table.add_row(escape(str(r["quantity"])), f"{r['paper']:.5g}", dv, rel)
        else:
            ok = {"yes": "reproduced", "no": "[red]not reproduced[/]"}.get(r.get("reproduced"), "n/a")
            direction = {"increasing": "rises", "decreasing": "falls"}.get(r["paper"], str(r["paper"]))
            table.add_row(escape(f"{r['quantity']} ({r['decktow']})"), direction, ok, "")
    return table


def validation_tables(rows: list[dict]) -> list[Table]:
    """decktow against MuJoCo at 80 columns: one table per scenario (its name the title), the element
    with the quantity (which wraps between words), the numbers on one line each."""
    tables: dict[str, Table] = {}
    for r in rows:
        table = tables.get(r["scenario"])
        if table is None:
            table = Table(title=f"{r['scenario']}: decktow against MuJoCo (same model, RK4, same step)")
            table.add_column("quantity (element)", min_width=22)
            for col in ("decktow", "MuJoCo", "diff.", "target", "ok"):
                table.add_column(col, justify="right" if col != "ok" else "left", no_wrap=True)
            tables[r["scenario"]] = table
        table.add_row(
            escape(f"{str(r['quantity']).replace('_', ' ')} ({r['element']})"),
            f"{r['decktow']:.5g}",
            f"{r['mujoco']:.5g}",
            f"{100 * r['relative_difference']:.2g} %",
            f"{100 * r['target']:g} %",
            "yes" if r["pass"] else "[bold red]no[/]",
        )
    return list(tables.values())


class Separated:
    """A name made of parts joined by ``sep`` (an operability condition, ``sea.hs=3-m__sea.heading=90-deg``)
    for a table cell: it wraps after a separator, never inside a part (a part wider than the cell folds)."""

    def __init__(self, text: str, sep: str = "__", style: str = ""):
        self.text, self.style = text, style
        pieces = text.split(sep)
        self.parts = [p + sep for p in pieces[:-1]] + pieces[-1:]

    def __rich_measure__(self, console, options):
        from rich.measure import Measurement

        return Measurement(max(len(p) for p in self.parts), len(self.text))

    def __rich_console__(self, console, options):
        from rich.text import Text

        width, lines = options.max_width, [""]
        for part in self.parts:
            if lines[-1] and len(lines[-1]) + len(part) > width:
                lines.append("")
            lines[-1] += part
        for line in lines:  # a part wider than the cell: folded, as rich would
            yield from Text(line, style=self.style, overflow="fold", no_wrap=False).wrap(console, width)


def operability_table(title: str, rows: list[dict]) -> Table:
    """``decktow operability``'s table at 80 columns: one row per condition (its ``any`` row); the
    condition's name wraps after a ``__`` between its keys (a key=value too wide folds), every number and
    decision stays on one line."""
    table = Table(title=title)
    table.add_column("condition", min_width=20, overflow="fold")
    for col in ("judged", "div.", "P [%]", "95 % CI [%]", "decision"):
        table.add_column(col, justify="right" if col != "decision" else "left", no_wrap=True)
    colour = {"go": "green", "undecided": "yellow", "no-go": "red"}
    for r in rows:
        p = "n/a" if not r["realisations"] else f"{100 * r['probability']:.1f}"
        ci = "n/a" if not r["realisations"] else f"[{100 * r['ci_low']:.1f}, {100 * r['ci_high']:.1f}]"
        table.add_row(
            Separated(str(r["condition"])),
            str(r["realisations"]),
            str(r["diverged"]),
            p,
            ci,
            f"[{colour.get(r['decision'], 'white')}]{r['decision']}[/]",
        )
    return table
