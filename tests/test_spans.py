"""The kernel run in spans (progress, Ctrl-C) is bit-identical to one call of rk4."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from decktow.model.compile import compile_model
from decktow.physics.integrate import rk4
from decktow.scenario.load import load_scenario

S = importlib.import_module("decktow.simulate")  # the module (decktow.simulate is also the function)


def _one_call(sc):
    """The Dataset of the whole run as one rk4 call (the kernel as before spans)."""
    model = compile_model(sc)
    work, out, rec, rec_state = S.allocate(model)
    ns, status, element, t_stop = rk4(
        model.arrays, model.y0, 0.0, model.dt, model.nsteps, model.stride, work, out, rec, rec_state
    )
    return S._result(sc, model, rec, rec_state, int(ns), int(status), int(element), float(t_stop), 0.0, False).data


@pytest.mark.parametrize("preset", ["three-winch", "rod-traction"])
def test_spans_are_bit_identical_to_one_call(preset, monkeypatch):
    sc = load_scenario(preset, ['duration="20 s"', 'steady_start="15 s"'])
    reference = _one_call(sc)
    seen = []
    monkeypatch.setattr(S, "FIRST_SPAN", 7)  # odd spans, none a multiple of the output stride
    monkeypatch.setattr(S, "_next_span", lambda steps, wall: 7 + 6 * (len(seen) % 5))
    result = S.simulate(sc, progress=lambda done, total: seen.append((done, total)))
    assert len(seen) > 100 and seen[-1][1] == compile_model(sc).nsteps
    assert result.complete
    assert set(result.data.data_vars) == set(reference.data_vars)
    for name in reference.data_vars:
        assert np.array_equal(result.data[name].values, reference[name].values, equal_nan=True), name
    assert np.array_equal(result.data["time"].values, reference["time"].values)


def test_stop_ends_the_run_interrupted_with_the_samples_so_far(monkeypatch):
    sc = load_scenario("three-winch", ['duration="20 s"'])
    monkeypatch.setattr(S, "FIRST_SPAN", 1000)
    monkeypatch.setattr(S, "_next_span", lambda steps, wall: 1000)
    model = compile_model(sc)
    rec, rec_state, ns, status, element, t_stop = S.run_kernel(model, stop=lambda: True)
    assert status == S.STATUS_INTERRUPTED
    assert t_stop == pytest.approx(1000 * model.dt)
    assert ns == 1000 // model.stride
    reference = _one_call(sc)
    result = S._result(sc, model, rec, rec_state, ns, status, element, t_stop, 0.0, False)
    assert result.status == "interrupted" and not result.complete
    assert result.data.sizes["time"] == ns
    np.testing.assert_array_equal(
        result.data["gear_force"].values, reference["gear_force"].isel(time=slice(0, ns)).values
    )
    assert result.summary["verdict"]["safe"] is False


def test_span_sizes_follow_the_measured_speed():
    assert S._next_span(1000, S.SPAN_S / 2) == 2000  # twice as fast as wanted: twice the steps
    assert S._next_span(1000, 0.0) == 8000  # at most 8x per span
    assert S._next_span(1000, 100.0) == 1
