"""The layout of every figure of a short winch run (its load spectra on a log axis included), of the
tow-bar system, of a chocked helicopter (the longest y label) and of the synthetic Dataset: no two
visible tick labels of an axis overlap; the title sits just above the top panel, not over it and not
far above it; no y label runs past its panel."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest

from conftest_data import make_dataset
from decktow.plots import figures


@pytest.fixture(scope="module")
def winch_dataset():
    from decktow import load_scenario, simulate

    return simulate(load_scenario("three-winch", ['duration="16 s"'])).data


@pytest.fixture(scope="module")
def rod_dataset():
    from decktow import load_scenario, simulate

    sc = load_scenario("rod-traction", ['duration="8 s"', 'traction_start="2 s"', 'steady_start="4 s"'])
    return simulate(sc).data


@pytest.fixture(scope="module")
def chocked_dataset():
    from decktow import load_scenario, simulate

    return simulate(load_scenario("chocked-helicopter", ['duration="4 s"'])).data


def _labels(axis, renderer):
    ticks = axis._update_ticks()  # the ticks drawn: those within the view (others keep stale positions)
    out = []
    for tick in ticks:
        for label in (tick.label1, tick.label2):
            if label.get_visible() and label.get_text():
                out.append((label.get_text(), label.get_window_extent(renderer)))
    return out


def overlapping_tick_labels(fig) -> list[tuple[str, str]]:
    """Pairs of visible tick labels of one axis whose boxes overlap (drawn at the figures' dpi)."""
    fig.set_dpi(figures.DPI)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    pairs = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            boxes = _labels(axis, renderer)
            for i, (a, ba) in enumerate(boxes):
                for b, bb in boxes[i + 1 :]:
                    if ba.x0 < bb.x1 and bb.x0 < ba.x1 and ba.y0 < bb.y1 and bb.y0 < ba.y1:
                        pairs.append((a, b))
    return pairs


def title_gap_in(fig) -> float:
    """The blank height between the figure's title and the top of its highest panel (its frame and tick
    labels; a long y label may reach higher, beside the title) [in]; negative when they overlap."""
    fig.set_dpi(figures.DPI)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    title = fig._suptitle.get_window_extent(renderer)
    tops = [ax.bbox.y1 for ax in fig.axes]
    for ax in fig.axes:
        tops += [box.y1 for _, box in _labels(ax.yaxis, renderer) + _labels(ax.xaxis, renderer)]
    top = max(tops)
    return (title.y0 - top) / fig.dpi


def ylabel_overrun_in(fig) -> float:
    """How far the longest y label of `fig` runs past the height of its panel [in] (<= 0: it fits)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    return max(
        (ax.yaxis.label.get_window_extent(renderer).height - ax.bbox.height) / fig.dpi
        for ax in fig.axes
        if ax.get_ylabel()
    )


def test_a_tall_figure_keeps_its_title_just_above_its_panels():
    import numpy as np
    import xarray as xr

    ds = make_dataset()
    da = xr.DataArray(
        np.zeros((ds.sizes["time"], 10)),
        dims=("time", "part"),
        coords={"time": ds["time"], "part": [f"p{i}" for i in range(10)]},
        attrs={"long_name": "ten parts", "units": "N"},
    )
    fig = figures.title_room(figures._panels_figure(ds, da, "Ten panels"))
    try:
        assert fig.get_figheight() > 18 and 0.0 < title_gap_in(fig) < 0.3, title_gap_in(fig)
    finally:
        plt.close(fig)


SOURCES = {"winch run": "winch_dataset", "chocked run": "chocked_dataset", "rod run": "rod_dataset", "synthetic": None}


@pytest.mark.parametrize(
    "source", [pytest.param(s, marks=pytest.mark.slow) if s == "rod run" else s for s in SOURCES]
)  # rod: a real 8 s run
def test_no_tick_labels_overlap_and_the_title_sits_above_the_panels(source, request):
    fixture = SOURCES[source]
    ds = request.getfixturevalue(fixture) if fixture else make_dataset(traction_start_s=1.0)
    names = []
    for name, available, build in figures._plan(ds):
        if not available:
            continue
        fig = build()
        try:
            assert not overlapping_tick_labels(fig), (name, overlapping_tick_labels(fig))
            assert 0.0 < title_gap_in(fig) < 0.3, (name, title_gap_in(fig))
            assert ylabel_overrun_in(fig) <= 0.0, (name, [ax.get_ylabel() for ax in fig.axes])
        finally:
            plt.close(fig)
        names.append(name)
    if source == "winch run":
        assert "fatigue_spectra.png" in names
    if source == "chocked run":
        assert "chock_force.png" in names
