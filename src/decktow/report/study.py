"""A study's report: the cases with their verdicts, the comparison with the papers, the overlays, and
links to each case's own report (``reports/<case>.html``, for cases whose time series were kept)."""

from __future__ import annotations

from pathlib import Path

from ..io import atomic_write_text
from .files import load_dataset, read_csv, read_json, reading
from .page import Section, esc, figure_html, render_page, table_html

__all__ = ["study_sections", "study_report_html", "write_case_reports"]


def _manifest(folder: Path) -> dict:
    p = folder / "study.json"
    return read_json(p) if p.is_file() else {}


def _case_scenario(manifest: dict, case: str):
    """The case's scenario rebuilt from study.json (base + overrides); None when it cannot be."""
    from ..errors import ScenarioError
    from ..scenario.load import load_scenario

    overrides = manifest.get("cases", {}).get(case)
    base = manifest.get("base")
    if overrides is None or not base:
        return None
    try:
        sc = load_scenario(base, list(overrides))
    except (ScenarioError, OSError):
        return None
    return sc.model_copy(update={"name": case})


def write_case_reports(folder: Path, cases: list[str] | None = None) -> dict[str, Path]:
    """Write ``reports/<case>.html`` for every case with a results/<case>.nc; return {case: path}."""

    from .run import run_report_html

    folder = Path(folder)
    manifest = _manifest(folder)
    names = cases if cases is not None else list(manifest.get("cases", {}))
    written = {}
    for case in names:
        nc, js = folder / "results" / f"{case}.nc", folder / "results" / f"{case}.json"
        if not (nc.is_file() and js.is_file()):
            continue
        rec, ds = read_json(js), load_dataset(nc)
        with reading(js):
            html = run_report_html(ds, rec["summary"], _case_scenario(manifest, case), None)
        path = folder / "reports" / f"{case}.html"
        atomic_write_text(path, html)
        written[case] = path
    return written


def _happened(folder: Path) -> dict[str, str]:
    """Per case, what happened and when, from cases.csv's rows ``event_time``, ``manoeuvre_start`` and
    ``manoeuvre_steady`` (:func:`decktow.studies.store.timings`): ``"rope_parts at 12.00 s; front_rope_parts
    did not fire"``; an event without a time that the case's events log has with a note (logged, not applied:
    its element had broken, its tractor was stopping already) reads ``"r not applied (the element has
    broken)"``; {} for a study without events or manoeuvres (or a cases.csv without these rows)."""
    from ..studies.store import TIMING_METRICS

    path = folder / "cases.csv"
    if not path.is_file():
        return {}
    words = {
        "event_time": ("at", "did not fire"),
        "manoeuvre_start": ("from", "not reached"),
        "manoeuvre_steady": ("steady at", None),
    }
    cells: dict[str, list[str]] = {}
    notes: dict[str, dict[str, str]] = {}
    for r in read_csv(path):
        if r.get("metric") not in TIMING_METRICS:
            continue
        when, never = words[r["metric"]]
        if r.get("value"):
            cells.setdefault(r["case"], []).append(f"{r['element']} {when} {float(r['value']):.2f} s")
        elif r["metric"] == "event_time" and r["element"] in _notes(folder, r["case"], notes):
            reason = notes[r["case"]][r["element"]].removeprefix("not applied: ")
            cells.setdefault(r["case"], []).append(f"{r['element']} not applied ({reason})")
        elif never is not None:
            cells.setdefault(r["case"], []).append(f"{r['element']} {never}")
    return {case: "; ".join(texts) for case, texts in cells.items()}


def _notes(folder: Path, case: str, cache: dict[str, dict[str, str]]) -> dict[str, str]:
    """``{event name: its first note}`` of the events a case's log has with a note (logged, not applied),
    read once per case into ``cache``."""
    from ..studies.store import read_case

    if case in cache:
        return cache[case]
    cache[case] = {}
    try:
        events = ((read_case(folder, case) or {}).get("summary") or {}).get("events") or []
    except (OSError, ValueError):
        return {}
    for e in events:
        if isinstance(e, dict) and "note" in e:
            cache[case].setdefault(str(e.get("name")), str(e["note"]))
    return cache[case]


def _case_rows(folder: Path, names: list[str], links: dict[str, Path]) -> tuple[list[list[str]], dict[str, str]]:
    """The cases table's rows and each case's status (:func:`decktow.studies.store.case_status`); with a
    column of what happened and when (:func:`_happened`) before the link when a case has events or a
    ship manoeuvre."""
    from ..studies.store import case_status

    rows, status = [], {}
    manifest = _manifest(folder)
    happened = _happened(folder)
    for case in names:
        js, err = folder / "results" / f"{case}.json", folder / "results" / f"{case}.error.json"
        overrides = ", ".join(manifest.get("cases", {}).get(case, []))
        link = (
            f'<a href="{esc(links[case].relative_to(folder).as_posix())}">report</a>' if case in links else "none kept"
        )
        if js.is_file():
            rec = read_json(js)
            status[case] = case_status(rec)
            s = rec.get("summary", {})
            v = s.get("verdict", {})
            viol = v.get("violations", [])
            crit = ", ".join(sorted({x["criterion"] for x in viol}))
            verdict = (
                '<span class="safe-cell">SAFE</span>' if v.get("safe") else '<span class="unsafe-cell">NOT SAFE</span>'
            )
            rows.append([esc(case), esc(overrides), esc(status[case]), verdict, str(len(viol)), esc(crit), link])
        elif err.is_file():
            rec = read_json(err)
            status[case] = "error"
            msg = str(rec.get("error", "error")).splitlines()[0]
            failed = '<span class="unsafe-cell">failed</span>'
            rows.append([esc(case), esc(overrides), "error", failed, "", esc(msg), ""])
        else:
            rows.append([esc(case), esc(overrides), "not run", "", "", "", ""])
        if happened:
            rows[-1].insert(-1, esc(happened.get(case, "")))
    return rows, status


def _status_counts(status: dict[str, str]) -> str:
    """'1 stopped on a safety event (v1.5 overturned), 0 failed': the safety stops are results, apart
    from the cases that failed (diverged or raised)."""
    from ..result import SAFETY_STOPS
    from ..studies.store import FAILED

    stops = [f"{c} {s}" for c, s in status.items() if s in SAFETY_STOPS]
    failed = [f"{c} {s}" for c, s in status.items() if s in FAILED]
    text = f"{len(stops)} stopped on a safety event" + (f" ({', '.join(stops)})" if stops else "")
    return text + f", {len(failed)} failed" + (f" ({', '.join(failed)})" if failed else "")


def _provenance(folder: Path, names: list[str]) -> str:
    """Where the cases came from (their summaries' ``provenance``): the decktow versions, the command lines
    and the dates from the first case run to the last; nothing when no case records it."""
    got = []
    for case in names:
        js = folder / "results" / f"{case}.json"
        if js.is_file():
            prov = read_json(js).get("summary", {}).get("provenance")
            if prov:
                got.append(prov)
    if not got:
        return ""
    dates = sorted(p.get("date_created", "") for p in got)
    versions = ", ".join(sorted({str(p.get("decktow_version")) for p in got}))
    commands = sorted({str(p.get("command_line")) for p in got})
    rows = [
        ["cases run (UTC)", esc(dates[0] if dates[0] == dates[-1] else f"{dates[0]} to {dates[-1]}")],
        ["decktow version", esc(versions)],
        ["command line", "<br>".join(f"<code>{esc(c)}</code>" for c in commands)],
    ]
    body = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in rows)
    return f'<div class="tw"><table id="provenance"><tbody>{body}</tbody></table></div>'


def _comparison(folder: Path) -> str:
    p = folder / "paper_comparison.csv"
    if not p.is_file():
        return ""
    rows = read_csv(p)
    out = []
    for r in rows:
        if r["kind"] == "value":
            rel = r.get("relative_difference") or ""
            rel = f"{100 * float(rel):+.1f} %" if rel else "n/a"
            dv = r.get("decktow") or ""
            dv = f"{float(dv):.5g}" if dv else "n/a"
            out.append([r["quantity"], f"{float(r['paper']):.5g}", dv, rel, r.get("source", "")])
        else:
            out.append(
                [r["quantity"], r["paper"], r["decktow"], f"reproduced: {r.get('reproduced') or 'n/a'}", r["source"]]
            )
    return table_html(["quantity", "paper", "decktow", "difference", "source"], out, {1, 2, 3})


STUDY_CAPTION = (
    "One line per case (an overlay) or, in a sweep figure of loads against a grid key, per value of another key "
    "with the unsafe cases ringed red; legend at the right, outside the data."
)


def study_sections(folder: Path, case_reports: dict[str, Path] | None = None) -> list[Section]:
    """The sections of a study's report."""
    folder = Path(folder)
    manifest = _manifest(folder)
    names = list(manifest.get("cases", {}))
    if not names:  # no study.json: the cases whose results are there
        names = sorted(p.name[:-5] for p in (folder / "results").glob("*.json") if not p.name.endswith(".error.json"))
    links = case_reports or {}
    rows, status = _case_rows(folder, names, links)
    n_safe = sum(1 for r in rows if 'class="safe-cell"' in r[3])
    header = ["case", "overrides", "status", "verdict", "violations", "criteria broken", "case report"]
    if rows and len(rows[0]) > len(header):  # the column of what happened and when
        header.insert(-1, "events (when)")
    sections = [
        Section(
            "cases",
            "Cases and verdicts",
            f'<p id="verdict-text">{n_safe} of {len(rows)} cases SAFE; {esc(_status_counts(status))}; base '
            f"scenario {esc(manifest.get('base', '?'))}.</p>"
            + "<p>A case stopped on a safety event (status overturned or deck_penetration) is a result: its "
            "verdict and metrics hold up to the stop. A failed case is none: one that diverged (a numerical "
            "failure) needs a look, e.g. a smaller time_step; one with an error runs again with --resume.</p>"
            + table_html(
                header,
                rows,
                {4},
                raw=True,
            ),
        )
    ]
    origin = _provenance(folder, names)
    if origin:
        sections.append(Section("origin", "Where the cases came from", origin))
    comparison = _comparison(folder)
    if comparison:
        sections.append(Section("papers", "Against the papers", comparison))
    figs = sorted((folder / "figures").glob("*.png")) if (folder / "figures").is_dir() else []
    if figs:
        body = "".join(figure_html(p, f"{p.stem.replace('_', ' ')}: {STUDY_CAPTION}", alt=p.name) for p in figs)
        sections.append(Section("study-figures", "The study's figures", body))
    sections.append(Section("figures", "Overlays of the main metrics", _main_overlays(folder, names, figs)))
    return sections


def _main_overlays(folder: Path, names: list[str], have: list[Path]) -> str:
    """The main metrics (rope or tow-bar force, lateral tire force, strut force, CG velocity), one line
    per case, drawn from the cases' NetCDF files; not again when figures/ holds them already."""
    import tempfile
    from types import SimpleNamespace

    from ..studies.compare import study_figures

    kept = [n for n in names if (folder / "results" / f"{n}.nc").is_file()]
    if not kept:
        return "<p>No overlays: the cases' time series were not kept (--no-timeseries).</p>"
    have_names = {p.name for p in have}
    with tempfile.TemporaryDirectory() as tmp:
        study = SimpleNamespace(cases=[SimpleNamespace(name=n) for n in kept], figure=[])
        paths = study_figures(study, folder, specs="default", folder=Path(tmp))
        return (
            "".join(
                figure_html(p, f"{p.stem.replace('_', ' ')}: {STUDY_CAPTION}", alt=p.name)
                for p in paths
                if p.name not in have_names
            )
            or "<p>The overlays are the study's figures above.</p>"
        )


def study_report_html(folder: Path, case_reports: dict[str, Path] | None = None) -> str:
    folder = Path(folder)
    manifest = _manifest(folder)
    name = manifest.get("name", folder.name)
    return render_page(
        f"decktow study: {name}",
        study_sections(folder, case_reports),
        subtitle=f"{len(manifest.get('cases', {}))} cases in {folder.name}/",
    )
