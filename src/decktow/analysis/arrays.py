"""A run's outputs as plain numpy arrays: what the verdict and the per-realisation metrics read.

:func:`decktow.analysis.criteria.verdict` judges a :class:`RunArrays`. Two things give one:

- an xarray Dataset (a ``results.nc``, ``Result.data``): :meth:`RunArrays.from_dataset`, which reads a
  variable's values only when the verdict asks for it;
- the kernel's sample buffers: :func:`decktow.result.run_arrays`, with the same output declarations
  (``elements``) that build the Dataset; ``build_dataset`` is ``run_arrays(...).to_dataset()``.

An operability realisation judges the second directly (no Dataset per realisation: building one cost
more than the reductions); ``decktow run`` and ``summary.json`` judge the first. The rules are the same
code either way: only the container differs. Labels are compared as strings, as the verdict reports them.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

__all__ = ["Var", "RunArrays", "run_events", "run_manoeuvres"]

TIME = "time"


class Var:
    """One output variable: ``dims`` (tuple of names, ``time`` among them), ``values`` (ndarray), ``attrs``."""

    __slots__ = ("dims", "values", "attrs")

    def __init__(self, dims, values, attrs=None):
        self.dims = tuple(dims)
        self.values = values
        self.attrs = dict(attrs or {})


class RunArrays:
    """A run's time axis, output variables, coordinates and attributes, as numpy arrays.

    ``coords`` holds the coordinates in Dataset form, ``{name: (dim, labels[, attrs])}`` (a dimension's
    own labels, e.g. ``winch``, and the labels along one, e.g. ``tire_body`` along ``tire``).
    """

    def __init__(self, time, variables: dict[str, Var], coords: dict[str, tuple], attrs: dict[str, Any], source=None):
        self.time = np.asarray(time, dtype=float)
        self._vars = variables
        self.coords = coords
        self.attrs = attrs
        self._source = source  # a Dataset whose variables are read on demand
        self._names = set(variables) if source is None else {str(n) for n in source.data_vars}
        self._labels: dict[str, list[str]] = {}
        if source is not None:
            self.sizes = {str(d): int(n) for d, n in source.sizes.items()}
        else:
            self.sizes = {d: n for v in variables.values() for d, n in zip(v.dims, np.shape(v.values), strict=True)}

    @classmethod
    def from_dataset(cls, ds) -> RunArrays:
        coords = {str(n): (str(c.dims[0]), c.values) for n, c in ds.coords.items() if c.ndim == 1}
        time = time_seconds(ds) if TIME in ds.variables else np.zeros(0)
        return cls(time, {}, coords, dict(ds.attrs), source=ds)

    def __contains__(self, name: str) -> bool:
        return name in self._names

    @property
    def names(self) -> list[str]:
        return list(self._vars) if self._source is None else [str(n) for n in self._source.data_vars]

    def var(self, name: str) -> Var:
        v = self._vars.get(name)
        if v is None:
            if self._source is None or name not in self._names:
                raise KeyError(name)
            da = self._source[name]
            v = self._vars[name] = Var(tuple(str(d) for d in da.dims), np.asarray(da.values), da.attrs)
        return v

    def coord(self, name: str):
        """The labels of coordinate ``name`` (ndarray) or None when the run has none."""
        c = self.coords.get(name)
        return None if c is None else np.asarray(c[1])

    def labels(self, dim: str) -> list[str]:
        """The labels of dimension ``dim`` as strings (0, 1, ... without a coordinate, as xarray)."""
        got = self._labels.get(dim)
        if got is None:
            c = self.coord(dim)
            got = [str(x) for x in c] if c is not None else [str(i) for i in range(self.sizes.get(dim, 0))]
            self._labels[dim] = got
        return got

    def select(self, name: str, **select) -> tuple[tuple[str, ...], np.ndarray]:
        """(dims, float values) of ``name`` with each ``dim=label`` of ``select`` picked (and dropped)."""
        v = self.var(name)
        values = np.asarray(v.values, dtype=float)
        dims = list(v.dims)
        for d, label in select.items():
            k = dims.index(d)
            values = np.take(values, self.labels(d).index(str(label)), axis=k)
            dims.pop(k)
        return tuple(dims), values

    def series(self, name: str, **select) -> np.ndarray:
        """The samples of a variable that is over time only once ``select`` is picked."""
        dims, values = self.select(name, **select)
        if dims != (TIME,):
            raise ValueError(f"{name}: dims {dims} after selecting {select}, expected ('time',)")
        return values

    def columns(self, name: str, dim: str, **select):
        """(label, samples over time) per element of ``name`` along ``dim`` (after ``select``); the
        variable must be over (time, dim) once ``select`` is picked."""
        dims, values = self.select(name, **select)
        if set(dims) != {TIME, dim} or len(dims) != 2:
            raise ValueError(f"{name}: dims {dims} after selecting {select}, expected time and {dim!r}")
        if dims[0] != TIME:
            values = values.T
        for j, label in enumerate(self.labels(dim)):
            yield label, values[:, j]

    def to_dataset(self):
        """The xarray Dataset of these arrays (the ``decktow run`` output contract), built in one step."""
        import xarray as xr

        from ..xarray_imports import install

        install()  # xarray checks each array against dask's and pint's types: without importing them

        data_vars = {n: (v.dims, v.values, v.attrs) for n, v in ((n, self.var(n)) for n in self.names)}
        ds = xr.Dataset(data_vars=data_vars, coords=self.coords)
        ds.attrs.update(self.attrs)
        return ds


def body_tracks(a) -> list[tuple[str, str, np.ndarray]]:
    """(body label, what, (n, 2) CG positions x, y in deck axes [m]) of the aircraft and every tractor of a
    run's :class:`~decktow.analysis.arrays.RunArrays` (the bodies whose variables it has)."""
    tracks = []
    if "cg_position" in a:
        xy = np.column_stack([a.series("cg_position", axis="x"), a.series("cg_position", axis="y")])
        tracks.append(("aircraft", "the aircraft's CG", xy))
    if "tractor_position" in a:
        ys = dict(a.columns("tractor_position", "tractor", axis="y"))
        for t, x in a.columns("tractor_position", "tractor", axis="x"):
            tracks.append((t, f"the CG of tractor {t}", np.column_stack([x, ys[t]])))
    return tracks


def deck_exits(a) -> list[tuple[str, str, tuple]]:
    """(body label, what, :func:`decktow.elements.geometry.first_exit`) of each body whose CG leaves the deck's
    plan (the run's ``deck_plan`` attribute, :mod:`decktow.elements.geometry`); [] without a plan."""
    if not a.attrs.get("deck_plan") or a.time.size == 0:
        return []
    from ..elements.geometry import first_exit

    poly = [tuple(q) for q in json.loads(a.attrs["deck_plan"])]
    out = []
    for label, what, xy in body_tracks(a):
        hit = first_exit(poly, a.time, xy[:, 0], xy[:, 1])
        if hit is not None:
            out.append((label, what, hit))
    return out


def time_seconds(ds) -> np.ndarray:
    """The Dataset's ``time`` in seconds [s]: as written (``decode_times=False``, or a Dataset built in
    memory), or decoded by xarray from the file's CF time (``seconds since <reference>``) back to the
    seconds since that reference."""
    t = np.asarray(ds[TIME].values)
    if not np.issubdtype(t.dtype, np.datetime64):
        return t.astype(float)
    units = str(ds[TIME].encoding.get("units", "seconds since 1970-01-01 00:00:00"))
    ref = units.split("since", 1)[1].strip() if "since" in units else "1970-01-01 00:00:00"
    epoch = np.datetime64(ref.replace(" ", "T", 1).rstrip("Z"), "ns")
    return (t.astype("datetime64[ns]") - epoch) / np.timedelta64(1, "s")


def run_events(ds) -> list[dict[str, Any]]:
    """The run's events that were applied in time order (the ``events`` attribute, :mod:`decktow.model.events`;
    one logged with a ``note``, not applied, is left out: it did nothing), each ``{name, element, action,
    trigger, time_s}`` and ``label`` (``"<name>: <action> at <time> s"``); [] for a run without events or an
    attribute that cannot be read."""
    raw = getattr(ds, "attrs", {}).get("events")
    try:
        log = json.loads(raw) if isinstance(raw, str) and raw else []
    except ValueError:
        return []
    out = []
    for e in log if isinstance(log, list) else []:
        try:
            t = float(e["time_s"])
        except (KeyError, TypeError, ValueError):
            continue
        if "note" in e:  # not applied (its element had broken, the tractor was stopping already)
            continue
        out.append({**e, "time_s": t, "label": f"{e.get('name', 'event')}: {e.get('action', '')} at {t:.2f} s"})
    return sorted(out, key=lambda e: e["time_s"])


def run_manoeuvres(ds) -> list[dict[str, Any]]:
    """The ship's manoeuvres of the run (the ``manoeuvre_*`` attributes, decktow.elements.manoeuvre), apart
    from its ``[[events]]``: each ``{kind: "manoeuvre", name, element: "ship", what, start_s, steady_s, end_s,
    yaw_rate_deg_s, heel_deg}`` and ``label``. ``steady_s``: when the yaw rate and the heel reach their
    steady values (the ramp's end; None when the run ended before); ``end_s``: None, a steady turn is held
    to the run's end. [] for a run without a manoeuvre, one that ended before the manoeuvre began, or
    attributes that cannot be read."""
    attrs = getattr(ds, "attrs", {})
    if "manoeuvre" not in attrs:
        return []
    try:
        start, ramp = float(attrs["manoeuvre_start_s"]), float(attrs.get("manoeuvre_ramp_s", 0.0))
        rate, heel = float(attrs["manoeuvre_yaw_rate_deg_s"]), float(attrs.get("manoeuvre_heel_deg", 0.0))
        t = ds.time if isinstance(ds, RunArrays) else time_seconds(ds)
    except (AttributeError, KeyError, TypeError, ValueError):
        return []
    end = float(t[-1]) if t.size else 0.0
    if start > end + 1e-9:
        return []
    name = str(attrs["manoeuvre"])
    steady = start + ramp if start + ramp <= end + 1e-9 else None
    if rate == 0.0:  # no turn (a scenario refuses it; a file may still hold it): heel only
        what = f"no turn (yaw rate 0 deg/s), heel {heel:.3g} deg"
    else:
        what = f"turn to {'port' if rate > 0.0 else 'starboard'} at {abs(rate):.3g} deg/s, heel {heel:.3g} deg"
    label = f"{name}: {what}, from {start:.2f} s"
    if ramp > 0.0:
        label += f", steady at {steady:.2f} s" if steady is not None else " (not steady by the run's end)"
    entry = {"kind": "manoeuvre", "name": name, "element": "ship", "what": what, "start_s": start}
    entry |= {"steady_s": steady, "end_s": None, "yaw_rate_deg_s": rate, "heel_deg": heel}
    return [entry | {"label": label}]
