"""Tick labels that can be read: on every figure of a short winch run (its load spectra on a log axis
included) and of the synthetic Dataset, no two visible tick labels of an axis overlap."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest

from conftest_data import make_dataset
from decktow.plots import figures


@pytest.fixture(scope="module")
def winch_dataset():
    from decktow import load_scenario, simulate

    return simulate(load_scenario("three-winch", ['duration="16 s"'])).data


def _labels(axis, renderer):
    ticks = axis.get_major_ticks() + axis.get_minor_ticks()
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


@pytest.mark.parametrize("source", ["winch run", "synthetic"])
def test_no_tick_labels_overlap(source, request):
    ds = request.getfixturevalue("winch_dataset") if source == "winch run" else make_dataset(traction_start_s=1.0)
    names = []
    for name, available, build in figures._plan(ds):
        if not available:
            continue
        fig = build()
        try:
            assert not overlapping_tick_labels(fig), (name, overlapping_tick_labels(fig))
        finally:
            plt.close(fig)
        names.append(name)
    if source == "winch run":
        assert "fatigue_spectra.png" in names
