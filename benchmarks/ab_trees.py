"""Kernel time of two decktow source trees (e.g. two commits), timed in turn: prints JSON.

    python benchmarks/ab_trees.py SRC_A SRC_B [--scenario three-winch] [--rounds 20] [--runs 3] [--cpu 1]
    python benchmarks/ab_trees.py src src,NUMBA_OPT=max,NUMBA_CACHE_DIR=/tmp/optmax   # a numba setting

Each SRC is a folder holding a ``decktow`` package (``git worktree add --detach /tmp/old <commit>``,
then ``/tmp/old/src``), optionally followed by ``,NAME=VALUE`` environment settings for its process
(a numba setting needs its own ``NUMBA_CACHE_DIR``: numba's cache does not key on every setting).
One persistent process per tree (``PYTHONPATH=SRC``, pinned to ``--cpu`` with
``taskset`` where it exists) compiles the scenario with its own code, runs its kernel once (compiling or
loading it), then, round after round and in alternating order, runs it ``--runs`` times and reports the
fastest. The host's drift hits both trees alike, as in ``ab_kernel.py``; unlike it, the trees may differ
in everything (model compiler, array layout, contract), so any two commits compare. ``ratio`` is B / A
per round: its median and interquartile range. ``same_final_state`` compares the kernels' last samples
of the state (only meaningful when both trees compute the same physics).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys

_SERVER = r"""
import hashlib, sys, time
import numpy as np
import decktow
from decktow.model.compile import compile_model
from decktow.simulate import run_kernel

model = compile_model(decktow.load_scenario(sys.argv[1]))
rec, rec_state, ns = run_kernel(model)[:3]
digest = hashlib.sha256(np.ascontiguousarray(rec_state[ns - 1]).tobytes()).hexdigest()[:16]
print("ready", digest, decktow.__file__, flush=True)
for line in sys.stdin:
    best = float("inf")
    for _ in range(int(line)):
        t0 = time.perf_counter()
        run_kernel(model)
        best = min(best, time.perf_counter() - t0)
    print(best, flush=True)
"""


def _start(spec: str, scenario: str, cpu: int | None) -> subprocess.Popen:
    src, *settings = spec.split(",")
    env = dict(os.environ, PYTHONPATH=os.path.abspath(src))
    env.update(kv.split("=", 1) for kv in settings)
    pin = ["taskset", "-c", str(cpu)] if cpu is not None and shutil.which("taskset") else []
    cmd = [*pin, sys.executable, "-c", _SERVER, scenario]
    return subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src_a")
    ap.add_argument("src_b")
    ap.add_argument("--scenario", default="three-winch")
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--runs", type=int, default=3, help="kernel runs per tree and round (the fastest counts)")
    ap.add_argument("--cpu", type=int, default=1, help="pin both processes to this CPU (-1: no pinning)")
    a = ap.parse_args()
    cpu = None if a.cpu < 0 else a.cpu
    procs = [_start(src, a.scenario, cpu) for src in (a.src_a, a.src_b)]
    heads = []
    for p in procs:
        line = p.stdout.readline().split()
        if not line or line[0] != "ready":
            raise SystemExit(f"a tree's server did not start (exit {p.wait()})")
        heads.append(line)
    times: list[list[float]] = [[], []]
    for r in range(a.rounds):
        for i in (0, 1) if r % 2 == 0 else (1, 0):
            procs[i].stdin.write(f"{a.runs}\n")
            procs[i].stdin.flush()
            times[i].append(float(procs[i].stdout.readline()))
    for p in procs:
        p.stdin.close()
        p.wait()
    ratios = [b / x for x, b in zip(times[0], times[1], strict=True)]
    q = statistics.quantiles(ratios, n=4) if len(ratios) > 1 else [ratios[0]] * 3
    out = {
        "scenario": a.scenario,
        "rounds": a.rounds,
        "trees": [
            {
                "src": src,
                "package": head[2],
                "median_run_s": statistics.median(t),
                "best_run_s": min(t),
            }
            for src, head, t in zip((a.src_a, a.src_b), heads, times, strict=True)
        ],
        "ratio_b_over_a_median": round(statistics.median(ratios), 4),
        "ratio_iqr": [round(q[0], 4), round(q[2], 4)],
        "same_final_state": heads[0][1] == heads[1][1],
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
