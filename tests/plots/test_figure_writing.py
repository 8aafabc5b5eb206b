"""How a run's figures are written: the resolution (``dpi``, ``decktow run --dpi``), the tight crop measured
without a draw of its own (the same pixels as matplotlib's ``bbox_inches="tight"``), and the forked renderers
that draw while the run's other files are written (stopped when writing fails)."""

from __future__ import annotations

import io
import multiprocessing as mp
import time

import matplotlib.pyplot as plt
import numpy as np
import pytest

from cli_helpers import invoke
from conftest_data import make_dataset
from decktow.plots import figures, render, save_figure


def _size(path) -> tuple[int, int]:
    data = path.read_bytes()
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def _figure():
    fig, ax = plt.subplots(figsize=figures.SINGLE_SIZE)
    ax.plot([0, 1, 2], [0, 1, 0], label="a line")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force [N]")
    figures._place_legend(ax)  # outside the axes, on the right: inside the crop only if it is measured
    return fig


def test_the_crop_is_matplotlibs_tight_box_pixel_for_pixel(tmp_path):
    for name, build in [
        ("single", _figure),
        ("panels", lambda: figures._panels_figure(make_dataset(n=200), "cg_velocity", "v")),
    ]:
        fig = build()
        buf = io.BytesIO()
        fig.savefig(buf, dpi=figures.DPI, bbox_inches="tight", format="png", pil_kwargs={"compress_level": 1})
        ours = plt.imread(save_figure(fig, tmp_path / f"{name}.png"))
        theirs = plt.imread(io.BytesIO(buf.getvalue()))
        assert ours.shape == theirs.shape and np.array_equal(ours, theirs), name


def test_the_resolution_scales_the_pixels(tmp_path):
    w100, h100 = _size(save_figure(_figure(), tmp_path / "a.png"))
    w50, h50 = _size(save_figure(_figure(), tmp_path / "b.png", dpi=50))
    w200, _ = _size(save_figure(_figure(), tmp_path / "c.png", dpi=200))
    assert figures.DPI == 100 and figures.DPI_RANGE == (50, 600)  # the range the command line states
    assert abs(w50 - w100 / 2) <= 2 and abs(h50 - h100 / 2) <= 2 and abs(w200 - 2 * w100) <= 4


@pytest.mark.parametrize("dpi", ["20", "601", "nan"])
def test_run_refuses_a_resolution_out_of_range(dpi, tmp_path, monkeypatch):
    res = invoke(["run", "--out", "o", "--dpi", dpi, "--set", 'duration="1 s"'], tmp_path, monkeypatch)
    assert res.exit_code == 2
    assert f"--dpi = {float(dpi):g}: the rule is a resolution from 50 to 600 dpi." in " ".join(res.output.split())
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_figures_drawn_by_workers_while_the_caller_writes(tmp_path):
    ds = make_dataset(n=200)
    pending = render.start_figures(ds, tmp_path, workers=2, dpi=50)
    assert pending._pool is not None  # forked renderers drawing now
    written = pending.wait()
    assert [p.name for p in written] == pending.names and len(written) >= 10
    assert all(_size(p)[0] > 100 for p in written)
    assert not mp.active_children()


@pytest.mark.slow
def test_the_renderers_draw_the_dataset_of_their_parents_memory(tmp_path, monkeypatch):
    """No copy of the Dataset is sent to a renderer (an attribute that cannot be pickled does not matter), and
    every figure is drawn by a renderer, none by the caller."""
    drawn_here = []
    original = render._render

    def recorded(*args, **kwargs):
        drawn_here.append(args[2])  # appended in the caller's memory only when the caller draws
        return original(*args, **kwargs)

    monkeypatch.setattr(render, "_render", recorded)
    ds = make_dataset(n=200)
    ds.attrs["not_sent"] = lambda: None  # pickling the Dataset would fail
    pending = render.start_figures(ds, tmp_path, workers=2, dpi=50)
    written = pending.wait()
    assert len(written) >= 10 and all(p.is_file() for p in written)
    assert drawn_here == [] and render._SHARED == {}


def test_a_renderer_without_the_shared_dataset_refuses_and_the_caller_draws(tmp_path):
    with pytest.raises(RuntimeError, match="not forked"):
        render._render_shared(-1, tmp_path, ["deck_motion.png"])


def test_the_costliest_figures_are_handed_out_first():
    names = [
        "fig12_front_rope_force.png",
        "fig14a_cg_displacement.png",
        "stability_margin.png",
        "deck_motion.png",
        "fatigue_spectra.png",
    ]
    order = render.drawing_order(names)
    assert order == [names[3], names[2], names[4], names[0], names[1]]


def test_stopped_renderers_write_nothing_afterwards(tmp_path):
    pending = render.start_figures(make_dataset(n=2000), tmp_path, workers=2)
    pending.stop()
    assert not mp.active_children()
    files = sorted(p.name for p in tmp_path.iterdir())
    time.sleep(1.0)
    assert sorted(p.name for p in tmp_path.iterdir()) == files


def test_a_failed_write_stops_the_renderers(tmp_path, monkeypatch):
    """results.nc cannot be written (a full disk) while the figures draw: the error is raised, the renderers
    are gone, none writes a figure afterwards and no summary.json is written."""
    import decktow
    import decktow.result

    res = decktow.simulate("three-winch", ['duration="1 s"', 'traction_start="0.5 s"'])

    def full_disk(ds, path):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(decktow.result, "write_netcdf", full_disk)
    with pytest.raises(OSError, match="No space left"):
        res.to_files(tmp_path / "o", figure_workers=2)
    assert not mp.active_children()
    files = sorted(p.name for p in (tmp_path / "o").rglob("*"))
    time.sleep(1.0)
    assert sorted(p.name for p in (tmp_path / "o").rglob("*")) == files
    assert "summary.json" not in files
