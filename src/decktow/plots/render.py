"""Drawing a run's figures: all of them here (:func:`paper_figures`), or in forked renderers while the
caller writes its files (:func:`start_figures`), one task per figure; :mod:`.figures` holds what each
figure is."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from ..io import claim
from . import figures as F

__all__ = ["paper_figures", "start_figures", "figure_names", "drawing_order", "PendingFigures", "FIGURE_TIMEOUT_S"]


FIGURE_TIMEOUT_S = 120.0  # a forked renderer that takes longer is killed and the figures are drawn here
#: the figures that take two to three times as long to draw as the others: handed to the renderers first, so
#: that no renderer starts one of them when the others are almost done
COSTLIEST = (
    "deck_motion.png",
    "fig7_euler_angles.png",
    "fig8_towbar_force.png",
    "stability_margin.png",
    "fatigue_spectra.png",
)

#: the Datasets being drawn by forked renderers, by token: a renderer forked after its Dataset was put here
#: finds it in its copy of this process's memory (no copy of the Dataset sent with each figure)
_SHARED: dict[int, xr.Dataset] = {}


def paper_figures(ds: xr.Dataset, outdir: Path, workers: int = 1, dpi: float | None = None) -> list[Path]:
    """Write the PNG figures of one run: the winch paper's section 3 set, or for a run with a tow bar
    the rod paper's (``fig7_euler_angles.png``, ``fig8_towbar_force.png``,
    ``fig9_aircraft_tire_lateral_force.png``, ``fig10_tractor_tire_lateral_force.png``,
    ``tire_vertical_force.png``, ``gear_force.png``, ``tractor_speed_drive_force.png``, ``sideslip_offground.png``,
    ``deck_motion.png``).

    Parameters
    ----------
    ds : xarray.Dataset
        Result Dataset (contract in :mod:`decktow.analysis.metrics`).
    outdir : pathlib.Path
        Directory for the PNGs; created if missing.
    workers : int
        Render in this many forked processes (matplotlib rendering is single-threaded and holds the
        GIL); 1 renders here. Where fork is unavailable, or a worker fails to start, it renders here.
    dpi : float, optional
        Resolution of the PNGs [dots per inch]; :data:`DPI` (100) unless given.

    Returns
    -------
    list of pathlib.Path
        Paths written, in this order, each only when its variables exist in `ds`:
        ``fig12_front_rope_force.png`` (rope_tension), ``fig13a_gear_force.png`` (gear_force),
        ``fig13b_tire_vertical_force.png``, ``fig13c_tire_friction_force.png`` (longitudinal),
        ``fig13d_tire_lateral_force.png`` (tire_force), ``fig14a_cg_displacement.png``
        (cg_position minus its first sample), ``fig14b_cg_velocity.png``, ``fig14c_euler_angles.png``,
        ``sideslip_offground.png`` (sideslip and/or off_ground) and ``deck_motion.png``.

    Notes
    -----
    Every figure of a judged quantity draws the run's limits of it (:mod:`decktow.plots.limits`): the
    rope, strut, tire, tow-bar (axial panel), tie-down, attitude and stability limits the Dataset's
    ``limits`` attribute sets. Each PNG (``dpi``, tight bounding box) is written atomically by
    :func:`save_figure`; figures are closed after saving.
    """
    return start_figures(ds, outdir, workers, dpi).wait()


class PendingFigures:
    """The figures of :func:`start_figures` being drawn: :meth:`wait` for their paths, :meth:`stop` them."""

    def __init__(self, ds, outdir: Path, names: list[str], dpi: float | None, pool=None, futures=(), token=None):
        self.ds, self.outdir, self.names, self.dpi = ds, outdir, names, dpi
        self._pool, self._futures, self._token = pool, list(futures), token

    def wait(self) -> list[Path]:
        """The figures' paths once every one is written; those a broken or stuck renderer did not draw are
        drawn here. An OSError (a full disk) or Ctrl-C stops the renderers and is raised."""
        if self._pool is None:
            return _render(self.ds, self.outdir, self.names, self.dpi)
        try:
            for future in self._futures:
                future.result(timeout=FIGURE_TIMEOUT_S)
            self._pool.shutdown()
            self._pool = None
            _SHARED.pop(self._token, None)
            return [self.outdir / name for name in self.names]
        except (OSError, KeyboardInterrupt):  # a full disk, a folder gone or Ctrl-C: the renderers stop here
            self.stop()  # none writes a file after the --out manifest was written
            raise
        except Exception:  # a broken or stuck worker: stop the pool, render everything here
            self.stop()
        return _render(self.ds, self.outdir, self.names, self.dpi)

    def stop(self) -> None:
        """Kill the renderers and wait until they are gone, so that none writes a file afterwards."""
        if self._pool is not None:
            _stop(self._pool)
            self._pool = None
        _SHARED.pop(self._token, None)


def start_figures(ds: xr.Dataset, outdir: Path, workers: int = 1, dpi: float | None = None) -> PendingFigures:
    """Begin :func:`paper_figures`: with ``workers`` > 1 the forked renderers draw while the caller writes
    its other files; ``.wait()`` returns the paths (with one worker the figures are drawn then, here)."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    names = [name for name, available, _ in F._plan(ds) if available and ds.sizes.get(F.TIME, 0) > 0]
    claim([outdir / name for name in names])  # for the forked renderers: the --out manifest is this process's
    if workers > 1 and len(names) > 2:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        try:
            ctx = mp.get_context("fork")
        except ValueError:
            ctx = None
        if ctx is not None:
            pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
            token = id(pool)
            _SHARED[token] = ds  # before the first task forks the renderers: each finds it in its memory
            try:
                # one task per figure, the costliest first: a renderer free takes the next
                futures = [pool.submit(_render_shared, token, outdir, [name], dpi) for name in drawing_order(names)]
            except Exception:  # a worker that cannot start: everything drawn here
                _stop(pool)
                _SHARED.pop(token, None)
            else:
                return PendingFigures(ds, outdir, names, dpi, pool, futures, token)
    return PendingFigures(ds, outdir, names, dpi)


def drawing_order(names: list[str]) -> list[str]:
    """The order the renderers are handed ``names``: the :data:`COSTLIEST` first, in its order, then the
    others in the given order."""
    rank = {name: i for i, name in enumerate(COSTLIEST)}
    return sorted(names, key=lambda name: rank.get(name, len(COSTLIEST)))


def figure_names() -> list[str]:
    """Every file name :func:`paper_figures` may write (the winch and the rod paper's sets and the declared
    figures): what a run claims in ``--out/figures`` before it simulates (:func:`.names.figure_names`,
    without matplotlib)."""
    from .names import figure_names as names

    return names()


def _stop(pool) -> None:
    """Kill a pool's renderers and wait until they are gone, so none writes a file afterwards."""
    import time

    procs = list(getattr(pool, "_processes", {}).values())
    for proc in procs:
        proc.kill()
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    if manager is not None:  # it reaps the killed workers too: joined, no process is left half-reaped
        manager.join(timeout=FIGURE_TIMEOUT_S)
    deadline = time.monotonic() + FIGURE_TIMEOUT_S
    for proc in procs:  # two threads reaping one child race: wait until its exit code is recorded
        while proc.exitcode is None and time.monotonic() < deadline:
            proc.join(timeout=0.05)


def _render_shared(token: int, outdir: Path, names: list[str], dpi: float | None = None) -> list[Path]:
    """:func:`_render` in a forked renderer, of the Dataset its parent shared under ``token`` (a renderer
    without it raises: its parent then draws every figure itself)."""
    ds = _SHARED.get(token)
    if ds is None:
        raise RuntimeError("the renderer was not forked from the process that shares the Dataset")
    return _render(ds, outdir, names, dpi)


def _render(ds: xr.Dataset, outdir: Path, names: list[str], dpi: float | None = None) -> list[Path]:
    """Render the named figures of :func:`_plan` into ``outdir``."""
    wanted = set(names)
    return [F.save_figure(build(), outdir / name, dpi) for name, _, build in F._plan(ds) if name in wanted]
