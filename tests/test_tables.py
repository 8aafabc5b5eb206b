"""The CLI's tables fit an 80-column terminal with every value cell on one line (headers and prose
labels may wrap between words, a number never)."""

from __future__ import annotations

from rich.console import Console
from rich.text import Text

from conftest_data import make_dataset
from decktow.analysis import summary as make_summary
from decktow.tables import (
    _fmt_intervals,
    _summary_table,
    comparison_table,
    operability_table,
    validation_tables,
)


def render(table) -> list[str]:
    console = Console(width=80, record=True, file=open("/dev/null", "w"))  # noqa: SIM115
    console.print(table)
    return console.export_text().splitlines()


def check_fits(table, columns: list[int]) -> None:
    lines = render(table)
    assert max(len(line) for line in lines) <= 80
    text = "\n".join(lines)
    for j in columns:
        for cell in table.columns[j]._cells:
            plain = Text.from_markup(str(cell)).plain
            assert plain in text, f"cell {plain!r} wrapped or cut"


def unsafe_summary() -> dict:
    s = make_summary(make_dataset(traction_start_s=1.0))
    s["status"] = "overturned"
    s["sideslip_intervals_s"]["tire_1"] = [[10.0 + k, 10.5 + k] for k in range(25)]
    s["verdict"] = {
        "safe": False,
        "violations": [
            {
                "criterion": "run_incomplete",
                "element": "run stopped at t = 50.1760 s: overturned (tipped past "
                "the point of no return, docs/criteria.md) (body aircraft)",
                "time_s": 50.16,
                "value": None,
                "limit": None,
                "unit": "",
            },
            {
                "criterion": "strut_force",
                "element": "gear_3",
                "time_s": 49.46,
                "value": 176212.9,
                "limit": 111000.0,
                "unit": "N",
            },
            {
                "criterion": "max_sideslip_time",
                "element": "tractor_tire_1",
                "time_s": 27.96,
                "value": 3.94,
                "limit": 0.0,
                "unit": "s",
            },
        ],
        "not_evaluated": [{"criterion": "towbar_tension", "reason": "the run has no tow bar: no towbar_force output"}],
        "limits_source": {},
    }
    return s


def test_summary_table_fits_80_columns():
    check_fits(_summary_table(unsafe_summary()), [1, 2])
    text = " ".join(" ".join(render(_summary_table(unsafe_summary()))).split())
    assert "176.2 > limit 111.0 kN" in text and "gear_3 from 49.46 s" in text and "overturned" in text
    assert "(+2" in text or "more)" in text  # the intervals beyond the cell: counted, not cut


def test_intervals_cell_short():
    assert _fmt_intervals([]) == "none"
    assert _fmt_intervals([[0.86, 1.38], [37.18, 37.62]]) == "0.86-1.38, 37.18-37.62"
    many = _fmt_intervals([[10.0 + k, 10.5 + k] for k in range(30)])
    assert len(many) <= 26 and many.endswith("more)")


def test_comparison_and_validation_tables_fit():
    rows = [
        {
            "kind": "value",
            "quantity": "front rope peak tension in the start-up stage, position C",
            "paper": 60123.4,
            "decktow": 58234.1,
            "relative_difference": -0.0314,
        },
        {
            "kind": "trend",
            "quantity": "the steady lateral tow-bar force amplitude falls as the speed rises",
            "paper": "decreasing",
            "decktow": "v0.6: 1.234e+04, v1.0: 1.1e+04, v1.5: 9876",
            "reproduced": "yes",
            "relative_difference": None,
        },
    ]
    check_fits(comparison_table("rod-speed: decktow against the paper", rows), [1, 2, 3])
    vrows = [
        {
            "scenario": sc,
            "quantity": q,
            "element": e,
            "decktow": -1234567.8,
            "mujoco": -1234567.9,
            "relative_difference": 5.65e-11,
            "target": 0.02,
            "pass": ok,
        }
        for sc in ("three-winch", "rod-traction-ss4")
        for q, e, ok in (
            ("longitudinal_tire_force_history", "tractor_tire_1", True),
            ("run_complete", "mujoco_fine", False),
        )
    ]
    tables = validation_tables(vrows)
    assert len(tables) == 2
    for t in tables:
        check_fits(t, [1, 2, 3, 4, 5])


def test_operability_table_fits_80_columns():
    """Long condition names fold (all of the name is there), the numbers and decisions stay whole."""
    rows = [
        {
            "condition": f"sea.hs=3-m__sea.heading={h}-deg__limits.rope_safe_working_load=30-kN",
            "realisations": 1000,
            "diverged": 12,
            "probability": 1.0 if h == 90 else 0.0123,
            "ci_low": 0.43850296824495455,
            "ci_high": 1.0,
            "decision": "undecided" if h == 90 else "no-go",
        }
        for h in (90, 135)
    ]
    rows.append({**rows[0], "condition": "empty", "realisations": 0, "probability": float("nan")})
    table = operability_table("a-long-study-name: P(any violation) in 60 s (judged, diverged)", rows)
    check_fits(table, [1, 2, 3, 4, 5])
    lines = render(table)
    first = "".join(line.split("│")[1].strip() for line in lines if line.startswith("│"))
    assert first == "".join(r["condition"] for r in rows)  # folded, not cut with an ellipsis
    assert "[43.9, 100.0]" in "\n".join(lines) and "n/a" in "\n".join(lines)


def test_operability_condition_names_wrap_after_a_separator():
    """At 80 columns a condition's name breaks after its "__", each key=value whole on its line."""
    parts = ["sea.hs=3-m", "sea.heading=90-deg", "wind.speed=12-m/s"]
    row = {"realisations": 30, "diverged": 0, "probability": 0.1, "ci_low": 0.01, "ci_high": 0.3, "decision": "go"}
    table = operability_table("t: P(any violation) in 6 s (judged, diverged)", [{**row, "condition": "__".join(parts)}])
    cells = [line.split("│")[1].strip() for line in render(table) if line.startswith("│")]
    assert cells == ["sea.hs=3-m__", "sea.heading=90-deg__", "wind.speed=12-m/s"], cells
    wide = Console(width=120, record=True, file=open("/dev/null", "w"))  # noqa: SIM115
    wide.print(table)
    assert "│ sea.hs=3-m__sea.heading=90-deg__wind.speed=12-m/s │" in wide.export_text()  # one line when it fits
