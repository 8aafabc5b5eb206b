"""The CPUs a process may use, which size every worker pool: its affinity mask and its cgroup CPU
quota (v2 ``cpu.max``, v1 ``cpu.cfs_quota_us``), not the machine's CPU count."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from decktow import budget
from decktow.budget import available_cpus, cgroup_cpu_quota
from decktow.plots import names


def _tree(tmp_path, self_cgroup: str, files: dict[str, str]):
    (tmp_path / "self").write_text(self_cgroup)
    for rel, text in files.items():
        path = tmp_path / "fs" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return str(tmp_path / "fs"), str(tmp_path / "self")


def test_a_v2_quota_of_its_cgroup_or_one_above_it_limits_the_cpus(tmp_path, monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(8)))
    root, self_cg = _tree(tmp_path, "0::/job/step\n", {"job/step/cpu.max": "150000 100000\n", "cpu.max": "max 100000"})
    assert cgroup_cpu_quota(root, self_cg) == 1.5
    assert available_cpus(root, self_cg) == 2  # 1.5 CPUs of time: rounded up
    (tmp_path / "fs" / "job" / "cpu.max").write_text("50000 100000\n")  # the job's limit applies to its step
    assert cgroup_cpu_quota(root, self_cg) == 0.5 and available_cpus(root, self_cg) == 1


def test_a_v1_cpu_controller_quota_limits_the_cpus(tmp_path, monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(8)))
    files = {"cpu,cpuacct/x/cpu.cfs_quota_us": "300000\n", "cpu,cpuacct/x/cpu.cfs_period_us": "100000\n"}
    root, self_cg = _tree(tmp_path, "5:memory:/x\n4:cpu,cpuacct:/x\n", files)
    assert cgroup_cpu_quota(root, self_cg) == 3.0 and available_cpus(root, self_cg) == 3


@pytest.mark.parametrize(
    ("self_cgroup", "files"),
    [
        ("0::/\n", {"cpu.max": "max 100000\n"}),  # no limit
        ("4:cpu:/x\n", {"cpu/x/cpu.cfs_quota_us": "-1\n", "cpu/x/cpu.cfs_period_us": "100000\n"}),
        ("0::/gone\n", {}),  # nothing to read
        ("0::/\n", {"cpu.max": "garbage\n"}),
    ],
)
def test_no_limit_or_none_readable_leaves_the_affinity(tmp_path, monkeypatch, self_cgroup, files):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2})
    root, self_cg = _tree(tmp_path, self_cgroup, files)
    assert cgroup_cpu_quota(root, self_cg) is None
    assert available_cpus(root, self_cg) == 3


def test_a_cgroup_name_that_is_not_utf8_is_no_limit(tmp_path, monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1})
    (tmp_path / "self").write_bytes(b"0::/caf\xe9\n")
    assert cgroup_cpu_quota(str(tmp_path), str(tmp_path / "self")) is None
    assert available_cpus(str(tmp_path), str(tmp_path / "self")) == 2


def test_without_an_affinity_call_the_cpu_count_is_used(tmp_path, monkeypatch):
    monkeypatch.delattr(os, "sched_getaffinity")
    monkeypatch.setattr(os, "cpu_count", lambda: 6)
    assert available_cpus(str(tmp_path), str(tmp_path / "none")) == 6


@pytest.mark.skipif(shutil.which("taskset") is None or len(os.sched_getaffinity(0)) < 2, reason="needs taskset, 2 CPUs")
def test_a_process_pinned_to_one_cpu_counts_one():
    cpu = min(os.sched_getaffinity(0))
    code = "from decktow.batch import available_cpus; from decktow.plots.names import figure_renderers;"
    code += "print(available_cpus(), figure_renderers())"
    out = subprocess.run(["taskset", "-c", str(cpu), sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["1", "1"]  # a run pinned to one CPU draws its figures in this process


def test_figure_renderers_one_per_cpu_up_to_the_cap(monkeypatch):
    monkeypatch.setattr(budget, "available_cpus", lambda: 16)
    assert names.figure_renderers() == names.MAX_RENDERERS == 4
    monkeypatch.setattr(budget, "available_cpus", lambda: 2)
    assert names.figure_renderers() == 2
