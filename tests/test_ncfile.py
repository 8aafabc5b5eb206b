"""decktow.ncfile writes the NetCDF-4 file xarray's h5netcdf engine writes: every HDF5 object, dimension scale,
type, fill value, value and attribute (and their order) the same; what it does not cover goes to xarray."""

from __future__ import annotations

import h5py
import numpy as np
import pytest
import xarray as xr

import decktow
from decktow import ncfile
from decktow.io import write_netcdf

RUNS = {
    "winch": ("three-winch", ['duration="2 s"', 'traction_start="1 s"']),
    "rod": ("rod-traction", ['duration="3 s"', 'traction_start="1 s"', 'steady_start="2 s"']),
    "secured": ("secured-helicopter", ['duration="3 s"', 'steady_start="2 s"']),
    "chocked": ("chocked-helicopter", ['duration="2 s"', 'steady_start="1 s"']),
}


def _attr(f, value):
    """An attribute's value with object references resolved to the names of the objects they point to."""
    if isinstance(value, np.ndarray) and value.dtype.names:  # REFERENCE_LIST: (dataset, axis) records
        return [(f[r[0]].name, int(r[1])) for r in value]
    if isinstance(value, np.ndarray) and value.dtype == object:  # DIMENSION_LIST: references per axis
        return [[f[r].name for r in np.atleast_1d(x)] if not isinstance(x, str) else x for x in value.ravel()]
    if isinstance(value, np.ndarray):
        return (value.dtype.str, value.shape, value.tobytes())
    return repr(value)


def structure(path) -> list:
    """Everything of an HDF5 file a netCDF reader sees: the links in creation order, each object's type,
    shape, layout, fill value and values, each attribute's name, HDF5 type, shape, character set and value,
    in creation order (``_NCProperties``, the record of the writing library, by its type only)."""
    out = []
    with h5py.File(path, "r") as f:
        out.append(("links", list(f.keys())))

        def visit(name, obj):
            entry = [name, type(obj).__name__]
            if isinstance(obj, h5py.Dataset):
                values = obj[()]
                data = tuple(values.tolist()) if values.dtype == object else (values.dtype.str, values.tobytes())
                fill = obj.fillvalue
                entry += [obj.dtype.str, h5py.check_string_dtype(obj.dtype), obj.shape, obj.maxshape, obj.chunks]
                entry += [obj.compression, obj.shuffle, repr(fill), data, h5py.h5ds.is_scale(obj.id)]
            for key in obj.attrs:
                aid = obj.attrs.get_id(key)
                kind = aid.get_type()
                cset = kind.get_cset() if isinstance(kind, h5py.h5t.TypeStringID) else None
                dtype, value = aid.dtype.str, _attr(f, obj.attrs[key])
                if key == "_NCProperties":  # its length and text name the writing library
                    dtype, value = dtype[:2], "(library record)"
                entry.append((key, type(kind).__name__, dtype, aid.shape, cset, value))
            out.append(entry)

        visit("/", f)
        f.visititems(visit)
    return out


def reference(ds, path) -> None:
    """``ds`` written by xarray's h5netcdf engine with write_netcdf's encoding."""
    encoding = {str(n): {"_FillValue": None} for n, c in ds.coords.items() if c.dtype.kind == "f"}
    ds.to_netcdf(path, engine="h5netcdf", encoding=encoding)


def assert_same_file(ds, tmp_path):
    write_netcdf(ds, tmp_path / "decktow.nc")
    reference(ds, tmp_path / "xarray.nc")
    assert structure(tmp_path / "decktow.nc") == structure(tmp_path / "xarray.nc")
    with (
        xr.open_dataset(tmp_path / "decktow.nc", engine="h5netcdf") as a,
        xr.open_dataset(tmp_path / "xarray.nc", engine="h5netcdf") as b,
    ):
        assert a.identical(b)
    with h5py.File(tmp_path / "decktow.nc", "r") as f:
        assert f.attrs["_NCProperties"].decode().startswith(f"version=2,decktow={decktow.__version__},hdf5=")


@pytest.fixture
def no_xarray_writer(monkeypatch):
    """xarray's writer refused: a file written under this fixture was written by decktow.ncfile."""

    def refused(*args, **kwargs):
        raise AssertionError("written by xarray's to_netcdf")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", refused)


@pytest.mark.parametrize(
    "run", [k if k in ("winch", "rod") else pytest.param(k, marks=pytest.mark.slow) for k in sorted(RUNS)]
)
@pytest.mark.slow
def test_a_runs_results_nc_is_the_file_xarray_writes(run, tmp_path):
    preset, sets = RUNS[run]
    ds = decktow.simulate(decktow.load_scenario(preset, sets)).data
    assert ncfile.supported(ds, {}) is None
    assert_same_file(ds, tmp_path)


def test_a_runs_results_nc_is_written_without_xarrays_writer(tmp_path, no_xarray_writer):
    ds = decktow.simulate(decktow.load_scenario(*RUNS["winch"])).data
    write_netcdf(ds, tmp_path / "results.nc")
    with xr.open_dataset(tmp_path / "results.nc", engine="h5netcdf") as back:
        assert set(back.data_vars) == set(ds.data_vars)
        np.testing.assert_array_equal(back["rope_tension"].values, ds["rope_tension"].values)


def _every_kind() -> xr.Dataset:
    """Every kind of variable and attribute decktow writes: float, int8 flags, int64, float32, labels,
    a dimension without a coordinate, a label coordinate along another dimension, NaN values."""
    t = np.arange(5.0)
    return xr.Dataset(
        {
            "force": (("time", "winch"), np.where(np.eye(5, 2) > 0, np.nan, 1.5), {"units": "N", "long_name": "f"}),
            "flag": (("time", "tire"), np.zeros((5, 3), "int8"), {"flag_values": np.array([0, 1], "int8")}),
            "count": ("tire", np.array([1, 2, 3], "int64"), {"units": "1"}),
            "single": (("time", "slot"), np.ones((5, 4), "float32")),
            "note": ("winch", np.array(["ä port", "starboard"]), {"long_name": "a label, not ASCII"}),
        },
        coords={
            "time": ("time", t, {"units": "s", "standard_name": "time"}),
            "winch": ("winch", ["port", "starboard"]),
            "tire": ("tire", ["nose", "left", "right"]),
            "tire_body": ("tire", ["aircraft"] * 3, {"long_name": "body"}),
        },
        attrs={"title": "t", "count": 3, "ratio": 0.25, "limits": "{}", "pair": np.array([1.0, 2.0])},
    )


def test_every_kind_of_variable_and_attribute_is_written_as_xarray_writes_it(tmp_path, no_xarray_writer):
    ds = _every_kind()
    assert ncfile.supported(ds, {}) is None
    write_netcdf(ds, tmp_path / "decktow.nc")  # by decktow.ncfile: xarray's writer is refused here
    with xr.open_dataset(tmp_path / "decktow.nc", engine="h5netcdf") as back:
        assert back["note"].values.tolist() == ["ä port", "starboard"]
        assert back["force"].isnull().sum() == 2


def test_every_kind_is_the_file_xarray_writes(tmp_path):
    assert_same_file(_every_kind(), tmp_path)


def test_a_large_dataset_is_written_to_its_file_directly_and_is_the_same(tmp_path, monkeypatch):
    monkeypatch.setattr("decktow.io.IN_MEMORY_NETCDF", 0)
    assert_same_file(_every_kind(), tmp_path)


def test_the_file_reads_with_the_netcdf_c_library(tmp_path):
    netCDF4 = pytest.importorskip("netCDF4", reason="netCDF4 (the netCDF-C library) is not installed")
    write_netcdf(_every_kind(), tmp_path / "a.nc")
    with netCDF4.Dataset(tmp_path / "a.nc") as nc:
        assert list(nc.dimensions) == ["time", "winch", "tire", "slot"]
        assert nc["force"].dimensions == ("time", "winch") and nc["force"].units == "N"
        assert nc["flag"].flag_values.tolist() == [0, 1] and nc.count == 3
    with xr.open_dataset(tmp_path / "a.nc", engine="netcdf4") as a, xr.open_dataset(tmp_path / "a.nc") as b:
        assert a.identical(b)


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        (lambda ds: ds["force"].encoding.update(zlib=True, complevel=4), "force: encoding ['complevel', 'zlib']"),
        (lambda ds: ds.assign(empty=("none", np.zeros(0))), "a dimension of size 0"),
        (lambda ds: ds.assign(scalar=((), 1.0)), "scalar: a scalar"),
        (lambda ds: ds.assign(raw=("winch", np.array([b"a", b"b"]))), "raw: dtype |S1"),
        (lambda ds: ds.assign(when=("winch", np.array(["2026-01-01", "2026-01-02"], "M8[ns]"))), None),
        (lambda ds: ds.assign_attrs(many=[1, 2]), "a global attribute of another kind"),
        (lambda ds: ds.assign(tire=("tire", [1.0, 2.0, 3.0], {"units": [1, 2]})), "tire: an attribute"),
    ],
)
def test_what_it_does_not_cover_goes_to_xarray(change, reason, tmp_path):
    ds = _every_kind()
    out = change(ds)
    ds = ds if out is None else out
    got = ncfile.supported(ds, {})
    if reason is None:  # CF-encoded by xarray into numbers and units: covered
        assert got is None
        assert_same_file(ds, tmp_path)
        return
    assert got is not None and got.startswith(reason), got
    write_netcdf(ds, tmp_path / "a.nc")  # by xarray
    reference(ds, tmp_path / "b.nc")
    assert structure(tmp_path / "a.nc")[1:] == structure(tmp_path / "b.nc")[1:]


def test_a_chunked_dataset_goes_to_xarray():
    da = pytest.importorskip("dask.array")
    ds = xr.Dataset({"a": ("time", da.zeros(6, chunks=2))})
    assert ncfile.supported(ds, {}).startswith("a: a chunked (dask) array")
