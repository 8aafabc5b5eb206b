"""decktow.sea.synthesis: statistics of long records against the spectral values, exactness, seeds.

A 3-hour record's standard deviation must be within 3 % of sqrt(m0) from |H|^2 S, and its
zero-upcrossing period within 5 % of 2 pi sqrt(m0 / m2) (encounter domain), for heave, roll and
pitch.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from decktow.sea import jonswap, load_rao
from decktow.sea import synthesis as Y
from decktow.sea.spectra import TableSpectrum

SEA = functools.partial(jonswap, hs=3.5, tp=9.0, gamma=3.3)


def tz_count(x: np.ndarray, dt: float) -> float:
    x = x - x.mean()
    up = np.count_nonzero((x[:-1] < 0) & (x[1:] >= 0))
    return (x.size - 1) * dt / up


CASES = [  # ship, heading, speed, spreading, seed
    ("supply", 150.0, 0.0, 0.0, 1),  # bow-quartering from starboard, holding station
    ("supply", 90.0, 0.0, 0.0, 2),  # beam seas: the roll resonance (0.66 rad/s) inside the sea
    ("s175", 150.0, 5.14444, 0.0, 3),  # at speed
    ("s175", 210.0, 7.71667, 4.0, 1),  # spread sea from the port bow at speed
    ("supply", 120.0, 0.0, 2.0, 4),
]


@pytest.mark.parametrize("ship, heading, speed, spreading, seed", CASES)
def test_three_hour_record_matches_spectral_std_and_tz(ship, heading, speed, spreading, seed):
    rao = load_rao(ship)
    stats = Y.spectral_stats(SEA, rao, heading, speed, spreading)
    dt = 0.1
    T = Y.motion_table(SEA, rao, heading=heading, speed=speed, spreading=spreading, seed=seed, dt=dt, n=108001)
    for col, dof in ((2, "heave"), (3, "roll"), (4, "pitch")):
        assert T[:, col].std() == pytest.approx(stats[dof]["std"], rel=0.03), dof
        assert tz_count(T[:, col], dt) == pytest.approx(stats[dof]["tz"], rel=0.05), dof


def test_following_seas_components_carry_the_spectral_variance():
    # S-175 at 10.3 m/s, waves from 30 deg off the stern: omega_e is negative above 1.1 rad/s and
    # multi-valued below. The components' own variance sum |A|^2 / 2 matches m0 (the synthesis is
    # right); a 3-hour record does not average the slow encounter components (docs/sea.md).
    rao = load_rao("s175")
    comp = Y.sea_components(SEA, rao, 30.0, 10.28889, 0.0, seed=1)
    assert np.any(comp.omega_e < 0)
    stats = Y.spectral_stats(SEA, rao, 30.0, 10.28889)
    var = 0.5 * (np.abs(comp.response) ** 2).sum(axis=0)
    for i, dof in ((2, "heave"), (3, "roll"), (4, "pitch")):
        assert math.sqrt(var[i]) == pytest.approx(stats[dof]["std"], rel=0.03), dof
    T = Y.table_from_components(comp, 0.0, 0.05, 2001)
    assert np.all(np.isfinite(T))


def test_same_seed_bit_identical_other_seed_differs():
    rao = load_rao("supply")
    kw = dict(heading=150.0, speed=0.0, spreading=2.0, dt=0.002, n=20001)
    a = Y.motion_table(SEA, rao, seed=7, **kw)
    b = Y.motion_table(SEA, rao, seed=7, **kw)
    c = Y.motion_table(SEA, rao, seed=8, **kw)
    assert a.dtype == np.float64 and a.shape == (20001, 12) and a.flags["C_CONTIGUOUS"]
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    ra = Y.motion_table(SEA, rao, seed=7, random_amplitudes=True, **kw)
    assert np.array_equal(ra, Y.motion_table(SEA, rao, seed=7, random_amplitudes=True, **kw))
    assert not np.array_equal(ra, a)


def test_components_jittered_and_not_periodic():
    comp = Y.sea_components(SEA, load_rao("supply"), 150.0, seed=3, components=300)
    lo, hi = comp.meta["band_rad_per_s"]
    edges = np.linspace(lo, hi, 301)
    assert np.all((comp.omega > edges[:-1]) & (comp.omega < edges[1:]))  # one per bin
    d = np.diff(comp.omega)
    assert d.std() > 0.2 * d.mean()  # not an evenly spaced (periodic) set
    with pytest.raises(ValueError, match="at least 200"):
        Y.sea_components(SEA, load_rao("supply"), 150.0, components=100)


@pytest.mark.parametrize("ship, heading, speed", [("supply", 150.0, 0.0), ("s175", 180.0, 10.28889)])
def test_table_rows_equal_direct_sums(ship, heading, speed):
    comp = Y.sea_components(SEA, load_rao(ship), heading, speed, seed=5)
    t0, dt, n = 12.5, 0.002, 300001
    T = Y.table_from_components(comp, t0, dt, n)
    rows = np.r_[0, 1, 2, 17, 4095, 4096, 123457, 299999, 300000]
    t = t0 + rows * dt
    scale = np.abs(comp.response).sum(axis=0)
    wmax = np.abs(comp.omega_e).max()
    assert np.all(np.abs(T[rows, :6] - Y.motion_at(comp, t)) <= 1e-10 * scale + 1e-15)
    assert np.all(np.abs(T[rows, 6:] - Y.motion_at(comp, t, 1)) <= 1e-10 * scale * wmax + 1e-15)
    D = Y.table_from_components(comp, t0, dt, 5001, method="direct")
    plain = np.real(np.exp(1j * np.multiply.outer(t0 + np.arange(5001) * dt, comp.omega_e)) @ comp.response)
    assert np.allclose(D[:, :6], plain, rtol=0, atol=1e-13)
    # the rate columns are the time derivative of the value columns
    fd = (T[2:, :6] - T[:-2, :6]) / (2 * dt)
    assert np.allclose(fd, T[1:-1, 6:], rtol=0, atol=2e-6 * np.abs(T[:, 6:]).max())


def test_accelerations_are_the_derivative_of_the_rates():
    comp = Y.sea_components(SEA, load_rao("supply"), 120.0, seed=2)
    t = np.linspace(0.0, 50.0, 501)
    h = 1e-4
    fd = (Y.motion_at(comp, t + h, 1) - Y.motion_at(comp, t - h, 1)) / (2 * h)
    acc = Y.acceleration_at(comp, t)
    assert np.allclose(acc, fd, rtol=0, atol=1e-7 * np.abs(acc).max())


def test_complex_amplitude_convention_on_one_wave():
    # one component: elevation a cos(omega_e t + eps) at the reference point, heave Re(H a e^{i(omega_e t + eps)})
    H = np.array([0.1 - 0.2j, 0.0, 0.8 - 0.4j, 0.01j, -0.02, 0.0])
    a, eps, w = 1.5, 0.3, 0.7
    comp = Y.MotionComponents(
        np.array([w]),
        np.array([w]),
        np.array([180.0]),
        np.array([a]),
        np.array([eps]),
        (H * a * np.exp(1j * eps))[None],
    )
    t = np.linspace(0, 30, 301)
    assert np.allclose(comp.elevation(t), a * np.cos(w * t + eps), atol=1e-14)
    T = Y.table_from_components(comp, 0.0, 0.1, 301, method="direct")
    assert np.allclose(T[:, 2], np.abs(H[2]) * a * np.cos(w * t + eps + np.angle(H[2])), atol=1e-14)
    assert np.allclose(T[:, 8], -np.abs(H[2]) * a * w * np.sin(w * t + eps + np.angle(H[2])), atol=1e-14)


def test_long_waves_heave_follows_the_elevation():
    # a sea of 60-second waves in beam seas: the supply vessel heaves with the surface
    spec = TableSpectrum([0.100, 0.102, 0.108, 0.110], [0.0, 1.0, 1.0, 0.0])
    rao = load_rao("supply")
    comp = Y.sea_components(spec, rao, 90.0, band=(0.1, 0.11), seed=1, components=200)
    t = np.arange(0.0, 3600.0, 1.0)
    z = comp.elevation(t)
    heave = Y.motion_at(comp, t)[:, 2]
    assert np.abs(heave - z).max() < 0.003 * np.abs(z).max()


def test_spectral_stats_long_crested_equals_plain_integral():
    rao = load_rao("supply")
    st = Y.spectral_stats(SEA, rao, 150.0)
    w = np.linspace(1e-3, rao.omega[-1], 8001)  # the default grid
    H = rao.evaluate(w, 150.0)
    m0 = np.trapezoid(np.abs(H[:, 2]) ** 2 * SEA(w), w)
    assert st["heave"]["std"] == pytest.approx(math.sqrt(m0), rel=1e-12)
    assert st["heave"]["tz"] > 5.0
