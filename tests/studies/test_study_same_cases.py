"""A study whose cases are one scenario in SI units ("1 m/s" and "3.6 km/h") warns, naming the cases."""

from __future__ import annotations

from pathlib import Path

from cli_helpers import flat, invoke
from decktow.studies import load_study
from decktow.studies import spec as spec_module

SHORT = 'set = { duration = "4 s", traction_start = "1 s", steady_start = "2 s" }'


def _study(folder: Path, body: str) -> Path:
    f = folder / "same.toml"
    f.write_text(f'name = "same"\nbase = "rod-traction"\n{SHORT}\n{body}', encoding="utf-8")
    return f


def test_grid_values_equal_in_si_warn_naming_the_cases(tmp_path):
    st = load_study(_study(tmp_path, '[grid]\n"wind.speed" = ["1 m/s", "3.6 km/h", "18 km/h", "5 m/s", "2 m/s"]\n'))
    assert len(st.cases) == 5  # still run: a warning, not a refusal
    assert any("wind.speed=1-m-s, wind.speed=3.6-km-h are the same scenario in SI units" in w for w in st.warnings)
    assert any("wind.speed=18-km-h, wind.speed=5-m-s" in w for w in st.warnings)  # 18 km/h is 5.000000000000001
    assert not any("2-m-s" in w for w in st.warnings)


def test_named_cases_equal_in_si_warn(tmp_path):
    body = (
        '[[cases]]\nname = "a"\nset = { "tractors.tractor.drive.speed" = "1 m/s" }\n'
        '[[cases]]\nname = "b"\nset = { "tractors.tractor.drive.speed" = "3.6 km/h" }\n'
        '[[cases]]\nname = "c"\nset = { "tractors.tractor.drive.speed" = "2 m/s" }\n'
    )
    st = load_study(_study(tmp_path, body))
    assert [w for w in st.warnings if "same scenario" in w] == [
        "cases a, b are the same scenario in SI units (2 cases): each runs the same simulation; give values that differ"
    ]


def test_a_large_grid_checks_each_keys_values(tmp_path, monkeypatch):
    monkeypatch.setattr(spec_module, "KEEP_SCENARIOS", 2)  # the scenarios of this grid are not kept
    grid = '[grid]\n"wind.speed" = ["1 m/s", "3.6 km/h", "2 m/s"]\n"ship.speed" = ["0 m/s", "1 m/s"]\n'
    st = load_study(_study(tmp_path, grid))
    assert len(st.cases) == 6
    assert st.warnings == [
        'grid.wind.speed: the values "1 m/s", "3.6 km/h" are the same in SI units: 2 case(s) run a simulation '
        "another case runs too; give values that differ"
    ]


def test_the_study_command_prints_the_warning_on_stderr(tmp_path, monkeypatch):
    f = _study(tmp_path, '[grid]\n"wind.speed" = ["1 m/s", "3.6 km/h"]\n')
    # refused at --out (a file there), after the study was loaded and checked: nothing runs
    (tmp_path / "out").write_text("not a folder", encoding="utf-8")
    result = invoke(["study", str(f), "--out", "out", "-q"], tmp_path, monkeypatch)
    assert result.exit_code == 2
    assert "warning: cases wind.speed=1-m-s, wind.speed=3.6-km-h are the same scenario" in flat(result.stderr)


def test_a_percentage_in_a_grid_names_its_case_as_a_percentage(tmp_path):
    # before: "4 %" gave the case name friction_lateral=4, the name of the bare value 4 (a ratio of 4)
    key = "aircraft.gears.gear_2.tire.friction_lateral"
    st = load_study(_study(tmp_path, f'[grid]\n"{key}" = ["4 %", "4", "0.5 ‰"]\n'))
    assert [c.name for c in st.cases] == [
        "tire.friction_lateral=4-pct",
        "tire.friction_lateral=4",
        "tire.friction_lateral=0.5-permille",
    ]
    assert [c.scenario.aircraft.gears[1].tire.friction_lateral for c in st.cases] == [0.04, 4.0, 0.0005]
