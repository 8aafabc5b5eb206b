"""Figures of traction runs (matplotlib, Agg backend): reusable axes functions and the paper figures."""

from decktow.plots.figures import component_panels, paper_figures, save_figure, time_series

__all__ = ["component_panels", "paper_figures", "save_figure", "time_series"]
