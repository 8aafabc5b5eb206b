"""Regenerate the tire-model section of docs/paper-comparison.md: the papers' studies with every tire on
the paper model and on the brush model, trend by trend, and the two baselines on their deck and with a
wet and an icy patch on the path, under both models.

    python tools/tire_models_report.py [--out decktow-tire-models] [--doc docs/paper-comparison.md]
        [--studies NAME ...] [--baselines PRESET ...] [--duration "30 s"] [--workers N]

Every tire of every body gets ``tire.model = "brush"``: ``--set aircraft.gears.*.tire.model="brush"``,
and ``tractors.*.gears.*.tire.model="brush"`` when the study's base scenario has tractors. The runs are
``decktow study`` folders, resumable: ``OUT/paper/NAME`` and ``OUT/brush/NAME`` for the studies,
``OUT/<model>/baseline-PRESET`` for the baselines. The section goes between the
``<!-- tire-models:start -->`` and ``<!-- tire-models:end -->`` markers; the hand-written discussion
around them is kept.
"""

from __future__ import annotations

import argparse
import datetime
import os
import sys
import tempfile
from pathlib import Path

from decktow.errors import ScenarioError
from decktow.io import OutFolderError, atomic_write_text
from decktow.scenario.load import read_raw
from decktow.studies.run import StudyError, run_study
from decktow.studies.spec import load_study
from decktow.studies.store import read_case
from paper_studies_report import paper_studies

START, END = "<!-- tire-models:start -->", "<!-- tire-models:end -->"
MODELS = ("paper", "brush")
BASELINES = ("three-winch", "rod-traction")
#: the wet patch on each baseline's path: a rectangle in deck axes [m] the aircraft's tires cross
WET_PATCH = {
    "three-winch": ((10.0, -8.0), (30.0, 8.0)),  # the curve's S between its control points (20, 10) and (30, -10)
    "rod-traction": ((15.0, -8.0), (40.0, 8.0)),  # the straight path 15-40 m from the start
}
#: the decks of the baseline study: case -> (the zone's friction, the table's label)
DECKS = {
    "deck": ("", r"the preset's ($\mu$ 0.5)"),
    # 0.5 -> 0.3, the wet painted marking's value
    "wet_patch": ("friction_factor = 0.6", r"wet patch, $\mu \times 0.6$"),
    "icy_patch": ('surface = "icy"', r"icy patch, $\mu$ 0.1"),
}


def tire_overrides(raw: dict, model: str = "brush") -> list[str]:
    """The ``--set`` that put every tire of the scenario's bodies on ``model``: the aircraft's gears, and
    each tractor's when it has tractors (a ``*`` key stands for every item of a list)."""
    keys = ["aircraft.gears.*"] + (["tractors.*.gears.*"] if raw.get("tractors") else [])
    return [f'{k}.tire.model="{model}"' for k in keys]


def _run(source, out: Path, extra: list[str], workers: int | None) -> tuple:
    """(the study, its outcome): ``decktow study`` into ``out``, resumed; exit 2 on a case or a folder it
    refuses (nothing runs before every case is valid)."""
    try:
        study = load_study(source, extra)
        return study, run_study(study, out, workers=workers, resume=True)
    except (ScenarioError, StudyError, OutFolderError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None


def _base(source) -> dict:
    """The raw tables of a study's base scenario: a file next to the study file, else a preset."""
    base = load_study(source).base
    beside = Path(str(source)).parent / base
    return read_raw(beside if beside.is_file() else base)


def study_pair(source, out: Path, common: list[str], workers: int | None) -> tuple:
    """The study under both tire models: (study, paper-model rows, brush-model rows, statuses by model)."""
    brush = tire_overrides(_base(source))
    rows, status = {}, {}
    for model in MODELS:
        extra = common + (brush if model == "brush" else [])
        study, outcome = _run(source, out / model / Path(str(source)).stem, extra, workers)
        rows[model], status[model] = outcome["comparison"], outcome["status"]
    return study, rows["paper"], rows["brush"], status


def _cell(r: dict) -> str:
    if r["kind"] == "trend":
        return f"{r['decktow']} ({r.get('reproduced') or 'n/a'})"
    v = r["decktow"]
    rel = r["relative_difference"]
    shown = "n/a" if v is None else f"{v:.5g}"
    return shown if rel is None else f"{shown} ({100 * rel:+.1f} %)"


def pair_markdown(study, paper_rows: list[dict], brush_rows: list[dict], status: dict) -> str:
    """One study's rows side by side: the paper, decktow with the paper tire, decktow with the brush tire."""
    lines = [f"#### {study.name}", ""]
    stopped = [f"{m}: {c} {s}" for m in MODELS for c, s in status[m].items() if s != "complete"]
    if stopped:
        lines += ["Cases that stopped: " + "; ".join(stopped) + ".", ""]
    lines += [
        "| quantity | paper | decktow, paper tire | decktow, brush tire | changed |",
        "|---|---|---|---|---|",
    ]
    for p, b in zip(paper_rows, brush_rows, strict=True):
        q = str(p["quantity"]).replace("|", "\\|")
        if p["kind"] == "trend":
            changed = "yes" if p.get("reproduced") != b.get("reproduced") else "no"
            lines.append(f"| trend: {q} | {p['paper']} | {_cell(p)} | {_cell(b)} | {changed} |")
        else:
            same = p["decktow"] == b["decktow"]
            lines.append(f"| {q} | {p['paper']:.5g} | {_cell(p)} | {_cell(b)} | {'no' if same else 'yes'} |")
    return "\n".join(lines) + "\n"


def baseline_study(preset: str, duration: str | None) -> str:
    """The text of a study of ``preset``, one case per deck of :data:`DECKS`: the preset's own deck, a wet
    and an icy patch on the path."""
    (x0, y0), (x1, y1) = WET_PATCH[preset]
    corners = ", ".join(f'["{x:g} m", "{y:g} m"]' for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)))
    text = f'name = "baseline-{preset}"\ndescription = "{preset}: its deck, a wet and an icy patch on the path"\n'
    text += f'base = "{preset}"\n' + (f'set = {{ duration = "{duration}" }}\n' if duration else "")
    for case, (friction, _) in DECKS.items():
        text += f'\n[[cases]]\nname = "{case}"\n'
        if friction:
            text += f'set = {{ deck_surfaces = [{{ name = "{case}", polygon = [{corners}], {friction} }}] }}\n'
    return text


def baseline_rows(preset: str, out: Path, duration: str | None, workers: int | None) -> list[dict]:
    """Each (tire model, deck) of ``preset``: the aircraft tires' peak lateral force and its tire, their
    sideslip and sliding times summed, the tractors' tires' sliding time, the aircraft's smallest stability
    margin, its CG's travel and the case's status."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / f"baseline-{preset}.toml"
        spec.write_text(baseline_study(preset, duration), encoding="utf-8")
        for model in MODELS:
            extra = tire_overrides(read_raw(preset)) if model == "brush" else []
            folder = out / model / f"baseline-{preset}"
            _, outcome = _run(spec, folder, extra, workers)
            for case in DECKS:
                rows.append(_baseline_row(folder, case, preset, model, outcome["status"][case]))
    return rows


def _baseline_row(folder: Path, case: str, preset: str, model: str, status: str) -> dict:
    """One case's row: the aircraft's tires apart from the tractors' (results.nc's ``tire_body``)."""
    import xarray as xr

    s = read_case(folder, case)["summary"]
    with xr.open_dataset(folder / "results" / f"{case}.nc") as ds:
        body = dict(zip(ds.tire.values.tolist(), ds.tire_body.values.tolist(), strict=True))
    aircraft = [t for t, b in body.items() if b == "aircraft"]
    others = [t for t, b in body.items() if b != "aircraft"]
    peak = max(((t, s["max_abs_lateral_tire_force_N"][t]) for t in aircraft), key=lambda kv: kv[1])
    return {
        "baseline": preset,
        "deck": case,
        "model": model,
        "peak_N": peak[1],
        "peak_tire": peak[0],
        "sideslip_s": sum(s["sideslip_time_s"][t] for t in aircraft),
        "sliding_s": sum(s["sliding_time_s"][t] for t in aircraft),
        "tractor_sliding_s": sum(s["sliding_time_s"][t] for t in others) if others else None,
        "margin": s["min_stability_margin"]["aircraft"],
        "travel_m": s["cg_displacement_m"][0],
        "status": status,
    }


def baseline_markdown(rows: list[dict]) -> str:
    lines = [
        "| baseline | deck | tire model | peak lateral force, aircraft tires [kN] (tire) | sideslip time, aircraft "
        "tires [s] | sliding time, aircraft tires [s] | sliding time, tractor tires [s] | min stability margin "
        "[N m] | CG travel in x [m] | status |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        tractor = "-" if r["tractor_sliding_s"] is None else f"{r['tractor_sliding_s']:.2f}"
        lines.append(
            f"| `{r['baseline']}` | {DECKS[r['deck']][1]} | {r['model']} | {r['peak_N'] / 1e3:.2f} ({r['peak_tire']}) "
            f"| {r['sideslip_s']:.2f} | {r['sliding_s']:.2f} | {tractor} | {r['margin']:,.0f} | {r['travel_m']:.1f} "
            f"| {r['status']} |"
        )
    return "\n".join(lines) + "\n"


def machine() -> str:
    """The CPU model and core count, as the section's header reports them."""
    name = ""
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                name = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.cpu_count()} cores{', ' + name if name else ''}"


def splice(doc: Path, block: str) -> None:
    """Write ``block`` between the document's markers (both exactly once), the rest of it kept."""
    text = doc.read_text(encoding="utf-8")
    if text.count(START) != 1 or text.count(END) != 1 or text.index(START) > text.index(END):
        raise SystemExit(f"error: {doc}: no {START} ... {END} block (each marker once, in that order)")
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    atomic_write_text(doc, head + START + "\n\n" + block + "\n" + END + tail)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="decktow-tire-models")
    ap.add_argument("--doc", default="docs/paper-comparison.md")
    ap.add_argument("--studies", nargs="*", default=None, help="built-in names or study files (default: all)")
    ap.add_argument("--baselines", nargs="*", default=list(BASELINES), choices=BASELINES)
    ap.add_argument("--duration", default=None, help='every run cut to this duration, e.g. "30 s"')
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    out = Path(args.out)
    common = [f'duration="{args.duration}"'] if args.duration else []
    studies = paper_studies() if args.studies is None else args.studies
    parts = [_header(args, studies)]
    for source in studies:
        study, paper_rows, brush_rows, status = study_pair(source, out, common, args.workers)
        parts.append(pair_markdown(study, paper_rows, brush_rows, status))
        print(f"{study.name}: {len(paper_rows)} rows per model")
    rows = [r for preset in args.baselines for r in baseline_rows(preset, out, args.duration, args.workers)]
    if rows:
        parts.append("#### the baselines with a wet and an icy patch on the path\n\n" + baseline_markdown(rows))
    splice(Path(args.doc), "\n".join(parts))


def _header(args, studies: list) -> str:
    names = " ".join(Path(str(s)).stem for s in studies)
    length = f"every run cut to {args.duration}" if args.duration else "full length"
    return (
        f"Generated by `python tools/tire_models_report.py` on {datetime.date.today().isoformat()} "
        f"({machine()}): studies {names or 'none'}, {length}; every tire of every body on the model named. "
        "`changed`: with the brush tire a trend's verdict differs, or a number does.\n"
    )


if __name__ == "__main__":
    main()
