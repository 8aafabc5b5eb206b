"""The everyday commands import nothing heavy: ``decktow --version``, ``--help``, ``presets``, ``studies`` and
a command's ``--help`` answer without numpy, xarray, matplotlib, numba or pandas (each costs a user a
fraction of a second to seconds before anything happens). Each command runs in a fresh interpreter (the
decktow under test), which reports the modules it imported when it exits."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import decktow

HEAVY = ("numpy", "xarray", "matplotlib", "numba", "pandas", "scipy")
PROBE = """
import atexit, json, sys
HEAVY = {heavy!r}
def _report():
    with open({path!r}, "w", encoding="utf-8") as f:
        json.dump(sorted(m for m in HEAVY if m in sys.modules), f)
atexit.register(_report)
from decktow.cli import main
sys.argv = ["decktow", *{args!r}]
main()
"""
COMMANDS = [["--version"], ["--help"], ["presets"], ["studies"], ["run", "--help"], ["study", "--help"]]


def _heavy_imports(args: list[str], tmp_path) -> tuple[list[str], str]:
    """The heavy modules the command ``decktow ARGS`` imported, and its stdout."""
    path = tmp_path / "modules.json"
    code = PROBE.format(heavy=HEAVY, path=str(path), args=list(args))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), COLUMNS="100")
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-3000:]
    return json.loads(path.read_text(encoding="utf-8")), res.stdout


@pytest.mark.parametrize("args", COMMANDS, ids=" ".join)
def test_everyday_commands_import_nothing_heavy(args, tmp_path):
    heavy, out = _heavy_imports(args, tmp_path)
    assert heavy == [], f"decktow {' '.join(args)} imported {heavy}"
    assert out.strip()


def test_version_answers_with_the_version(tmp_path):
    heavy, out = _heavy_imports(["--version"], tmp_path)
    assert out.strip() == f"decktow {decktow.__version__}"


def test_presets_lists_every_preset(tmp_path):
    from decktow.scenario.load import preset_names

    _, out = _heavy_imports(["presets"], tmp_path)
    assert all(name in out for name in preset_names())


@pytest.mark.slow
def test_the_probe_sees_a_heavy_import(tmp_path):
    """The probe itself: a command that imports numpy (show loads a scenario) is reported."""
    heavy, _ = _heavy_imports(["show", "three-winch"], tmp_path)
    assert "numpy" in heavy


@pytest.mark.slow
def test_the_public_face_is_imported_on_first_use():
    code = (
        "import sys, decktow; assert 'numpy' not in sys.modules; import decktow.simulate; "
        "assert callable(decktow.simulate) and decktow.simulate.__name__ == 'simulate'; "
        "print(decktow.Result.__name__, decktow.load_scenario.__name__, decktow.read_summary.__name__)"
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-3000:]
    assert res.stdout.split() == ["Result", "load_scenario", "read_summary"]
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        decktow.nope  # noqa: B018
