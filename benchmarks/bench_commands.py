"""Wall time of the everyday commands against the import floor: prints JSON.

    python benchmarks/bench_commands.py [--scenario three-winch] [--repeat 5]

Each command runs as a fresh process (the interpreter and ``sys.path`` of this script, so the decktow it
imports), round after round in one process, the commands in turn and their order reversed every other
round (a shared machine drifts), so that every command and the floor see the same load. The floor is
``python -c "import numpy, xarray, matplotlib.pyplot"``: what any Python tool that writes a NetCDF file
and a figure pays before it does anything. Timed, best of --repeat each:

- floor_s: the import floor;
- version_s, help_s, presets_s: ``decktow --version``, ``decktow --help``, ``decktow presets``;
- run_s: ``decktow run SCENARIO --out DIR --overwrite`` (the kernel already compiled and cached: one untimed
  run first), files and figures written;
- run_no_figures_s: the same with ``--no-figures``;
- stack_floor_s: numpy, xarray and numba with one small cached kernel loaded and called: the least any
  numba-and-xarray tool pays, whatever it computes (numba's import and the set-up of its CPU target);
- stack_floor_halves_s: its two halves (numpy with the kernel; numpy with xarray) started together, until
  both end: the most a run split into two processes could gain over stack_floor_s;
- stack_floor_figures_s: the stack floor, plus matplotlib drawing and saving 12 one-panel figures of one line each
  (a run of the winch baseline writes 12 figures, most with more panels and lines);
- ratios: each command's best over the floor's best (the goals: --version at most 0.25, run at most 2,
  run --no-figures at most 1.3).

Also the median of each, the CPU time of each (``cpu_s``: the best of the user and system time of the
command and its children, e.g. the figure renderers; on a host shared with other work it drifts far
less than the wall time) and its ratio to the floor's (``cpu_ratios``), the rounds, the scenario, the CPU
model and count, the load average at the start and the end, and the date (UTC).

Every command runs once untimed first, with Python's byte-code cache on (``PYTHONDONTWRITEBYTECODE``
dropped, the cache in the temporary folder), so that each is timed as it runs after ``pip install .``,
which compiles every module: a tree run with byte code off compiles decktow's sources on every start.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FLOOR = "import numpy, xarray, matplotlib.pyplot"
#: the stack's own floor of a run: numpy, xarray and numba with one cached kernel loaded and called (what
#: any numba tool pays before its first step: numba's import and its CPU target's set-up) and, with figures,
#: matplotlib drawing FLOOR_FIGURES one-panel figures of one 4501-sample line each
FLOOR_KERNEL = """
import numpy as np
from numba import njit


@njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
def kernel(y, n):
    for _ in range(n):
        for j in range(y.shape[0]):
            y[j] = y[j] + 1e-3 * np.sin(y[j])
    return y[0]
"""
STACK_FLOOR = "import numpy, xarray, floor_kernel; floor_kernel.kernel(numpy.ones(3), 10)"
#: the stack floor's two halves, started together: what a run split into two processes could overlap at best
HALF_KERNEL = "import numpy, floor_kernel; floor_kernel.kernel(numpy.ones(3), 10)"
HALF_XARRAY = "import numpy, xarray"
FLOOR_FIGURES = 12
STACK_FLOOR_FIGURES = (
    STACK_FLOOR + "; import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt\n"
    "t = numpy.linspace(0, 45, 4501)\n"
    f"for i in range({FLOOR_FIGURES}):\n"
    "    fig, ax = plt.subplots(figsize=(7, 3.5)); ax.plot(t, numpy.sin(t + i), label='a'); ax.legend()\n"
    "    ax.set_xlabel('time [s]'); ax.set_ylabel('force [kN]'); fig.suptitle('figure')\n"
    "    fig.savefig(f'floor{i}.png', dpi=100); plt.close(fig)\n"
)
CLI = "import sys; from decktow.cli import main; sys.argv[0] = 'decktow'; main()"


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _timed(cmd: list, env: dict, cwd: str) -> tuple[float, float]:
    """(wall, CPU) seconds of one command, or of several started together when ``cmd`` is a list of argvs
    (until the last ends): the CPU of the processes and of their children, once all are reaped."""
    cmds = cmd if isinstance(cmd[0], list) else [cmd]
    c0, t0 = _children_cpu(), time.perf_counter()
    procs = [
        subprocess.Popen(c, env=env, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        for c in cmds
    ]
    errs = [p.communicate()[1] for p in procs]
    wall, cpu = time.perf_counter() - t0, _children_cpu() - c0
    for c, p, err in zip(cmds, procs, errs, strict=True):
        if p.returncode != 0:
            raise SystemExit(f"{' '.join(c)} exited {p.returncode}:\n{err[-3000:]}")
    return wall, cpu


def _load() -> list[float]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return []


def commands(scenario: str, out: Path) -> dict[str, list[str]]:
    """The commands timed, each an argv; ``floor`` first."""
    py = [sys.executable, "-c"]
    run = [*py, CLI, "run", scenario, "--out", str(out), "--overwrite", "--quiet"]
    return {
        "floor": [*py, FLOOR],
        "stack_floor": [*py, STACK_FLOOR],
        "stack_floor_halves": [[*py, HALF_KERNEL], [*py, HALF_XARRAY]],
        "stack_floor_figures": [*py, STACK_FLOOR_FIGURES],
        "version": [*py, CLI, "--version"],
        "help": [*py, CLI, "--help"],
        "presets": [*py, CLI, "presets"],
        "run": run,
        "run_no_figures": [*run, "--no-figures"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="three-winch", help="preset or TOML file of the two runs")
    ap.add_argument("--repeat", type=int, default=5, help="rounds; each command runs once a round")
    args = ap.parse_args()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # as after `pip install .`: every module's byte code cached
    scenario = str(Path(args.scenario).resolve()) if Path(args.scenario).is_file() else args.scenario
    load_start = _load()
    with tempfile.TemporaryDirectory() as work:
        cmds = commands(scenario, Path(work) / "out")
        env["PYTHONPYCACHEPREFIX"] = str(Path(work) / "pycache")  # written here, never into a source tree
        (Path(work) / "floor_kernel.py").write_text(FLOOR_KERNEL, encoding="utf-8")
        env["PYTHONPATH"] = os.pathsep.join([work, env["PYTHONPATH"]])
        for cmd in cmds.values():  # byte code and the kernel compiled and cached, the folder made: not timed
            _timed(cmd, env, work)
        times: dict[str, list[float]] = {name: [] for name in cmds}
        cpus: dict[str, list[float]] = {name: [] for name in cmds}
        for r in range(args.repeat):
            order = list(cmds) if r % 2 == 0 else list(reversed(cmds))
            for name in order:
                wall, cpu = _timed(cmds[name], env, work)
                times[name].append(wall)
                cpus[name].append(cpu)
    best = {name: min(t) for name, t in times.items()}
    cpu_best = {name: min(t) for name, t in cpus.items()}
    out = {
        "scenario": args.scenario,
        "rounds": args.repeat,
        "cpu": _cpu_model(),
        "cpu_count": os.cpu_count(),
        "date_utc": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M"),
        **{f"{name}_s": round(b, 3) for name, b in best.items()},
        "median_s": {name: round(statistics.median(t), 3) for name, t in times.items()},
        "ratios": {name: round(best[name] / best["floor"], 3) for name in cmds if name != "floor"},
        "cpu_s": {name: round(c, 3) for name, c in cpu_best.items()},
        "cpu_ratios": {name: round(cpu_best[name] / cpu_best["floor"], 3) for name in cmds if name != "floor"},
        "loadavg_start": load_start,
        "loadavg_end": _load(),
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
