"""Building and writing a Dataset imports no array library the process has not imported (dask, pint), and
xarray still recognises their arrays once they are imported (decktow.xarray_imports).

Each case runs in a fresh interpreter: the test process has imported dask and pint long before."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

CODE = """
import sys
import numpy as np
import xarray as xr
from decktow.analysis.arrays import RunArrays, Var
from decktow.io import write_netcdf
from decktow.xarray_imports import install
LIBS = ("dask", "distributed", "pint")
assert not [m for m in LIBS if m in sys.modules], "imported before the test"
time = np.arange(4.0)
coords = {"time": ("time", time), "axis": ("axis", ["x", "y"])}
ds = RunArrays(time, {"a": Var(("time", "axis"), np.ones((4, 2)), {"units": "m"})}, coords, {}).to_dataset()
write_netcdf(ds, sys.argv[1] + "/a.nc")
back = xr.open_dataset(sys.argv[1] + "/a.nc", engine="h5netcdf").load()
assert back["a"].attrs["units"] == "m" and float(back["a"].sum()) == 8.0
print("imported:", *[m for m in LIBS if m in sys.modules])
assert install() is True
import dask.array as da
from xarray.namedarray.pycompat import is_duck_dask_array
lazy = xr.Dataset({"a": ("time", da.zeros(6, chunks=2))})
assert is_duck_dask_array(lazy["a"].data) and lazy.chunks["time"] == (2, 2, 2)
write_netcdf(lazy, sys.argv[1] + "/lazy.nc")
assert xr.open_dataset(sys.argv[1] + "/lazy.nc", engine="h5netcdf")["a"].shape == (6,)
import pint
q = xr.DataArray(pint.UnitRegistry().Quantity(np.ones(3), "m"))
assert type(q.data).__name__ == "Quantity", type(q.data)
print("ok")
"""


@pytest.mark.slow
def test_a_dataset_is_built_and_written_without_dask_or_pint(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    res = subprocess.run(
        [sys.executable, "-c", CODE, str(tmp_path)], env=env, capture_output=True, text=True, timeout=300
    )
    assert res.returncode == 0, res.stderr[-3000:]
    assert res.stdout.splitlines() == ["imported:", "ok"], res.stdout


def _pristine(monkeypatch):
    """xarray's internals as xarray made them (this process may have installed the checks already), put back
    after the test; the checks not installed."""
    from xarray.backends import locks, writers
    from xarray.namedarray import pycompat, utils

    from decktow import xarray_imports

    def unwrapped(f):
        return getattr(f, "__wrapped__", f)

    scheduler = unwrapped(locks.get_dask_scheduler)
    monkeypatch.setattr(pycompat, "_cached_duck_array_modules", dict(pycompat._cached_duck_array_modules))
    monkeypatch.setattr(utils, "is_dask_collection", unwrapped(utils.is_dask_collection))
    monkeypatch.setattr(locks, "get_dask_scheduler", scheduler)
    monkeypatch.setattr(writers, "get_dask_scheduler", scheduler)
    monkeypatch.setattr(xarray_imports, "_installed", False)
    return pycompat, utils, locks, writers


def _refuses_new_modules(pycompat):
    class Strict(pycompat.DuckArrayModule):  # an xarray that names its libraries before importing any
        def __init__(self, mod):
            if mod not in ("dask", "pint", "cupy", "sparse", "cubed", "numbagg"):
                raise NotImplementedError(mod)
            super().__init__(mod)

    return Strict


OTHER_XARRAYS = {
    "a record made another way": lambda pc, u, lk, w: setattr(pc, "DuckArrayModule", _refuses_new_modules(pc)),
    "a record without available": lambda pc, u, lk, w: setattr(pc, "DuckArrayModule", lambda mod: object()),
    "the cache not read by name": lambda pc, u, lk, w: setattr(pc, "_get_cached_duck_array_module", lambda m: None),
    "a cache of another kind": lambda pc, u, lk, w: setattr(pc, "_cached_duck_array_modules", object()),
    "no scheduler check": lambda pc, u, lk, w: delattr(lk, "get_dask_scheduler"),
    "the writer's own scheduler check": lambda pc, u, lk, w: setattr(w, "get_dask_scheduler", lambda *a: None),
}


@pytest.mark.parametrize("other", sorted(OTHER_XARRAYS))
def test_with_other_xarray_internals_nothing_changes(other, monkeypatch):
    from decktow import xarray_imports

    pycompat, utils, locks, writers = _pristine(monkeypatch)
    monkeypatch.setattr(pycompat, "DuckArrayModule", pycompat.DuckArrayModule)  # each change undone afterwards
    monkeypatch.setattr(pycompat, "_get_cached_duck_array_module", pycompat._get_cached_duck_array_module)
    monkeypatch.setattr(locks, "get_dask_scheduler", locks.get_dask_scheduler)
    OTHER_XARRAYS[other](pycompat, utils, locks, writers)
    before = (pycompat._cached_duck_array_modules, utils.is_dask_collection, writers.get_dask_scheduler)
    assert xarray_imports.install() is False
    assert (pycompat._cached_duck_array_modules, utils.is_dask_collection, writers.get_dask_scheduler) == before
    assert xarray_imports._installed is False


def test_with_xarrays_own_internals_the_checks_are_installed(monkeypatch):
    from decktow import xarray_imports

    pycompat, utils, locks, writers = _pristine(monkeypatch)
    assert xarray_imports.install() is True
    assert type(pycompat._cached_duck_array_modules).__name__ == "_DuckModules"
    assert writers.get_dask_scheduler.__wrapped__ is locks.get_dask_scheduler.__wrapped__


def test_the_record_of_a_library_not_imported_is_xarrays_own(monkeypatch):
    """An xarray whose record of a library has a field more: the record of a library not imported has it too."""
    from decktow import xarray_imports

    pycompat, *_ = _pristine(monkeypatch)

    class Richer(pycompat.DuckArrayModule):
        def __init__(self, mod):
            super().__init__(mod)
            self.name = mod

    monkeypatch.setattr(pycompat, "DuckArrayModule", Richer)
    monkeypatch.delitem(sys.modules, "cupy", raising=False)
    pycompat._cached_duck_array_modules.pop("cupy", None)
    assert xarray_imports.install() is True
    record = pycompat._get_cached_duck_array_module("cupy")
    assert record.available is False and record.type == () and hasattr(record, "name")
    assert pycompat.array_type("cupy") == ()
