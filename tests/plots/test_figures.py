"""Tests of decktow.plots.figures on synthetic contract Datasets."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

from conftest_data import make_dataset
from decktow.plots import figures, paper_figures, save_figure, time_series

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
ALL_FIGURES = [
    "fig12_front_rope_force.png",
    "fig13a_gear_force.png",
    "fig13b_tire_vertical_force.png",
    "fig13c_tire_friction_force.png",
    "fig13d_tire_lateral_force.png",
    "fig14a_cg_displacement.png",
    "fig14b_cg_velocity.png",
    "fig14c_euler_angles.png",
    "sideslip_offground.png",
    "deck_motion.png",
]


def assert_png(path: Path) -> None:
    assert path.is_file()
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC
    assert data[12:16] == b"IHDR"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert width > 100 and height > 100


def test_matplotlib_backend_is_agg():
    assert plt.get_backend().lower() == "agg"


@pytest.mark.slow
def test_paper_figures_writes_all_valid_pngs(tmp_path):
    open_before = plt.get_fignums()
    written = paper_figures(make_dataset(n=300), tmp_path)
    assert [p.name for p in written] == ALL_FIGURES
    assert all(p.parent == tmp_path for p in written)
    for path in written:
        assert_png(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(ALL_FIGURES)  # no temp files left
    assert plt.get_fignums() == open_before  # every figure closed


@pytest.mark.slow  # over 4 s: out of the quick loop (CI runs it)
def test_without_rope_tension_skips_fig12(tmp_path):
    ds = make_dataset(n=200, drop=("rope_tension", "capstan_slip"))
    written = paper_figures(ds, tmp_path)
    names = [p.name for p in written]
    assert names == ALL_FIGURES[1:]
    assert not (tmp_path / "fig12_front_rope_force.png").exists()
    for path in written:
        assert_png(path)


def test_only_present_variables_are_drawn(tmp_path):
    keep = {"deck_translation", "deck_rotation", "sideslip"}
    ds = make_dataset(n=100)
    ds = ds.drop_vars([v for v in ds.data_vars if v not in keep])
    written = paper_figures(ds, tmp_path / "new" / "dir")
    assert [p.name for p in written] == ["sideslip_offground.png", "deck_motion.png"]
    for path in written:
        assert_png(path)


@pytest.mark.slow  # over 4 s: out of the quick loop (CI runs it)
def test_tire_force_without_lateral_component_skips_fig13d(tmp_path):
    ds = make_dataset(n=100)
    ds = ds.sel(direction=["longitudinal", "vertical"])
    names = [p.name for p in paper_figures(ds, tmp_path)]
    assert "fig13d_tire_lateral_force.png" not in names
    assert "fig13b_tire_vertical_force.png" in names
    assert "fig13c_tire_friction_force.png" in names


@pytest.mark.slow  # over 4 s: out of the quick loop (CI runs it)
def test_without_traction_start_and_other_winch_names(tmp_path):
    ds = make_dataset(n=100, winches=("bow", "aft_port", "aft_starboard", "spare"))
    del ds.attrs["traction_start_s"]
    written = paper_figures(ds, tmp_path)
    assert [p.name for p in written] == ALL_FIGURES


def test_existing_file_is_replaced(tmp_path):
    target = tmp_path / "deck_motion.png"
    target.write_bytes(b"old")
    ds = make_dataset(n=50)
    paper_figures(ds.drop_vars([v for v in ds.data_vars if not v.startswith("deck_")]), tmp_path)
    assert_png(target)


def test_time_series_lines_labels_and_axes():
    ds = make_dataset(n=120)
    fig, ax = plt.subplots()
    try:
        lines = time_series(ax, ds, "rope_tension")
        assert [ln.get_label() for ln in lines] == ["front", "rear_1", "rear_2"]
        np.testing.assert_array_equal(lines[1].get_xdata(), ds["time"].values)
        np.testing.assert_array_equal(lines[1].get_ydata(), ds["rope_tension"].sel(winch="rear_1").values)
        assert ax.get_xlabel() == "time [s]"
        assert ax.get_ylabel() == "rope tension [N]"
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert legend == ["front", "rear_1", "rear_2", "traction start"]
        vline = [ln for ln in ax.get_lines() if ln.get_label() == "traction start"]
        assert len(vline) == 1 and vline[0].get_linestyle() == ":"
        assert vline[0].get_xdata()[0] == pytest.approx(ds.attrs["traction_start_s"])
        assert ax.xaxis._major_tick_kw.get("gridOn", False)
    finally:
        plt.close(fig)


def test_time_series_select_label_dim_and_ylabel():
    ds = make_dataset(n=60)
    fig, ax = plt.subplots()
    try:
        lines = time_series(ax, ds, "tire_force", select={"direction": "lateral"}, ylabel="lateral [N]")
        assert [ln.get_label() for ln in lines] == ["tire_1", "tire_2", "tire_3"]
        expected = ds["tire_force"].sel(tire="tire_3", direction="lateral").values
        np.testing.assert_array_equal(lines[2].get_ydata(), expected)
        assert ax.get_ylabel() == "lateral [N]"
        ax.clear()
        lines = time_series(ax, ds, "tire_force", select={"tire": ["tire_1"]}, label_dim="direction")
        assert [ln.get_label() for ln in lines] == [
            "longitudinal, tire_1",
            "lateral, tire_1",
            "vertical, tire_1",
        ]
        with pytest.raises(ValueError):
            time_series(ax, ds, "tire_force", label_dim="nope")
    finally:
        plt.close(fig)


def test_save_figure_failure_leaves_no_temp_and_closes(tmp_path, monkeypatch):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])

    def broken_savefig(fname, **kwargs):
        Path(fname).write_bytes(b"partial")
        raise OSError("disk full")

    monkeypatch.setattr(fig, "savefig", broken_savefig)
    with pytest.raises(OSError):
        save_figure(fig, tmp_path / "x.png")
    assert list(tmp_path.iterdir()) == []
    assert fig.number not in plt.get_fignums()


def test_deck_motion_panel_units():
    ds = make_dataset(n=40)
    fig = figures._panels_figure(ds, figures.deck_motion(ds), "t", units=figures.DECK_UNITS)
    try:
        assert [ax.get_ylabel() for ax in fig.axes] == [
            "surge [m]",
            "sway [m]",
            "heave [m]",
            "roll [deg]",
            "pitch [deg]",
            "yaw [deg]",
        ]
    finally:
        plt.close(fig)


def test_no_traction_start_line_at_the_runs_start():
    """A run with traction_start = 0 (a securing run) draws no 'traction start' line at t = 0."""
    ds = make_dataset()
    ds.attrs["traction_start_s"] = 0.0
    fig, ax = plt.subplots()
    time_series(ax, ds, "rope_tension")
    assert "traction start" not in [ln.get_label() for ln in ax.get_lines()]
    plt.close(fig)


def _stability_dataset():
    import json

    import xarray as xr

    t = np.round(np.arange(0, 10.0, 0.1), 9)
    m = np.stack([1e4 * np.cos(t / 2) + 2e3, 5e3 + 0 * t], axis=1)  # aircraft dips below 0
    clearance = np.ones((t.size, 2))
    clearance[(t >= 3.0) & (t < 3.3), 0] = -0.01  # a tail strike at 3.0 s
    clearance[(t >= 7.0) & (t < 7.2), 0] = 0.0  # another touch at 7.0 s
    ds = xr.Dataset(
        {
            "stability_margin": (("time", "body"), m, {"units": "N m", "long_name": "margin"}),
            "hard_point_clearance": (("time", "hard_point"), clearance, {"units": "m"}),
        },
        coords={"time": t, "body": ["aircraft", "tractor"], "hard_point": ["aircraft.tail_skid", "tractor.fl"]},
    )
    ds.attrs.update(
        {"overturned_body": "aircraft", "overturned_time_s": 9.5, "limits": json.dumps({"min_stability_margin": 500.0})}
    )
    return ds


def test_stability_events_are_the_min_the_overturn_and_the_strikes():
    ev = figures.stability_events(_stability_dataset())
    t_min = ev["aircraft"]["min"][0]
    assert t_min == pytest.approx(2 * np.pi, abs=0.06) and ev["aircraft"]["min"][1] == pytest.approx(-8e3, rel=1e-3)
    assert ev["aircraft"]["overturned"] == 9.5 and ev["tractor"]["overturned"] is None
    assert ev["aircraft"]["strikes"] == {"aircraft.tail_skid": [pytest.approx(3.0), pytest.approx(7.0)]}
    assert ev["tractor"]["strikes"] == {}


def test_stability_figure_marks_its_events(tmp_path):
    fig = figures._stability_figure(_stability_dataset(), "margin")
    labels = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert any(s.startswith("min -8,000 N m") for s in labels), labels
    assert "overturned 9.5 s" in labels and "strike aircraft.tail_skid" in labels
    assert "tip-over onset (0)" in labels and "min_stability_margin limit 500 N m" in labels
    assert_png(save_figure(fig, tmp_path / "stability_margin.png"))


def test_axis_labels_show_deg_for_the_files_degree():
    """results.nc spells angles in UDUNITS (``degree``); the figures keep showing deg."""
    da = xr.DataArray(np.zeros(3), dims="time", attrs={"units": "degree", "long_name": "stability angle"})
    assert figures._units_label(da) == "stability angle [deg]"
    fig = figures._panels_figure(make_dataset(n=40), "euler_angles", "t")
    try:
        assert [ax.get_ylabel() for ax in fig.axes] == ["x [deg]", "y [deg]", "z [deg]"]
    finally:
        plt.close(fig)
