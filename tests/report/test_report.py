"""The HTML report without a browser: one self-contained file, what it holds, the CLI commands."""

from __future__ import annotations

import json
import re
import tempfile
from pathlib import Path

import pytest

from cli_helpers import flat, invoke
from decktow.report import Section, register_report, render_page, report_kind, write_report
from decktow.report.animation import _flags, _frames, _hull

EXTERNAL = re.compile(r"""(?:src|href|action|poster|data)\s*=\s*["']?\s*(?:https?:|//|ftp:)""", re.I)


def assert_self_contained(html: str) -> None:
    """No attribute that would load something from outside: every src is a data: URI, no <link>,
    no script or style from a URL, no CSS url() or @import."""
    assert not EXTERNAL.search(html)
    assert "<link" not in html.lower()
    assert not re.search(r"<script[^>]*\bsrc=", html, re.I)
    assert not re.search(r"url\(\s*['\"]?(?!data:)", html, re.I)
    assert "@import" not in html
    for src in re.findall(r"""\bsrc="([^"]*)\"""", html):
        assert src.startswith("data:image/png;base64,"), src[:40]


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """A 14 s winch run (4 s of traction), with its report from --report."""
    root = tmp_path_factory.mktemp("short")
    mp = pytest.MonkeyPatch()
    try:
        res = invoke(["run", "--out", "out", "--set", 'duration="14 s"', "--report"], root, mp)
    finally:
        mp.undo()
    assert res.exit_code == 0, res.output
    return root / "out", res


def test_run_report_flag_writes_one_file(short_run):
    out, res = short_run
    path = out / "report.html"
    assert path.is_file()
    assert "report.html" in flat(res.output)
    html = path.read_text(encoding="utf-8")
    assert_self_contained(html)
    assert html.count("<img ") == len(list((out / "figures").glob("*.png")))  # every figure, inlined


def test_run_report_content(short_run):
    out, _ = short_run
    html = (out / "report.html").read_text(encoding="utf-8")
    summary = json.loads((out / "summary.json").read_text())
    # the verdict comes first, before the scenario and the figures
    assert html.index('id="verdict"') < html.index('id="scenario"') < html.index('id="figures"')
    expected = "SAFE" if summary["verdict"]["safe"] else "NOT SAFE"
    assert f'id="verdict-text">{expected}' in html
    for v in summary["verdict"]["violations"]:
        assert v["criterion"] in html
    assert "where it comes from" in html and "winch paper section 3" in html  # provenance
    assert "fig12_front_rope_force.png" in html and "Rope tension of each winch" in html  # caption
    data = json.loads(re.search(r'<script id="anim-data" type="application/json">(.*?)</script>', html, re.S)[1])
    assert data["t"][-1] == pytest.approx(summary["final_time_s"])
    assert [w["name"] for w in data["links"] if w["group"] == "winches"] == ["front", "rear_1", "rear_2"]
    assert {w["kind"] for w in data["links"]} == {"deck"} and len(data["points"]) == 3
    assert len(data["t"]) <= 600 and all(len(p["lines"][0]["y"]) == len(data["t"]) for p in data["plots"])


def test_report_command_rewrites_and_refuses(short_run, tmp_path, monkeypatch):
    out, _ = short_run
    res = invoke(["report", str(out)], tmp_path, monkeypatch)
    assert res.exit_code == 0, res.output
    res = invoke(["report", str(tmp_path)], tmp_path, monkeypatch)
    assert res.exit_code == 2
    assert "neither a run's output" in flat(res.output)
    res = invoke(["report", str(tmp_path / "missing")], tmp_path, monkeypatch)
    assert res.exit_code == 2


@pytest.mark.slow  # renders the eleven figures
def test_report_without_scenario_or_figures(short_run, tmp_path):
    """A folder with only results.nc and summary.json: the report draws the figures itself and
    says the scenario is not there."""
    out, _ = short_run
    for name in ("results.nc", "summary.json"):
        (tmp_path / name).write_bytes((out / name).read_bytes())
    html = write_report(tmp_path).read_text(encoding="utf-8")
    assert "No scenario.toml beside the results" in html
    assert html.count("<img ") >= 10
    assert_self_contained(html)


def test_extension_point_new_kind(tmp_path):
    """Another kind (the operability study's) registers a detector and a builder; render_page draws it."""
    (tmp_path / "operability.json").write_text("{}")

    def build(folder):
        return "decktow operability: t", "sub", [Section("envelope", "Envelopes", "<p>polar</p>")]

    register_report("test-kind", lambda f: (f / "operability.json").is_file(), build)
    try:
        assert report_kind(tmp_path) == "test-kind"
        html = write_report(tmp_path).read_text()
        assert '<section id="envelope"><h2>Envelopes</h2><p>polar</p></section>' in html
        assert "<script" not in html  # no animation: no script
    finally:
        from decktow import report

        report._KINDS[:] = [k for k in report._KINDS if k[0] != "test-kind"]


def test_render_page_escapes_and_keeps_scripts_closed():
    html = render_page("a <b>", [Section("x", "<i>", "<p>ok</p>", data={"s": "</script><script>alert(1)"})])
    assert "<title>a &lt;b&gt;</title>" in html and "<h2>&lt;i&gt;</h2>" in html
    assert "</script><script>alert" not in html


def test_frames_keep_the_last_sample():
    idx = _frames(2251, 600)
    assert idx[0] == 0 and idx[-1] == 2250 and len(idx) <= 601
    assert list(_frames(5, 600)) == [0, 1, 2, 3, 4]


def test_flags_not_lost_between_frames():
    import numpy as np

    v = np.zeros(10)
    v[3] = 1  # between frames 0 and 4
    assert _flags(v, np.array([0, 4, 8, 9])) == "0100"


def test_hull_of_a_square_with_inner_point():
    assert sorted(_hull([(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)])) == [(0, 0), (0, 1), (1, 0), (1, 1)]


def test_plot_decimation_keeps_the_peaks():
    import numpy as np

    from decktow.report.animation import _peaks

    assert list(_peaks([0, 5, -7, 1, 2, 3], np.array([0, 3, 5]))) == [0, -7, 3]


def test_irregular_sea_from_the_results_attributes():
    """An irregular sea is described from results.nc's sea_* attributes (and the ship's RAOs)."""
    import xarray as xr

    from decktow.report.run import _sea_rows

    ds = xr.Dataset(
        attrs={
            "sea_kind": "irregular",
            "sea_spectrum": "jonswap",
            "sea_hs_m": 3.25,
            "sea_tp_s": 9.7,
            "sea_heading_deg": 150.0,
            "sea_seed": 1,
            "ship_rao": "supply",
        }
    )
    rows = dict((a, b) for a, b in _sea_rows(ds, None))
    assert rows["sea"] == "irregular: jonswap spectrum, Hs 3.25 m, Tp 9.7 s, heading 150 deg, seed 1"
    assert rows["ship RAOs"] == "supply"


def test_study_report_lists_cases_with_verdicts(short_run, tmp_path):
    """A study folder (study.json, results/<case>.json and .nc, figures/): the cases table with each
    verdict, the overlays inlined; without case reports the link column says none was kept."""
    out, _ = short_run
    summary = json.loads((out / "summary.json").read_text())
    (tmp_path / "results").mkdir()
    (tmp_path / "figures").mkdir()
    manifest = {"name": "mini", "base": "three-winch", "cases": {"a": ['duration="14 s"'], "b": ["x=1"]}}
    (tmp_path / "study.json").write_text(json.dumps(manifest))
    (tmp_path / "cases.csv").write_text("case,metric,element,value,unit\n")
    (tmp_path / "results" / "a.json").write_text(json.dumps({"case": "a", "summary": summary}))
    (tmp_path / "results" / "b.error.json").write_text(json.dumps({"case": "b", "error": "ValueError: boom"}))
    (tmp_path / "figures" / "rope_tension.png").write_bytes(
        (out / "figures" / "fig12_front_rope_force.png").read_bytes()
    )
    assert report_kind(tmp_path) == "study"
    html = write_report(tmp_path, case_reports=False).read_text()
    assert_self_contained(html)
    safe = "SAFE" if summary["verdict"]["safe"] else "NOT SAFE"
    assert f'id="verdict-text">{int(summary["verdict"]["safe"])} of 2 cases SAFE' in html
    assert f">{safe}</span>" in html and "ValueError: boom" in html and "none kept" in html
    assert html.count("<img ") == 1
    assert "events (when)" not in html


def test_study_report_says_when_each_case_s_events_fired(short_run, tmp_path):
    """With a study's event and manoeuvre rows in cases.csv, the cases table has a column of what happened
    and when, an event that did not fire named so; without them (the test above) there is no such column."""
    out, _ = short_run
    summary = json.loads((out / "summary.json").read_text())
    (tmp_path / "results").mkdir()
    manifest = {"name": "mini", "base": "three-winch", "cases": {"a": ['duration="14 s"'], "b": ['duration="15 s"']}}
    (tmp_path / "study.json").write_text(json.dumps(manifest))
    (tmp_path / "cases.csv").write_text(
        "case,metric,element,value,unit,status\n"
        "a,event_time,rope_parts,12.0,s,complete\n"
        "a,manoeuvre_start,steady turn,1.5,s,complete\n"
        "a,manoeuvre_steady,steady turn,,s,complete\n"
        "b,event_time,rope_parts,,s,complete\n"
    )
    for case in ("a", "b"):
        (tmp_path / "results" / f"{case}.json").write_text(json.dumps({"case": case, "summary": summary}))
    html = write_report(tmp_path, case_reports=False).read_text()
    assert "<th>events (when)</th>" in html
    assert "<td>rope_parts at 12.00 s; steady turn from 1.50 s</td>" in html
    assert "<td>rope_parts did not fire</td>" in html


def test_study_report_tells_an_event_not_applied_from_one_that_did_not_fire(short_run, tmp_path):
    """An event without a time in cases.csv is "not applied (<why>)" in a case whose events log has it with a
    note (its element had broken before), "did not fire" in a case whose log lacks it."""
    out, _ = short_run
    summary = json.loads((out / "summary.json").read_text())
    (tmp_path / "results").mkdir()
    manifest = {"name": "mini", "base": "three-winch", "cases": {"a": ['duration="14 s"'], "b": ['duration="15 s"']}}
    (tmp_path / "study.json").write_text(json.dumps(manifest))
    (tmp_path / "cases.csv").write_text(
        "case,metric,element,value,unit,status\n"
        "a,event_time,p,2.0,s,complete\n"
        "a,event_time,r,,s,complete\n"
        "b,event_time,r,,s,complete\n"
    )
    parted = {"name": "p", "element": "winches.front", "action": "break", "trigger": "at 2 s", "time_s": 2.0}
    again = parted | {"name": "r", "trigger": "at 3 s", "time_s": 3.0, "note": "not applied: the element has broken"}
    for case, events in (("a", [parted, again]), ("b", [])):
        record = {"case": case, "summary": summary | {"events": events}}
        (tmp_path / "results" / f"{case}.json").write_text(json.dumps(record))
    html = write_report(tmp_path, case_reports=False).read_text()
    assert "<td>p at 2.00 s; r not applied (the element has broken)</td>" in html
    assert "<td>r did not fire</td>" in html


def _anim_data(html: str) -> dict:
    return json.loads(re.search(r'<script id="anim-data" type="application/json">(.*?)</script>', html, re.S)[1])


def test_deck_outline_in_the_animation(short_run):
    """ship.deck_outline goes into the page's animation data, the view holds it, the legend and the
    note name it; without it the page says the scenario gives no deck edges."""
    from decktow.report.run import animation_section, load_run

    out, _ = short_run
    html = (out / "report.html").read_text(encoding="utf-8")
    assert _anim_data(html)["deck_outline"] is None and "gives no deck edges" in html
    assert 'id="outline-legend"' not in html
    ds, summary, sc = load_run(out)
    outline = [[-30.0, -20.0], [100.0, -20.0], [100.0, 20.0], [-30.0, 20.0]]
    sc = sc.model_copy(update={"ship": sc.ship.model_copy(update={"deck_outline": outline})})
    section = animation_section(ds, sc, summary)
    assert section.data["deck_outline"] == outline
    deck = section.data["deck"]
    assert deck["xmin"] <= -30 and deck["xmax"] >= 100 and deck["ymin"] <= -20 and deck["ymax"] >= 20
    assert 'id="outline-legend"' in section.body and "ship.deck_outline" in section.body
    page = render_page("t", [section])
    assert _anim_data(page)["deck_outline"] == outline
    assert "D.deck_outline" in page  # the script draws it


def test_deck_surface_zones_in_the_animation(short_run):
    """A scenario's deck surface zones go into the page's animation data with their friction in words, the
    view holds them, the legend and the note name them and the script draws them; without zones none. The
    scenario in brief lists them."""
    from decktow.report.run import animation_section, load_run, scenario_section

    out, _ = short_run
    ds, summary, sc = load_run(out)
    assert _anim_data((out / "report.html").read_text(encoding="utf-8"))["areas"] == []
    zones = [
        {"name": "wet", "polygon": [[5.0, -40.0], [9.0, -40.0], [9.0, 2.0]], "surface": "wet-nonskid"},
        {"name": "half", "polygon": [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]], "friction_factor": 0.5},
    ]
    sc = type(sc).model_validate({**sc.model_dump(), "deck_surfaces": zones})
    section = animation_section(ds, sc, summary)
    areas = section.data["areas"]
    assert [a["name"] for a in areas] == ["wet", "half"]
    assert areas[0]["polygon"] == zones[0]["polygon"] and areas[0]["label"] == "wet-nonskid, mu 0.6 / 0.6"
    assert areas[1]["label"] == "x 0.5 of each tire's friction"
    assert section.data["deck"]["ymin"] <= -40  # the view holds the zones
    assert 'id="areas-legend"' in section.body and "deck surface zones" in section.body
    page = render_page("t", [section])
    assert _anim_data(page)["areas"] == areas
    assert "D.areas" in page  # the script draws them
    brief = scenario_section(ds, sc, summary).body
    assert "wet (wet-nonskid, mu 0.6 / 0.6); half (x 0.5 of each tire&#x27;s friction)" in brief


def test_the_animation_draws_what_the_blocks_declare(short_run, monkeypatch):
    """Points take their flags from the outputs the block declares (a tire off the deck: "lifted"),
    links their force; a block's new primitive is drawn with no code in animation_data."""
    from decktow.elements import Draw
    from decktow.elements import winch as winch_block
    from decktow.report.animation import animation_data
    from decktow.report.run import load_run

    out, _ = short_run
    ds, summary, sc = load_run(out)
    lifted = ds["off_ground"].copy()
    lifted.loc[{"tire": "tire_2"}] = 1
    data = animation_data(ds.assign(off_ground=lifted), sc, summary)
    flags = {p["name"]: p["flags"] for p in data["points"]}
    assert set(flags["tire_2"]["lifted"]) == {"1"} and set(flags["tire_1"]["lifted"]) == {"0"}
    assert all(set(f["warn"]) <= {"0", "1"} for f in flags.values())
    front = next(link for link in data["links"] if link["name"] == "front")
    assert max(front["f"]) == pytest.approx(ds["rope_tension"].sel(winch="front").max(), abs=0.5)
    assert data["force_max"] == pytest.approx(float(ds["rope_tension"].max()))
    new = Draw(
        "path",
        "rope_lines",
        lambda scenario: [{"body": w.body, "points": [w.deck_point[:2], [0.0, 0.0]]} for w in scenario.winches],
    )
    monkeypatch.setattr(winch_block, "DRAW", winch_block.DRAW + (new,), raising=True)
    assert len(animation_data(ds, sc, summary)["paths"]) == len(data["paths"]) + 3


def test_operability_report_from_files_alone(tmp_path):
    """An operability folder without figures or kept runs (fast, no simulation): the decisions, the
    table and the binding criteria come from conditions.csv; a condition whose realisations all
    diverged shows n/a and its diverged count."""
    (tmp_path / "operability.json").write_text(json.dumps({"name": "files", "identity": {"base": "x", "seed": 3}}))
    head = "condition,sea_hs,criterion,violations,realisations,diverged,probability,ci_low,ci_high,decision\n"
    rows = [
        "a,2.0,rope_safe_working_load,0,40,0,0.0,0.0,0.0876,undecided",
        "a,2.0,any,0,40,0,0.0,0.0,0.0876,undecided",
        "b,4.0,rope_safe_working_load,9,10,0,0.9,0.596,0.982,no-go",
        "b,4.0,tire_load,2,10,0,0.2,0.057,0.51,no-go",
        "b,4.0,any,9,10,0,0.9,0.596,0.982,no-go",
        "c,6.0,rope_safe_working_load,0,0,5,,,,undecided",
        "c,6.0,any,0,0,5,,,,undecided",
    ]
    (tmp_path / "conditions.csv").write_text(head + "\n".join(rows) + "\n")
    assert report_kind(tmp_path) == "operability"
    html = write_report(tmp_path).read_text(encoding="utf-8")
    assert_self_contained(html)
    assert 'id="verdict-text">3 conditions: 0 go, 2 undecided, 1 no-go</p>' in html
    assert "55 realisations, 5 diverged" in html  # 40 + 10 judged, 5 diverged
    body = re.search(r'<section id="conditions">.*?<tbody>(.*?)</tbody>', html, re.S)[1]
    cells = [re.findall(r"<td[^>]*>(.*?)</td>", r) for r in re.findall(r"<tr>(.*?)</tr>", body)]
    # no key in the manifest: each condition by conditions.csv's key columns, its name on hover
    assert [re.sub(r"<[^>]+>", "", c[0]) for c in cells] == ["sea_hs 2 m", "sea_hs 4 m", "sea_hs 6 m"]
    assert re.findall(r'data-condition="([^"]+)"', body) == ["a", "b", "c"]
    # condition, decision, P [CI], binding criterion, judged, diverged, kept realisations
    no_go = ['<span class="unsafe-cell">no-go</span>', "90.0 % [59.6, 98.2]", "rope_safe_working_load", "10", "0"]
    assert cells[1][1:6] == no_go
    assert cells[0][3] == "none yet"  # 0/40: undecided for want of realisations, not of a criterion
    assert cells[2][2:6] == ["n/a", "nothing judged", "0", "5"]
    assert "no violation (too few realisations to decide) in 1" in html
    assert "nothing judged (every realisation diverged) in 1" in html
    assert "judged realisations at acceptance" not in html  # no envelope.nc here: the acceptance is unknown
    assert "no envelope figure" in html.lower() and "none kept" in html
    assert "<b>9/10<br>(90.0 %)</b>" in html and "2/10<br>(20.0 %)" in html


def test_operability_key_columns_in_display_units():
    """conditions.csv names each key column with its unit, angles in degrees (a folder written before: SI
    values, the unit from the key); the report shows headings in degrees and names the unit."""
    import math

    from decktow.report.operability import _key_display

    assert _key_display("sea_heading_deg", 90.0) == ("sea_heading [deg]", "90")
    assert _key_display("sea_hs_m", "3.0") == ("sea_hs [m]", "3")
    assert _key_display("sea_tp_s", 9.7) == ("sea_tp [s]", "9.7")
    assert _key_display("wind_speed_m_s", 12.5) == ("wind_speed [m/s]", "12.5")
    assert _key_display("sea_heading", math.pi / 2) == ("sea_heading [deg]", "90")
    assert _key_display("wind_direction", str(math.pi)) == ("wind_direction [deg]", "180")
    assert _key_display("sea_hs", "3.0") == ("sea_hs [m]", "3")
    assert _key_display("sea_tp", 9.7) == ("sea_tp [s]", "9.7")
    assert _key_display("wind_speed", 12.5) == ("wind_speed [m/s]", "12.5")
    assert _key_display("limits_rope_safe_working_load", 30000.0) == ("limits_rope_safe_working_load", "30000")
    assert _key_display("sea_hs", "n/a") == ("sea_hs", "n/a")


def test_operability_report_says_how_many_realisations_decide_go(tmp_path):
    """With the acceptance known (envelope.nc's attributes), a condition without a violation that is not
    go is said to need realisations, and how many decide it."""
    import xarray as xr

    (tmp_path / "operability.json").write_text(json.dumps({"name": "n", "identity": {"base": "x", "seed": 1}}))
    head = "condition,sea_hs,criterion,violations,realisations,diverged,probability,ci_low,ci_high,decision\n"
    rows = ["a,2.0,rope_safe_working_load,0,6,0,0.0,0.0,0.39,undecided", "a,2.0,any,0,6,0,0.0,0.0,0.39,undecided"]
    (tmp_path / "conditions.csv").write_text(head + "\n".join(rows) + "\n")
    xr.Dataset(attrs={"acceptance": 0.01, "exposure_s": 30.0}).to_netcdf(tmp_path / "envelope.nc", engine="h5netcdf")
    html = write_report(tmp_path).read_text(encoding="utf-8")
    assert "no violation (too few realisations to decide) in 1" in html
    assert "go after 381 judged realisations at acceptance 0.01" in html


def test_run_report_shows_points_off_the_deck():
    from decktow.report.run import verdict_section

    body = verdict_section({"verdict": {"safe": True, "violations": []}, "warnings": ["winches.a <off> the ship"]}).body
    assert 'id="domain-warnings"' in body and "<li>winches.a &lt;off&gt; the ship</li>" in body
    assert "domain-warnings" not in verdict_section({"verdict": {"safe": True, "violations": []}}).body


def _copy_run(out: Path, to: Path) -> Path:
    to.mkdir()
    for name in ("results.nc", "summary.json", "scenario.toml", ".decktow-manifest.json"):
        (to / name).write_bytes((out / name).read_bytes())
    return to


@pytest.mark.parametrize(
    "name, damage, reason",
    [
        ("summary.json", b'{"status": "complete", "verd', "Unterminated string"),
        ("summary.json", "état".encode("latin-1"), "can't decode byte 0xe9"),
        ("summary.json", b"[1, 2]", "a JSON list, not an object"),
        ("results.nc", b"CDF\x01 truncated", "file signature not found"),
    ],
)
def test_report_of_a_damaged_run_folder_exits_2_naming_the_file(short_run, tmp_path, monkeypatch, name, damage, reason):
    folder = _copy_run(short_run[0], tmp_path / "run")
    (folder / name).write_bytes(damage)
    res = invoke(["report", str(folder)], tmp_path, monkeypatch)  # an exception would propagate: no traceback
    assert res.exit_code == 2, res.output
    text = flat(res.output)
    assert f"{folder / name}: cannot be read (" in text and reason in text, text
    assert not (folder / "report.html").exists()


def test_report_of_a_damaged_study_or_operability_folder_names_the_file(short_run, tmp_path, monkeypatch):
    study = tmp_path / "study"
    (study / "results").mkdir(parents=True)
    (study / "study.json").write_text(json.dumps({"name": "mini", "base": "three-winch", "cases": {"a": []}}))
    (study / "results" / "a.json").write_text('{"case": "a", "summ')
    res = invoke(["report", str(study), "--no-cases"], tmp_path, monkeypatch)
    assert res.exit_code == 2 and f"{study / 'results' / 'a.json'}: cannot be read" in flat(res.output), res.output
    oper = tmp_path / "oper"
    oper.mkdir()
    (oper / "operability.json").write_text(json.dumps({"name": "files", "identity": {"base": "x", "seed": 3}}))
    head = "condition,sea_hs,criterion,violations,realisations,diverged,probability,ci_low,ci_high,decision\n"
    (oper / "conditions.csv").write_text(head + "a,2.0,any,0,forty,0,0.0,0.0,0.0876,undecided\n")
    res = invoke(["report", str(oper)], tmp_path, monkeypatch)
    assert res.exit_code == 2 and f"{oper / 'conditions.csv'}: cannot be read" in flat(res.output), res.output
    (oper / "operability.json").write_bytes(b"\xff\xfe{}")
    res = invoke(["report", str(oper)], tmp_path, monkeypatch)
    assert res.exit_code == 2 and f"{oper / 'operability.json'}: cannot be read" in flat(res.output), res.output


def test_checks_table_sorted_by_utilisation_and_absent_without_checks():
    """summary.json verdict.checks: every check on the first screen, highest utilisation first, a failed
    one marked; a verdict without checks leaves its place empty and hidden."""
    from decktow.report.run import verdict_section

    checks = [
        {
            "criterion": "strut_force",
            "element": "gear_1",
            "peak": 54.4e3,
            "limit": 111e3,
            "unit": "N",
            "utilisation": 0.49,
            "time_s": 12.5,
            "passed": True,
        },
        {
            "criterion": "tire_load",
            "element": "tire_3",
            "peak": 99.7e3,
            "limit": 89e3,
            "unit": "N",
            "utilisation": 1.12,
            "time_s": 30.25,
            "passed": False,
        },
        {
            "criterion": "rope_safe_working_load",
            "element": "front",
            "peak": 27.9e3,
            "limit": 45e3,
            "unit": "N",
            "utilisation": 0.62,
            "time_s": 10.4,
            "passed": True,
        },
        {
            "criterion": "max_sideslip_time",
            "element": "tire_1",
            "peak": 0.0,
            "limit": 0.0,
            "unit": "s",
            "utilisation": None,
            "time_s": None,
            "passed": True,
        },
    ]
    body = verdict_section({"verdict": {"safe": False, "violations": [], "checks": checks}}).body
    part = body.split('<div id="checks">')[1]
    rows = [re.sub(r"<[^>]+>", " ", r).split() for r in re.findall(r"<tr>(.*?)</tr>", part.split("</tbody>")[0])[1:]]
    assert [r[0] for r in rows] == ["tire_load", "rope_safe_working_load", "strut_force", "max_sideslip_time"]
    assert rows[0] == ["tire_load", "tire_3", "99.7", "kN", "89.0", "kN", "112", "%", "30.25", "s", "FAIL"]
    assert rows[2][-1] == "pass" and "n/a" in rows[3]
    assert 'class="util over" style="width:100px"' in part and 'style="width:49px"' in part
    empty = verdict_section({"verdict": {"safe": True, "violations": []}}).body
    assert '<div id="checks" hidden></div>' in empty and "Governing checks" not in empty
    unjudged = verdict_section({"verdict": {"safe": None, "violations": [], "not_evaluated": []}}).body
    assert 'id="verdict-text">NOT JUDGED: no limits to judge against' in unjudged  # as the CLI says


def test_a_run_outside_the_domain_is_not_judged_and_draws_the_hull():
    """A run whose fittings lie off the ship: NOT JUDGED with the reason, the caveat of an irregular sea, and
    the top view draws the hull's plan the run was checked against."""
    import decktow
    from conftest_data import PAPER_ON_SUPPLY
    from decktow.report.animation import animation_data
    from decktow.report.run import verdict_section

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "paper-on-supply.toml"
        path.write_text(PAPER_ON_SUPPLY)
        sc = decktow.load_scenario(path, ["duration=11"])
    res = decktow.simulate(sc)
    html = verdict_section(res.summary, res.data.attrs).body
    assert "NOT JUDGED: outside the model&#x27;s domain" in html or "NOT JUDGED: outside the model's domain" in html
    assert 'id="verdict-caveat"' in html and "one realisation of a random sea" in html
    data = animation_data(res.data, sc)
    plan = json.loads(res.data.attrs["deck_plan"])
    assert len(data["deck_outline"]) == len(plan)
    for drawn, corner in zip(data["deck_outline"], plan, strict=True):  # drawn at mm resolution
        assert drawn == pytest.approx(corner, abs=1e-3)
    assert "hull" in data["deck_outline_source"]


def test_the_scenario_section_gives_every_limit_with_its_unit():
    """Each limit in its key's display unit (no bare 36000 or 0), a rated limit by its elements' ratings."""
    import decktow
    from decktow.report.run import _limits_text

    rod = _limits_text(decktow.load_scenario("rod-traction"))
    assert "tractor_tire_load 36 kN" in rod and "min_stability_margin 0 N*m" in rod and "max_sideslip_time 0 s" in rod
    secured = _limits_text(decktow.load_scenario("secured-helicopter"))
    assert "tie_down_load 44.5 kN (tie_downs.*.rated_load)" in secured
    roll = _limits_text(decktow.load_scenario("three-winch", ['limits.max_relative_roll="10 deg"']))
    assert "max_relative_roll 10 deg" in roll
