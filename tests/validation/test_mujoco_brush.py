"""The brush tire in the MuJoCo check: its law written again (validation/mujoco/brush.py) and its integration.

The twin's law is checked against the guide's closed forms (docs/guides/tire-models.md) and, state by state,
against the kernel's (physics/tire.brush_tire, which the check itself never imports); the integration by
``compare`` on short runs in which every tire is a brush tire, within the check's targets and, tighter,
within AGREEMENT on every extreme and history. The same runs with the twin's tire put back on the paper
law, or with the brush law's load dependence, its sliding relaxation or its damping left out, fail: the
check sees each part of the brush law.
"""

from __future__ import annotations

import inspect
import math
import textwrap

import numpy as np
import pytest

import decktow
from decktow.elements.gear import BrushTire
from decktow.validation import mujoco as check
from decktow.validation.mujoco import brush, plant
from mujoco_rows import check_rows

BRUSH = ['aircraft.gears.*.tire.model="brush"']
BRUSH_TRACTOR = ['tractors.*.gears.*.tire.model="brush"']
# (preset, overrides, duration [s]): the winch traction started at 1 s (test_mujoco_check.WINCH_5S); the rod
# traction with the tractor's tires on the brush model too (driven, steered by the tow bar); the winch traction
# with a nose tire of lateral friction 0.05, which fully slides (the brush law's sliding relaxation), and the
# same at 0.02, where the relaxation back to full sliding moves the aircraft by more than the targets; the
# parked aircraft held by chains and its braked main wheels on a deck in sea state 4 (standstill, the patch a
# spring); sea state 4 under the rod traction, where the tractor's driven tires slide (slow)
CASES = {
    "three-winch": ("three-winch", ["traction_start=1 s", *BRUSH], 5.0),
    "rod-traction": ("rod-traction", [*BRUSH, *BRUSH_TRACTOR], 5.0),
    "nose-slides": (
        "three-winch",
        ["traction_start=1 s", "aircraft.gears.gear_1.tire.friction_lateral=0.05", *BRUSH],
        5.0,
    ),
    "nose-slides-hard": (
        "three-winch",
        ["traction_start=1 s", "aircraft.gears.gear_1.tire.friction_lateral=0.02", *BRUSH],
        5.0,
    ),
    "secured-helicopter": ("secured-helicopter", BRUSH, 5.0),
    "rod-traction-ss4": ("rod-traction-ss4", [*BRUSH, *BRUSH_TRACTOR], 20.0),
}


class _Tire:
    """The schema fields the brush law reads, for the law-level tests."""

    def __init__(self, nominal_load=None, sigma_y=None):
        self.radius, self.longitudinal_damping, self.lateral_damping = 0.28, 1.0e4, 1.0e4
        self.brush = BrushTire(nominal_load=nominal_load, relaxation_length_lateral=sigma_y)


#: the largest relative difference accepted on any extreme or history: the cases measure 2.8e-9 at most (the
#: secured helicopter's gear force history), so a margin over three hundredfold; the brush law with its sliding
#: relaxation or its damping left out moves the nose-slides case by 5.4e-3 and 9.4e-3, within the check's own
#: targets but far beyond this
AGREEMENT = 1e-6


def test_load_factors_are_the_guides():
    """At twice the nominal load the default sensitivities give 1.6 C0 (C(Fz) = C0 2 (1 - 0.2)) and 0.9 mu0
    (the guide's table); far beyond, both stay at the floor 0.05."""
    g_c, g_mu = brush.load_factors(2.0 * 40e3, 40e3, -0.2, -0.1)
    assert 2.0 * g_c == pytest.approx(1.6) and g_mu == pytest.approx(0.9)
    assert brush.load_factors(100 * 40e3, 40e3, -0.2, -0.1) == (0.05, 0.05)


@pytest.mark.parametrize("alpha_deg", [0.5, 2.0, 4.0, 6.0, -3.0])
def test_steady_rolling_force_is_the_parabolic_brush_model(alpha_deg):
    """Rolling at V_x = 3 m/s at a slip angle alpha (V_sy = V_x tan alpha) with the lateral deflection at its
    steady value v = sigma tan alpha: the rate is zero (the damping adds nothing) and the force is Pacejka's
    3 mu Fz theta s (1 - |theta s| + (theta s)^2 / 3) below full sliding, mu Fz beyond (one direction)."""
    law = brush.BrushLaw(_Tire(nominal_load=40e3), 40e3)
    fz, mu, vx = 40e3, 0.5, 3.0
    s = math.tan(math.radians(alpha_deg))
    fx, fy, du, dv = law.forces((0.0, 0.28 * s), (0.0, vx * s), vx, fz, (mu, mu))
    theta = 6.0 * fz / (3.0 * mu * fz)
    a = abs(theta * s)
    expected = mu * fz if a >= 1.0 else 3.0 * mu * fz * a * (1.0 - a + a * a / 3.0)
    assert fx == 0.0 and du == 0.0
    if a < 1.0:
        assert dv == pytest.approx(0.0, abs=1e-15)
    assert -fy == pytest.approx(math.copysign(expected, s), rel=1e-12)


def test_parked_tire_is_the_spring_c_over_sigma():
    """At standstill, in the linear range and without a deflection rate, the patch is a spring C / sigma
    (6 Fz0 / 0.2 m at the nominal load); off the deck the deflection relaxes at C0 / (sigma c)."""
    law = brush.BrushLaw(_Tire(nominal_load=40e3, sigma_y=0.2), 40e3)
    v = 1e-5
    _, fy, _, dv = law.forces((0.0, v), (0.0, 0.0), 0.0, 40e3, (0.5, 0.5))
    assert dv == 0.0
    assert -fy / v == pytest.approx(6.0 * 40e3 / 0.2, rel=3e-4)  # the parabola's curvature: 2e-4 at this v
    fx, fy, du, dv = law.forces((0.0, v), (0.3, 0.3), 2.0, 0.0, (0.5, 0.5))
    assert (fx, fy, du) == (0.0, 0.0, 0.0) and dv == pytest.approx(-6.0 * 40e3 / (0.2 * 1e4) * v, rel=1e-12)


def test_the_twin_law_is_the_kernel_law_state_by_state():
    """The twin's law against the kernel's (physics/tire.brush_tire; the check itself imports nothing from
    decktow.physics) on 4000 random states: rolling both ways, standstill, full sliding, off the deck, loads
    up to 3 Fz0, a frictionless direction."""
    from decktow.physics.tire import brush_tire

    rng = np.random.default_rng(7)
    law = brush.BrushLaw(_Tire(nominal_load=40e3, sigma_y=0.35), 40e3)
    params = (*law.c0, *law.sigma, law.fz0, law.q_c, law.q_mu)
    kinds = {"sliding": 0, "rolling": 0, "off": 0, "frictionless": 0}
    for i in range(4000):
        u, v = rng.normal(0.0, 0.04, 2)
        slip = tuple(rng.normal(0.0, 0.3, 2))
        speed = 0.0 if i % 7 == 0 else rng.normal(0.0, 3.0)
        fz = 0.0 if i % 11 == 0 else rng.uniform(0.0, 3.0 * 40e3)
        mu = (rng.uniform(0.05, 0.8), 0.0 if i % 13 == 0 else rng.uniform(0.05, 0.8))
        got = law.forces((u, v), slip, speed, fz, mu)
        ref = brush_tire(u, v, slip[0], slip[1], speed, fz, mu[0], mu[1], params, *law.damping)
        np.testing.assert_allclose(got, ref[:4], rtol=1e-9, atol=1e-6, err_msg=str(i))
        kinds["sliding"] += ref[4] == 1.0 and fz > 0.0
        kinds["rolling"] += speed != 0.0 and fz > 0.0
        kinds["off"] += fz == 0.0
        kinds["frictionless"] += mu[1] == 0.0
    assert min(kinds.values()) > 100, kinds


@pytest.fixture(scope="module")
def _mujoco():
    return pytest.importorskip("mujoco", reason="the MuJoCo check needs `pip install '.[validation]'` (package mujoco)")


#: the cases beyond the quick loop: the 20 s run, and the nose tire at 0.02 (the nose-slides case at 0.05 covers
#: the full sliding there)
SLOW_CASES = {"rod-traction-ss4", "nose-slides-hard"}


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow) if c in SLOW_CASES else c for c in CASES])
def test_brush_tires_agree(_mujoco, case):
    """Every tire on the brush model: decktow and MuJoCo agree on every compared quantity within the check's
    targets, over a window in which the tires carry load sideways (and the nose tire, or the tractor's driven
    tires, fully slide), or hold the parked aircraft fore and aft under its brakes."""
    name, overrides, duration = CASES[case]
    sc = decktow.load_scenario(name, overrides)
    assert check.unmodelled(sc) == []
    runs = {}
    rows = check.compare(sc, duration=duration, fine=False, _runs=runs)
    check_rows(rows, AGREEMENT)
    ds = runs["decktow"]
    extremes = {(r["quantity"], r["element"]): r["decktow"] for r in rows}
    assert max(v for (q, _), v in extremes.items() if q == "lateral_tire_force_range") > 2e3
    if case == "secured-helicopter":
        for tire in ("tire_2", "tire_3"):  # the braked main wheels
            assert extremes[("longitudinal_tire_force_range", tire)] > 2e3
    else:
        assert extremes[("cg_displacement", "x")] > 1.0
    slid = ds["sliding"].sum("time").values
    if case.startswith("nose-slides"):
        assert slid[0] > 100 and not slid[1:].any()  # the nose tire at full sliding on most samples
    elif case == "rod-traction-ss4":
        assert slid[-2:].min() > 100 and not slid[:-2].any()  # the tractor's two driven tires
    else:
        assert not slid.any()


def _law_without(*pieces):
    """The twin's brush law with each ``(source, replacement)`` piece of :meth:`brush.BrushLaw.forces` put in
    its place, the rest of the law as it is (each piece must occur once: a rewritten law fails here, not
    silently later)."""
    text = textwrap.dedent(inspect.getsource(brush.BrushLaw.forces))
    for old, new in pieces:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    namespace = dict(vars(brush))
    exec(text, namespace)
    return type("MutatedLaw", (brush.BrushLaw,), {"forces": namespace["forces"]})


# the pieces of the law's source left out: the relaxation back to full sliding, the damping in the demand
NO_RELAXATION = (("if lam_s > 1.0:", "if False:"),)
NO_DAMPING = (("c_x * r_x / stiff_x", "0.0"), ("c_y * r_y / stiff_y", "0.0"))


class _NoLoad(brush.BrushLaw):
    def __init__(self, tire, static_load):
        super().__init__(tire, static_load)
        self.q_c = self.q_mu = 0.0


# (the twin's tire law, the case, the rows that must fail): the paper law and the law without its load
# dependence fail the check's own targets on the rod traction (measured: the paper law off by up to 8.8 % on
# tire_2's lateral force range and 8.0 % on its history; without the load dependence by 1.4 % on the range);
# without its sliding relaxation or its damping the law moves the nose-slides case by 5.4e-3 (the cg's lateral
# displacement) and 9.4e-3 (the nose tire's lateral force history), within the check's own targets: AGREEMENT
# catches them there (None: no row need fail); with a nose-tire lateral friction of 0.02 the missing relaxation
# fails the check's own targets too (5.5 % on the cg's lateral displacement), and so does the missing damping
# on the winch baseline (3.7 % on tire_3's lateral force history)
WRONG_LAWS = {
    "the paper tire's law": (
        lambda tire, load: None,  # plant.GearTwin falls back on Eq. 10
        "rod-traction",
        {("lateral_tire_force_range", "tire_2"), ("lateral_tire_force_history", "tire_2")},
    ),
    "no load dependence": (_NoLoad, "rod-traction", {("lateral_tire_force_range", "tire_2")}),
    "no sliding relaxation": (_law_without(*NO_RELAXATION), "nose-slides", None),
    "no damping": (_law_without(*NO_DAMPING), "nose-slides", None),
    "no sliding relaxation, the nose tire at 0.02": (
        _law_without(*NO_RELAXATION),
        "nose-slides-hard",
        {("cg_displacement", "y")},
    ),
    "no damping, the winch baseline": (
        _law_without(*NO_DAMPING),
        "three-winch",
        {("lateral_tire_force_history", "tire_3")},
    ),
}


#: the mutations beyond the quick loop: those the quick ones already see on another case
SLOW_WRONG = {"no sliding relaxation, the nose tire at 0.02", "no damping, the winch baseline"}


@pytest.mark.parametrize(
    "wrong", [pytest.param(w, marks=pytest.mark.slow) if w in SLOW_WRONG else w for w in WRONG_LAWS]
)
def test_the_comparison_fails_without_the_brush_law(_mujoco, monkeypatch, wrong):
    """The twin's tire on another law, or on the brush law with one of its parts left out: the comparison
    fails on the rows named (the check's own targets), and every such run misses AGREEMENT by a thousandfold
    at least."""
    law, case, must_fail = WRONG_LAWS[wrong]
    monkeypatch.setattr(plant, "BrushLaw", law)
    name, overrides, duration = CASES[case]
    rows = check.compare(decktow.load_scenario(name, overrides), duration=duration, fine=False)
    failed = {(r["quantity"], r["element"]) for r in rows if not r["pass"]}
    assert must_fail is None or must_fail <= failed, (wrong, failed)
    worst = max(r["relative_difference"] for r in rows if r["quantity"] != "run_complete")
    assert worst > 1e3 * AGREEMENT, (wrong, worst)
    with pytest.raises(AssertionError, match="> 1e-06" if must_fail is None else sorted(must_fail)[0][0]):
        check_rows(rows, AGREEMENT)


def test_the_law_pieces_left_out_are_the_laws():
    """The mutated laws differ from the twin's law only in the piece left out: off full sliding the law
    without its sliding relaxation gives the law's forces and rates, and at zero deflection rate the law
    without its damping does too; at full sliding (and with a rate) each differs."""
    law = brush.BrushLaw(_Tire(nominal_load=40e3, sigma_y=0.2), 40e3)
    no_relax = _law_without(*NO_RELAXATION)(_Tire(nominal_load=40e3, sigma_y=0.2), 40e3)
    no_damp = _law_without(*NO_DAMPING)(_Tire(nominal_load=40e3, sigma_y=0.2), 40e3)
    small, large = ((0.0, 1e-4), (0.0, 0.1), 2.0, 40e3, (0.5, 0.5)), ((0.0, 0.1), (0.0, 0.3), 2.0, 40e3, (0.5, 0.5))
    assert no_relax.forces(*small) == law.forces(*small)
    assert no_relax.forces(*large)[3] != law.forces(*large)[3]
    steady = ((0.0, 1e-4), (0.0, 2.0 * 1e-4 / 0.2), 2.0, 40e3, (0.5, 0.5))  # V_sy = |V_x| v / sigma: no rate
    assert no_damp.forces(*steady) == pytest.approx(law.forces(*steady), abs=1e-9)
    assert no_damp.forces(*small)[1] != pytest.approx(law.forces(*small)[1], rel=1e-3)
