"""Figures of a traction run: small reusable axes functions and the paper's figure set.

Every function works on the result Dataset (see :mod:`decktow.analysis.metrics` for the contract) and
draws only what exists in it: a figure whose variables are absent is skipped, never drawn from zeros.

References
----------
Nan et al. 2025 (the winch paper), Aerospace 12(7):579, section 3: Fig. 12 (front winch rope force), Fig. 13
(landing gear and tire forces), Fig. 14 (centroid displacement, velocity, Euler angles), Figs. 22 and
23 (sideslip and off-ground flags), and the ship motion of section 2 (roll, pitch, heave).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from ..analysis.arrays import run_events, run_manoeuvres  # noqa: E402
from ..cf import display_unit  # noqa: E402
from .limits import GID as LIMIT_GID  # noqa: E402
from .limits import (
    LEGEND_OUTSIDE,  # noqa: E402
    draw_limits,  # noqa: E402
)

__all__ = ["time_series", "component_panels", "save_figure", "run_events", "run_manoeuvres", "mark_events"]

TIME = "time"
#: The figures' resolution [dots per inch] unless told (``decktow run --dpi``): 100 draws a run's figures
#: about a fifth faster than 150, its PNGs 700 px wide; 150 or more for print.
DPI = 100
DPI_RANGE = (50, 600)  # [dpi] the resolutions a run accepts
#: Figure sizes [in]; kept modest because rendering and PNG encoding time scale with the pixel count.
SINGLE_SIZE = (7.0, 3.6)
PANEL_WIDTH = 7.0
PANEL_HEIGHT = 1.8
#: Units of the deck motion's panels (``deck_translation`` in m, ``deck_rotation`` in deg, drawn together).
DECK_TITLE = "Deck motion at the deck origin: surge, sway, heave, roll, pitch, yaw"
DECK_UNITS = {"surge": "m", "sway": "m", "heave": "m", "roll": "deg", "pitch": "deg", "yaw": "deg"}
#: The legend of each Euler-angle panel names its angle.
EULER_NAMES = {"x": "roll (about x)", "y": "pitch (about y)", "z": "yaw (about z)"}
#: The legend of each deck-motion panel names its degree of freedom.
DECK_NAMES = {
    "surge": "surge (deck x, forward)",
    "sway": "sway (deck y, to port)",
    "heave": "heave (up)",
    "roll": "roll (about deck x)",
    "pitch": "pitch (about deck y)",
    "yaw": "yaw (about deck z)",
}


def deck_motion(ds: xr.Dataset) -> xr.DataArray:
    """The deck's six motions (time, dof = surge ... yaw), for one figure (units per component: :data:`DECK_UNITS`)."""
    from ..analysis.metrics import six_dof

    return six_dof(ds, "deck").assign_attrs({"long_name": "deck motion at the deck origin"})


def _units_label(da: xr.DataArray, units: str | None = None) -> str:
    """``"long_name [units]"`` from the attributes of `da` (units may be overridden)."""
    name = da.attrs.get("long_name", da.name or "")
    units = units if units is not None else display_unit(da.attrs.get("units"))
    return f"{name} [{units}]" if units else str(name)


def _traction_start(ds: xr.Dataset) -> float | None:
    """The finite, positive ``traction_start_s`` attribute, or None (a start at 0 s marks nothing: a
    securing run has no traction)."""
    value = ds.attrs.get("traction_start_s")
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) and value > 0.0 else None


def time_series(
    ax,
    ds: xr.Dataset,
    var: str | xr.DataArray,
    *,
    select: Mapping[str, Any] | None = None,
    label_dim: str | None = None,
    ylabel: str | None = None,
    limit_of: tuple[str, Mapping[str, Any]] | None = None,
    **plot_kwargs,
) -> list:
    """Plot one variable against time, one line per element of its non-time dimension(s), with the
    limits it is judged against.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on.
    ds : xarray.Dataset
        Result Dataset; supplies ``time`` and the ``traction_start_s`` attribute.
    var : str or xarray.DataArray
        Name of the variable in `ds`, or an array on the same ``time`` (e.g. a derived quantity).
    select : mapping, optional
        Label selection applied first, e.g. ``{"direction": "lateral"}`` or ``{"tire": ["tire_1"]}``.
    label_dim : str, optional
        Dimension whose coordinate values label the lines. Default: the only non-time dimension;
        with several, each line is labelled by all its coordinate values joined with ", ".
    ylabel : str, optional
        Y axis label; default ``"long_name [units]"`` from the variable's attributes.
    limit_of : (str, mapping), optional
        The output and selection whose limits the axes draw (:func:`decktow.plots.limits.draw_limits`);
        default for a variable given by name: that variable at `select`. An array (a derived quantity)
        draws none unless given.
    **plot_kwargs
        Passed to :meth:`matplotlib.axes.Axes.plot` (e.g. ``drawstyle="steps-post"``).

    Returns
    -------
    list of matplotlib.lines.Line2D
        The data lines, in the order of the coordinate values (the traction start line excluded).

    Notes
    -----
    Adds x label ``"time [s]"``, a grid, a vertical dotted line labelled ``"traction start"`` at the
    ``traction_start_s`` attribute when present, each event of the run (:func:`mark_events`), a dashed
    line labelled ``"<criterion> limit <value>"`` at each limit of the run that judges the lines drawn, and a legend.
    """
    da = ds[var] if isinstance(var, str) else var
    if select:
        da = da.sel(dict(select))
    others = [d for d in da.dims if d != TIME]
    if label_dim is not None and label_dim not in others:
        raise ValueError(f"label_dim {label_dim!r} is not a non-time dimension of {da.name!r}: {da.dims}")
    if label_dim is not None:
        others = [label_dim] + [d for d in others if d != label_dim]
    t = np.asarray(ds[TIME].values if TIME not in da.coords else da[TIME].values, dtype=float)

    lines = []
    if not others:
        lines += ax.plot(t, np.asarray(da.values), label=da.attrs.get("long_name", da.name), **plot_kwargs)
    else:
        da = da.transpose(TIME, *others)
        values = np.asarray(da.values).reshape(da.sizes[TIME], -1)
        labels = [np.asarray(da[d].values) for d in others]
        grids = np.meshgrid(*labels, indexing="ij")
        names = [", ".join(str(g.flat[j]) for g in grids) for j in range(values.shape[1])]
        for j, name in enumerate(names):
            lines += ax.plot(t, values[:, j], label=name, **plot_kwargs)

    start = _traction_start(ds)
    if start is not None:
        ax.axvline(start, color="0.3", linestyle=":", linewidth=1.2, label="traction start")
    mark_events(ax, ds)
    if limit_of is None and isinstance(var, str):
        limit_of = (var, select or {})
    if limit_of is not None:
        draw_limits(ax, ds, *limit_of)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel if ylabel is not None else _units_label(da))
    ax.grid(True, alpha=0.4)
    _place_legend(ax)
    return lines


#: the gid of an event's vertical line (:func:`mark_events`)
EVENT_GID = "decktow-event"
EVENT_STYLE = dict(color="tab:red", linestyle="-.", linewidth=1.1, alpha=0.85)


#: a manoeuvre of the ship (:func:`run_manoeuvres`): a dotted line at its start, its ramp shaded
MANOEUVRE_STYLE = dict(color="tab:purple", linestyle=":", linewidth=1.3, alpha=0.9)


def mark_events(ax, ds) -> None:
    """Each event of the run (:func:`run_events`) as a vertical dash-dotted line at its time, and each
    manoeuvre of the ship (:func:`run_manoeuvres`) as a dotted line at its start with its ramp (start to
    steady) lightly shaded; labelled in the legend and, rotated, at the top of the axes; once per axes
    (several lines drawn on one axes mark them once)."""
    events, manoeuvres = run_events(ds), run_manoeuvres(ds)
    if not (events or manoeuvres) or any(ln.get_gid() == EVENT_GID for ln in ax.get_lines()):
        return
    from matplotlib.transforms import blended_transform_factory

    top = blended_transform_factory(ax.transData, ax.transAxes)
    marks = [(e["time_s"], e, EVENT_STYLE) for e in events] + [(m["start_s"], m, MANOEUVRE_STYLE) for m in manoeuvres]
    for t, e, style in marks:
        ax.axvline(t, label=e["label"], gid=EVENT_GID, **style)
        if e.get("kind") == "manoeuvre" and e.get("steady_s") is not None and e["steady_s"] > t:
            ax.axvspan(t, e["steady_s"], color=style["color"], alpha=0.08, linewidth=0, gid=EVENT_GID)
        ax.text(
            t,
            0.98,
            f" {e.get('name', '')}",
            transform=top,
            rotation=90,
            ha="right",
            va="top",
            fontsize="x-small",
            color=style["color"],
            gid=EVENT_GID,
            clip_on=True,
        )


def _place_legend(ax, handles=None, labels=None) -> None:
    """The legend outside the axes, at their right (by rule: never over the data; the PNGs are saved
    with a tight bounding box, so the figure grows to hold it); each label once (a limit on both signs
    is two lines of one label)."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
        keep = dict(zip(labels, handles, strict=True))
        # the limits after the data and the markers, in the order drawn
        order = sorted(keep, key=lambda lab: str(keep[lab].get_gid()).startswith(LIMIT_GID))
        handles, labels = [keep[lab] for lab in order], order
    ax.legend(handles, labels, **LEGEND_OUTSIDE)


def flag_offsets(n: int) -> list[float]:
    """Vertical offsets of ``n`` overlapping 0/1 step lines so that each stays visible: line k is drawn
    at its flag + k * step (step at most 0.06, all of them within 0.3)."""
    step = min(0.06, 0.3 / max(n - 1, 1))
    return [k * step for k in range(n)]


def component_panels(
    ds: xr.Dataset,
    var: str | xr.DataArray,
    dim: str,
    *,
    units: Mapping[str, str] | None = None,
    names: Mapping[str, str] | None = None,
    output: str | None = None,
    **plot_kwargs,
):
    """One stacked panel per element of `dim`, sharing the time axis, each with its limits.

    Parameters
    ----------
    ds : xarray.Dataset
        Result Dataset.
    var : str or xarray.DataArray
        Variable with dimensions (time, `dim`).
    dim : str
        Dimension split into panels (e.g. ``"axis"``, ``"dof"``).
    units : mapping, optional
        Units per coordinate value, overriding the variable's ``units`` attribute.
    names : mapping, optional
        Legend label per coordinate value (default: the value itself, e.g. ``"surge"``).
    output : str, optional
        The output whose limits each panel draws at its component (default: `var` given by name; an
        array draws none unless given).
    **plot_kwargs
        Passed to :func:`time_series`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure; only the bottom panel keeps its x label; each panel has its legend outside at the right.
    """
    da = ds[var] if isinstance(var, str) else var
    labels = [str(v) for v in da[dim].values]
    fig, axes = plt.subplots(
        len(labels), 1, sharex=True, figsize=(PANEL_WIDTH, PANEL_HEIGHT * len(labels) + 0.5), squeeze=False
    )
    name = da.attrs.get("long_name", da.name)
    output = output if output is not None else var if isinstance(var, str) else None
    for ax, value, label in zip(axes[:, 0], da[dim].values, labels, strict=True):
        unit = (units or {}).get(label, display_unit(da.attrs.get("units")))
        ylabel = f"{label} [{unit}]" if unit else label
        one = da.sel({dim: value}, drop=True).rename(f"{name} {label}")
        one = one.assign_attrs({**one.attrs, "long_name": (names or {}).get(label, label)})
        limit_of = None if output is None else (output, {dim: label})
        # each panel's legend names its component
        time_series(ax, ds, one, ylabel=ylabel, limit_of=limit_of, **plot_kwargs)
    for ax in axes[:-1, 0]:
        ax.set_xlabel("")
    return fig


def save_figure(fig, path: Path, dpi: float | None = None) -> Path:
    """Save `fig` as PNG atomically, then close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Figure to write.
    path : pathlib.Path
        Target file; written to a temporary file in the same directory and renamed into place
        (:func:`decktow.io.atomic_path`), so a reader never sees a partial PNG.
    dpi : float, optional
        Resolution [dots per inch]; :data:`DPI` unless given.

    Returns
    -------
    pathlib.Path
        `path`.

    Notes
    -----
    The PNG is cropped to the figure's tight bounding box padded by ``savefig.pad_inches``: the box of
    ``bbox_inches="tight"``, the same pixels, measured on the figure's own renderer instead of a draw of
    the whole figure first (a tenth of the time).
    """
    from decktow.io import atomic_path

    path = Path(path)
    dpi = DPI if dpi is None else dpi
    try:
        bbox = fig.get_tightbbox(fig.canvas.get_renderer()).padded(plt.rcParams["savefig.pad_inches"])
        with atomic_path(path) as tmp:
            # zlib level 1: ~10 % larger files, noticeably faster than the default level 6
            fig.savefig(tmp, dpi=dpi, bbox_inches=bbox, format="png", pil_kwargs={"compress_level": 1})
    finally:
        plt.close(fig)
    return path


def _has(ds: xr.Dataset, name: str, **coords: str) -> bool:
    """Whether `ds` has variable `name` with every given coordinate value."""
    if name not in ds.data_vars:
        return False
    da = ds[name]
    return all(dim in da.coords and value in da[dim].values for dim, value in coords.items())


def _single(ds: xr.Dataset, var: str, title: str, **kwargs):
    """Figure with one time-series axes."""
    fig, ax = plt.subplots(figsize=SINGLE_SIZE)
    time_series(ax, ds, var, **kwargs)
    fig.suptitle(title)
    return fig


def _rope_figure(ds: xr.Dataset):
    """Rope tension of all winches, the front winch highlighted (paper Fig. 12)."""
    fig, ax = plt.subplots(figsize=SINGLE_SIZE)
    da = ds["rope_tension"]
    dim = next(d for d in da.dims if d != TIME)
    names = [str(v) for v in da[dim].values]
    front = "front" if "front" in names else names[0]
    lines = time_series(ax, ds, "rope_tension", label_dim=dim)
    for line in lines:
        if line.get_label() == front:
            line.set_linewidth(2.2)
            line.set_zorder(3)
        else:
            line.set_linewidth(1.0)
            line.set_alpha(0.6)
    _place_legend(ax)  # rebuilt so the handles show the new styles
    fig.suptitle(f"Rope force of the winches, {front} highlighted (cf. paper Fig. 12)")
    return fig


def _tire_figure(ds: xr.Dataset, direction: str, what: str, panel: str | None):
    """One tire force component per tire (paper Fig. 13b-d; ``panel`` None: a figure of its own)."""
    ylabel = f"{direction} tire force [{ds['tire_force'].attrs.get('units', 'N')}]"
    return _single(
        ds,
        "tire_force",
        f"{what} force of the tires" + (f" (cf. paper Fig. {panel})" if panel else ""),
        select={"direction": direction},
        ylabel=ylabel,
    )


def _cg_displacement_figure(ds: xr.Dataset):
    """Centroid displacement from the first sample, one panel per axis (paper Fig. 14a)."""
    pos = ds["cg_position"]
    disp = (pos - pos.isel({TIME: 0}, drop=True)).assign_attrs(pos.attrs)
    disp.attrs["long_name"] = "centre of mass displacement"
    fig = component_panels(ds, disp.rename("cg_displacement"), _other_dim(pos))
    fig.suptitle("Displacement of the aircraft centroid (cf. paper Fig. 14a)")
    return fig


def _other_dim(da: xr.DataArray) -> str:
    """The single non-time dimension of `da`."""
    (dim,) = [d for d in da.dims if d != TIME]
    return dim


def _panels_figure(
    ds: xr.Dataset,
    var: str | xr.DataArray,
    title: str,
    units: Mapping[str, str] | None = None,
    names: Mapping[str, str] | None = None,
):
    """Figure with one panel per component of a (time, component) variable (by name, or an array)."""
    da = ds[var] if isinstance(var, str) else var
    fig = component_panels(ds, var, _other_dim(da), units=units, names=names)
    fig.suptitle(title)
    return fig


def _flags_figure(ds: xr.Dataset):
    """Step plots of the sideslip and off-ground flags per tire (paper Figs. 22, 23)."""
    present = [(v, t) for v, t in (("sideslip", "Sideslip"), ("off_ground", "Off-ground")) if v in ds.data_vars]
    fig, axes = plt.subplots(
        len(present),
        1,
        sharex=True,
        figsize=(PANEL_WIDTH, 1.2 * PANEL_HEIGHT * len(present) + 0.5),
        squeeze=False,
    )
    for ax, (var, title) in zip(axes[:, 0], present, strict=True):
        lines = time_series(ax, ds, var, ylabel=f"{title.lower()} [0/1]", drawstyle="steps-post")
        # overlapping 0/1 steps: each tire's line offset a little upwards, so every tire stays visible
        offsets = flag_offsets(len(lines))
        for line, off in zip(lines, offsets, strict=True):
            line.set_ydata(np.asarray(line.get_ydata(), dtype=float) + off)
            line.set_linewidth(1.4)
        ax.set_ylim(-0.1, 1.15 + offsets[-1] if offsets else 1.15)
        ax.set_yticks([0, 1])
        ax.set_title(title, fontsize="medium")
    for ax in axes[:-1, 0]:
        ax.set_xlabel("")
    fig.suptitle("Sideslip and off-ground situation of the tires (cf. paper Figs. 22, 23; lines offset per tire)")
    return fig


def _body_tires(ds: xr.Dataset, kind: str) -> list[str]:
    """Tire labels of the aircraft (``kind="aircraft"``) or of the tractors (``"tractor"``)."""
    if "tire" not in ds.coords or "tire_body" not in ds.coords:
        return [str(t) for t in ds["tire"].values] if kind == "aircraft" and "tire" in ds.coords else []
    tires = [str(t) for t in ds["tire"].values]
    bodies = [str(b) for b in ds["tire_body"].values]
    first = bodies[0] if bodies else None  # the aircraft is body 0
    return [t for t, b in zip(tires, bodies, strict=True) if (b == first) == (kind == "aircraft")]


def _legend_once(ax) -> None:
    """Legend with each label once (several time_series calls on one axes repeat 'traction start')."""
    handles, labels = ax.get_legend_handles_labels()
    keep = {lab: h for h, lab in zip(handles, labels, strict=True)}
    _place_legend(ax, list(keep.values()), list(keep.keys()))


def _both_bodies_euler(ds: xr.Dataset):
    """Euler angles of the aircraft and the tractor(s), one panel per angle (rod paper Fig. 7)."""
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(PANEL_WIDTH, PANEL_HEIGHT * 3 + 0.5), squeeze=False)
    names = {"x": "roll", "y": "pitch", "z": "yaw"}
    for ax, axis in zip(axes[:, 0], ["x", "y", "z"], strict=True):
        ac = ds["euler_angles"].sel(axis=axis, drop=True).rename("aircraft").assign_attrs(long_name="aircraft")
        time_series(ax, ds, ac, ylabel=f"{names[axis]} [deg]", limit_of=("euler_angles", {"axis": axis}))
        tr = ds["tractor_euler_angles"].sel(axis=axis, drop=True)
        for name in tr["tractor"].values:
            one = tr.sel(tractor=name, drop=True).rename(str(name)).assign_attrs(long_name=str(name))
            at = ("tractor_euler_angles", {"axis": axis, "tractor": str(name)})
            time_series(ax, ds, one, ylabel=f"{names[axis]} [deg]", linestyle="--", limit_of=at)
        _legend_once(ax)
    for ax in axes[:-1, 0]:
        ax.set_xlabel("")
    fig.suptitle("Euler angles of the aircraft and the tractor relative to the deck (cf. rod paper Fig. 7)")
    return fig


def _towbar_figure(ds: xr.Dataset):
    """Longitudinal and lateral tow-bar force in the towed body's axes (rod paper Fig. 8) and the axial
    force (tension positive) the tow-bar limits judge, one panel per component and one line per tow bar."""
    da = ds["towbar_force"]
    da = da.assign_attrs({**da.attrs, "long_name": "tow-bar force"})
    # the legend names the tow bars; the axial panel draws the tension and compression limits
    fig = component_panels(ds, da, "component", label_dim="tow_bar", output="towbar_force")
    fig.suptitle("Tow-bar force on the towed body: longitudinal and lateral in its axes (cf. rod paper Fig. 8), axial")
    return fig


def _tire_lateral_of(ds: xr.Dataset, kind: str, panel: str):
    tires = _body_tires(ds, kind)
    who = "aircraft" if kind == "aircraft" else "tractor"
    return _single(
        ds,
        "tire_force",
        f"Lateral force of the {who} tires (cf. rod paper Fig. {panel})",
        select={"direction": "lateral", "tire": tires},
        ylabel="lateral tire force [N]",
    )


_DRIVE_LABELS = {
    "tractor_speed": "speed",
    "tractor_speed_setpoint": "set point",
    "drive_force": "drive force",
    "drive_traction_limit": "traction limit",
}


def _drive_figure(ds: xr.Dataset):
    """Tractor speed against its set point, and the drive force against the traction limit, one pair
    of lines per drive (tractor)."""
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(PANEL_WIDTH, PANEL_HEIGHT * 2 + 0.5), squeeze=False)
    for ax, measured, reference, ylabel in (
        (axes[0, 0], "tractor_speed", "tractor_speed_setpoint", "speed [m/s]"),
        (axes[1, 0], "drive_force", "drive_traction_limit", "force [N]"),
    ):
        for drive in ds[measured]["drive"].values:
            style: dict[str, Any] = {}
            for var, linestyle in ((measured, "-"), (reference, "--")):
                if var not in ds.data_vars:
                    continue
                label = f"{drive} {_DRIVE_LABELS[var]}"
                one = ds[var].sel(drive=drive, drop=True).rename(label).assign_attrs(long_name=label)
                (line,) = time_series(ax, ds, one, ylabel=ylabel, linestyle=linestyle, **style)
                style = {"color": line.get_color()}  # a drive's reference line in its colour
    for ax in axes[:, 0]:
        _legend_once(ax)
    axes[0, 0].set_xlabel("")
    fig.suptitle("Tractor speed control: speed and drive force (rod paper section 3.4)")
    return fig


def _rod_plan(ds: xr.Dataset) -> list[tuple[str, bool, Callable[[], Any]]]:
    """The rod paper's figures (Figs. 7-10) and the run's other figures, for a tow-bar run."""
    return [
        (
            "fig7_euler_angles.png",
            _has(ds, "euler_angles") and _has(ds, "tractor_euler_angles"),
            lambda: _both_bodies_euler(ds),
        ),
        (
            "fig8_towbar_force.png",
            _has(ds, "towbar_force"),
            lambda: _towbar_figure(ds),
        ),
        (
            "fig9_aircraft_tire_lateral_force.png",
            _has(ds, "tire_force", direction="lateral"),
            lambda: _tire_lateral_of(ds, "aircraft", "9"),
        ),
        (
            "fig10_tractor_tire_lateral_force.png",
            _has(ds, "tire_force", direction="lateral") and bool(_body_tires(ds, "tractor")),
            lambda: _tire_lateral_of(ds, "tractor", "10"),
        ),
        (
            "tire_vertical_force.png",
            _has(ds, "tire_force", direction="vertical"),
            lambda: _tire_figure(ds, "vertical", "Vertical (normal)", None),
        ),
        (
            "gear_force.png",
            _has(ds, "gear_force"),
            lambda: _single(ds, "gear_force", "Landing-gear and tractor suspension strut forces"),
        ),
        (
            "tractor_speed_drive_force.png",
            _has(ds, "tractor_speed") and _has(ds, "drive_force"),
            lambda: _drive_figure(ds),
        ),
        ("sideslip_offground.png", _has(ds, "sideslip") or _has(ds, "off_ground"), lambda: _flags_figure(ds)),
        (
            "deck_motion.png",
            _has(ds, "deck_translation") and _has(ds, "deck_rotation"),
            lambda: _panels_figure(
                ds,
                deck_motion(ds),
                DECK_TITLE,
                units=DECK_UNITS,
                names=DECK_NAMES,
            ),
        ),
    ]


def _plan(ds: xr.Dataset) -> list[tuple[str, bool, Callable[[], Any]]]:
    """(file name, variables available, figure builder) of every figure, in order: the paper's set,
    then the figures that element blocks declare with their outputs (``Output.figure``); each figure
    with :data:`TITLE_ROOM` above its panels (:func:`title_room`) and y labels that fit their panels
    (:func:`fit_ylabels`)."""
    return [(name, available, _titled(build)) for name, available, build in _paper_plan(ds) + _declared_plan(ds)]


#: The room between a figure's top edge and its top panel, for the title [in]. matplotlib's default is
#: a fraction of the height (0.12): about this much on a one-panel figure, 1.4 in on the six deck panels.
TITLE_ROOM = 0.5


#: The title's top below the figure's top edge [in] (matplotlib's default is 2 % of the height).
TITLE_TOP = 0.08


def title_room(fig, inches: float = TITLE_ROOM):
    """Put the top panel of `fig` ``inches`` below its top edge and its title's top :data:`TITLE_TOP`
    below it, whatever the figure's height; returns `fig`."""
    height = fig.get_figheight()
    fig.subplots_adjust(top=1.0 - inches / height)
    if fig._suptitle is not None:
        fig._suptitle.set_y(1.0 - TITLE_TOP / height)
    return fig


def fit_ylabels(fig):
    """Wrap each y label of `fig` that is longer than its panel is tall onto as many lines as it needs,
    at spaces (its ``[unit]`` kept with the word before it), so that no label runs past its panel (a
    long name, such as the landing-gear strut's, is longer than a one-panel figure is tall); returns
    `fig`. The lengths are measured with the figure's renderer at its dpi."""
    import textwrap

    renderer = None
    for ax in fig.axes:
        label = ax.yaxis.label
        text = label.get_text()
        if not text or "\n" in text:
            continue
        renderer = renderer or fig.canvas.get_renderer()
        room = ax.get_position().height * fig.get_figheight() * fig.dpi
        length = label.get_window_extent(renderer).height
        if length <= room:
            continue
        words = text.replace(" [", "\u00a0[")  # the unit stays with its word
        width = max(8, int(len(text) * room / length))
        while True:
            label.set_text("\n".join(textwrap.wrap(words, width, break_long_words=False)))
            if label.get_window_extent(renderer).height <= room or width <= 8:
                break
            width = max(8, int(width * 0.9))
    return fig


def _titled(build: Callable[[], Any]) -> Callable[[], Any]:
    return lambda: fit_ylabels(title_room(build()))


def _declared_plan(ds: xr.Dataset) -> list[tuple[str, bool, Callable[[], Any]]]:
    """One time-series figure per output an element block declares with ``figure = (file, title)``."""
    from ..elements import BLOCKS

    plan = []
    for blk in BLOCKS:
        for o in blk.OUTPUTS:
            if o.figure is not None:
                name, title = o.figure
                if o.name == "stability_margin":  # with its events marked
                    plan.append((name, _has(ds, o.name), lambda title=title: _stability_figure(ds, title)))
                    continue
                plan.append((name, _has(ds, o.name), lambda var=o.name, title=title: _single(ds, var, title)))
    from . import fatigue as FG  # the fatigue elements' load spectra (analysis.fatigue)

    plan.append((FG.FILE, _has(ds, "fatigue_cycle_histogram"), lambda: FG.spectra_figure(ds)))
    return plan


def stability_events(ds: xr.Dataset) -> dict[str, dict[str, Any]]:
    """The events the stability figure marks, per body: ``min`` (time [s], value [N m]) of the margin,
    ``overturned`` (time [s] or None, attributes ``overturned_body`` / ``overturned_time_s``) and
    ``strikes`` {hard point: [start time of each touch, s]} of the body's hard points (``<body>.<point>``,
    clearance <= 0)."""
    from ..analysis.metrics import intervals

    da = ds["stability_margin"]
    time = ds[TIME].values
    tipped = ds.attrs.get("overturned_body")
    out: dict[str, dict[str, Any]] = {}
    for body in [str(b) for b in da["body"].values]:
        x = np.asarray(da.sel(body=body).values, dtype=float)
        finite = np.isfinite(x)
        i = int(np.nanargmin(np.where(finite, x, np.nan))) if finite.any() else None
        strikes = {}
        if "hard_point_clearance" in ds.data_vars:
            for hp in [str(h) for h in ds["hard_point"].values]:
                if hp.split(".", 1)[0] == body:
                    c = np.asarray(ds["hard_point_clearance"].sel(hard_point=hp).values, dtype=float)
                    touches = [a for a, _ in intervals(time, c <= 0.0)]
                    if touches:
                        strikes[hp] = touches
        out[body] = {
            "min": None if i is None else (float(time[i]), float(x[i])),
            "overturned": float(ds.attrs["overturned_time_s"]) if tipped is not None and str(tipped) == body else None,
            "strikes": strikes,
        }
    return out


def _stability_figure(ds: xr.Dataset, title: str):
    """The force-angle margin of every body, one panel each (their scales differ), with the tip-over onset
    (0), the run's ``min_stability_margin`` limit (:mod:`decktow.plots.limits`), the minimum, the overturn
    stop and hard-point strikes marked (:func:`stability_events`)."""
    da = ds["stability_margin"]
    bodies = [str(b) for b in da["body"].values]
    events = stability_events(ds)
    fig, axes = plt.subplots(
        len(bodies), 1, sharex=True, figsize=(PANEL_WIDTH, PANEL_HEIGHT * len(bodies) + 0.7), squeeze=False
    )
    for ax, body in zip(axes[:, 0], bodies, strict=True):
        one = da.sel(body=body, drop=True).rename(f"{body} margin")
        ax.axhline(0.0, color="0.2", linestyle="--", linewidth=1.0, label="tip-over onset (0)")
        time_series(ax, ds, one, ylabel=f"{body} [N m]", limit_of=("stability_margin", {"body": body}))
        ev = events[body]
        if ev["min"] is not None:
            t, v = ev["min"]
            ax.plot([t], [v], "v", color="black", markersize=7, label=f"min {v:,.0f} N m at {t:.2f} s")
        if ev["overturned"] is not None:
            ax.axvline(ev["overturned"], color="tab:red", linewidth=2.0, label=f"overturned {ev['overturned']:.6g} s")
        first = True
        for hp, times in ev["strikes"].items():
            for t in times:
                label = f"strike {hp}" if first else None
                ax.axvline(t, color="tab:purple", linestyle="-.", linewidth=1.0, label=label)
                first = False
        _place_legend(ax)
    for ax in axes[:-1, 0]:
        ax.set_xlabel("")
    fig.suptitle(title)
    return fig


def _paper_plan(ds: xr.Dataset) -> list[tuple[str, bool, Callable[[], Any]]]:
    """(file name, variables available, figure builder) of every paper figure, in order.

    A run with a tow bar gets the rod paper's figure set (:func:`_rod_plan`); any other run the winch
    paper's.
    """
    if "towbar_force" in ds.data_vars:
        return _rod_plan(ds)
    plan: list[tuple[str, bool, Callable[[], Any]]] = [
        ("fig12_front_rope_force.png", _has(ds, "rope_tension"), lambda: _rope_figure(ds)),
        (
            "fig13a_gear_force.png",
            _has(ds, "gear_force"),
            lambda: _single(ds, "gear_force", "Landing gear strut force (cf. paper Fig. 13a)"),
        ),
        (
            "fig13b_tire_vertical_force.png",
            _has(ds, "tire_force", direction="vertical"),
            lambda: _tire_figure(ds, "vertical", "Vertical", "13b"),
        ),
        (
            "fig13c_tire_friction_force.png",
            _has(ds, "tire_force", direction="longitudinal"),
            lambda: _tire_figure(ds, "longitudinal", "Friction (longitudinal)", "13c"),
        ),
        (
            "fig13d_tire_lateral_force.png",
            _has(ds, "tire_force", direction="lateral"),
            lambda: _tire_figure(ds, "lateral", "Lateral", "13d"),
        ),
        ("fig14a_cg_displacement.png", _has(ds, "cg_position"), lambda: _cg_displacement_figure(ds)),
        (
            "fig14b_cg_velocity.png",
            _has(ds, "cg_velocity"),
            lambda: _panels_figure(ds, "cg_velocity", "Velocity of the aircraft centroid (cf. paper Fig. 14b)"),
        ),
        (
            "fig14c_euler_angles.png",
            _has(ds, "euler_angles"),
            lambda: _panels_figure(
                ds, "euler_angles", "Euler angles of the aircraft (cf. paper Fig. 14c)", names=EULER_NAMES
            ),
        ),
        (
            "sideslip_offground.png",
            _has(ds, "sideslip") or _has(ds, "off_ground"),
            lambda: _flags_figure(ds),
        ),
        (
            "deck_motion.png",
            _has(ds, "deck_translation") and _has(ds, "deck_rotation"),
            lambda: _panels_figure(
                ds,
                deck_motion(ds),
                DECK_TITLE,
                units=DECK_UNITS,
                names=DECK_NAMES,
            ),
        ),
    ]
    return plan
