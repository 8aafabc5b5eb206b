"""decktow.sea.spectra: zeroth moments against Hs^2/16, peaks at Tp, table refusals, spreading."""

from __future__ import annotations

import math

import numpy as np
import pytest

from decktow.sea import spectra as S

W = np.linspace(1e-3, 40.0, 400001)  # fine grid: the omega^-5 tail beyond 40 rad/s holds < 1e-7 of m0


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
@pytest.mark.parametrize("hs, tp", [(1.0, 6.0), (3.5, 9.0), (8.0, 14.0)])
def test_jonswap_m0_and_peak(hs, tp, gamma):
    s = S.jonswap(W, hs, tp, gamma)
    assert S.spectral_moment(W, s) == pytest.approx(hs**2 / 16.0, rel=0.01)
    assert W[np.argmax(s)] == pytest.approx(2 * math.pi / tp, abs=2e-4)


def test_jonswap_gamma_1_is_pierson_moskowitz_and_gamma_7_normalisation_is_approximate():
    assert np.allclose(S.jonswap(W, 2.0, 8.0, 1.0), S.pierson_moskowitz(W, 2.0, 8.0), rtol=1e-14, atol=0)
    m0 = S.spectral_moment(W, S.jonswap(W, 2.0, 8.0, 7.0))
    assert m0 / (2.0**2 / 16) == pytest.approx(0.982, abs=0.002)  # as stated in the docstring


@pytest.mark.parametrize("hs, tp", [(1.0, 5.0), (3.5, 9.0), (10.0, 16.0)])
def test_pierson_moskowitz_m0_and_peak(hs, tp):
    s = S.pierson_moskowitz(W, hs, tp)
    assert S.spectral_moment(W, s) == pytest.approx(hs**2 / 16.0, rel=0.01)
    assert W[np.argmax(s)] == pytest.approx(2 * math.pi / tp, abs=2e-4)
    assert S.bretschneider is S.pierson_moskowitz


@pytest.mark.parametrize("hs, t1", [(1.0, 4.0), (3.5, 7.0), (9.0, 12.0)])
def test_ittc_m0_mean_period_and_peak(hs, t1):
    s = S.ittc(W, hs, t1)
    m0, m1 = S.spectral_moment(W, s), S.spectral_moment(W, s, 1)
    assert m0 == pytest.approx(hs**2 / 16.0, rel=0.01)
    assert 2 * math.pi * m0 / m1 == pytest.approx(t1, rel=0.01)  # T1 is the mean period
    assert 2 * math.pi / W[np.argmax(s)] == pytest.approx(1.296 * t1, rel=0.002)


def test_parameter_refusals():
    with pytest.raises(ValueError, match="hs"):
        S.jonswap(W, -1.0, 9.0)
    with pytest.raises(ValueError, match="gamma"):
        S.jonswap(W, 1.0, 9.0, 0.5)
    with pytest.raises(ValueError, match="t1"):
        S.ittc(W, 1.0, float("nan"))


def test_table_csv_round_trip_and_m0(tmp_path):
    w = np.linspace(0.1, 4.0, 2000)
    s = S.jonswap(w, 3.0, 10.0)
    p = tmp_path / "spec.csv"
    rows = "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(w, s, strict=True))
    p.write_text("# measured at buoy X\nomega_rad_per_s,s_m2_s\n" + rows)
    spec = S.read_spectrum_csv(p)
    assert np.array_equal(spec.omega, w) and np.array_equal(spec.s, s)
    assert spec(np.array([0.05, 5.0])).tolist() == [0.0, 0.0]
    assert S.spectral_moment(W, spec(W)) == pytest.approx(9.0 / 16.0, rel=0.01)


@pytest.mark.parametrize(
    "body, match",
    [
        ("omega_rad_per_s,s_m2_s\n0.1,1\n0.2,2\n0.2,1\n", r"column omega_rad_per_s, row 4: .*strictly increasing"),
        ("omega_rad_per_s,s_m2_s\n0.1,1\n0.2,-2\n0.3,1\n", r"column s_m2_s, row 3: .*never negative"),
        ("omega_rad_per_s,s_m2_s\n0.1,1\n0.2,nan\n0.3,1\n", r"column s_m2_s, row 3: .*not a finite number"),
        ("omega_rad_per_s,s_m2_s\n0.1,1\n0.2,x\n0.3,1\n", r"column s_m2_s, row 3: 'x' is not a number"),
        ("omega_rad_per_s,s_m2_s\n0.1,0\n0.2,0\n0.3,0\n", r"zero everywhere"),
        ("omega_rad_per_s,s_m2_s\n0.1,1\n0.2,1\n", r"at least 3"),
        ("omega,s\n0.1,1\n0.2,1\n0.3,1\n", r"no column 'omega_rad_per_s'"),
        ("omega_rad_per_s,s_m2_s\n-0.1,1\n0.2,1\n0.3,1\n", r"column omega_rad_per_s, row 2: .* < 0"),
    ],
)
def test_table_refusals_name_the_rule(tmp_path, body, match):
    p = tmp_path / "bad.csv"
    p.write_text(body)
    with pytest.raises(ValueError, match=match) as err:
        S.read_spectrum_csv(p)
    assert str(p) in str(err.value)


@pytest.mark.parametrize("s", [0.5, 1.0, 2.0, 4.0, 15.0])
def test_cos2s_density_normalised_and_weights_sum_to_one(s):
    th = np.linspace(-math.pi / 2, math.pi / 2, 200001)
    assert np.trapezoid(S.cos2s(th, s), th) == pytest.approx(1.0, rel=1e-6)
    off = np.linspace(-90, 90, 37)
    w = S.spreading_weights(off, s)
    assert w.sum() == pytest.approx(1.0, abs=1e-14)
    assert np.argmax(w) == 18 and np.allclose(w, w[::-1])
    # the quantile function inverts the distribution: median 0, symmetric
    q = S.spreading_quantile(np.array([0.0, 0.25, 0.5, 0.75, 1.0]), s)
    assert q[2] == pytest.approx(0.0, abs=1e-12) and q[1] == pytest.approx(-q[3])
    assert q[0] == pytest.approx(-math.pi / 2) and q[4] == pytest.approx(math.pi / 2)


def test_spreading_zero_is_long_crested():
    w = S.spreading_weights(np.linspace(-90, 90, 19), 0)
    assert w.sum() == 1.0 and w[9] == 1.0
    assert np.all(S.spreading_quantile(np.linspace(0, 1, 5), 0) == 0.0)
    with pytest.raises(ValueError, match="long-crested"):
        S.cos2s(0.0, 0)


@pytest.mark.parametrize(
    "hs, tp, bad", [(0.0, 8.0, "hs"), (float("nan"), 8.0, "hs"), (2.0, -1.0, "tp"), (2.0, float("inf"), "tp")]
)
def test_pierson_moskowitz_and_jonswap_refuse_alike(hs, tp, bad):
    """One argument check for both: the same message for the same bad hs or tp."""
    from decktow.sea.spectra import jonswap, pierson_moskowitz

    messages = []
    for f in (pierson_moskowitz, jonswap):
        with pytest.raises(ValueError, match=rf"^{bad} = ") as exc:
            f([0.5, 1.0], hs, tp)
        messages.append(str(exc.value))
    assert messages[0] == messages[1]
