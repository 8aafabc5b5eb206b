"""Wilson interval, decisions and the Gumbel fit against hand-computed values."""

import math

import numpy as np
import pytest

from decktow.operability.statistics import (
    Z95,
    decide,
    fit_extremes,
    gringorten_positions,
    gumbel_exceedance,
    gumbel_mle,
    gumbel_moments,
    gumbel_ppcc,
    gumbel_quantile,
    realisations_to_go,
    wilson_interval,
)


def test_wilson_hand_values():
    # k = 0, n = 10: upper = z^2 / (n + z^2) = 3.841459 / 13.841459
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0
    assert hi == pytest.approx(3.841458820694124 / 13.841458820694124, rel=1e-12)
    assert hi == pytest.approx(0.2775327998628892, rel=1e-12)
    # k = 5, n = 10: centre 0.5, half = z / (1 + z^2/10) * sqrt(0.025 + z^2/400)
    z = 1.959963984540054
    half = z / (1 + z * z / 10) * math.sqrt(0.025 + z * z / 400)
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == pytest.approx((0.5 - half, 0.5 + half), rel=1e-12)
    assert (lo, hi) == pytest.approx((0.2365931, 0.7634069), abs=1e-6)  # by hand: 0.5 -+ 0.2634069
    # k = 1, n = 20 by hand: centre = (0.05 + 0.0960365) / 1.1920729 = 0.1225063,
    # half = 1.959964 / 1.1920729 * sqrt(0.002375 + 0.0024009) = 0.1136249
    p, n = 0.05, 20
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert wilson_interval(1, 20) == pytest.approx((c - h, c + h), rel=1e-12)
    assert wilson_interval(1, 20) == pytest.approx((0.0088814, 0.2361312), abs=1e-6)
    assert wilson_interval(10, 10)[1] == 1.0
    assert wilson_interval(0, 0) == (0.0, 1.0)
    assert Z95 == pytest.approx(1.96, abs=1e-3)
    with pytest.raises(ValueError):
        wilson_interval(3, 2)


def test_decisions():
    assert decide(0.0, 0.04, 0.05) == "go"
    assert decide(0.06, 0.5, 0.05) == "no-go"
    assert decide(0.01, 0.2, 0.05) == "undecided"
    # 0 violations in 72 realisations: upper bound 3.84 / 75.84 = 0.0507, still undecided at 5 %; 73: go
    assert decide(*wilson_interval(0, 72), 0.05) == "undecided"
    assert decide(*wilson_interval(0, 73), 0.05) == "go"


def test_realisations_to_go():
    # by hand: n > z^2 (1 - a) / a; a = 0.05: 3.841459 * 0.95 / 0.05 = 72.99 -> 73; a = 0.01: 380.3 -> 381
    assert realisations_to_go(0.05) == 73
    assert realisations_to_go(0.01) == 381
    assert realisations_to_go(0.1) == 35  # 3.841459 * 0.9 / 0.1 = 34.57
    for a in (0.001, 0.02, 0.05, 0.1, 0.2, 0.5, 0.9):
        n = realisations_to_go(a)
        assert decide(*wilson_interval(0, n), a) == "go"
        if n > 1:
            assert decide(*wilson_interval(0, n - 1), a) == "undecided"
    for bad in (0.0, -0.1, 1.5):
        with pytest.raises(ValueError, match="acceptance"):
            realisations_to_go(bad)


def test_gumbel_moments_hand_values():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    s = math.sqrt(5.0 / 3.0)  # sample std (ddof 1) of 1..4
    beta = s * math.sqrt(6.0) / math.pi
    mu = 2.5 - 0.5772156649015329 * beta
    assert gumbel_moments(x) == pytest.approx((mu, beta), rel=1e-12)
    assert beta == pytest.approx(1.006584, abs=1e-6)


def test_gumbel_mle_satisfies_likelihood_equations():
    rng = np.random.default_rng(3)
    x = rng.gumbel(10.0, 2.0, size=400)
    mu, beta = gumbel_mle(x)
    w = np.exp(-x / beta)
    assert beta == pytest.approx(x.mean() - (x * w).sum() / w.sum(), rel=1e-12)
    assert mu == pytest.approx(-beta * math.log(w.mean()), rel=1e-12)
    assert mu == pytest.approx(10.0, abs=0.3) and beta == pytest.approx(2.0, abs=0.2)


@pytest.mark.parametrize(
    "n, loc, scale",
    [(3, 1e5, 3e3), (20, -1e4, 50.0), (100, 0.0, 1.0), (1000, 37.9e3, 2.1e3), (5000, 5.0, 1e-3), (50, 1e9, 1e6)],
)
def test_gumbel_mle_equals_scipy(n, loc, scale):
    """The peer estimate: scipy.stats.gumbel_r.fit, on samples of several sizes, offsets and scales
    (loads near 1e5 N, margins near -1e4 N m, a sample of 3)."""
    from scipy.stats import gumbel_r

    x = np.random.default_rng(n).gumbel(loc, scale, size=n)
    mu, beta = gumbel_mle(x)
    mu_s, beta_s = gumbel_r.fit(x, loc=x.mean(), scale=x.std())
    assert beta == pytest.approx(beta_s, rel=1e-7)
    assert mu == pytest.approx(mu_s, rel=1e-9, abs=1e-7 * beta_s)


def test_gumbel_mle_refuses_and_degenerates():
    assert gumbel_mle([4.0, 4.0, 4.0]) == (4.0, 0.0)
    with pytest.raises(ValueError):
        gumbel_mle([1.0])
    with pytest.raises(ValueError):
        gumbel_mle([1.0, math.nan])


def test_gumbel_quantiles_and_exceedance():
    mu, beta = 100.0, 10.0
    # hand: -ln(-ln(0.99)) = 4.600149, -ln(-ln(0.999)) = 6.907255
    assert gumbel_quantile(mu, beta, 1e-2) == pytest.approx(100.0 + 10.0 * 4.600149, abs=1e-5)
    assert gumbel_quantile(mu, beta, 1e-3) == pytest.approx(100.0 + 10.0 * 6.907255, abs=1e-5)
    assert gumbel_exceedance(mu, beta, 146.00149)[()] == pytest.approx(1e-2, rel=1e-5)
    assert gumbel_exceedance(mu, beta, mu)[()] == pytest.approx(1 - math.exp(-1), rel=1e-12)


def test_ppcc_and_minima():
    n = 30
    exact = 5.0 - 2.0 * np.log(-np.log(gringorten_positions(n)))  # a perfect Gumbel sample
    assert gumbel_ppcc(exact) == pytest.approx(1.0, abs=1e-12)
    fit = fit_extremes(-exact, minima=True, method="moments")
    mu, beta = gumbel_moments(exact)
    assert fit["most_probable"] == pytest.approx(-mu) and fit["beta"] == pytest.approx(beta)
    assert fit["p1e-3"] == pytest.approx(-gumbel_quantile(mu, beta, 1e-3))
    assert fit["ppcc"] == pytest.approx(1.0)
    assert math.isnan(fit_extremes([1.0])["mu"])
