"""Tests of the command line (decktow.cli): run, presets, show; exit codes 0, 1, 2."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tomllib

import pytest
import xarray as xr

from cli_helpers import flat, invoke
from decktow.scenario.load import load_scenario

SHORT = ["--set", 'duration="3 s"', "--set", 'traction_start="1 s"']
OUTPUTS = {"results.nc", "summary.json", "scenario.toml", "figures", ".decktow-manifest.json"}  # the manifest: io.py


@pytest.fixture(scope="module")
def good_run(tmp_path_factory):
    cwd = tmp_path_factory.mktemp("cli_run")
    with pytest.MonkeyPatch.context() as mp:
        result = invoke(["run", "three-winch", "--out", str(cwd / "out"), *SHORT], cwd, mp)
    return result, cwd / "out"


@pytest.fixture(scope="module")
def diverged_run(tmp_path_factory):
    # a 200 t aircraft dropped onto its tires: the nose tire is pushed through the deck at t = 0.592 s
    cwd = tmp_path_factory.mktemp("cli_diverge")
    # (0.5 ms: the 200 t load makes the wheel-spin mode too fast for the preset's 4 ms step)
    args = [
        "run",
        "--out",
        str(cwd / "out"),
        "--set",
        'aircraft.mass="2e5 kg"',
        "--set",
        'initial_state="touching"',
        *SHORT,
        "--set",
        'time_step="0.5 ms"',
    ]
    with pytest.MonkeyPatch.context() as mp:
        result = invoke(args, cwd, mp)
    return result, cwd / "out"


# --- run -------------------------------------------------------------------------------------


def test_run_exit_0(good_run):
    result, _ = good_run
    assert result.exit_code == 0, result.output


def test_run_writes_outputs(good_run):
    _, out = good_run
    assert {p.name for p in out.iterdir()} == OUTPUTS
    pngs = list((out / "figures").glob("*.png"))
    assert len(pngs) >= 10
    assert all(p.stat().st_size > 0 for p in pngs)
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["complete"] is True
    assert summary["final_time_s"] == pytest.approx(3.0)
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        assert ds.sizes["time"] == 151
        assert int(ds.attrs["complete"]) == 1
    sc = load_scenario(out / "scenario.toml")
    assert sc.duration == 3.0 and sc.traction_start == 1.0


def test_run_prints_summary(good_run):
    result, _ = good_run
    text = flat(result.stdout)
    assert "max rope tension" in text
    assert "front" in text
    assert "wrote" in text


def test_run_quiet_no_figures(tmp_path, monkeypatch):
    result = invoke(["run", "--out", "q", "--quiet", "--no-figures", *SHORT], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert result.stdout.strip() == ""
    assert {p.name for p in (tmp_path / "q").iterdir()} == {
        "results.nc",
        "summary.json",
        "scenario.toml",
        ".decktow-manifest.json",
    }


def test_run_default_out_folder(tmp_path, monkeypatch):
    result = invoke(["run", "-q", "--no-figures", *SHORT], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "decktow-out" / "results.nc").is_file()


def test_run_scenario_toml_repeats(good_run, tmp_path, monkeypatch):
    _, out = good_run
    result = invoke(["run", str(out / "scenario.toml"), "--out", "rep", "-q", "--no-figures"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    first = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    again = json.loads((tmp_path / "rep" / "summary.json").read_text(encoding="utf-8"))
    assert again["max_rope_tension_N"]["front"] == pytest.approx(first["max_rope_tension_N"]["front"], rel=1e-6)
    assert again["cg_displacement_m"] == pytest.approx(first["cg_displacement_m"], rel=1e-6, abs=1e-9)


# --- presets and show ------------------------------------------------------------------------


def test_presets(tmp_path, monkeypatch):
    result = invoke(["presets"], tmp_path, monkeypatch)
    assert result.exit_code == 0
    assert "three-winch" in result.stdout


def test_show_prints_toml_that_loads_back(tmp_path, monkeypatch):
    result = invoke(["show", "three-winch"], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    text = result.stdout
    raw = tomllib.loads(text)
    assert raw["name"] == "three-winch"
    assert "# winches.front.rope.axial_stiffness: assumed" in text
    assert sum(1 for line in text.splitlines() if line.startswith("#") and "assumed" in line) >= 10
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    again = load_scenario(path)
    original = load_scenario("three-winch")
    assert again.aircraft.mass == original.aircraft.mass
    assert again.ship.roll.amplitude == pytest.approx(original.ship.roll.amplitude, rel=1e-12)
    assert again.notes == original.notes


def test_show_with_override(tmp_path, monkeypatch):
    result = invoke(["show", "--set", 'ship.roll.amplitude="9.1 deg"'], tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert tomllib.loads(result.stdout)["ship"]["roll"]["amplitude"] == "9.1 deg"


# --- refused input: exit 2, nothing written --------------------------------------------------

BAD = {
    "negative mass": (["--set", 'aircraft.mass="-5 kg"'], ["aircraft.mass", "-5 kg", "the rule is > 0 kg"]),
    "misspelt key": (["--set", "wind.sped=3"], ["wind.sped", "3", "unknown key"]),
    "wrong unit": (["--set", 'ship.pitch.amplitude="5 kg"'], ["ship.pitch.amplitude", "5 kg", "convertible to rad"]),
    "winch value": (
        ["--set", 'winches.rear_1.rope.axial_stiffness="-1 N"'],
        ["winches.rear_1.rope.axial_stiffness", "-1 N", "the rule is > 0 N"],
    ),
    "step too large": (
        ["--set", 'time_step="8 ms"', "--set", 'output_step="40 ms"'],
        ["time_step", "8 ms", "unstable", "time_step <="],
    ),
    "no equals": (["--set", "duration"], ["duration", "key=value"]),
    "negative limit": (
        ["--set", 'limits.rope_safe_working_load="-3 kN"'],
        ["limits.rope_safe_working_load", "-3 kN", "the rule is > 0 kN"],
    ),
    "unknown limit": (["--set", "limits.max_speed=3"], ["limits.max_speed", "unknown key"]),
}


@pytest.mark.parametrize(("extra", "parts"), BAD.values(), ids=BAD.keys())
def test_run_refused(extra, parts, tmp_path, monkeypatch):
    result = invoke(["run", "--out", "out", *SHORT, *extra], tmp_path, monkeypatch)
    assert result.exit_code == 2, result.output
    text = flat(result.stderr)
    for part in parts:
        assert part in text, (part, text)
    assert "nothing was simulated or written" in text
    assert not (tmp_path / "out").exists()


def test_run_missing_file(tmp_path, monkeypatch):
    result = invoke(["run", "missing.toml", "--out", "out"], tmp_path, monkeypatch)
    assert result.exit_code == 2
    text = flat(result.stderr)
    assert "missing.toml" in text
    assert "neither a file nor a preset" in text
    assert "three-winch" in text
    assert not (tmp_path / "out").exists()


def test_run_invalid_toml(tmp_path, monkeypatch):
    (tmp_path / "bad.toml").write_text("duration = [\n", encoding="utf-8")
    result = invoke(["run", "bad.toml", "--out", "out"], tmp_path, monkeypatch)
    assert result.exit_code == 2
    assert "not valid TOML" in flat(result.stderr)
    assert not (tmp_path / "out").exists()


def test_show_refused(tmp_path, monkeypatch):
    result = invoke(["show", "--set", "wind.sped=3"], tmp_path, monkeypatch)
    assert result.exit_code == 2
    assert "wind.sped" in flat(result.stderr)
    assert result.stdout == ""


def test_nothing_executed_from_set(tmp_path, monkeypatch):
    result = invoke(
        ["run", "--out", "out", "--set", "duration=__import__('os').system('touch X')"], tmp_path, monkeypatch
    )
    assert result.exit_code == 2
    assert not (tmp_path / "X").exists()
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_module_entry_point_exit_code(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "decktow", "run", "--out", "out", "--set", 'aircraft.mass="-5 kg"'],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    assert "aircraft.mass" in flat(proc.stderr)
    assert not (tmp_path / "out").exists()


# --- diverging run: exit 1, partial results written --------------------------------------------


def test_diverged_exit_1(diverged_run):
    result, _ = diverged_run
    assert result.exit_code == 1, result.output


def test_diverged_message_names_time_and_element(diverged_run):
    result, _ = diverged_run
    text = flat(result.stderr)
    assert "incomplete" in text
    match = re.search(r"t = (\d+\.\d+) s", text)
    assert match and 0.0 < float(match.group(1)) < 3.0  # stopped before the 3 s end, at a named time
    assert re.search(r"tire of gear_[123]", text)
    assert "penetrates the deck" in text


def test_diverged_writes_partial_results(diverged_run):
    _, out = diverged_run
    assert (out / "results.nc").is_file()
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["complete"] is False
    assert 0.0 < summary["final_time_s"] < 3.0
    with xr.open_dataset(out / "results.nc", engine="h5netcdf", decode_times=False) as ds:  # seconds
        assert int(ds.attrs["complete"]) == 0
        assert "gear_" in ds.attrs["status"]
        assert 0 < ds.sizes["time"] < 150  # 3 s at 20 ms would be 151 samples
        assert float(ds["time"].max()) == summary["final_time_s"]


def test_out_that_is_a_file_is_refused_before_simulating(tmp_path, monkeypatch):
    (tmp_path / "afile").write_text("keep me")
    result = invoke(["run", "--out", "afile", *SHORT], tmp_path, monkeypatch)
    assert result.exit_code == 2
    assert "not a folder" in flat(result.stderr)
    assert (tmp_path / "afile").read_text() == "keep me"


def test_run_prints_the_verdict_first(good_run):
    result, out = good_run
    text = flat(result.output)
    assert "verdict" in text and "SAFE" in text
    assert text.index("verdict") < text.index("max rope tension")
    verdict = json.loads((out / "summary.json").read_text())["verdict"]
    assert set(verdict) == {"safe", "violations", "not_evaluated", "limits_source", "checks"}
    top = next(c for c in verdict["checks"] if c["passed"])  # the governing check, printed with its utilisation
    assert "governing checks" in text and f"{100 * top['utilisation']:.0f} %" in text


def test_unsafe_complete_run_exits_0_and_lists_the_violation(tmp_path, monkeypatch):
    args = ["run", "--out", "u", "--no-figures", *SHORT, "--set", 'limits.rope_safe_working_load="1 kN"']
    result = invoke(args, tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    text = flat(result.output)
    assert "NOT SAFE" in text
    assert "rope_safe_working_load" in text and "limit 1.0 kN" in text
    verdict = json.loads((tmp_path / "u" / "summary.json").read_text())["verdict"]
    assert verdict["safe"] is False
    assert {v["element"] for v in verdict["violations"] if v["criterion"] == "rope_safe_working_load"} >= {"front"}


def test_diverged_run_is_not_safe(diverged_run):
    result, out = diverged_run
    verdict = json.loads((out / "summary.json").read_text(encoding="utf-8"))["verdict"]
    assert verdict["safe"] is False
    stop = [v for v in verdict["violations"] if v["criterion"] == "run_incomplete"]
    assert len(stop) == 1
    assert stop[0]["element"].startswith("run stopped at t = ") and "gear_" in stop[0]["element"]
    assert "NOT SAFE" in flat(result.output)
