"""A run's report: verdict, scenario in brief, summary table, top-view animation, figures."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import xarray as xr

from .animation import animation_data
from .page import Section, esc, figure_html, render_page, table_html

__all__ = ["run_sections", "run_report_html", "FIGURE_CAPTIONS"]

#: One line per figure: what to look at.
FIGURE_CAPTIONS = {
    "fig12_front_rope_force.png": "Rope tension of each winch: the start-up peak and the steady oscillation with "
    "the ship's roll; a dashed line is a limit the run is judged against.",
    "fig13a_gear_force.png": "Strut force of each landing gear: the load moves between the gears as the deck rolls; "
    "look for peaks near a dashed limit line and for a strut unloading to zero.",
    "fig13b_tire_vertical_force.png": "Normal force of each tire: zero means the tire is off the deck.",
    "fig13c_tire_friction_force.png": "Longitudinal (friction) force of each tire along its rolling direction.",
    "fig13d_tire_lateral_force.png": "Lateral force of each tire: flat tops are sideslip, the force capped at mu N.",
    "fig14a_cg_displacement.png": "Aircraft CG displacement from its start: the move along x, the drift across y.",
    "fig14b_cg_velocity.png": "Aircraft CG velocity relative to the deck, per axis.",
    "fig14c_euler_angles.png": "Aircraft roll, pitch and yaw relative to the deck: roll and pitch show the gears' "
    "compliance, yaw the steering along the path.",
    "fig7_euler_angles.png": "Roll, pitch and yaw of the aircraft and the tractor relative to the deck (rod paper "
    "Fig. 7): the tractor, light and short, rolls most.",
    "fig8_towbar_force.png": "Tow-bar force in the aircraft's axes (rod paper Fig. 8) and along the bar (the "
    "axial panel, where the tension and compression limits are drawn): the start-up peak, then the oscillation "
    "with the sea.",
    "tire_vertical_force.png": "Normal force of each tire of the aircraft and the tractors, against their tire "
    "load limits (dashed); zero means the tire is off the deck.",
    "fig9_aircraft_tire_lateral_force.png": "Lateral force of the aircraft's tires (rod paper Fig. 9).",
    "fig10_tractor_tire_lateral_force.png": "Lateral force of the tractor's tires (rod paper Fig. 10): flat tops "
    "are sideslip.",
    "gear_force.png": "Strut force of every gear, aircraft and tractor.",
    "tractor_speed_drive_force.png": "Tractor speed against its set point (top) and the drive force against the "
    "tires' traction limit (bottom): a drive at its limit cannot hold the speed.",
    "sideslip_offground.png": "When each tire slides sideways or lifts off the deck (0/1, the lines offset so "
    "every tire stays visible).",
    "deck_motion.png": "Motion of the deck origin, one panel per degree of freedom: what drives everything else.",
    "stability_margin.png": "Force-angle stability margin of each body: zero is the onset of tip-over; look at how "
    "close the minimum comes.",
    "tie_down_tension.png": "Tension of each tie-down chain, against its limit (dashed: its rated load unless "
    "[limits] sets one); zero is a slack chain, and the peak after a slack spell is a snatch load.",
}


def _kn(value, unit: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    if unit == "N":
        return f"{value / 1e3:,.1f} kN"
    if unit in ("s", "deg"):
        return f"{value:.2f} {unit}"
    if unit in ("", "1"):
        return f"{value:.3g}"
    if unit == "N m":
        return f"{value / 1e3:,.1f} kN m"
    return f"{value:.3g} {unit}"


def _utilisation(x) -> float:
    u = x.get("utilisation")
    return float(u) if isinstance(u, int | float) and math.isfinite(u) else -math.inf


def checks_html(verdict: dict) -> str:
    """The governing checks: every criterion and element judged (summary.json ``verdict.checks``), highest
    utilisation first, each with its peak, its limit and when; nothing when the verdict has no checks."""
    checks = verdict.get("checks")
    if not checks:
        return '<div id="checks" hidden></div>'  # the place of the governing checks (verdict.checks)
    rows = []
    for x in sorted(checks, key=_utilisation, reverse=True):
        unit, u = x.get("unit", ""), _utilisation(x)
        passed = x.get("passed")
        bar = ""
        if math.isfinite(u):
            width = max(1, min(100, round(100 * u)))
            bar = f'<span class="util{" over" if u > 1 else ""}" style="width:{width}px"></span>{100 * u:.0f} %'
        state = {True: '<span class="safe-cell">pass</span>', False: '<span class="unsafe-cell">FAIL</span>'}
        rows.append(
            [
                esc(x.get("criterion", "")),
                esc(x.get("element", "")),
                esc(_kn(x.get("peak"), unit)),
                esc(_kn(x.get("limit"), unit)),
                bar or "n/a",
                esc("" if x.get("time_s") is None else f"{x['time_s']:.2f} s"),
                state.get(passed, esc(passed)),
            ]
        )
    header = ["criterion", "element", "peak", "limit", "utilisation", "at", "check"]
    return (
        '<div id="checks"><p><b>Governing checks</b>: every limit judged, how close it came and when (highest '
        "utilisation first; summary.json verdict.checks).</p>" + table_html(header, rows, {2, 3, 4, 5}, raw=True)
    ) + "</div>"


def provenance_html(summary: dict, attrs) -> str:
    """Where the run came from: its date, decktow's version, the command line and the scenario's hash
    (summary.json ``provenance``, else results.nc's attributes); what the files do not record said so."""
    from .. import __version__

    got = {**{k: attrs.get(k) for k in ("date_created", "decktow_version", "command_line", "scenario_sha256")}}
    got.update({k: v for k, v in (summary.get("provenance") or {}).items() if v})
    missing = "not recorded (written by an earlier decktow)"
    rows = [
        ["run date (UTC)", esc(got.get("date_created") or missing)],
        ["decktow version", esc(got.get("decktow_version") or missing) + f" (this report: decktow {esc(__version__)})"],
        ["command line", f"<code>{esc(got.get('command_line') or missing)}</code>"],
        ["scenario SHA-256", f'<code id="scenario-hash">{esc(got.get("scenario_sha256") or missing)}</code>'],
    ]
    body = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in rows)
    return f'<div class="tw"><table id="provenance"><tbody>{body}</tbody></table></div>'


def stop_time(summary: dict) -> float:
    """When the run stopped [s]: the overturn stop's time (the step it was found at, as the console and
    the figures say), else the last sample's."""
    tipped = [t for t in (summary.get("overturned") or {}).values() if t is not None]
    return float(tipped[0]) if tipped else float(summary.get("final_time_s", float("nan")))


def verdict_section(summary: dict, attrs=None) -> Section:
    """SAFE / NOT SAFE, the governing checks, where the run came from, and each violation: criterion,
    element, from when, worst value, limit."""
    v = summary.get("verdict") or {}
    violations = v.get("violations", [])
    if not v:
        body = '<p class="verdict unsafe">no verdict in summary.json</p>'
    elif "safe" in v and v["safe"] is None:
        domain = any(x["criterion"] == "domain" for x in v.get("not_evaluated", []))
        why = "outside the model's domain" if domain else "no limits to judge against"
        body = f'<p class="verdict undecided" id="verdict-text">NOT JUDGED: {why}</p>'
    elif v.get("safe"):
        body = '<p class="verdict safe" id="verdict-text">SAFE</p>'
        body += "<p>No limit of the scenario's [limits] was broken.</p>"
    else:
        n = len(violations)
        body = (
            f'<p class="verdict unsafe" id="verdict-text">NOT SAFE: {n} violation{"s" if n != 1 else ""}</p>'
            if n
            else '<p class="verdict unsafe" id="verdict-text">NOT SAFE</p>'
        )
    for caveat in v.get("caveats", []):
        body += f'<p class="muted" id="verdict-caveat">Caveat: {esc(caveat)}.</p>'
    body += provenance_html(summary, attrs or {}) + checks_html(v)
    status = summary.get("status")
    if status and status != "complete":
        body += (
            f'<p class="unsafe-cell" id="run-status">The run stopped: status {esc(status)} at '
            f"{stop_time(summary):.6g} s (results up to then; the animation ends there).</p>"
        )
    if summary.get("warnings"):
        items = "".join(f"<li>{esc(w)}</li>" for w in summary["warnings"])
        body += (
            '<p class="unsafe-cell" id="domain-warnings">Outside the model\'s domain (summary.json warnings): the '
            f"deck motion at these points is the rigid ship's, extrapolated.</p><ul>{items}</ul>"
        )
    if violations:
        rows = []
        for x in violations:
            unit = x.get("unit", "")
            at = "" if x.get("time_s") is None else f"{x['time_s']:.2f} s"
            if x["criterion"] == "run_incomplete":
                rows.append([x["criterion"], x["element"], at, "stopped", ""])
            else:
                rows.append([x["criterion"], x["element"], at, _kn(x.get("value"), unit), _kn(x.get("limit"), unit)])
        body += table_html(["criterion", "element", "first exceeded at", "worst value", "limit"], rows, {2, 3, 4})
    if v.get("not_evaluated"):
        body += "<p>Not evaluated:</p>" + table_html(
            ["criterion", "reason"], [[x["criterion"], x["reason"]] for x in v["not_evaluated"]]
        )
    if v.get("limits_source"):
        body += (
            '<p class="muted">Limits from: '
            + esc("; ".join(f"{k}: {s}" for k, s in v["limits_source"].items()))
            + " (docs/criteria.md).</p>"
        )
    return Section("verdict", "Verdict", body)


def _deg(rad) -> str:
    return f"{math.degrees(rad):.3g} deg"


def _sea_rows(ds: xr.Dataset, sc) -> list[list[str]]:
    attrs = ds.attrs
    if "sea_kind" in attrs:
        kind = attrs["sea_kind"]
        if kind == "measured":
            return [["sea", f"measured motion record {attrs.get('sea_motion_file', '')}"]]
        parts = [f"{attrs.get('sea_spectrum', 'irregular')} spectrum"]
        for key, label, unit in (
            ("sea_hs_m", "Hs", "m"),
            ("sea_tp_s", "Tp", "s"),
            ("sea_t1_s", "T1", "s"),
            ("sea_gamma", "gamma", ""),
            ("sea_heading_deg", "heading", "deg"),
            ("sea_spreading", "spreading s", ""),
            ("sea_components", "components", ""),
            ("sea_seed", "seed", ""),
            ("sea_ramp_s", "ramp", "s"),
        ):
            if key in attrs:
                val = attrs[key]
                text = f"{float(val):.4g}" if isinstance(val, float) else str(val)
                parts.append(f"{label} {text}{' ' + unit if unit else ''}")
        rows = [["sea", "irregular: " + ", ".join(parts)]]
        rao = attrs.get("ship_rao") or (sc.ship.rao if sc is not None else None)
        if rao:
            rows.append(["ship RAOs", str(rao)])
        if sc is not None:
            rows.append(["handling spot", ", ".join(f"{v:g}" for v in sc.ship.spot) + " m from the motion reference"])
        return rows
    if sc is None:
        level = attrs.get("sea_state", -1)
        return [["sea", f"sea state {level}" if level is not None and int(level) >= 0 else "harmonic (see scenario)"]]
    text = []
    for dof in ("roll", "pitch", "heave"):
        h = getattr(sc.ship, dof)
        if h is not None:
            amp = f"{h.amplitude:g} m" if dof == "heave" else _deg(h.amplitude)
            text.append(f"{dof} {amp} / {h.period:g} s")
    prefix = f"sea state {sc.sea_state} (rod paper Table 6): " if sc.sea_state is not None else "harmonic: "
    return [["sea", prefix + ", ".join(text)]]


def _system(sc) -> str:
    parts = []
    if sc.winches:
        names = ", ".join(w.name for w in sc.winches)
        parts.append(f"{len(sc.winches)} winch{'es' if len(sc.winches) != 1 else ''} ({names})")
    for bar in sc.tow_bars:
        parts.append(f"tractor {bar.tractor} + tow bar {bar.name} ({bar.length:g} m)")
    if sc.tie_downs:
        parts.append(f"{len(sc.tie_downs)} tie-down chains (securing)")
    return "; ".join(parts) or "aircraft only"


def _surface_rows(sc) -> list:
    """The deck surface zones and their friction, when the scenario has some."""
    from ..elements.deck_surface import friction_text

    if not sc.deck_surfaces:
        return []
    return [["deck surfaces", "; ".join(f"{z.name} ({friction_text(z)})" for z in sc.deck_surfaces)]]


def _speeds(sc) -> str:
    out = []
    for w in sc.winches:
        c = w.control
        what = f"{c.speed:.3g} m/s reel-in" if c.mode == "speed" else f"{c.tension / 1e3:g} kN pull"
        out.append(f"{w.name}: {what}")
    for t in sc.tractors:
        if t.drive is not None:
            out.append(f"{t.name}: {t.drive.speed:.3g} m/s")
    return ", ".join(out) or "none"


#: Which notes tell where each row's values came from (note keys starting with, or containing, these).
ROW_NOTES = {
    "aircraft": ("aircraft.mass", "aircraft.cg_height"),
    "sea": ("sea_state", "ship.roll", "ship.pitch", "ship.heave", "sea.", "ship.rao", "ship.spot"),
    "ship RAOs": ("ship.rao", "ship.particulars"),
    "wind": ("wind.speed", "wind.direction", "wind.law"),
    "ship speed": ("ship.speed",),
    "traction speed": (".control.speed", ".control.tension", ".drive.speed"),
    "timing": ("duration", "time_step", "traction_start"),
    "deck surfaces": ("deck_surfaces",),
    "limits": ("limits.",),
}


def _sources(sc, item: str) -> str:
    keys = ROW_NOTES.get(item, ())
    found = [
        (k, v) for k, v in sc.notes.items() if any(k.startswith(p) or (p.startswith(".") and p in k) for p in keys)
    ]
    return "<br>".join(f"<b>{esc(k)}</b>: {esc(v)}" for k, v in found)


def _limits_text(sc) -> str:
    """The run's limits, each in its key's display unit (a rated limit: its value per element)."""
    from ..analysis.criteria import limits_from_scenario
    from ..scenario.messages import format_bound, unit_at
    from ..scenario.schema import Limits

    lim = limits_from_scenario(sc)
    parts = []
    for k, v in lim.items():
        if k in ("source", "aircraft") or v is None:
            continue
        unit = unit_at(Limits, (k,))
        if isinstance(v, bool):
            parts.append(f"{k} {str(v).lower()}")
        elif isinstance(v, dict):  # each element's own rating, unless [limits] sets one for all
            values = sorted(set(v.values()))
            shown = " / ".join(format_bound(x, unit) for x in values)
            parts.append(f"{k} {shown} ({lim['source'].get(k, '')})" if values else f"{k} (no element)")
        elif isinstance(v, int | float):
            parts.append(f"{k} {format_bound(v, unit)}")
    return ", ".join(parts) or "none: nothing is checked but the run's completion"


def scenario_section(ds: xr.Dataset, sc, summary: dict) -> Section:
    """System, sea, wind, speeds, timing, limits, each with where its values came from (the notes)."""
    if sc is None:
        body = "<p>No scenario.toml beside the results: the scenario is not shown.</p>" + table_html(
            ["item", "value"], _sea_rows(ds, None)
        )
        return Section("scenario", "Scenario in brief", body)
    ac = sc.aircraft
    rows = [
        ["name", sc.name],
        ["description", sc.description or ""],
        ["system", _system(sc)],
        ["aircraft", f"{ac.mass / 1e3:g} t on {len(ac.gears)} gears, CG {ac.cg_height:g} m up"],
        *_sea_rows(ds, sc),
        ["wind", f"{sc.wind.speed:g} m/s toward {_deg(sc.wind.direction)} ({sc.wind.law} law)"],
        ["ship speed", f"{sc.ship.speed:g} m/s"],
        ["traction speed", _speeds(sc)],
        *_surface_rows(sc),
        [
            "timing",
            f"{sc.duration:g} s, RK4 step {sc.time_step * 1e3:g} ms, output every {sc.output_step * 1e3:g} ms, "
            f"traction from {sc.traction_start:g} s",
        ],
        ["limits", _limits_text(sc)],
    ]
    table = [[esc(item), esc(value), _sources(sc, item)] for item, value in rows]
    body = table_html(["item", "value", "where it comes from (the scenario's notes)"], table, raw=True)
    if sc.notes:
        body += (
            f"<details><summary>All {len(sc.notes)} notes of the scenario</summary>"
            + table_html(["key", "source"], [[k, v] for k, v in sc.notes.items()])
            + "</details>"
        )
    return Section("scenario", "Scenario in brief", body)


def summary_section(summary: dict) -> Section:
    """The summary table of ``decktow run`` (the same rows), as HTML."""
    from rich.text import Text

    from ..tables import _summary_table

    table = _summary_table(summary)
    cols = table.columns
    n = max((len(c._cells) for c in cols), default=0)
    rows = [[Text.from_markup(str(c._cells[i])).plain if i < len(c._cells) else "" for c in cols] for i in range(n)]
    return Section("summary", "Summary", table_html([c.header for c in cols], rows, {2}))


ANIMATION_HTML = """
<div class="anim">
  <div>
    <canvas id="deck" width="640" height="560" aria-label="top view of the deck"></canvas>
    <div class="controls">
      <button id="play" type="button">play</button>
      <input id="slider" type="range" min="0" max="0" value="0" step="1" aria-label="time">
      <span id="clock">t = 0.00 s</span>
      <label>speed <select id="speed"><option value="1">1x</option><option value="2" selected>2x</option>
      <option value="5">5x</option><option value="10">10x</option></select></label>
      <label><input id="zoom" type="checkbox"> follow the aircraft (30 m)</label>
    </div>
    <div class="legend">
      <span><i class="swatch" style="background:#212529"></i>tire rolling</span>
      <span><i class="swatch" style="background:#e03131"></i>tire sliding sideways</span>
      <span><i class="swatch" style="border:2px solid #f08c00"></i>tire off the deck</span>
      <span>&#9632; winch / deck fitting</span><span>- - path</span>{outline}
    </div>
    <canvas id="elev" width="640" height="190" aria-label="side elevation: roll and pitch of each body"></canvas>
  </div>
  <div id="plots">{plots}</div>
</div>
"""


def animation_section(ds: xr.Dataset, sc, summary: dict) -> Section:
    data = animation_data(ds, sc, summary)
    plots = "".join(
        f'<div><canvas class="ts" id="plot{i}" data-plot="{i}" width="470" height="140"></canvas>'
        f'<div class="readout" id="readout{i}"></div></div>'
        for i in range(len(data["plots"]))
    )
    outline = (
        '<span id="outline-legend"><i class="swatch" style="border:2px solid #1c3d5a;border-radius:0"></i>deck edge'
        "</span>"
        if data.get("deck_outline")
        else ""
    ) + (
        '<span id="areas-legend"><i class="swatch" style="background:rgba(51,154,240,0.22);border:1px dashed '
        '#1971c2;border-radius:0"></i>deck surface zone (its tire friction)</span>'
        if data.get("areas")
        else ""
    )
    note = (
        f'<p class="muted">Top view, deck x (forward) to the right, deck y (port) up the page; '
        f"{len(data['t'])} frames every {data['frame_step']:.2f} s (decimated from the {data['output_step']:.3g} s "
        "output; a tire is marked if it slid or lifted at any sample since the previous frame). Ropes, chains "
        "and the tow bar are coloured and widened by their force on the scale at the right (tow bar dashed in "
        "compression). "
        + (
            f"The thick dark line is the deck's edge ({esc(data.get('deck_outline_source', 'ship.deck_outline'))}, "
            "light inside); the grey area is where the "
            "bodies, fittings and deck edge are, plus 3 m (a path is drawn as far as it lies in it). "
            if data.get("deck_outline")
            else "The scenario gives no deck edges (ship.deck_outline would draw them): the grey area is where "
            "the bodies and fittings are, plus 3 m (a path is drawn as far as it lies in it). "
        )
        + (
            "Blue dashed areas: the deck surface zones, each with its tire friction (a tire in a zone uses it; "
            "results.nc's tire_surface and tire_friction say which and what). "
            if data.get("areas")
            else ""
        )
        + "Footprints: the hull of each body's wheels and hard points. Thin grey: the whole CG track; black: up "
        "to now. Below the top view, the side elevation: each body seen from aft (its roll) and from starboard (its "
        "pitch) relative to the deck, true to scale, its wheels' contact points and CG over the deck line; a "
        "body tipping over lifts its wheels on one side. The small plots: hover for the values at a time, click "
        "to move the animation there.</p>"
    )
    events = [e for e in data["events"] if e.get("kind") != "manoeuvre"]
    if events:
        note += (
            '<p class="muted">Events: '
            + "; ".join(esc(e["label"]) for e in events)
            + ". Each is a red dash-dotted line in the small plots and named above the top view from its time "
            "on; a rope or tow bar that parted is no longer drawn (a rope's deck fitting a red square, labelled "
            "parted), a tractor after its emergency stop is outlined red.</p>"
        )
    turns = [e for e in data["events"] if e.get("kind") == "manoeuvre"]
    if turns:
        note += (
            '<p class="muted">Ship manoeuvres: '
            + "; ".join(esc(e["label"]) for e in turns)
            + ". Each is a purple dotted line at its start in the small plots and named above the top view from "
            "then on (the top view is drawn in deck axes: the deck turns with the ship).</p>"
        )
    if not data["complete"]:
        note += (
            f'<p class="unsafe-cell">The run stopped at {stop_time(summary):.6g} s ({esc(data["status"])}): the '
            "animation ends there.</p>"
        )
    body = ANIMATION_HTML.replace("{plots}", plots).replace("{outline}", outline) + note
    return Section("animation", "Top view of the move", body, data=data)


def figures_section(ds: xr.Dataset, figures_dir: Path | None) -> Section:
    """The run's figures inlined (its figures/*.png, or drawn now when the folder has none)."""
    from ..plots.figures import _plan

    order = [name for name, available, _ in _plan(ds) if available]
    with tempfile.TemporaryDirectory() as tmp:
        folder = figures_dir
        if folder is None or not all((folder / n).is_file() for n in order):
            from ..plots import paper_figures
            from ..plots.names import figure_renderers

            folder = Path(tmp)
            paper_figures(ds, folder, workers=figure_renderers())
        parts = []
        for name in order:
            path = folder / name
            if path.is_file():
                caption = FIGURE_CAPTIONS.get(name, name[:-4].replace("_", " "))
                parts.append(figure_html(path, caption, alt=name))
    return Section("figures", "Figures", "".join(parts) or "<p>No figures.</p>")


def load_run(folder: Path):
    """(Dataset, summary, scenario or None) of a run's output folder."""
    from ..errors import ScenarioError
    from ..scenario.load import load_scenario
    from .files import load_dataset, read_json

    ds = load_dataset(folder / "results.nc")
    summary = read_json(folder / "summary.json")
    sc = None
    if (folder / "scenario.toml").is_file():
        try:
            sc = load_scenario(folder / "scenario.toml")
        except ScenarioError:
            sc = None
    return ds, summary, sc


def fatigue_section(summary: dict) -> Section | None:
    """The fatigue table of ``decktow run`` (summary.json ``fatigue``, docs/fatigue.md), as HTML; None
    for a run without fatigue entries."""
    from rich.text import Text

    from ..tables import fatigue_table

    table = fatigue_table(summary)
    if table is None:
        return None
    cols = table.columns
    n = max((len(c._cells) for c in cols), default=0)
    rows = [[Text.from_markup(str(c._cells[i])).plain if i < len(c._cells) else "" for c in cols] for i in range(n)]
    note = f"<p>{esc(table.caption)}</p>" if table.caption else ""
    return Section("fatigue", "Fatigue", table_html([c.header for c in cols], rows, {1, 2}) + note)


def run_sections(ds: xr.Dataset, summary: dict, scenario=None, figures_dir: Path | None = None) -> list[Section]:
    """The sections of a run's report, in order (the fatigue section only for a run with fatigue entries)."""
    sections = [
        verdict_section(summary, ds.attrs),
        scenario_section(ds, scenario, summary),
        animation_section(ds, scenario, summary),
        summary_section(summary),
        fatigue_section(summary),
        figures_section(ds, figures_dir),
    ]
    return [s for s in sections if s is not None]


def run_report_html(ds: xr.Dataset, summary: dict, scenario=None, figures_dir: Path | None = None) -> str:
    name = ds.attrs.get("scenario_name", "run")
    from .. import __version__

    subtitle = (
        f"decktow {__version__} report of a run of scenario {name}: results format "
        f"{ds.attrs.get('format_version', '?')}, {summary.get('final_time_s', 0):.2f} s simulated, status "
        f"{summary.get('status', 'complete')}."
    )
    return render_page(f"decktow run: {name}", run_sections(ds, summary, scenario, figures_dir), subtitle=subtitle)
