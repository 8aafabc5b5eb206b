"""decktow.physics.rope: F_rope = k dL + c d(dL)/dt with k = EA / L0, c = tau k (winch paper Eq. 7)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from decktow.physics.rope import rope_tension
from decktow.physics.winch import capstan_rope

SETTINGS = settings(deadline=None, max_examples=300)

length = st.floats(min_value=1.0, max_value=150.0, allow_nan=False)
stretch = st.floats(min_value=-0.5, max_value=0.5, allow_nan=False)
rate = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False)
ea = st.floats(min_value=1e5, max_value=1e9, allow_nan=False)
tau = st.floats(min_value=1e-4, max_value=1.0, allow_nan=False)


@SETTINGS
@given(length, stretch, rate, rate, ea, tau)
def test_rope_tension_is_kelvin_voigt(L0, dL, Ld, L0d, EA, td):
    L = L0 + dL
    trial, k, c = rope_tension(L, Ld, L0, L0d, EA, td)
    k_expected = EA / L0
    assert k == pytest.approx(k_expected, rel=1e-14)
    assert c == pytest.approx(td * k_expected, rel=1e-14)
    expected = k_expected * dL + td * k_expected * (Ld - L0d)
    assert trial == pytest.approx(expected, rel=1e-9, abs=1e-9 * k_expected * (abs(dL) + 1e-3))


def test_rope_tension_numbers():
    # EA = 1.2e7 N over L0 = 84.4 m: k = 142180.1 N/m; 0.1 m stretch and 0.05 m/s with tau = 0.02 s
    trial, k, c = rope_tension(84.5, 0.05, 84.4, 0.0, 1.2e7, 0.02)
    assert k == pytest.approx(1.2e7 / 84.4)
    assert c == pytest.approx(0.02 * 1.2e7 / 84.4)
    assert trial == pytest.approx(1.2e7 / 84.4 * (0.1 + 0.02 * 0.05), rel=1e-9)
    # reeling in at 5 km/h (dL0/dt < 0) raises the damper term at constant L
    trial_reel, _, _ = rope_tension(84.4, 0.0, 84.4, -5 / 3.6, 1.2e7, 0.02)
    assert trial_reel == pytest.approx(0.02 * 1.2e7 / 84.4 * 5 / 3.6, rel=1e-12)


@SETTINGS
@given(length, st.floats(min_value=-0.5, max_value=-1e-6), rate, st.floats(min_value=-2.0, max_value=2.0), ea, tau)
def test_slack_rope_carries_no_tension_through_the_capstan(L0, dL, Ld, vd, EA, td):
    """A rope shorter than its free length (trial < 0, Ld chosen so the damper cannot lift it) is slack."""
    L = L0 + dL
    Ld = min(Ld, -vd)  # rope not stretching faster than the drum reels in
    trial, k, c = rope_tension(L, Ld, L0, -vd, EA, td)
    assert trial < 0
    tension, free_rate, slipping = capstan_rope(trial, Ld, vd, L, L0, k, c, 80_324.0)
    assert tension == 0.0
    assert free_rate == -vd  # the drum keeps paying in/out rope
    assert slipping == 0.0
