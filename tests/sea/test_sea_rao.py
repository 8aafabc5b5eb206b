"""decktow.sea.rao: the VERES conventions checked physically, symmetry, interpolation, file round trips.

Long-wave limits (decktow conventions, k = omega^2 / g at the files' first frequency, 0.105 rad/s,
T = 60 s): surge -i cos(beta), sway -i sin(beta), heave 1, roll -i k sin(beta), pitch i k cos(beta),
yaw 0, for every heading of both ships (docs/sea.md, "RAO verification").
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from decktow.sea import rao as R

SHARED = Path("/work/shared/data/rao")
SHIPS = ["s175", "supply"]


@pytest.fixture(scope="module", params=SHIPS)
def rao(request):
    return R.load_rao(request.param)


def long_wave(beta_deg, k):
    b = np.radians(beta_deg)
    c, s = np.cos(b), np.sin(b)
    return np.array([-1j * c, -1j * s, 1.0, -1j * k * s, 1j * k * c, 0.0])


def test_long_wave_limits_every_heading_every_speed(rao):
    g = rao.particulars["g_m_s2"]
    k = rao.omega[0] ** 2 / g
    assert k == pytest.approx(0.00112, rel=0.01)
    for si, u in enumerate(rao.speed):
        for hi, b in enumerate(rao.heading):
            H = rao.values[si, hi, 0]
            e = long_wave(b, k)
            assert abs(H[2] - 1.0) < 0.003, (u, b, H[2])  # heave 1 in phase
            if u == 0.0:  # surge, sway: the horizontal particle motion (at speed, off by up to 0.19: docs/sea.md)
                assert abs(H[0] - e[0]) < 0.012, (u, b, H[0])
                assert abs(H[1] - e[1]) < 0.012, (u, b, H[1])
            assert abs(H[4] - e[4]) < (0.05 if u == 0.0 else 0.15) * k, (u, b, H[4])  # pitch follows the slope
            assert abs(H[5]) < 0.5 * k, (u, b, H[5])
            sb = math.sin(math.radians(b))
            if abs(sb) > 0.5:  # roll: the slope's phase; 1.35 k (S-175) and 1.62 k (supply) at 60 s
                ratio = H[3] / e[3]
                assert abs(ratio.imag) < 0.1 * abs(ratio) and 1.0 < ratio.real < 1.7, (u, b, ratio)


def test_heave_lags_near_resonance_exp_plus_i_omega_t(rao):
    # beam seas, zero speed: the heave phase passes -90 deg near resonance (a lag in exp(+i omega t))
    H = rao.at(90.0, 0.0)[:, 2]
    ph = np.angle(H)
    i = int(np.argmin(np.abs(ph + math.pi / 2)))
    assert 0.6 < rao.omega[i] < 1.3
    assert np.all(H.imag[(rao.omega > 0.3) & (rao.omega < rao.omega[i])] < 0)


def test_s175_heading_180_is_head_seas():
    r = R.load_rao("s175")
    u = r.speed[-1]
    head = np.abs(r.at(180.0, u)[:, 2])
    follow = np.abs(r.at(0.0, u)[:, 2])
    zero = np.abs(r.at(180.0, 0.0)[:, 2])
    i = int(np.argmax(head))
    assert head[i] > 1.4 and r.omega[i] == pytest.approx(0.546, abs=0.01)  # resonance reached at lower omega
    we = r.omega[i] + r.omega[i] ** 2 * u / 9.81
    assert 0.8 < we < 0.9  # ... because the encounter frequency is higher: the heave natural frequency
    assert follow.max() < 1.001 and zero.max() < 1.001


def test_port_starboard_symmetry(rao):
    for b in rao.heading[(rao.heading != 0) & (rao.heading != 180)]:
        i = int(np.flatnonzero(rao.heading == b)[0])
        j = int(np.flatnonzero(rao.heading == (360.0 - b) % 360.0)[0])
        assert np.array_equal(rao.values[:, j], rao.values[:, i] * R.MIRROR)
    # head and following seas have no sway, roll or yaw at all
    for b in (0.0, 180.0):
        H = rao.at(b, 0.0)
        assert np.abs(H[:, [1, 3, 5]]).max() < 1e-6


def test_roll_peak_as_the_data_readme_measured():
    for name, peak, w in (("s175", 0.063, 0.314), ("supply", 0.054, 0.661)):
        H = np.abs(R.load_rao(name).at(270.0, 0.0)[:, 3])
        i = int(np.argmax(H))
        assert H[i] == pytest.approx(peak, abs=0.001) and R.load_rao(name).omega[i] == pytest.approx(w, abs=0.001)


def test_packaged_equals_reader_and_carries_licence(rao):
    src = SHARED / f"{rao.name}.re1"
    if not src.exists():
        pytest.skip("shared VERES files not present")
    r = R.read_re1(src)
    assert np.array_equal(r.values, rao.values) and np.array_equal(r.heading, rao.heading)
    assert np.array_equal(r.omega, rao.omega) and np.array_equal(r.speed, rao.speed)
    assert r.reference_point == rao.reference_point
    assert "MIT License" in rao.attrs["license"] and "Fossen" in rao.attrs["license"]
    assert "MSS" in rao.attrs["provenance"]
    lic = Path(R.__file__).parent / "data" / "LICENSE-MSS.txt"
    assert lic.read_text() == rao.attrs["license"]


def test_reference_points():
    s = R.load_rao("s175")
    assert s.reference_point == pytest.approx((-2.54748, 0.0, 9.55))  # LCG 2.55 m aft of Lpp/2, VCG
    assert s.particulars["lpp_m"] == 175.0 and s.particulars["beam_m"] == pytest.approx(25.4)
    assert R.load_rao("supply").reference_point == pytest.approx((-5.38592, 0.0, 6.0))


def test_interpolation_heading_wraps_and_is_linear_in_complex():
    r = R.load_rao("s175")
    w = r.omega
    a, b = r.at(350.0, 5.14444), r.at(0.0, 5.14444)
    assert np.allclose(r.at(355.0, 5.14444), 0.5 * (a + b), rtol=0, atol=1e-15)
    assert np.allclose(r.at(715.0, 5.14444), r.at(355.0, 5.14444), rtol=0, atol=1e-15)
    s0, s1 = r.speed[1], r.speed[2]
    mid = r.at(120.0, 0.5 * (s0 + s1))
    assert np.allclose(mid, 0.5 * (r.at(120.0, s0) + r.at(120.0, s1)), rtol=0, atol=1e-15)
    # tabulated points are returned exactly; frequency interpolation linear; zero above the table
    assert np.array_equal(r.at(130.0, s1), r.values[2, 13])
    wm = 0.5 * (w[4] + w[5])
    assert np.allclose(r.evaluate(wm, 130.0, s1), 0.5 * (r.values[2, 13, 4] + r.values[2, 13, 5]), atol=1e-15)
    assert np.all(r.evaluate(5.0, 130.0, 0.0) == 0) and np.array_equal(r.evaluate(0.01, 130.0, 0.0), r.values[0, 13, 0])


def test_speed_outside_table():
    r = R.load_rao("supply")
    assert np.array_equal(r.at(150.0, 5.0), r.at(150.0, 0.0))  # nearest (the only) speed
    with pytest.raises(ValueError, match="outside the tabulated"):
        r.at(150.0, 5.0, outside="raise")


def test_netcdf_and_csv_round_trip(tmp_path):
    r = R.load_rao("s175")
    p = tmp_path / "s.nc"
    r.to_netcdf(p, half=False)
    q = R.load_rao(p)
    assert np.array_equal(q.values, r.values) and q.reference_point == r.reference_point
    assert q.particulars["lpp_m"] == 175.0
    c = tmp_path / "s.csv"
    R.write_rao_csv(R.RAO(r.omega, r.heading, r.speed[:2], r.values[:2], r.reference_point, r.particulars), c)
    q = R.load_rao(c)
    assert np.array_equal(q.values, r.values[:2]) and np.array_equal(q.heading, r.heading)
    assert q.reference_point == r.reference_point and q.particulars["lpp_m"] == 175.0


def test_csv_one_side_is_mirrored(tmp_path):
    r = R.load_rao("supply")
    full = tmp_path / "full.csv"
    R.write_rao_csv(r, full)
    lines = full.read_text().splitlines()
    side = (0.0,) + tuple(range(180, 360))  # 180..350 and 0 (= 360), its own mirror
    keep = [ln for ln in lines if ln.startswith(("#", "speed")) or float(ln.split(",")[1]) in side]
    assert len(keep) < len(lines)
    c = tmp_path / "half.csv"
    c.write_text("\n".join(keep) + "\n")
    q = R.read_rao_csv(c)
    assert np.array_equal(q.heading, r.heading) and np.array_equal(q.values, r.values)


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda rows: rows[:-1], r"no row for speed"),
        (lambda rows: rows + [rows[-1]], r"already given in row"),
        (lambda rows: rows[:3] + [rows[3].replace(rows[3].split(",")[5], "nan", 1)] + rows[4:], r"row \d+: nan"),
        (lambda rows: [rows[0].replace("yaw_im", "yaw_i")] + rows[1:], r"missing columns \['yaw_im'\]"),
    ],
)
def test_csv_refusals(tmp_path, edit, match):
    r = R.load_rao("supply")
    c = tmp_path / "ok.csv"
    R.write_rao_csv(r, c)
    lines = c.read_text().splitlines()
    meta = [ln for ln in lines if ln.startswith("#")]
    rows = [ln for ln in lines if not ln.startswith("#")]
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(meta + edit(rows)) + "\n")
    with pytest.raises(ValueError, match=match) as err:
        R.read_rao_csv(bad)
    assert str(bad) in str(err.value)


def test_load_rao_refuses_unknown():
    with pytest.raises(ValueError, match="neither a packaged name"):
        R.load_rao("titanic")
