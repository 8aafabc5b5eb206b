"""The summary table of a run (``decktow run`` prints it; the HTML report shows the same rows).

Built with rich; this module imports no other decktow module at import time but the element blocks
(for their declared summary rows), so the CLI and the report can both use it.
"""

from __future__ import annotations

from rich.markup import escape
from rich.table import Table


def _fmt_intervals(iv: list) -> str:
    if not iv:
        return "none"
    text = ", ".join(f"{a:.2f}-{b:.2f}" for a, b in iv[:4])
    return text + (f" (+{len(iv) - 4} more)" if len(iv) > 4 else "")


def _summary_table(summary: dict) -> Table:
    table = Table(title="decktow summary", show_lines=False)
    table.add_column("quantity")
    table.add_column("element")
    table.add_column("value", justify="right")
    _verdict_rows(table, summary.get("verdict"))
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
    for key, label in (("sideslip_intervals_s", "sideslip"), ("off_ground_intervals_s", "off ground")):
        for tire, iv in summary.get(key, {}).items():
            table.add_row(escape(f"{label} [s]"), tire, _fmt_intervals(iv))  # escape: rich reads [s] as markup
    if "cg_displacement_m" in summary:
        dx, dy, dz = summary["cg_displacement_m"]
        table.add_row("CG displacement", "x, y, z", f"{dx:.2f}, {dy:.2f}, {dz:.3f} m")
    _declared_rows(table, summary)
    return table


def _fmt_limit_value(value, unit: str) -> str:
    if value is None:
        return "n/a"
    if unit == "N":
        return f"{value / 1e3:,.1f} kN"
    if unit in ("s", "deg"):
        return f"{value:.2f} {unit}"
    return f"{value:.3g}" if unit in ("", "1") else f"{value:.3g} {unit}"


def _verdict_rows(table: Table, verdict: dict | None) -> None:
    """The verdict first: SAFE / NOT SAFE, then one row per violation (time, worst value, limit)."""
    if not verdict:
        return
    n = len(verdict.get("violations", []))
    if verdict.get("safe"):
        table.add_row("[bold green]verdict[/]", "", "[bold green]SAFE[/]")
    else:
        table.add_row("[bold red]verdict[/]", "", f"[bold red]NOT SAFE[/] ({n} violation{'s' if n != 1 else ''})")
    for v in verdict.get("violations", []):
        at = "" if v.get("time_s") is None else f" from {v['time_s']:.2f} s"
        if v["criterion"] == "run_incomplete":
            table.add_row("  run incomplete", escape(str(v["element"])), f"[red]stopped{at}[/]")
            continue
        unit = v.get("unit", "")
        text = f"{_fmt_limit_value(v['value'], unit)} > limit {_fmt_limit_value(v['limit'], unit)}{at}"
        if v["criterion"] == "min_stability_margin":
            text = text.replace(" > ", " < ")
        table.add_row(f"  {v['criterion']}", escape(str(v["element"])), f"[red]{escape(text)}[/]")
    for item in verdict.get("not_evaluated", []):
        table.add_row(f"  not evaluated: {item['criterion']}", "", escape(item["reason"]))


def _declared_rows(table: Table, summary: dict) -> None:
    """Rows of the summary entries that element blocks declare with their outputs (Output.summaries)."""
    from .model.elements import BLOCKS

    for blk in BLOCKS:
        for o in blk.OUTPUTS:
            for reduction, key, label in o.summaries:
                for element, value in summary.get(key, {}).items():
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
                    else:
                        text = f"{value:,.1f} {o.units}"
                    table.add_row(escape(label), element, text)
