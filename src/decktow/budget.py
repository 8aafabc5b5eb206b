"""Work and memory budget of a run, checked before anything runs; size limits of input files; the
CPUs a process may use (:func:`available_cpus`, which sizes every worker pool).

A run needs ``nsteps`` RK4 steps and sample buffers of ``nsamples x bytes per sample``; both are known
from the model before the first step. :func:`run_problems` compares them with the limits:

* memory: ``--max-memory`` / ``DECKTOW_MAX_MEMORY``, a size (``"4 GB"``, ``"512 MiB"``, bytes) or a
  percentage of the memory available now (``"50%"``, the default; ``/proc/meminfo`` MemAvailable, else
  ``os.sysconf``). The estimate is the sample buffers times :data:`PEAK_FACTOR` (the Dataset built
  from them and the NetCDF write hold copies);
* steps: ``--max-steps`` / ``DECKTOW_MAX_STEPS`` (default :data:`DEFAULT_MAX_STEPS`);
* scenario and study files: ``DECKTOW_MAX_SCENARIO_SIZE`` (default 10 MB).

This module imports nothing else from decktow: the scenario loader and simulate both use it.
"""

from __future__ import annotations

import math
import os
import re

__all__ = [
    "parse_bytes",
    "format_bytes",
    "available_memory",
    "available_cpus",
    "cgroup_cpu_quota",
    "memory_limit",
    "steps_limit",
    "max_scenario_bytes",
    "run_problems",
]

ENV_MEMORY, ENV_STEPS, ENV_FILE = "DECKTOW_MAX_MEMORY", "DECKTOW_MAX_STEPS", "DECKTOW_MAX_SCENARIO_SIZE"
DEFAULT_MEMORY = "50%"  # of the memory available when the run starts
DEFAULT_MAX_STEPS = 100_000_000  # about 5 min at 3 us a step (2-core AMD EPYC, 2026-12); the baseline has 11,250
DEFAULT_MAX_SCENARIO_BYTES = 10_000_000  # a scenario file has a few kB
# a run's peak memory above the process's own / its sample buffers: 1.36 (three-winch) and 1.43
# (rod-traction) measured on 1 h runs, simulate and to_files without figures (the Dataset copies the samples)
PEAK_FACTOR = 1.5

_UNITS = {
    "": 1,
    "b": 1,
    "kb": 10**3,
    "mb": 10**6,
    "gb": 10**9,
    "tb": 10**12,
    "k": 10**3,
    "m": 10**6,
    "g": 10**9,
    "t": 10**12,
    "kib": 2**10,
    "mib": 2**20,
    "gib": 2**30,
    "tib": 2**40,
}


def parse_bytes(text: str | int | float, what: str, *, percent_of: int | None = None) -> int:
    """``"10 MB"``, ``"1.5 GiB"``, ``"2e9"`` [bytes] or, with ``percent_of``, ``"50%"`` of it -> bytes.

    Raises ValueError naming ``what``, the value and the rule.
    """
    s = str(text).strip()
    m = re.fullmatch(r"([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([A-Za-z]*|%)", s)
    unit = m.group(2).lower() if m else None
    if m and unit == "%" and percent_of is not None and 0 < float(m.group(1)) <= 100:
        return int(percent_of * float(m.group(1)) / 100)
    if m and unit in _UNITS and math.isfinite(float(m.group(1))) and float(m.group(1)) > 0:
        return int(float(m.group(1)) * _UNITS[unit])
    rule = "a size > 0 such as 4 GB, 512 MiB or a number of bytes" + (
        ", or a percentage of the available memory such as 50%" if percent_of is not None else ""
    )
    raise ValueError(f"{what} = {s!r}: the rule is {rule}")


def format_bytes(n: float) -> str:
    """Bytes as text with a decimal prefix: 1.2 GB."""
    for unit, k in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if abs(n) >= k:
            return f"{n / k:.4g} {unit}"
    return f"{int(n)} B"


def available_memory() -> int:
    """Memory available to new allocations now [bytes]: /proc/meminfo MemAvailable, else the free
    physical pages (os.sysconf); 0 when neither is known."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 0


def available_cpus(cgroup_root: str = "/sys/fs/cgroup", self_cgroup: str = "/proc/self/cgroup") -> int:
    """The CPUs this process can use: the CPUs of its affinity mask (``taskset``, the cpuset of a
    container or of a batch job's allocation), fewer when a cgroup CPU quota (``docker --cpus``,
    Kubernetes limits) allows fewer (the quota in CPUs, rounded up); ``os.cpu_count()`` where neither is
    known. ``os.cpu_count()`` counts the machine's CPUs, so that worker pools sized by it oversubscribe
    a limited process."""
    try:
        n = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # no affinity on this platform
        n = os.cpu_count() or 1
    quota = cgroup_cpu_quota(cgroup_root, self_cgroup)
    if quota is not None:
        n = min(n, math.ceil(quota))
    return max(1, n)


def cgroup_cpu_quota(cgroup_root: str = "/sys/fs/cgroup", self_cgroup: str = "/proc/self/cgroup") -> float | None:
    """This process's cgroup CPU limit [CPUs]: the smallest ``quota / period`` of its cgroup and the
    cgroups above it that it sees (those inside its cgroup namespace, a container's own and below; cgroup
    v2 ``cpu.max``; v1 ``cpu.cfs_quota_us`` and ``cpu.cfs_period_us`` of the ``cpu`` controller); None when
    no limit is set or none can be read."""
    try:
        lines = open(self_cgroup, encoding="utf-8").read().splitlines()
    except (OSError, ValueError):  # a cgroup's name need not be UTF-8
        return None
    limits = []
    for line in lines:
        hierarchy, _, rest = line.partition(":")
        controllers, _, path = rest.partition(":")
        if hierarchy == "0" and controllers == "":
            folder, files = cgroup_root, ("cpu.max",)
        elif "cpu" in controllers.split(","):
            folder, files = os.path.join(cgroup_root, controllers), ("cpu.cfs_quota_us", "cpu.cfs_period_us")
            if not os.path.isdir(folder):  # mounted as cpu,cpuacct with cpu a link to it, or only cpu
                folder = os.path.join(cgroup_root, "cpu")
        else:
            continue
        parts = [p for p in path.strip().split("/") if p]
        for depth in range(len(parts), -1, -1):  # the limits of the cgroups above apply too
            limit = _cpu_limit(os.path.join(folder, *parts[:depth]), files)
            if limit is not None:
                limits.append(limit)
    return min(limits) if limits else None


def _cpu_limit(folder: str, files: tuple[str, ...]) -> float | None:
    """quota / period of one cgroup folder, None for no limit (``max``, -1) or a file that is not there."""
    try:
        if len(files) == 1:  # v2: "<quota> <period>" or "max <period>"
            quota, period = open(os.path.join(folder, files[0]), encoding="utf-8").read().split()[:2]
        else:
            quota, period = (open(os.path.join(folder, f), encoding="utf-8").read().strip() for f in files)
        if quota == "max" or int(quota) <= 0 or int(period) <= 0:
            return None
        return int(quota) / int(period)
    except (OSError, ValueError):
        return None


def memory_limit(given: str | None = None) -> tuple[int, str]:
    """The memory limit [bytes] and where it came from: ``given`` (--max-memory), else
    DECKTOW_MAX_MEMORY, else 50 % of the available memory."""
    text, source = given, "--max-memory"
    if text is None:
        text, source = os.environ.get(ENV_MEMORY), ENV_MEMORY
    if text is None:
        text, source = DEFAULT_MEMORY, "the default"
    avail = available_memory()
    if str(text).strip().endswith("%"):
        source += f", {str(text).strip()} of the {format_bytes(avail)} available"
    return parse_bytes(text, source.split(",")[0], percent_of=avail or None), source


def steps_limit(given: int | str | None = None) -> tuple[int, str]:
    """The step limit and where it came from: ``given`` (--max-steps), else DECKTOW_MAX_STEPS, else
    :data:`DEFAULT_MAX_STEPS`."""
    text, source = given, "--max-steps"
    if text is None:
        text, source = os.environ.get(ENV_STEPS), ENV_STEPS
    if text is None:
        return DEFAULT_MAX_STEPS, "the default"
    try:
        value = float(str(text).strip())
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 1):
        raise ValueError(f"{source} = {str(text)!r}: the rule is a number of steps >= 1 (such as 1e9)")
    return int(value), source


def max_scenario_bytes() -> int:
    """Largest scenario or study file read [bytes]: DECKTOW_MAX_SCENARIO_SIZE, default 10 MB."""
    text = os.environ.get(ENV_FILE)
    return DEFAULT_MAX_SCENARIO_BYTES if text is None else parse_bytes(text, ENV_FILE)


_HOW = "a shorter duration, a longer time_step or output_step, or a higher limit"


def _count(n: float) -> str:
    """A step count as read: 11,250 or 250,000,000 (whole numbers with separators), 1.5e+12 beyond."""
    return f"{n:,.0f}" if abs(n) < 1e12 and float(n).is_integer() else f"{n:.4g}"


def run_problems(
    *, nsteps: int, nsamples: int, sample_bytes: int, dt: float, max_memory=None, max_steps=None, fixed_bytes: int = 0
) -> list[str]:
    """The budget's refusals of a run (empty: within budget).

    Parameters
    ----------
    nsteps, nsamples : int
        RK4 steps and output samples of the run.
    sample_bytes : int
        Bytes of one sample of every output buffer and the state [bytes].
    fixed_bytes : int
        Memory the run holds whatever its samples: the model's arrays, e.g. an irregular sea's motion
        table (12 floats per RK4 half step) [bytes].
    dt : float
        Time step [s], for the message.
    max_memory, max_steps : str or None
        The CLI's --max-memory and --max-steps (None: environment, then defaults).
    """
    problems = []
    mem, mem_source = memory_limit(max_memory)
    steps, steps_source = steps_limit(max_steps)
    need = PEAK_FACTOR * nsamples * sample_bytes + fixed_bytes
    if need > mem:
        fixed = f" + {format_bytes(fixed_bytes)} of model arrays" if fixed_bytes >= 10**6 else ""
        problems.append(
            f"memory: the run needs about {format_bytes(need)} ({nsamples:,} output samples x "
            f"{format_bytes(sample_bytes)}, x {PEAK_FACTOR:g} for the results built from them{fixed}), more than "
            f"the limit {format_bytes(mem)} ({mem_source}); the rule is {_HOW} "
            f"(--max-memory SIZE or {ENV_MEMORY}, e.g. 8 GB or 80%)"
        )
    if nsteps > steps:
        problems.append(
            f"work: the run needs {_count(nsteps)} RK4 steps (time_step = {dt * 1e3:.4g} ms), more than the limit "
            f"{_count(steps)} steps ({steps_source}); the rule is {_HOW} (--max-steps N or {ENV_STEPS})"
        )
    return problems
