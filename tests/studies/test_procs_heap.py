"""Pool workers keep freed heap blocks (batch.keep_heap): a realisation's motion table, built
again and again, faults no page after the first (it faulted about 1350 pages, 3 ms, every time)."""

from __future__ import annotations

import resource
import sys

import pytest

from decktow.batch import keep_heap, local_pool

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")


def _faults_per_table(builds: int = 6) -> float:
    import decktow
    from decktow.elements.ship import sea_motion_table, sea_plan, ship_rao, stage_grid

    sc = decktow.load_scenario("three-winch-irregular")
    rao = ship_rao(sc)
    plan = sea_plan(sc, rao)
    half, n = stage_grid(sc)
    for _ in range(2):  # the first builds grow the heap
        sea_motion_table(sc, half, n, rao=rao, plan=plan)
    f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(builds):
        sea_motion_table(sc, half, n, rao=rao, plan=plan)
    return (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0) / builds


def test_pool_worker_reuses_the_heap():
    pool = local_pool(1)
    try:
        faults = pool.submit(_faults_per_table).result(timeout=120)
    finally:
        pool.shutdown()
    # a 22,501-row table of 12 columns is 540 pages; without keep_heap about 1350 faults per build
    assert faults < 20, faults


@pytest.mark.slow
def test_a_process_without_it_faults_every_time():
    """The control: a fresh process that has not called keep_heap pays the faults (what the test above
    guards against), so the first test can fail."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    with ctx.Pool(1) as p:
        faults = p.apply(_faults_per_table)
    assert faults > 100, faults


def test_keep_heap_reports_success_on_glibc():
    import platform

    if platform.libc_ver()[0] != "glibc":
        pytest.skip("not glibc")
    import multiprocessing as mp

    with mp.get_context("spawn").Pool(1) as p:  # not in this process: forked workers would inherit it
        assert p.apply(keep_heap) is True
