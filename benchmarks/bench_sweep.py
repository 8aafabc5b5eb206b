"""Benchmark of sweeps: prints JSON.

    python benchmarks/bench_sweep.py [--cases 200] [--workers 2] [--skip-cold] [--study sea-wind]

Measures, on this machine:
- sweep_1_worker / sweep_N_workers: a sweep of --cases runs of the winch baseline with the roll
  amplitude varied from 1 to 10 deg (results written per case, as `decktow study` does), with the
  local executor on 1 worker and on --workers workers: wall time, cases per second, simulated
  seconds per wall second; speedup = rate(N) / rate(1). Worker start-up (spawn, imports, loading the
  cached kernel) is included, as a user sees it.
- sweep_N_workers_no_timeseries: the same sweep keeping only the summaries (`--no-timeseries`: no
  per-case NetCDF); no_timeseries_speedup = its rate over sweep_N_workers'.
- study_sea_wind_s: wall time of `decktow study sea-wind` in a fresh process (warm numba cache).
- study_sea_wind_cold_s: the same with an empty numba cache (compilation included).
  ``--study NAME_OR_FILE`` times that study instead (the keys then say its name: ``study_<name>_s``).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _sweep_file(folder: Path, ncases: int) -> Path:
    lines = ['name = "bench-roll"', 'base = "three-winch"', "", "[grid]"]
    amps = [f'"{1.0 + 9.0 * i / max(ncases - 1, 1):.6f} deg"' for i in range(ncases)]
    lines.append(f'"ship.roll.amplitude" = [{", ".join(amps)}]')
    path = folder / "sweep.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _run_sweep(path: Path, out: Path, workers: int, timeseries: bool = True) -> dict:
    from decktow.studies import load_study, run_study

    study = load_study(path)
    t0 = time.perf_counter()
    outcome = run_study(study, out, workers=workers, timeseries=timeseries)
    wall = time.perf_counter() - t0
    n = len(study.cases)
    simulated = sum(c.scenario.duration for c in study.cases)
    return {
        "workers": workers,
        "timeseries": timeseries,
        "cases": n,
        "failed": len(outcome["failed"]),
        "wall_s": wall,
        "cases_per_s": n / wall,
        "simulated_s_per_wall_s": simulated / wall,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-cold", action="store_true")
    ap.add_argument("--study", default="sea-wind", help="the study run by `decktow study` (a name or a file)")
    args = ap.parse_args()
    key = "study_" + Path(args.study).stem.replace("-", "_")
    out: dict = {"cpu_count": os.cpu_count()}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        sweep = _sweep_file(tmp, args.cases)
        one = _run_sweep(sweep, tmp / "one", 1)
        many = _run_sweep(sweep, tmp / "many", args.workers)
        out["sweep_1_worker"] = one
        out[f"sweep_{args.workers}_workers"] = many
        out["speedup"] = many["cases_per_s"] / one["cases_per_s"]
        lean = _run_sweep(sweep, tmp / "lean", args.workers, timeseries=False)
        out[f"sweep_{args.workers}_workers_no_timeseries"] = lean
        out["no_timeseries_speedup"] = lean["cases_per_s"] / many["cases_per_s"]
        cmd = [sys.executable, "-m", "decktow", "study", args.study, "--out", str(tmp / "sw"), "--quiet"]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        out[f"{key}_s"] = time.perf_counter() - t0
        if not args.skip_cold:
            with tempfile.TemporaryDirectory() as cache:
                env = dict(os.environ, NUMBA_CACHE_DIR=cache)
                cmd[cmd.index(str(tmp / "sw"))] = str(tmp / "sw-cold")
                t0 = time.perf_counter()
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
                out[f"{key}_cold_s"] = time.perf_counter() - t0
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
