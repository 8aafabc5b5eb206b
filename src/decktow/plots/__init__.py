"""Figures of traction runs (matplotlib, Agg backend): reusable axes functions and the paper figures.

The public functions are imported on first use: ``decktow.plots.names`` and ``decktow.plots.host`` are
reached without importing matplotlib.
"""

from __future__ import annotations

import importlib

__all__ = ["component_panels", "paper_figures", "save_figure", "time_series"]

_HOME = {"component_panels": "figures", "save_figure": "figures", "time_series": "figures", "paper_figures": "render"}


def __getattr__(name: str):
    if name in _HOME:
        return getattr(importlib.import_module(f"{__name__}.{_HOME[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_HOME])
