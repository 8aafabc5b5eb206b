"""Irregular and measured ship motion through the whole model (docs/sea.md).

The kernel reads the ship's six-DOF motion from a table at the RK4 stage times (physics/ship.py
table_state); these tests check the scenario -> table -> kernel -> outputs chain against the papers'
harmonic closed form and against itself.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import decktow
from decktow.analysis import six_dof
from decktow.errors import ScenarioError
from decktow.physics import ship as S
from decktow.sea.measured import write_measured_csv
from validation_sea_model import harmonic_record

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")


@pytest.fixture(scope="module")
def measured_vs_harmonic(tmp_path_factory):
    """rod-traction-ss4 (harmonic, sea state 4, 13 m/s wind) for 12 s, and the same run driven by a
    measured-motion file written from its harmonic motion at 20 ms."""
    folder = tmp_path_factory.mktemp("measured")
    base = decktow.load_scenario("rod-traction-ss4", ["duration=12 s", "steady_start=6 s"])
    t = np.arange(0, 12.5, 0.02)
    values, rates = harmonic_record(base, t)
    write_measured_csv(folder / "motion.csv", t, values, rates)
    (folder / "measured.toml").write_text(
        'extends = "rod-traction-ss4"\nduration = "12 s"\nsteady_start = "6 s"\n'
        '[sea]\nmotion = "motion.csv"\nramp = "0 s"\n',
        encoding="utf-8",
    )
    harmonic = decktow.simulate(base)
    measured = decktow.simulate(folder / "measured.toml")
    return harmonic, measured


def test_a_measured_file_of_the_harmonic_motion_reproduces_the_harmonic_run(measured_vs_harmonic):
    harmonic, measured = measured_vs_harmonic
    assert harmonic.complete and measured.complete
    assert measured.data.attrs["sea_kind"] == "measured"
    worst = {}
    for name, a in harmonic.data.data_vars.items():
        if not np.issubdtype(a.dtype, np.floating):
            continue
        b = measured.data[name]
        scale = float(np.nanmax(np.abs(a.values))) or 1.0
        worst[name] = float(np.nanmax(np.abs(a.values - b.values))) / scale
    # the record is a cubic Hermite spline through exact values and rates at 20 ms: (omega h)^4 / 384
    bad = {k: v for k, v in worst.items() if v > 1e-6}
    assert not bad, bad


def test_the_kernel_sees_the_table_rows_exactly_at_the_output_times():
    """Output sample i is time i * output_step = row 2 i stride of the half-step table."""
    sc = decktow.load_scenario("rod-traction-irregular", ["duration=4 s", "steady_start=3 s"])
    model = decktow.model.compile_model(sc)
    r = decktow.simulate(sc)
    table = np.asarray(model.arrays.ship_table)
    rows = table[:: 2 * model.stride][: r.data.sizes["time"]]
    motion = six_dof(r.data, "ship").values
    np.testing.assert_array_equal(motion[:, :3], rows[:, :3])
    np.testing.assert_allclose(np.radians(motion[:, 3:]), rows[:, 3:6], rtol=1e-15, atol=0)
    assert model.arrays.ship[S.SHIP_MODE] == S.SHIP_MODE_TABLE
    assert model.arrays.ship[S.SHIP_TABLE_RATE] == pytest.approx(2.0 / sc.time_step)


def test_the_deck_origin_moves_with_the_lever_arm_of_the_spot():
    """deck translation = ship translation + R spot - spot (the rotations equal): for the preset's spot 25 m aft,
    pitch raises the deck."""
    sc = decktow.load_scenario("rod-traction-irregular", ["duration=4 s", "steady_start=3 s"])
    ds = decktow.simulate(sc).data
    ship, deck = six_dof(ds, "ship"), six_dof(ds, "deck")
    spot = np.array(sc.ship.spot)
    for i in range(0, ds.sizes["time"], 37):
        x, y, z, phi, theta, psi = ship.isel(time=i).values * np.array([1, 1, 1] + [math.pi / 180] * 3)
        R = np.array(S.rot_z.py_func(psi)).reshape(3, 3)
        R = R @ np.array(S.rot_x.py_func(phi)).reshape(3, 3) @ np.array(S.rot_y.py_func(theta)).reshape(3, 3)
        want = np.array([x, y, z]) + R @ spot - spot
        np.testing.assert_allclose(deck.isel(time=i).values[:3], want, atol=1e-12)
        np.testing.assert_allclose(deck.isel(time=i).values[3:], ship.isel(time=i).values[3:], atol=0)


def test_same_seed_same_motion_bit_for_bit_and_another_seed_differs():
    a = decktow.simulate("rod-traction-irregular", ["duration=4 s", "steady_start=3 s"]).data
    b = decktow.simulate("rod-traction-irregular", ["duration=4 s", "steady_start=3 s"]).data
    c = decktow.simulate("rod-traction-irregular", ["duration=4 s", "steady_start=3 s", "sea.seed=2"]).data
    for name in ("ship_translation", "ship_rotation", "gear_force", "cg_position"):
        np.testing.assert_array_equal(a[name].values, b[name].values)
    assert not np.array_equal(a["ship_rotation"].values, c["ship_rotation"].values)
    assert a.attrs["sea_seed"] == 1 and c.attrs["sea_seed"] == 2
    for key in ("sea_spectrum", "sea_hs_m", "sea_tp_s", "sea_heading_deg", "ship_rao", "ship_speed_m_s"):
        assert key in a.attrs, key


def test_the_ramp_starts_the_motion_from_rest():
    ds = decktow.simulate("rod-traction-irregular", ["duration=4 s", "steady_start=3 s"]).data
    first = six_dof(ds, "ship").isel(time=0).values
    assert np.all(first == 0.0)
    assert np.all(ds["deck_velocity"].isel(time=0).values == 0.0)


def test_sea_and_harmonic_motion_in_one_file_are_refused(tmp_path):
    f = tmp_path / "both.toml"
    f.write_text('extends = "rod-traction"\nsea_state = 3\n[ship]\nrao = "supply"\n[sea]\nhs = "2 m"\ntp = "8 s"\n')
    with pytest.raises(ScenarioError, match="not both"):
        decktow.load_scenario(f)


def test_a_file_with_sea_over_a_harmonic_preset_replaces_its_motion(tmp_path):
    f = tmp_path / "sea.toml"
    f.write_text('extends = "three-winch"\n[ship]\nrao = "supply"\n[sea]\nhs = "2 m"\ntp = "8 s"\n')
    sc = decktow.load_scenario(f)
    assert sc.sea is not None and sc.ship.roll is None and sc.sea_state is None
    # and back: a harmonic sea state over the irregular preset drops its [sea]
    sc = decktow.load_scenario("three-winch-irregular", ["sea_state=3"])
    assert sc.sea is None and sc.sea_state == 3


def test_an_irregular_sea_needs_raos():
    with pytest.raises(ScenarioError, match="needs the ship's RAOs"):
        decktow.load_scenario("three-winch", ["sea.hs=2 m", "sea.tp=8 s"])


def test_a_speed_the_rao_set_has_no_data_near_is_refused():
    sc = decktow.load_scenario("rod-traction-irregular", ["ship.speed=5 m/s", "duration=4 s", "steady_start=3 s"])
    with pytest.raises(ScenarioError, match="outside the RAO's speeds"):
        decktow.model.compile_model(sc)


def test_the_parametric_rao_runs_from_particulars(tmp_path):
    f = tmp_path / "parametric.toml"
    f.write_text(
        'extends = "rod-traction"\nduration = "4 s"\nsteady_start = "3 s"\n'
        '[ship.particulars]\nlength = "82.8 m"\nbeam = "19.2 m"\ndraught = "6 m"\nblock_coefficient = 0.7\n'
        'gm = "1.5 m"\nroll_period = "9.5 s"\n[sea]\nhs = "3.25 m"\ntp = "9.7 s"\nheading = "150 deg"\n'
    )
    with pytest.raises(ScenarioError, match="ship.spot: required"):
        decktow.load_scenario(f)  # a parametric ship has no known deck: the spot must be given
    f.write_text(
        f.read_text().replace("[ship.particulars]", '[ship]\nspot = ["-30 m", "0 m", "3 m"]\n[ship.particulars]')
    )
    r = decktow.simulate(f)
    assert r.complete
    assert "parametric" in r.data.attrs["ship_rao"]
    assert float(np.abs(r.data["ship_rotation"].sel(rotation="roll")).max()) > 0.1  # it rolls, in degrees


@pytest.mark.slow
def test_cli_refuses_a_bad_measured_file_before_running(tmp_path):
    (tmp_path / "motion.csv").write_text("time_s,surge_m,sway_m,heave_m,roll_deg,pitch_deg,yaw_deg\n0,0,0,0,0,0,0\n")
    (tmp_path / "m.toml").write_text('extends = "rod-traction"\n[sea]\nmotion = "motion.csv"\n')
    out = tmp_path / "out"
    p = subprocess.run(
        [sys.executable, "-m", "decktow", "run", str(tmp_path / "m.toml"), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2, p.stderr + p.stdout
    assert "motion.csv" in p.stderr + p.stdout
    assert not (out / "results.nc").exists()


def test_a_packaged_rao_brings_a_deck_spot_and_the_papers_spot_is_dropped():
    """[sea] over a harmonic preset: the preset's spot (on the rotation centre, the papers' reading) goes
    with its motion; the packaged ship's documented deck spot applies unless one is given."""
    from decktow.scenario.schema import DEFAULT_SPOTS

    sc = decktow.load_scenario("three-winch", ["sea.hs=3 m", "sea.tp=9 s", "ship.rao=s175"])
    assert sc.ship.spot == list(DEFAULT_SPOTS["s175"])
    assert "default" in sc.notes["ship.spot"]
    given = ['ship.spot=["-1 m", "0 m", "1 m"]', "sea.hs=3 m", "sea.tp=9 s", "ship.rao=s175"]
    assert decktow.load_scenario("three-winch", given).ship.spot == [-1.0, 0.0, 1.0]
    assert decktow.load_scenario("three-winch-irregular", ["sea_state=2"]).ship.spot == [0.0, 0.0, 0.0]


@pytest.mark.slow
def test_mujoco_reads_the_same_table_and_agrees():
    """The MuJoCo check re-derives the six-DOF kinematics (A_z A_x A_y, its angular velocity) from the
    same motion table. It validates integration and kinematics, not the sea (the table is decktow's)
    nor the force laws (the check re-implements the same ones)."""
    from decktow.validation import mujoco as check

    if not check.mujoco_available():
        pytest.skip("mujoco is not installed (the [mujoco] extra)")
    rows = check.compare("rod-traction-irregular", duration=6.0, fine=False)
    assert rows and all(r["pass"] for r in rows), [r for r in rows if not r["pass"]]
    worst = max(float(r["relative_difference"]) for r in rows)
    assert worst < 1e-8


def test_a_motion_table_over_the_memory_limit_is_refused_before_it_is_built(monkeypatch):
    monkeypatch.setenv("DECKTOW_MAX_MEMORY", "100 MB")
    sc = decktow.load_scenario("rod-traction-irregular", ["duration=2000 s"])
    with pytest.raises(ScenarioError, match="motion table needs about 288 MB"):
        decktow.model.compile_model(sc)
