"""Where the right-hand side's time goes, by cumulative ablation: prints JSON.

    python benchmarks/profile_rhs.py [--scenario rod-traction] [--rounds 3] [--cpu 1]

numba code has no line profiler, so this measures by removing parts: it copies the package to a
temporary folder once per step, switches off one more section of ``physics/system.py`` in each
copy (the stage calls of ``rhs``: path followers, winches, drives, tow bars, tie-downs, hard points,
tip-over margins, gears, strut accelerations, body solves, ship, bodies, in that order, each on top of
the previous), and times ``rhs`` alone in a numba loop (200,000 calls at the state a third into the
complete kernel's run, best of 15) in a fresh process pinned to one CPU (``--cpu``, Linux
``taskset``); ``--steps K`` stops the ladder after its first K steps (each costs a cold compile).
The cost of a section is the drop when it is removed. The ablated copies compute
nonsense: only their timing means something.

Notes on reading the numbers:
- the harness advances t on every call, so the ship's trigonometry is never served from its cache;
  in RK4 half the stages hit the cache, so the ship's share of a real run is about half of its row;
- this VM's speed drifts with its neighbours' load by up to 2x over minutes: compare rows of one
  round, not rounds of different days. Each round runs all steps back to back.
- removing code changes what LLVM does with the rest: a negative or implausible row (seen late in the
  ladder of the winch baseline, after its solve) is a compiler effect, not a cost; the early rows
  are the reliable ones, and the gear row is measured on top of a complete rest;
- the section patterns are exact source lines; if ``system.py`` changes, a step whose pattern is
  missing stops the script with its name.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"


# (step name, exact text in physics/system.py, replacement): cumulative. rhs calls one stage function
# per element kind (physics/<kind>.py); a step skips one call behind a constant ``if False:`` (numba
# prunes it) and gives its result the value of "nothing found".
def _skip(call: str, result: str | None = None) -> tuple[str, str]:
    if result is None:
        return f"    {call}(", f"    if False: {call}("
    return f"    {result} = {call}(", f"    {result} = -1\n    if False: {call}("


STEPS = [
    ("path followers", *_skip("path_stage")),
    ("winches (rope, capstan, drum, PID)", *_skip("winch_stage")),
    ("drives (PID)", *_skip("drive_stage")),
    ("tow bars", *_skip("towbar_stage")),
    ("tie-downs", *_skip("tiedown_stage")),
    ("hard points", *_skip("hardpoint_stage", "struck")),
    ("tip-over margins", *_skip("tipover_stage", "tipped")),
    ("gears (strut, tire, wheel)", *_skip("gear_stage", "tire")),
    ("strut accelerations", *_skip("strut_stage")),
    ("body solves (6x6 LDL^T)", *_skip("solve_stage", "body")),
    (
        "ship kinematics (no cache hit)",
        "ship_state_cached(m.ship, m.ship_table, t, work.ship_cache)",
        "ship_state_cached(m.ship, m.ship_table, 0.0, work.ship_cache)",  # always served from its cache
    ),
    ("body stage (pose, weight, wind, system init)", *_skip("body_stage")),
]

# the state of every step: a third into the run of the complete kernel (the ablated ones run nonsense,
# and compiling rk4 for each of them doubled the time of a step)
STATE = r"""
import sys, numpy as np, decktow
from decktow.model import compile_model
from decktow.simulate import run_kernel

rec, rs, ns, st, el, ts = run_kernel(compile_model(decktow.load_scenario(sys.argv[1])))
np.save(sys.argv[2], rs[ns // 3])
"""

HARNESS = r"""
import sys, time, numpy as np, decktow
from numba import njit
from decktow.model import compile_model
from decktow.simulate import allocate
from decktow.physics.system import rhs

@njit(cache=False)
def loop(n, y, dy, model, work, out):
    acc = 0.0
    for i in range(n):
        rhs(10.0 + i * 1e-6, y, dy, model, work, out, False, False)
        acc += dy[0]
    return acc

m = compile_model(decktow.load_scenario(sys.argv[1]))
y = np.load(sys.argv[2])
dy = np.zeros_like(y)
work, out, _, _ = allocate(m)
loop(10, y, dy, m.arrays, work, out)
best = 1e9
for _ in range(15):
    t0 = time.process_time()
    loop(200000, y, dy, m.arrays, work, out)
    best = min(best, time.process_time() - t0)
print(best / 200000 * 1e9)
"""


def _copies(root: Path, steps: int) -> list[tuple[str, Path]]:
    text = (SRC / "decktow" / "physics" / "system.py").read_text()
    out = []
    for k, (name, old, new) in enumerate([("full rhs", "", "")] + STEPS[:steps]):
        if old:
            if old not in text:
                raise SystemExit(f"profile_rhs: the pattern of step {name!r} is not in physics/system.py any more")
            text = text.replace(old, new, 1)
        dst = root / f"step{k}"
        shutil.copytree(SRC / "decktow", dst / "decktow", ignore=shutil.ignore_patterns("__pycache__", "*.nb?"))
        (dst / "decktow" / "physics" / "system.py").write_text(text)
        out.append((name, dst))
    return out


def _state(scenario: str, root: Path) -> Path:
    """Save the state a third into the scenario's run of the complete kernel (``SRC``) to an .npy."""
    dst = root / "state.npy"
    env = dict(os.environ, PYTHONPATH=str(SRC), NUMBA_CACHE_DIR=str(root / "cache-state"))
    subprocess.run([sys.executable, "-c", STATE, scenario, str(dst)], env=env, check=True)
    return dst


def _time(path: Path, scenario: str, cpu: int | None, cache: Path, state: Path) -> float:
    cmd = [sys.executable, "-c", HARNESS, scenario, str(state)]
    if cpu is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(cpu)] + cmd
    env = dict(os.environ, PYTHONPATH=str(path), NUMBA_CACHE_DIR=str(cache))
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    return float(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="rod-traction")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cpu", type=int, default=1, help="CPU to pin to (-1: no pinning)")
    ap.add_argument("--steps", type=int, default=len(STEPS), help="ladder steps to run (from the first)")
    args = ap.parse_args()
    cpu = None if args.cpu < 0 else args.cpu
    with tempfile.TemporaryDirectory() as tmp:
        copies = _copies(Path(tmp), args.steps)
        state = _state(args.scenario, Path(tmp))
        rounds = []
        for _ in range(args.rounds):
            rounds.append(
                [_time(p, args.scenario, cpu, Path(tmp) / f"cache{k}", state) for k, (_, p) in enumerate(copies)]
            )
    best = [min(r[k] for r in rounds) for k in range(len(copies))]
    rows = [{"section": copies[k][0], "ns_per_rhs": round(best[k - 1] - best[k], 1)} for k in range(1, len(copies))]
    rows.append({"section": "rest (call, unpacking, harness loop)", "ns_per_rhs": round(best[-1], 1)})
    print(
        json.dumps(
            {
                "scenario": args.scenario,
                "full_rhs_ns": round(best[0], 1),
                "sections": rows,
                "rounds_ns": [[round(x, 1) for x in r] for r in rounds],
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
