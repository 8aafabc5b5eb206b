"""CPU time of each figure of a run, drawn and saved in this process: prints JSON.

    python benchmarks/bench_figures.py [--scenario three-winch] [--repeat 2] [--dpi 100]

The scenario is simulated once; then every figure ``decktow run`` writes for it is built and saved
(``decktow.plots.figures.save_figure``, into a temporary folder) --repeat rounds in turn, in this one process,
matplotlib imported before the first round. Printed: for each figure the build and the save CPU time
(``process_time``) of its best round, the total of the best rounds, the first round's total (a first figure
pays matplotlib's font and text caches), the rounds, the dpi, the CPU model and count and the date (UTC).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import tempfile
import time
from pathlib import Path

from bench_commands import _cpu_model  # this folder's: the same machine line in every benchmark


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="three-winch", help="preset or TOML file")
    ap.add_argument("--repeat", type=int, default=2, help="rounds over every figure")
    ap.add_argument("--dpi", type=float, default=None, help="[dots per inch]; decktow default if not given")
    args = ap.parse_args()

    import matplotlib.pyplot  # noqa: F401  (its import is not a figure's)

    import decktow
    from decktow.plots import figures as F

    ds = decktow.simulate(decktow.load_scenario(args.scenario)).data
    plan = [(name, build) for name, available, build in F._plan(ds) if available]
    rounds: list[dict[str, tuple[float, float]]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeat):
            one = {}
            for name, build in plan:
                t0 = time.process_time()
                fig = build()
                t1 = time.process_time()
                F.save_figure(fig, Path(tmp) / name, args.dpi)
                one[name] = (t1 - t0, time.process_time() - t1)
            rounds.append(one)
    best = {name: min(rounds, key=lambda r, n=name: sum(r[n]))[name] for name, _ in plan}
    print(
        json.dumps(
            {
                "scenario": args.scenario,
                "rounds": args.repeat,
                "dpi": args.dpi if args.dpi is not None else F.DPI,
                "figures": {n: {"build_s": round(b, 4), "save_s": round(s, 4)} for n, (b, s) in best.items()},
                "count": len(plan),
                "total_best_s": round(sum(b + s for b, s in best.values()), 3),
                "first_round_s": round(sum(b + s for b, s in rounds[0].values()), 3),
                "cpu": _cpu_model(),
                "cpu_count": os.cpu_count(),
                "date_utc": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M"),
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
