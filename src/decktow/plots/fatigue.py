"""The load spectra of a run's fatigue elements: cycles exceeding each load range (docs/fatigue.md)."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

from .limits import LEGEND_OUTSIDE  # noqa: E402
from .names import FATIGUE_FILE as FILE  # noqa: E402

__all__ = ["FILE", "TITLE", "exceedance", "spectra_figure", "cycle_axis"]

TITLE = "Load spectra: rainflow cycles exceeding each load range"


def exceedance(counts: np.ndarray, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(load range [N], cycles with a range at or above it) at each bin's lower edge of a cycle histogram
    (range bin x mean bin), the empty bins at the top left out."""
    per_range = np.asarray(counts, dtype=float).sum(axis=1)
    above = np.cumsum(per_range[::-1])[::-1]
    keep = above > 0.0
    return np.asarray(edges, dtype=float)[:-1][keep], above[keep]


def cycle_axis(axis) -> None:
    """Plain numbers on a logarithmic cycle axis: 0.5, 1, 2, 5, 10 ... when it spans fewer than three
    decades, else the powers of ten; no labels on the minor ticks (the default labels them in
    scientific notation when the axis spans about a decade, where they run into each other)."""
    lo, hi = sorted(axis.get_view_interval())
    decades = math.log10(hi / lo) if lo > 0.0 and hi > lo else 0.0
    axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0) if decades < 3.0 else (1.0,)))
    axis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def spectra_figure(ds):
    """One panel per element kind (their loads differ by orders), a step line per fatigue element:
    cycles (log) against the load range [kN]."""
    names = [str(n) for n in ds["fatigue_element"].values]
    kinds = list(dict.fromkeys(n.split(".")[0] for n in names))
    fig, axes = plt.subplots(len(kinds), 1, figsize=(7.0, 1.0 + 2.0 * len(kinds)), squeeze=False)
    for ax, kind in zip(axes[:, 0], kinds, strict=True):
        for j, name in enumerate(names):
            if name.split(".")[0] != kind:
                continue
            r, n = exceedance(ds["fatigue_cycle_histogram"].values[j], ds["fatigue_range_edges"].values[j])
            if r.size:
                ax.step(n, r / 1e3, where="post", label=name.split(".", 1)[1])
        ax.set_xscale("log")
        cycle_axis(ax.xaxis)
        ax.set_xlabel("cycles exceeding (half cycles as 0.5)")
        ax.set_ylabel(f"{kind} range [kN]")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(**LEGEND_OUTSIDE)  # the figures' rule: outside the axes, never over the data
    start = ds.attrs.get("fatigue_start_s")
    fig.suptitle(TITLE + ("" if start is None else f" (from {float(start):g} s)"))
    # room between the panels for the upper one's x label; the PNG's tight box trims the outer margins
    fig.subplots_adjust(hspace=0.45)
    return fig
