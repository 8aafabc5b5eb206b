"""Time the irregular-sea motion table (decktow.sea) and print JSON.

    python benchmarks/bench_sea.py [--repeat 7] [--duration 600] [--dt 0.002] [--components 300]

For each case: building the components (spectrum, RAO interpolation, random numbers) and the
(n, 12) table at dt (n = duration / dt + 1; 600 s at 2 ms = RK4 half-steps of a 4 ms step is
300,001 rows), as min and median over --repeat runs in this process, with the interpolation ratio
R (rows per exact node). Also the direct sums (every row summed over all components, the
reference) once, and motion_at for 50 Hz output times. Target: table < 0.2 s.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import platform
import statistics
import time

import numpy as np

from decktow.sea import jonswap, load_rao
from decktow.sea import synthesis as Y

CASES = [  # name, ship, heading, speed, spreading
    ("supply-bow-quartering", "supply", 150.0, 0.0, 0.0),
    ("supply-spread", "supply", 120.0, 0.0, 2.0),
    ("s175-head-10ms", "s175", 180.0, 10.28889, 0.0),
    ("s175-following-10ms", "s175", 30.0, 10.28889, 0.0),
]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--dt", type=float, default=0.002)
    ap.add_argument("--components", type=int, default=300)
    a = ap.parse_args()
    n = int(round(a.duration / a.dt)) + 1
    sea = functools.partial(jonswap, hs=3.5, tp=9.0, gamma=3.3)
    out = {
        "rows": n,
        "dt_s": a.dt,
        "components": a.components,
        "host": platform.node(),
        "cpus": os.cpu_count(),
        "loadavg_1min": os.getloadavg()[0],
        "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "cases": {},
    }
    raos = {s: load_rao(s) for s in ("supply", "s175")}
    for name, ship, beta, u, s in CASES:
        rao = raos[ship]
        comp_t, table_t, total_t = [], [], []
        for rep in range(a.repeat + 1):
            t0 = time.perf_counter()
            comp = Y.sea_components(sea, rao, beta, u, s, seed=rep, components=a.components)
            t1 = time.perf_counter()
            T = Y.table_from_components(comp, 0.0, a.dt, n)
            t2 = time.perf_counter()
            if rep:  # the first is a warm-up
                comp_t.append(t1 - t0)
                table_t.append(t2 - t1)
                total_t.append(t2 - t0)
        assert T.shape == (n, 12)
        t0 = time.perf_counter()
        D = Y.table_from_components(comp, 0.0, a.dt, n, method="direct")
        direct = time.perf_counter() - t0
        scale = np.abs(comp.response).sum(axis=0)
        t_out = np.arange(0.0, a.duration + 1e-9, 0.02)
        t0 = time.perf_counter()
        Y.acceleration_at(comp, t_out)
        acc = time.perf_counter() - t0
        out["cases"][name] = {
            "interpolation_ratio_R": Y.hermite_ratio(comp, a.dt, n),
            "components_s": {"min": min(comp_t), "median": statistics.median(comp_t)},
            "table_s": {"min": min(table_t), "median": statistics.median(table_t)},
            "components_plus_table_s": {"min": min(total_t), "median": statistics.median(total_t)},
            "direct_sums_s": direct,
            "max_abs_table_minus_direct_over_sum_abs_A": float((np.abs(T[:, :6] - D[:, :6]).max(axis=0) / scale).max()),
            "acceleration_at_50Hz_s": acc,
        }
    out["loadavg_1min_end"] = os.getloadavg()[0]
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
