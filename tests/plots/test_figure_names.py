"""The figure names a run claims before it simulates (decktow.plots.names, without matplotlib) are the
names the figure plans draw, and reaching them imports no matplotlib."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import xarray as xr

from decktow.plots import figures as F
from decktow.plots import names as N
from decktow.plots.render import figure_names


def test_the_names_are_the_plans_names():
    empty = xr.Dataset()
    assert tuple(name for name, _, _ in F._paper_plan(empty)) == N.WINCH_PAPER
    assert tuple(name for name, _, _ in F._rod_plan(empty)) == N.ROD_PAPER
    plans = (F._paper_plan(empty), F._rod_plan(empty), F._declared_plan(empty))
    assert N.figure_names() == sorted({name for plan in plans for name, _, _ in plan}) == figure_names()


def test_the_names_and_the_limits_import_no_matplotlib():
    code = (
        "import json, sys; import decktow.plots.names as n, decktow.plots.limits; n.figure_names(); "
        "from decktow.result import run_files; run_files(True); print(json.dumps('matplotlib' in sys.modules))"
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert json.loads(res.stdout) is False
