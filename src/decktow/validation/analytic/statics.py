"""Static gear loads (lever rule) and the capstan ratio at slip (Euler-Eytelwein): groups 1 and 4."""

from __future__ import annotations

import math

import numpy as np

from .closed_forms import GRAVITY, euler_eytelwein_ratio, lever_rule_gear_loads
from .common import GROUP_CAPSTAN, GROUP_STATIC, _row, _run, _winch_aircraft_calm


def _axles(gears):
    """Front and rear axle x [m] and the gears of each (front: the largest x)."""
    xs = np.array([g.position[0] for g in gears])
    x_front, x_rear = xs.max(), xs.min()
    front = [g for g in gears if g.position[0] == x_front]
    rear = [g for g in gears if g.position[0] == x_rear]
    if len(front) + len(rear) != len(gears):
        raise ValueError("lever rule: every gear must be on the front or the rear axle")
    for axle in (front, rear):
        if abs(sum(g.position[1] for g in axle)) > 1e-9:
            raise ValueError("lever rule: each axle's gears must be symmetric about the CG plane")
    return x_front, x_rear, front, rear


def _static_rows(body, gear_force, tire_fn, gear_names, tire_names, where, tolerance, note):
    """Strut and tire rows of one body: measured vs :func:`lever_rule_gear_loads`."""
    wheel_masses = {g.wheel_mass for g in body.gears}
    if len(wheel_masses) != 1:
        raise ValueError("lever rule: one wheel mass per body")
    mw = wheel_masses.pop()
    x_front, x_rear, front, _ = _axles(body.gears)
    n_front = len(front)
    loads = lever_rule_gear_loads(body.mass, mw, x_front, x_rear, n_front, len(body.gears) - n_front)
    rows = []
    for j, gear in enumerate(body.gears):
        axle = "front" if gear.position[0] == x_front else "rear"
        rows.append(
            _row(
                GROUP_STATIC,
                f"strut force, {where}",
                gear_names[j],
                gear_force[j],
                loads[f"strut_{axle}"],
                "N",
                tolerance,
                note,
            )
        )
    for j, gear in enumerate(body.gears):
        axle = "front" if gear.position[0] == x_front else "rear"
        tire_note = "strut share + wheel weight m_w g; " + note
        rows.append(
            _row(
                GROUP_STATIC,
                f"tire normal force, {where}",
                tire_names[j],
                tire_fn[j],
                loads[f"tire_{axle}"],
                "N",
                tolerance,
                tire_note,
            )
        )
    rows.append(
        _row(
            GROUP_STATIC,
            f"sum of strut forces, {where}",
            body.name,
            np.sum(gear_force),
            body.mass * GRAVITY,
            "N",
            1e-4,
            "closed form m g (the wheels hang below the struts)",
        )
    )
    rows.append(
        _row(
            GROUP_STATIC,
            f"sum of tire normal forces, {where}",
            body.name,
            np.sum(tire_fn),
            (body.mass + mw * len(body.gears)) * GRAVITY,
            "N",
            1e-3,
            "closed form (m + n m_w) g",
        )
    )
    return rows


def static_gear_load_rows(fast=False):
    """Group 1: the settled aircraft (winch preset) and tractor (rod preset) vs two-axle statics."""
    import decktow

    rows = []
    # -- the winch paper's aircraft: from 'touching' (struts extended, tires just touching) it settles
    settle = 4.0 if fast else 5.0
    sc = _winch_aircraft_calm(initial_state="touching", duration=settle, time_step=1e-3, output_step=0.01)
    _, ds = _run(sc)
    last = ds.isel(time=-1)
    start = float(np.abs(ds.gear_force.isel(time=0).values).max())
    note = f"settled {settle:g} s from 'touching' (strut loads {start:.2g} N at t = 0); test_static_loads: rel 0.01"
    rows += _static_rows(
        sc.aircraft,
        last.gear_force.values,
        last.tire_force.sel(direction="vertical").values,
        [str(g) for g in ds.gear.values],
        [str(t) for t in ds.tire.values],
        "winch aircraft",
        0.01,
        note,
    )

    # -- the rod paper's tractor: calm, from 'touching', drive holding still before traction_start
    duration, hold = (6.0, 5.0) if fast else (8.0, 7.0)
    ov = [
        "sea_state=0",
        "wind.speed=0",
        'initial_state="touching"',
        f"duration={duration!r}",
        f"traction_start={hold!r}",
        f"steady_start={hold!r}",
        "time_step=0.001",
        "output_step=0.01",
    ]
    sc = decktow.load_scenario("rod-traction", overrides=ov)
    _, ds = _run(sc)
    before = ds.sel(time=ds.time[ds.time < hold - 1e-9][-1])  # last sample with the drive holding still
    t_read = float(before.time)
    idx = [i for i, b in enumerate(ds.gear_body.values) if b == sc.tractors[0].name]
    bar = float(before.towbar_force.sel(tow_bar=sc.tow_bars[0].name, component="axial"))
    note = (
        f"settled {t_read:g} s from 'touching', tow bar attached (axial force {bar:.2g} N then), drive "
        "holding still; test_rod_traction checks the t = 0 static start at rel 1e-6"
    )
    rows += _static_rows(
        sc.tractors[0],
        before.gear_force.values[idx],
        before.tire_force.sel(direction="vertical").values[idx],
        [str(ds.gear.values[i]) for i in idx],
        [str(ds.tire.values[i]) for i in idx],
        "rod tractor",
        0.01,
        note,
    )
    return rows


def capstan_rows(fast=False):
    """Group 4: the three baseline winches made to slip; rope tension at slip over the tail tension.

    The braked aircraft is kicked aft (the front rope reaches its capstan's capacity) and, in a second
    run, forward (the rear ropes do); each winch is judged in the run where it slips longer. One aft kick
    made all three slip with the 16 mm rope (the rear ropes on the rebound); the stiffer 22 mm rope
    (docs/assumptions.md, "Rope sizing") rebounds to 70 kN of their 80 kN capacity, so each side gets its
    own kick.
    """
    from ...model.compile import compile_model

    duration, hold = (2.0, 1.98) if fast else (3.0, 2.98)
    sc = _winch_aircraft_calm(
        "traction_start=" + repr(hold),
        initial_state="static",
        duration=duration,
        time_step=1e-3,
        output_step=2e-3,
        keep_winches=True,
    )
    model = compile_model(sc)
    runs = []
    for kick in (-3.0, 3.0):  # [m/s] aft: the front rope to capacity; forward: the rear ropes
        y0 = model.y0.copy()
        y0[model.state_names.index("aircraft.vx")] = kick
        _, ds = _run(sc, y0)
        braked = ds.time < hold  # drums braked before traction_start: the capstan must hold or slip
        runs.append((kick, ds.rope_tension.where(braked, drop=True), ds.capstan_slip.where(braked, drop=True)))
    rows = []
    for w in sc.winches:
        kick, tension, slip = max(runs, key=lambda r: int(r[2].sel(winch=w.name).sum()))
        T = tension.sel(winch=w.name).values
        s = slip.sel(winch=w.name).values.astype(bool)
        T2 = w.capstan.tail_tension
        cf = euler_eytelwein_ratio(w.capstan.friction, w.capstan.wrap_angle)
        at_slip = float(T[s].max() / T2) if s.any() else float("nan")
        spread = float(np.ptp(T[s]) / T2) if s.any() else float("nan")
        rows.append(
            _row(
                GROUP_CAPSTAN,
                "T1/T2 at slip (rope tension / tail tension)",
                w.name,
                at_slip,
                cf,
                "1",
                1e-12,
                f"mu = {w.capstan.friction:g}, alpha = {math.degrees(w.capstan.wrap_angle):g} deg, "
                f"T2 = {T2:g} N; drum braked, aircraft kicked to {kick:g} m/s; slipping in {int(s.sum())} "
                f"samples (2 ms), spread of T/T2 over them {spread:.2g}; test_winch: rel 1e-13",
            )
        )
        grip = float(T[~s].max() / T2)
        rows.append(
            _row(
                GROUP_CAPSTAN,
                "largest T1/T2 while gripping (bound)",
                w.name,
                grip,
                cf,
                "1",
                1e-12,
                "closed form: upper bound; relative difference signed, grip / bound - 1 (<= 0 passes)",
                relative_difference=grip / cf - 1.0,
            )
        )
    return rows
