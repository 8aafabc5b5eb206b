"""Benchmark of an operability study's throughput: prints JSON.

    python benchmarks/bench_operability.py [--realisations 1000] [--workers 2] [--scenario three-winch-irregular]

Measures, in one process, on this machine:
- reference: one warm ``decktow.simulate`` of the scenario (the kernel compiled or loaded first; the
  median of --reference-runs runs, each with a new sea seed), and ``reference_wall_s`` = realisations x
  that / workers: what a study of plain simulate calls on that many workers would take at best;
- study: ``decktow.operability.run_operability`` of --realisations realisations of the scenario (one
  condition, its own duration: 45 s for three-winch-irregular) on --workers local workers, no figures
  (the tables, envelope.nc and report.md are written): wall time including worker start-up and the
  tables, realisations per second; ``ratio`` = study wall / reference_wall_s (target <= 1.5);
- serial: --serial realisations on 1 worker in this process: the fast path's cost per realisation
  (``serial_over_simulate``: against one warm simulate; below 1 is faster), free of parallel scaling;
- memory: peak resident set of the largest worker process (``ru_maxrss`` of the children) and of this
  process, to check that it does not grow with the number of realisations (compare two --realisations).
- ``loadavg_start`` / ``loadavg_end``: the 1-minute load average; on a shared machine numbers drift.

The issue 15 target: 1000 realisations of the 45 s winch baseline on 2 workers within 1.5 x the
reference and at most 30 s wall (a quiet machine).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--realisations", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scenario", default="three-winch-irregular")
    ap.add_argument("--reference-runs", type=int, default=5)
    ap.add_argument("--serial", type=int, default=20, help="realisations of the in-process (1 worker) comparison")
    args = ap.parse_args()
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    import decktow
    from decktow.operability import load_operability, run_operability

    out: dict = {"cpu_count": os.cpu_count(), "loadavg_start": os.getloadavg()[0], "scenario": args.scenario}
    sc = decktow.load_scenario(args.scenario)
    times = []
    for i in range(args.reference_runs + 1):
        s = sc.model_copy(update={"sea": sc.sea.model_copy(update={"seed": 1000 + i})})
        t0 = time.perf_counter()
        decktow.simulate(s)
        if i:  # the first one compiles or loads the kernel and warms the file caches
            times.append(time.perf_counter() - t0)
    ref = statistics.median(times)
    out["simulate_warm_s"] = ref
    out["simulate_warm_all_s"] = times
    out["reference_wall_s"] = args.realisations * ref / args.workers
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        study = tmp / "bench.toml"
        study.write_text(
            f'name = "bench"\nbase = "{args.scenario}"\nrealisations = {args.realisations}\nseed = 1\n[conditions]\n'
        )
        st = load_operability(study)
        t0 = time.perf_counter()
        res = run_operability(st, tmp / "out", workers=args.workers, figures=False)
        wall = time.perf_counter() - t0
        records = next(iter(res["records"].values()))
        per = [r["wall_time_s"] for r in records.values()]
        # the fast path's cost per realisation in this process, against simulate's (no parallel scaling in it)
        serial = tmp / "serial.toml"
        serial.write_text(
            study.read_text().replace(f"realisations = {args.realisations}", f"realisations = {args.serial}")
        )
        t0 = time.perf_counter()
        run_operability(load_operability(serial), tmp / "serial", workers=1, figures=False)
        out["serial_per_realisation_s"] = (time.perf_counter() - t0) / args.serial
        out["serial_over_simulate"] = out["serial_per_realisation_s"] / ref
    out["study"] = {
        "realisations": args.realisations,
        "workers": args.workers,
        "simulated_s_each": sc.duration,
        "wall_s": wall,
        "realisations_per_s": args.realisations / wall,
        "median_realisation_s": statistics.median(per),
        "diverged": sum(1 for r in records.values() if not r["judged"]),
    }
    out["ratio"] = wall / out["reference_wall_s"]
    out["within_1_5x"] = out["ratio"] <= 1.5
    out["within_30_s"] = wall <= 30.0
    out["peak_rss_worker_MB"] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    out["peak_rss_parent_MB"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out["loadavg_end"] = os.getloadavg()[0]
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
