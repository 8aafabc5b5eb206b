"""A ship's manoeuvre among what happened and when: summary.json's ``manoeuvres`` (apart from ``events``,
whose entries keep their keys), the CLI's summary table in time order with the events, the figures' marks
(a dotted line at the start, the ramp shaded), the report's top view and its note, decktow.read_summary."""

from __future__ import annotations

import json
import math

import matplotlib.pyplot as plt
import pytest
from rich.console import Console

import decktow
from conftest_data import make_dataset
from decktow.analysis.arrays import run_manoeuvres
from decktow.analysis.tidy import summary_records
from decktow.plots import figures as F
from decktow.report.animation import animation_data
from decktow.report.run import animation_section
from decktow.scenario.schema import Scenario
from decktow.simulate import simulate
from decktow.tables import _summary_table

START, RAMP, RATE, HEEL = 1.0, 3.0, 3.0, 4.0  # [s], [s], [deg/s], [deg]
GUST = {"name": "gust", "element": "wind", "action": "gust", "at": "2 s", "speed": "1 m/s"} | {
    "rise": "1 s",
    "duration": "2 s",
}


def _turning(duration=6.0, events=(GUST,), **turn) -> Scenario:
    """The winch paper's helicopter parked, brakes set, on a calm sea; the ship at 10 m/s turns to port at
    3 deg/s from 1 s (3 s ramp), heeled 4 deg; a gust at 2 s (the helicopter has no wind area: it loads
    nothing, it is there to be listed)."""
    d = decktow.load_scenario("secured-helicopter").model_dump()
    still = {"amplitude": 0.0, "period": 10.0, "phase": 0.0}
    d.update(name="turn-log", duration=duration, sea_state=None, tie_downs=[], limits={}, events=list(events))
    d["ship"].update(roll=still, pitch=still, heave=still, speed=10.0)
    m = {"start": START, "yaw_rate": math.radians(RATE), "ramp": RAMP, "heel": math.radians(HEEL)}
    d["ship"]["manoeuvre"] = m | turn
    d["wind"]["speed"] = 0.0
    d["aircraft"]["wind_area"] = 0.0
    return Scenario.model_validate(d)


@pytest.fixture(scope="module")
def run():
    return simulate(_turning())


def test_the_summary_lists_the_turn_apart_from_the_events(run):
    (m,) = run.summary["manoeuvres"]
    assert m["kind"] == "manoeuvre" and m["name"] == "steady turn" and m["element"] == "ship"
    assert (m["start_s"], m["steady_s"], m["end_s"]) == (START, START + RAMP, None)
    assert m["yaw_rate_deg_s"] == pytest.approx(RATE, rel=1e-12) and m["heel_deg"] == pytest.approx(HEEL)
    assert m["what"] == "turn to port at 3 deg/s, heel 4 deg"
    # the events' schema is theirs alone: the gust, no manoeuvre among them
    (e,) = run.summary["events"]
    assert {"name", "element", "action", "trigger", "time_s"} <= set(e) and "kind" not in e
    assert (e["name"], e["time_s"]) == ("gust", 2.0)
    json.dumps(run.summary, allow_nan=False)  # strict JSON (end_s null)


def test_the_cli_table_lists_the_turn_and_the_event_in_time_order(run):
    console = Console(width=80, record=True)
    console.print(_summary_table(run.summary))
    text = console.export_text()
    turn, gust = text.index("manoeuvre steady turn"), text.index("event gust")
    assert turn < gust  # 1 s before 2 s
    assert "from 1.00 s, steady 4.00 s" in text
    late = dict(run.summary, manoeuvres=[dict(run.summary["manoeuvres"][0], start_s=3.0, steady_s=6.0)])
    console = Console(width=80, record=True)
    console.print(_summary_table(late))
    text = console.export_text()
    assert text.index("event gust") < text.index("manoeuvre steady turn")


def test_the_report_marks_the_turn_in_its_plots_and_says_it(run):
    data = animation_data(run.data, run.scenario, run.summary)
    kinds = [(e["name"], e.get("kind")) for e in data["events"]]
    assert kinds == [("steady turn", "manoeuvre"), ("gust", None)]
    turn = data["events"][0]
    assert turn["time_s"] == START and data["t"][turn["frame"]] >= START - 1e-9
    assert turn["color"] != "#c92a2a"  # not an event's red
    body = animation_section(run.data, run.scenario, run.summary).body
    assert "Ship manoeuvres: steady turn: turn to port at 3 deg/s, heel 4 deg, from 1.00 s, steady at 4.00 s" in body
    assert "Events: gust: gust at 2.00 s" in body


def test_read_summary_gives_the_event_and_manoeuvre_times(run):
    rows = {(r["quantity"], r["element"]): r for r in summary_records(run.summary)}
    assert rows["event_time", "gust"]["value"] == 2.0 and rows["event_time", "gust"]["unit"] == "s"
    assert rows["manoeuvre_start", "steady turn"]["value"] == START
    assert rows["manoeuvre_steady", "steady turn"]["value"] == START + RAMP


def _turn_attrs(ds, start=START, ramp=RAMP):
    ds = ds.copy()
    ds.attrs.update(
        manoeuvre="steady turn",
        manoeuvre_start_s=start,
        manoeuvre_ramp_s=ramp,
        manoeuvre_yaw_rate_deg_s=-2.0,
        manoeuvre_heel_deg=-3.0,
    )
    return ds


def test_a_turn_the_run_did_not_reach_is_not_listed_nor_steady_before_its_ramp_ends():
    ds = make_dataset(n=400)  # 0 .. 3.99 s
    assert run_manoeuvres(ds) == []
    (m,) = run_manoeuvres(_turn_attrs(ds, start=1.0, ramp=2.0))
    assert (m["steady_s"], m["what"]) == (3.0, "turn to starboard at 2 deg/s, heel -3 deg")
    (m,) = run_manoeuvres(_turn_attrs(ds, start=1.0, ramp=5.0))
    assert m["steady_s"] is None and m["label"].endswith("(not steady by the run's end)")
    assert run_manoeuvres(_turn_attrs(ds, start=5.0)) == []
    bad = _turn_attrs(ds)
    bad.attrs["manoeuvre_start_s"] = "soon"
    assert run_manoeuvres(bad) == []


def test_every_figure_marks_the_turn_once_per_axes():
    ds = _turn_attrs(make_dataset(n=400), start=1.0, ramp=2.0)
    drawn = 0
    for name, available, build in F._plan(ds):
        if not available:
            continue
        fig = build()
        for ax in fig.axes:
            if not ax.get_lines():
                continue
            marks = [ln for ln in ax.get_lines() if ln.get_gid() == F.EVENT_GID]
            assert [float(ln.get_xdata()[0]) for ln in marks] == [1.0], name
            assert marks[0].get_color() == F.MANOEUVRE_STYLE["color"], name
            spans = [p for p in ax.patches if p.get_gid() == F.EVENT_GID]
            assert len(spans) == 1 and spans[0].get_x() == pytest.approx(1.0), name
            assert spans[0].get_width() == pytest.approx(2.0), name
            drawn += 1
        plt.close(fig)
    assert drawn >= 15
