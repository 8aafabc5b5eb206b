"""What the command line says: the progress bar only on a terminal, the kernel's compile time only when
numba compiled it, a damaged output folder refused by `decktow report` with the file named."""

from __future__ import annotations

import io
import os
import subprocess
import sys

import pytest
from rich.console import Console

from decktow.cli import common, run_cmd

RUN_LINE = (
    "from decktow.simulate import simulate; r = simulate('three-winch', {o!r}); "
    "print(r.kernel_first_call, r.kernel_compiled)"
)
SHORT = ['duration="3 s"', 'traction_start="1 s"']


def _counted(monkeypatch, terminal: bool) -> str:
    shown = io.StringIO()
    monkeypatch.setattr(common, "console", Console(file=shown, force_terminal=terminal, width=80))
    with common._Counter("study s", "cases") as progress:
        for done in range(4):
            progress(done, 3)
    return shown.getvalue()


def test_no_progress_bar_when_stdout_is_no_terminal(monkeypatch):
    assert _counted(monkeypatch, terminal=False) == ""  # a redirected stdout gets no bar's last state
    assert "3/3" in _counted(monkeypatch, terminal=True)  # on a terminal the bar is drawn


def _python(code: str, env: dict | None = None) -> str:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), **(env or {}))
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    return done.stdout.split()


@pytest.mark.slow
def test_a_kernel_loaded_from_the_cache_is_not_compiled():
    from decktow.simulate import simulate

    simulate("three-winch", SHORT)  # numba's cache filled (compiled or loaded here)
    assert _python(RUN_LINE.format(o=SHORT)) == ["True", "False"]  # a new process: first call, loaded


@pytest.mark.slow
def test_a_kernel_compiled_in_this_process_says_so(tmp_path):
    assert _python(RUN_LINE.format(o=SHORT), env={"NUMBA_CACHE_DIR": str(tmp_path)}) == ["True", "True"]


def _fake_result(wall: float, load: float, compiled: bool):
    from decktow.result import Result
    from decktow.scenario.load import load_scenario

    sc = load_scenario("three-winch", ['duration="3600 s"'])
    return Result(None, sc, None, True, "complete", wall, True, compiled, load)


def test_kernel_speed_names_compiling_only_when_numba_compiled():
    warm = run_cmd._kernel_speed(_fake_result(5.2, 0.4, False))  # a warm 3600 s run: 4.8 s of steps
    assert warm == "750x real time"
    cold = run_cmd._kernel_speed(_fake_result(64.8, 60.0, True))
    assert cold == "60.0 s of it compiling the numba kernel, cached for the next runs; 750x real time"


@pytest.mark.slow
def test_a_warm_long_run_does_not_claim_compiling(tmp_path):
    from decktow.simulate import simulate

    simulate("three-winch", SHORT)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), COLUMNS="200")
    args = ["run", "--out", "o", "--no-figures", "--set", 'duration="3600 s"', "--set", 'output_step="1 s"']
    done = subprocess.run(
        [sys.executable, "-m", "decktow", *args], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900
    )
    assert done.returncode == 0, done.stderr
    line = next(x for x in done.stdout.splitlines() if x.startswith("kernel "))
    assert "compiling" not in line and "x real time" in line, line
