"""Every script in benchmarks/ runs on a tiny case, so that none rots unseen.

Each runs as a subprocess (the interpreter and ``sys.path`` of this test, so the decktow under test)
with the smallest arguments it takes, must exit 0 and print valid JSON with the keys its docstring
promises (``bit_identical.py`` prints a line per preset and exits 1 on a difference). The numbers are
not judged: a benchmark here proves that it runs, not how fast. Cases over about 4 s are ``slow``.
``ab_kernel.py`` compiles its kernel variant into a numba cache of its own in pytest's cache folder:
the first run after a kernel change (and every run in a fresh checkout) pays for that, about 30 s of
CPU, later runs load it.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import decktow

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
SRC = Path(decktow.__file__).resolve().parents[1]  # the folder holding the decktow under test
PHYSICS = Path(decktow.__file__).resolve().parent / "physics"

# the winch baseline cut to 4 s (traction from 1 s), and its irregular-sea version cut to 6 s
SHORT = 'extends = "three-winch"\nduration = "4 s"\ntraction_start = "1 s"\n'
SHORT_SEA = 'extends = "three-winch-irregular"\nduration = "6 s"\ntraction_start = "4 s"\nsea.ramp = "4 s"\n'
STUDY = 'name = "tiny"\nbase = "{base}"\n\n[grid]\n"wind.speed" = ["2 m/s", "4 m/s"]\n'


def run(script: str, *args, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    """``python benchmarks/<script> args`` in ``cwd``; fails the test, with its stderr, unless it exits 0."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), **(env or {}))
    cmd = [sys.executable, str(BENCH / script), *map(str, args)]
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, f"{script} exited {res.returncode}:\n{res.stderr[-4000:]}"
    return res


def run_json(script: str, *args, cwd: Path, env: dict | None = None):
    out = run(script, *args, cwd=cwd, env=env).stdout
    try:
        return json.loads(out)
    except json.JSONDecodeError as exc:
        pytest.fail(f"{script} printed no valid JSON ({exc}):\n{out[-2000:]}")


def has(d: dict, *keys: str) -> None:
    missing = [k for k in keys if k not in d]
    assert not missing, f"missing keys {missing} in {sorted(d)}"


@pytest.fixture
def short(tmp_path) -> Path:
    path = tmp_path / "short.toml"
    path.write_text(SHORT, encoding="utf-8")
    return path


def test_every_benchmark_script_has_a_test():
    """A new script in benchmarks/ gets its case here: this module names every one."""
    text = Path(__file__).read_text(encoding="utf-8")
    scripts = sorted(p.name for p in BENCH.glob("*.py"))
    assert len(scripts) >= 14
    untested = [s for s in scripts if f'"{s}"' not in text]
    assert not untested, f"benchmarks without a case in tests/test_benchmarks.py: {untested}"


@pytest.fixture
def ab_cache(request, tmp_path) -> str:
    """A numba cache for the kernel variants of ab_kernel.py that outlives the test (pytest's cache folder).

    Never decktow's own: a variant's cached entries name its package (``decktow._ab_variant0``), and an
    index holding them stops every later decktow process that loads it (ModuleNotFoundError)."""
    cache = getattr(request.config, "cache", None)
    return str(cache.mkdir("ab-kernel-numba") if cache is not None else tmp_path / "numba")


@pytest.mark.slow
def test_ab_kernel(tmp_path, short, ab_cache):
    # one variant, the installed kernel loaded as a package of its own (compiled once into ab_cache)
    env = {"NUMBA_CACHE_DIR": ab_cache}
    out = run_json("ab_kernel.py", PHYSICS, "--rounds", 1, "--scenario", short, cwd=tmp_path, env=env)
    has(out, "scenario", "rounds", "variants")
    assert len(out["variants"]) == 1
    row = out["variants"][0]
    has(row, "variant", "best_ns_per_rhs", "median_ns_per_rhs", "median_ratio_to_first", "ratio_iqr")
    assert row["median_ratio_to_first"] == 1.0 and row["final_state_max_rel_diff"] == 0.0
    assert 0 < row["best_ns_per_rhs"] <= row["median_ns_per_rhs"]


@pytest.mark.slow
def test_ab_trees(tmp_path, short):
    out = run_json("ab_trees.py", SRC, SRC, "--rounds", 1, "--runs", 1, "--cpu", -1, "--scenario", short, cwd=tmp_path)
    has(out, "scenario", "rounds", "trees", "ratio_b_over_a_median", "ratio_iqr", "same_final_state")
    assert [Path(t["package"]) for t in out["trees"]] == [Path(decktow.__file__)] * 2
    assert out["same_final_state"] is True


@pytest.mark.slow
def test_bench_commands(tmp_path, short):
    out = run_json("bench_commands.py", "--scenario", short, "--repeat", 1, cwd=tmp_path)
    has(out, "scenario", "rounds", "cpu", "cpu_count", "date_utc", "median_s", "ratios")
    names = ["floor", "stack_floor", "stack_floor_halves", "stack_floor_figures", "version", "help", "presets"]
    names += ["run", "run_no_figures"]
    for name in names:
        assert out[f"{name}_s"] > 0 and out["median_s"][name] >= out[f"{name}_s"]
    assert sorted(out["ratios"]) == sorted(names[1:]) and out["rounds"] == 1
    assert sorted(out["cpu_ratios"]) == sorted(names[1:]) and all(out["cpu_s"][name] > 0 for name in names)
    assert out["cpu_s"]["run"] > out["cpu_s"]["version"] and len(out["loadavg_end"]) == 3
    # the stack's floor draws figures on top of loading a kernel: it cannot cost less than without them
    assert out["cpu_s"]["stack_floor_figures"] > out["cpu_s"]["stack_floor"]


@pytest.mark.slow
def test_bench_figures(tmp_path, short):
    out = run_json("bench_figures.py", "--scenario", short, "--repeat", 1, "--dpi", 50, cwd=tmp_path)
    has(out, "scenario", "rounds", "dpi", "figures", "count", "total_best_s", "first_round_s", "cpu", "date_utc")
    assert out["count"] == len(out["figures"]) >= 5 and out["dpi"] == 50
    assert all(f["build_s"] >= 0 and f["save_s"] > 0 for f in out["figures"].values())
    total = sum(f["build_s"] + f["save_s"] for f in out["figures"].values())
    assert abs(total - out["total_best_s"]) < 0.01


@pytest.mark.slow
def test_bench_operability(tmp_path):
    sea = tmp_path / "short-sea.toml"
    sea.write_text(SHORT_SEA, encoding="utf-8")
    args = ["--realisations", 2, "--workers", 1, "--scenario", sea, "--reference-runs", 1, "--serial", 1]
    out = run_json("bench_operability.py", *args, "--naive", 1, "--kernel-runs", 1, cwd=tmp_path)
    has(out, "simulate_warm_s", "reference_wall_s", "alternating", "naive_parallel", "kernel_bound_s", "study")
    has(out, "study_over_kernel_bound", "ratio", "within_1_5x", "peak_rss_worker_MB", "loadavg_end")
    assert out["study"]["realisations"] == 2 and out["study"]["diverged"] == 0


@pytest.mark.slow
def test_bench_run(tmp_path, short):
    out = run_json("bench_run.py", "--scenario", short, "--repeat", 1, "--skip-cold", cwd=tmp_path)
    has(out, "scenario", "warm_kernel_s", "real_time_factor", "rhs_evals_per_s", "ns_per_rhs", "warm_simulate_s")
    has(out, "peak_memory_MB", "cached_cli_s", "cpu_count")
    assert out["duration_s"] == 4.0


@pytest.mark.slow
def test_bench_run_sea(tmp_path):
    out = run_json("bench_run.py", "--sea", "--repeat", 1, cwd=tmp_path)
    has(out, "repeat", "pairs", "table_build_600s_s", "table_rows")
    assert [p["irregular"] for p in out["pairs"]] == ["three-winch-irregular", "rod-traction-irregular"]
    for p in out["pairs"]:
        has(p, "harmonic_kernel_s", "irregular_kernel_s", "irregular_over_harmonic")


@pytest.mark.slow
def test_bench_sea(tmp_path):
    out = run_json("bench_sea.py", "--repeat", 1, "--duration", 2, "--components", 200, cwd=tmp_path)
    has(out, "rows", "dt_s", "components", "cases")
    assert out["rows"] == 1001 and len(out["cases"]) == 4
    for case in out["cases"].values():
        has(case, "interpolation_ratio_R", "components_s", "table_s", "direct_sums_s", "acceleration_at_50Hz_s")
        assert case["max_abs_table_minus_direct_over_sum_abs_A"] < 1e-6


@pytest.mark.slow
def test_bench_spans(tmp_path, short):
    out = run_json("bench_spans.py", "--scenario", short, "--repeat", 1, cwd=tmp_path)
    assert len(out) == 1
    has(out[0], "scenario", "nsteps", "one_call_wall_median_s", "spans_wall_median_s", "wall_ratio_of_medians")
    has(out[0], "cpu_ratio_of_medians", "spans_per_run")
    assert out[0]["nsteps"] == 1000


@pytest.mark.slow
def test_bench_events(tmp_path):
    sets = ["--set", 'duration="2 s"', "--set", 'traction_start="0.5 s"']
    out = run_json("bench_events.py", "--scenario", "three-winch", "--repeat", 1, *sets, cwd=tmp_path)
    assert len(out) == 1
    has(out[0], "scenario", "nsteps", "none_wall_median_s", "watching_wall_ratio_median", "acting_cpu_ratio_median")
    assert out[0]["events"] == {"watching": 3, "acting": 4}
    assert out[0]["watching_final_state_max_rel_diff"] == 0.0  # triggers that never hold change nothing


@pytest.mark.slow
def test_bench_sweep(tmp_path, short):
    study = tmp_path / "tiny.toml"
    study.write_text(STUDY.format(base=short.as_posix()), encoding="utf-8")
    out = run_json("bench_sweep.py", "--cases", 2, "--workers", 1, "--skip-cold", "--study", study, cwd=tmp_path)
    has(out, "sweep_1_worker", "speedup", "no_timeseries_speedup", "study_tiny_s")
    for key in ("sweep_1_worker", "sweep_1_workers", "sweep_1_workers_no_timeseries"):
        has(out[key], "cases", "failed", "wall_s", "cases_per_s", "simulated_s_per_wall_s")
        assert out[key]["cases"] == 2 and out[key]["failed"] == 0


@pytest.mark.slow
def test_bench_validate(tmp_path):
    out = run_json("bench_validate.py", "--cases", 4, "--workers", 1, cwd=tmp_path)
    has(out, "validate_s", "per_case_ms", "main_cpu_s", "cases_per_s", "progress_calls", "first_progress_s")
    assert out["cases"] == 4 and out["over_max_refused"] is True


def _bit_identical():
    spec = importlib.util.spec_from_file_location("bit_identical", BENCH / "bit_identical.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class _Archive(dict):
    """An .npz archive's face: ``files`` and ``[name]``."""

    @property
    def files(self):
        return list(self)


@pytest.mark.slow
def test_bit_identical(tmp_path):
    res = run("bit_identical.py", SRC, SRC, "--presets", "rod-traction", "--duration", 3, "--reuse-cache", cwd=tmp_path)
    lines = res.stdout.splitlines()
    assert len(lines) == 1 and lines[0].startswith("rod-traction: identical (") and lines[0].endswith(" attributes)")


def test_bit_identical_compares_the_bits():
    """The comparison of bit_identical.py: the same bits, so a NaN payload or the sign of zero counts."""
    module = _bit_identical()
    nan2 = np.frombuffer(np.uint64(0x7FF8000000000001).tobytes(), dtype=np.float64)
    a = {"x": np.array([0.0, 1.0]), "n": np.array([np.nan]), "i": np.array([1, 2])}
    cases = [
        ({"x": np.array([0.0, 1.0])}, "x", True),
        ({"x": np.array([-0.0, 1.0])}, "x", False),
        ({"x": np.array([0.0, 1.0], dtype=np.float32)}, "x", False),
        ({"n": np.array([np.nan])}, "n", True),
        ({"n": nan2}, "n", False),
        ({"i": np.array([1, 2])}, "i", True),
        ({"i": np.array([1, 3])}, "i", False),
        ({}, "x", False),
    ]
    for b, name, same in cases:
        assert module._equal(_Archive(a), _Archive(b), name) is same, (name, b)


def test_bit_identical_tells_a_new_output_from_a_difference():
    """An array only SRC_B has (a new output) with everything else the same bits: IDENTICAL (shared arrays),
    the array named as added; one only SRC_A has (an output dropped) is DIFFERENT, named as removed; a
    shared array that differs is DIFFERENT."""
    module = _bit_identical()
    a = _Archive(x=np.array([0.0, 1.0]), i=np.array([1, 2]))
    gained = _Archive(a, fatigue=np.array([0.5]), coord_cycle=np.array([0]))
    changed = _Archive(gained, x=np.array([0.0, 1.5]))
    assert module.line("p", module.compare(a, _Archive(a))) == "p: identical (2 arrays, 0 attributes)"
    new = module.compare(a, gained)
    assert new["status"] == "identical_shared" and new["added"] == ["coord_cycle", "fatigue"]
    assert module.line("p", new) == (
        "p: IDENTICAL (shared arrays); added: coord_cycle, fatigue (2 shared arrays, 0 shared attributes)"
    )
    gone = module.compare(gained, a)
    assert gone["status"] == "different" and gone["removed"] == ["coord_cycle", "fatigue"]
    assert gone["different"] == []
    assert (
        module.line("p", gone) == "p: DIFFERENT; removed: coord_cycle, fatigue (2 shared arrays, 0 shared attributes)"
    )
    diff = module.compare(a, changed)
    assert diff["status"] == "different" and diff["different"] == ["x"]
    assert module.line("p", diff) == (
        "p: DIFFERENT x; added: coord_cycle, fatigue (2 shared arrays, 0 shared attributes)"
    )
    assert module.line("p", module.compare(a, _Archive(a, x=np.array([1.0, 1.0])))) == (
        "p: DIFFERENT x (2 arrays, 0 attributes)"
    )


def test_bit_identical_compares_the_attributes_but_not_the_provenance():
    """The Dataset's and the variables' attributes count (the events JSON, a unit); the run's provenance
    (its date, version, command line) does not; an attribute dropped is DIFFERENT, one added is a new output."""
    module = _bit_identical()
    arrays = _Archive(x=np.array([0.0, 1.0]))
    events = json.dumps([{"name": "front_parts", "time_s": 3.0}])
    base = {
        "attrs.events": {"dtype": "str", "values": events},
        "attrs.date_created": {"dtype": "str", "values": "2026-01-01T00:00:00Z"},
        "attrs.decktow_version": {"dtype": "str", "values": "0.1.0"},
        "attrs.history": {"dtype": "str", "values": "2026-01-01T00:00:00Z: python -c (decktow 0.1.0)"},
        "x.attrs.units": {"dtype": "str", "values": "m"},
        "x.attrs.fill": {"dtype": "float64", "values": float("nan")},
    }

    def other(**changes):
        out = dict(base)
        for k, v in changes.items():
            if v is None:
                del out[k]
            else:
                out[k] = v
        return module.compare(arrays, arrays, base, out)

    later = {"dtype": "str", "values": "2026-06-01T12:00:00Z"}
    same = other(**{"attrs.date_created": later, "attrs.decktow_version": {"dtype": "str", "values": "0.2.0"}})
    assert same["status"] == "identical" and same["shared_attributes"] == 3  # NaN equals NaN; provenance left out
    assert module.line("p", same) == "p: identical (1 arrays, 3 attributes)"
    moved = json.dumps([{"name": "front_parts", "time_s": 3.004}])
    late = other(**{"attrs.events": {"dtype": "str", "values": moved}})
    assert late["status"] == "different" and late["different"] == ["attrs.events"]
    unit = other(**{"x.attrs.units": {"dtype": "str", "values": "mm"}})
    assert unit["status"] == "different" and unit["different"] == ["x.attrs.units"]
    dropped = other(**{"attrs.events": None})
    assert dropped["status"] == "different" and dropped["removed"] == ["attrs.events"]
    assert module.line("p", dropped) == "p: DIFFERENT; removed: attrs.events (1 shared arrays, 2 shared attributes)"
    gained = other(**{"x.attrs.comment": {"dtype": "str", "values": "new"}})
    assert gained["status"] == "identical_shared" and gained["added"] == ["x.attrs.comment"]
    signed = other(**{"x.attrs.fill": {"dtype": "float64", "values": -0.0}})
    assert signed["different"] == ["x.attrs.fill"]


@pytest.mark.parametrize(
    ("tree_b", "code", "status"),
    [
        ({"x": [0.0, 1.0], "y": [2.0]}, 0, "identical_shared"),
        ({"x": [0.0, 1.0]}, 0, "identical"),
        ({"x": [0.0, -1.0], "y": [2.0]}, 1, "different"),
        ({}, 1, "different"),  # x removed
        ({"x": [0.0, 1.0], "attrs": {"events": "[]"}}, 1, "different"),  # the events attribute changed
    ],
)
def test_bit_identical_exits_1_only_on_a_difference_and_writes_its_json(tree_b, code, status, tmp_path, monkeypatch):
    """The script's whole comparison with each tree's run replaced by a saved archive (no simulation)."""
    module = _bit_identical()
    trees = {"A": {"x": [0.0, 1.0]}, "B": tree_b}
    events = {"A": '[{"name": "stop"}]', "B": tree_b.get("attrs", {}).get("events", '[{"name": "stop"}]')}

    def saved(name, src, duration, dst, cache):
        np.savez(dst, **{k: np.asarray(v) for k, v in trees[src].items() if k != "attrs"})
        attrs = {"attrs.events": events[src], "attrs.date_created": src}  # the date differs: not compared
        Path(dst + module.ATTRS_SUFFIX).write_text(json.dumps(attrs), encoding="utf-8")

    monkeypatch.setattr(module, "_run", saved)
    argv = ["bit_identical.py", "A", "B", "--presets", "p,q", "--json", str(tmp_path / "bits.json")]
    monkeypatch.setattr(sys, "argv", argv)
    with pytest.raises(SystemExit) as stop:
        module.main()
    assert stop.value.code == code
    report = json.loads((tmp_path / "bits.json").read_text(encoding="utf-8"))
    assert report["status"] == status and {p["status"] for p in report["presets"].values()} == {status}
    assert report["presets"]["p"]["added"] == (["y"] if "y" in tree_b else [])
    assert report["presets"]["p"]["removed"] == ([] if "x" in tree_b else ["x"])
    assert "date_created" in report["ignored"]
    assert [p.name for p in tmp_path.iterdir()] == ["bits.json"]  # no temporary left


def test_bit_identical_writes_its_json_atomically(tmp_path, monkeypatch):
    """A write that fails before it is complete leaves the old file as it was and no temporary beside it."""
    module = _bit_identical()
    target = tmp_path / "bits.json"
    target.write_text('{"status": "identical"}', encoding="utf-8")

    def refuse(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(module.os, "replace", refuse)
    with pytest.raises(OSError, match="disk full"):
        module.write_atomically(str(target), '{"status": "different"}')
    assert target.read_text(encoding="utf-8") == '{"status": "identical"}'
    assert [p.name for p in tmp_path.iterdir()] == ["bits.json"]
    monkeypatch.undo()
    module.write_atomically(str(target), '{"status": "different"}')
    assert target.read_text(encoding="utf-8") == '{"status": "different"}'
    assert [p.name for p in tmp_path.iterdir()] == ["bits.json"]


@pytest.mark.slow
def test_profile_rhs(tmp_path, short):
    # --steps 0: the complete kernel only (in place, no copy to compile); every step's pattern is still checked
    args = ["--steps", 0, "--rounds", 1, "--evals", 400, "--best-of", 1, "--cpu", -1, "--scenario", short]
    out = run_json("profile_rhs.py", *args, cwd=tmp_path)
    has(out, "scenario", "full_rhs_ns", "span_steps", "sections", "rounds_ns")
    assert out["full_rhs_ns"] > 0 and out["span_steps"] == 100
    assert [row["section"] for row in out["sections"]] == ["rest (RK4 update, sampling, the stages left)"]


@pytest.mark.slow
def test_rod_speed_capsize(tmp_path):
    from decktow.result import write_netcdf

    results = tmp_path / "results"
    results.mkdir()
    res = decktow.simulate("rod-traction-ss4", ["duration=8 s", "steady_start=4 s"])
    write_netcdf(res.data, results / "v1.0.nc")
    md = tmp_path / "troughs.md"
    lines = run("rod_speed_capsize.py", results, "--from-time", 2, "--markdown", md, cwd=tmp_path).stdout.splitlines()
    rows = [json.loads(line) for line in lines]
    assert len(rows) == 2  # a trough per roll period (6 s): the windows from 0 and 6 s, samples from 2 s
    has(rows[0], "case", "time_s", "travel_x_m", "margin_N_m", "lateral_tip_ratio", "deck_vertical_acc_m_s2")
    has(rows[0], "pitch_part_closed_form_m_s2", "deck_roll_deg")
    assert rows[0]["case"] == "v1.0"
    assert md.read_text(encoding="utf-8").count("\n| v1.0 |") == 2


@pytest.mark.slow
def test_spike_lanes(tmp_path):
    out = run_json("spike_lanes.py", "--systems", 16, "--reps", 1, "--rounds", 1, cwd=tmp_path)
    has(out, "scalar_ns", "lanes2_ns", "lanes16_ns", "ratio_2", "ratio_4", "ratio_8", "ratio_16", "machine")


@pytest.mark.slow
def test_step_study(tmp_path, short):
    md = tmp_path / "steps.md"
    out = run_json("step_study.py", short, "--steps", "2,4", "--markdown", md, cwd=tmp_path)
    has(out, "scenario", "overrides", "rows")
    assert sorted(out["rows"]) == ["2.0", "4.0"]
    for row in out["rows"].values():
        has(row, "complete", "kernel_s", "max_front_rope_tension_N", "gear_2_force_max_N", "max_rel_diff")
    assert out["rows"]["2.0"]["max_rel_diff"] == 0.0  # the finest step is the reference
    assert md.read_text(encoding="utf-8").startswith("| quantity | 2 ms | 4 ms |")


@pytest.mark.slow
def test_bench_fatigue(tmp_path):
    sea = tmp_path / "short-sea.toml"
    sea.write_text(SHORT_SEA, encoding="utf-8")
    out = run_json("bench_fatigue.py", "--scenario", sea, "--realisations", 1, cwd=tmp_path)
    has(out, "scenario", "realisations", "counted", "realisation_on_s", "realisation_off_s", "added_share", "loadavg")
    assert out["counted"] == 6 and out["realisation_on_s"] > 0 and out["realisation_off_s"] > 0
