"""decktow.sea.parametric: long-wave limits, symmetry, the JMO box against its own closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from decktow.sea import parametric as P
from decktow.sea.encounter import G

S175 = dict(length=175.0, beam=25.4, draught=9.5, block_coefficient=0.572, gm=0.98)


def test_long_wave_limits_and_symmetry():
    r = P.parametric_rao(**S175, speed=[0.0, 8.0], omega=np.linspace(0.01, 2.0, 200))
    k = r.omega[0] ** 2 / G
    for si in range(2):
        for hi, b in enumerate(r.heading):
            br = math.radians(b)
            H = r.values[si, hi, 0]
            assert abs(H[2] - 1) < 1e-3
            assert abs(H[4] - 1j * k * math.cos(br)) < 0.01 * k
            assert abs(H[3] - (-1j * k * math.sin(br))) < 0.01 * k
            assert abs(H[0] - (-1j * math.cos(br))) < 1e-3 and abs(H[1] - (-1j * math.sin(br))) < 1e-3
    for hi, b in enumerate(r.heading):
        j = int(np.flatnonzero(r.heading == (360 - b) % 360)[0])
        assert np.allclose(r.values[:, j], r.values[:, hi] * np.array([1, -1, 1, -1, 1, -1]), atol=1e-15)


def test_beam_sea_heave_is_the_box_oscillator():
    # beta = 90, U = 0: k_e = 0, kappa = 1, F = f, so heave = f / ((1 - 2kT) + i A^2/(kB))
    w = np.linspace(0.2, 1.5, 50)
    heave, pitch = P.jmo_heave_pitch(w, 90.0, 0.0, 175.0, 25.4, 9.5, 0.572)
    k = w * w / G
    Be = 0.572 * 25.4
    A = 2 * np.sin(0.5 * k * Be) * np.exp(-k * 9.5)
    d = A * A / (k * Be)
    assert np.allclose(heave, ((1 - k * 9.5) + 1j * d) / ((1 - 2 * k * 9.5) + 1j * d), rtol=1e-13)
    assert np.abs(pitch).max() < 1e-15  # cos(90 deg) is 6e-17, not 0
    # resonance at 2 k T = 1: omega = sqrt(g / (2 T))
    ww = np.linspace(0.4, 1.2, 4001)
    h, _ = P.jmo_heave_pitch(ww, 90.0, 0.0, 175.0, 25.4, 9.5, 0.572)
    assert ww[np.argmax(np.abs(h))] == pytest.approx(math.sqrt(G / 19.0), rel=0.06)


def test_roll_resonance_at_encounter_frequency():
    T_roll, zeta = 20.0, 0.05
    w = np.linspace(0.1, 1.0, 9001)
    roll = P.roll_one_dof(w, 90.0, 0.0, 175.0, 25.4, T_roll, zeta)
    i = int(np.argmax(np.abs(roll)))
    assert w[i] == pytest.approx(2 * math.pi / T_roll, rel=0.01)
    k = w[i] ** 2 / G
    mu = math.sin(0.5 * k * 25.4) / (0.5 * k * 25.4)
    assert abs(roll[i]) == pytest.approx(k * mu / (2 * zeta), rel=0.01)
    # head seas at speed: resonance where omega_e = omega_roll, i.e. at a lower wave frequency
    r = P.roll_one_dof(w, 150.0, 8.0, 175.0, 25.4, T_roll, zeta)
    we = w - w * w * 8.0 * math.cos(math.radians(150)) / G
    assert we[np.argmax(np.abs(r))] == pytest.approx(2 * math.pi / T_roll, rel=0.02)


def test_imo_roll_period_and_refusals():
    assert P.imo_roll_period(175.0, 25.4, 9.5, 0.98) == pytest.approx(18.43, abs=0.01)
    with pytest.raises(ValueError, match="block_coefficient"):
        P.parametric_rao(**(S175 | {"block_coefficient": 0.1}))
    with pytest.raises(ValueError, match="gm"):
        P.parametric_rao(**(S175 | {"gm": -1.0}))


def test_following_seas_finite():
    r = P.parametric_rao(**S175, speed=10.0, omega=np.linspace(0.05, 3.0, 300))
    assert np.all(np.isfinite(r.values))
