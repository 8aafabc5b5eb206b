"""decktow.sea.measured: a record written from a known harmonic motion is reproduced; bad records refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

from decktow.sea import measured as M

AMP = np.array([0.3, 0.2, 1.1, math.radians(4.0), math.radians(1.5), math.radians(0.8)])
PER = np.array([11.0, 13.0, 9.0, 14.0, 8.5, 12.0])
PHS = np.array([0.1, 1.2, -0.4, 0.7, 2.0, -1.0])


def harmonic(t):
    w = 2 * math.pi / PER
    arg = np.multiply.outer(t, w) + PHS
    return AMP * np.sin(arg), AMP * w * np.cos(arg)


@pytest.mark.parametrize("with_rates", [False, True])
@pytest.mark.parametrize("ext", [".csv", ".nc"])
def test_harmonic_record_reproduced_to_1e6(tmp_path, with_rates, ext):
    t = np.arange(0.0, 70.0 + 1e-9, 0.05)  # 20 Hz, as a motion reference unit records
    x, v = harmonic(t)
    p = tmp_path / f"rec{ext}"
    if ext == ".csv":
        M.write_measured_csv(p, t, x, v if with_rates else None)
    else:
        import xarray as xr

        f = np.array([1, 1, 1, 180 / math.pi, 180 / math.pi, 180 / math.pi])
        data = {f"{d}_{u}": ("time_s", x[:, i] * f[i]) for i, (d, u) in enumerate(zip(M.DOFS, M._UNIT, strict=True))}
        if with_rates:
            data |= {
                f"{d}_{u}_per_s": ("time_s", v[:, i] * f[i])
                for i, (d, u) in enumerate(zip(M.DOFS, M._UNIT, strict=True))
            }
        xr.Dataset(data, coords={"time_s": t}).to_netcdf(p, engine="h5netcdf")
    t0, dt, n = 2.0, 0.002, 30001  # 60 s at RK4 half-steps of a 4 ms step
    T = M.measured_table(p, t0, dt, n)
    tg = t0 + np.arange(n) * dt
    xe, ve = harmonic(tg)
    assert T.shape == (n, 12)
    assert np.all(np.abs(T[:, :6] - xe) <= 1e-6 * AMP)
    assert np.all(np.abs(T[:, 6:] - ve) <= 1e-6 * AMP * 2 * math.pi / PER)


def _write(tmp_path, t, x, name="bad.csv"):
    p = tmp_path / name
    M.write_measured_csv(p, t, x)
    return p


def test_refuses_time_not_increasing(tmp_path):
    t = np.arange(0.0, 20.0, 0.1)
    t[50] = t[49]
    p = _write(tmp_path, t, harmonic(t)[0])
    with pytest.raises(ValueError, match=r"column time_s, row 52: 4.9 s is not greater.*strictly increasing") as e:
        M.read_measured(p)
    assert str(p) in str(e.value)


def test_refuses_non_finite(tmp_path):
    t = np.arange(0.0, 20.0, 0.1)
    x = harmonic(t)[0]
    x[10, 3] = np.nan
    p = _write(tmp_path, t, x)
    with pytest.raises(ValueError, match=r"column roll_deg, row 12: nan is not finite"):
        M.read_measured(p)


def test_refuses_too_short(tmp_path):
    t = np.arange(0.0, 20.0, 0.1)
    p = _write(tmp_path, t, harmonic(t)[0])
    with pytest.raises(ValueError, match=r"ends at 19.9.* before the required end 30.0 s .*covers the run"):
        M.measured_table(p, 0.0, 0.004, 7501)
    with pytest.raises(ValueError, match=r"starts at 0.0 s, after the required start -1.0"):
        M.measured_table(p, -1.0, 0.004, 100)


def test_refuses_too_coarse(tmp_path):
    t = np.arange(0.0, 200.0, 1.0)  # 1 s sampling: over the 0.5 s cap
    p = _write(tmp_path, t, harmonic(t)[0])
    with pytest.raises(ValueError, match=r"column time_s, row \d+: sample interval 1 s > 0.5 s"):
        M.measured_table(p, 0.0, 0.004, 1000)
    # a fast motion (2 s period) sampled at 0.4 s: under the cap but only 5 samples per period
    x = 0.1 * np.sin(2 * math.pi * np.multiply.outer(t := np.arange(0.0, 60.0, 0.4), np.ones(6)) / 2.0)
    p = _write(tmp_path, t, x, "fast.csv")
    with pytest.raises(ValueError, match=r"Tz/10\); the shortest mean period is 2"):
        M.measured_table(p, 0.0, 0.004, 1000)


def test_refuses_missing_columns_and_partial_rates(tmp_path):
    p = tmp_path / "m.csv"
    p.write_text("time_s,surge_m,sway_m,heave_m,roll_deg,pitch_deg\n0,0,0,0,0,0\n")
    with pytest.raises(ValueError, match=r"no column 'yaw_deg or yaw_rad'"):
        M.read_measured(p)
    t = np.arange(0.0, 2.0, 0.1)
    x, v = harmonic(t)
    M.write_measured_csv(p, t, x, v, overwrite=True)  # replaces the broken file above
    lines = p.read_text().splitlines()
    lines[0] = lines[0].replace("yaw_deg_per_s", "yaw_dps")
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"all six or none; missing \['yaw_deg_per_s'\]"):
        M.read_measured(p)
