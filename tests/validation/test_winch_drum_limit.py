"""The winch drive's torque-speed envelope (max_line_speed) bounds a drum whose rope slips on the capstan,
and never acts in the winch paper's baseline (docs/assumptions.md, "Ropes" and "Winch control")."""

from __future__ import annotations

import numpy as np

import decktow
from decktow.validation.report import WINCH_STRESS

WINCHES = ("front", "rear_1", "rear_2")


def test_slipping_drum_stays_below_its_no_load_speed():
    result = decktow.simulate(decktow.load_scenario("three-winch", WINCH_STRESS + ['duration="45 s"']))
    assert result.complete, result.message
    ds = result.data
    assert float(ds.capstan_slip.sel(winch="front").sum()) > 500  # the front rope slips for > 10 s
    v_max = result.scenario.winches[0].control.max_line_speed
    assert v_max == 8.0
    print(f"front drum speed {float(ds.drum_speed.min()):.2f} .. {float(ds.drum_speed.max()):.2f} m/s, "
          f"largest free length {float(ds.rope_free_length.max()):.1f} m")
    assert float(np.abs(ds.drum_speed).max()) < v_max  # without the envelope: about 1.7 km/s
    assert float(ds.rope_free_length.max()) < 100.0  # without it: some 1.7 km of rope paid out


def test_envelope_never_acts_in_the_paper_baseline():
    base = decktow.simulate("three-winch").data
    unlimited = decktow.simulate(decktow.load_scenario(
        "three-winch", [f"winches.{w}.control.max_line_speed=1e6 m/s" for w in WINCHES])).data  # fmt: skip
    assert float(np.abs(base.drum_speed).max()) < 4.0  # full pull up to 4 m/s at v_max = 8 m/s
    for name in base.data_vars:
        np.testing.assert_array_equal(base[name].values, unlimited[name].values, err_msg=name)
