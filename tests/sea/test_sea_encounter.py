"""decktow.sea.encounter: the sign of the heading convention and the following-sea turning point."""

from __future__ import annotations

import numpy as np
import pytest

from decktow.sea import encounter as E


def test_head_seas_raise_following_seas_lower_beam_seas_keep():
    w = 0.6
    assert E.encounter_frequency(w, 10.0, 180.0) > w  # waves from ahead: met more often
    assert E.encounter_frequency(w, 10.0, 0.0) < w  # from astern
    assert E.encounter_frequency(w, 10.0, 90.0) == pytest.approx(w, abs=1e-15)
    assert E.encounter_frequency(w, 10.0, 180.0) == pytest.approx(w + w * w * 10.0 / E.G)


def test_following_seas_multivalued_and_negative():
    U = 8.0
    wt = E.following_sea_turning_frequency(U, 0.0)
    assert wt == pytest.approx(E.G / (2 * U))
    w = np.linspace(0.01, 3.0, 3000)
    we = E.encounter_frequency(w, U, 0.0)
    assert we.max() == pytest.approx(E.G / (4 * U), rel=1e-4)
    assert E.encounter_frequency(E.G / U, U, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert we[-1] < 0
    assert E.following_sea_turning_frequency(U, 180.0) == float("inf")
