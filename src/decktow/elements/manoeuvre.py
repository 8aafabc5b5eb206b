"""A ship's steady turn in the motion table (docs/sea.md, "Manoeuvres").

The simulation frame moves with the ship's forward speed U along its heading at t = 0 (physics.ship).
In a turn the heading psi(t) = integral of the yaw rate r(t), and the motion reference point moves in
that frame at ``U (cos psi - 1, sin psi)``: its velocity turns with the heading, so a body at rest on
the deck is accelerated by ``U r`` toward the turn's centre (plus ``r^2`` times its distance from the
reference point). The heel follows the yaw rate's ramp. The sea's (or the papers' harmonic) motion is
carried along in the turning ship's axes: its surge and sway turn with the heading, its roll and yaw
add to the heel and the heading. Everything is a row of the six-DOF table (positions and rates), which
the kernel reads as any other motion.
"""

from __future__ import annotations

import math

import numpy as np

from ..physics import ship as S

GRAVITY = 9.80665  # [m/s^2]
NAME = "steady turn"  # the manoeuvre's name in results.nc (``manoeuvre``), summary.json and a study's table
_GAUSS = np.polynomial.legendre.leggauss(5)  # the heading integrals over each row interval of the ramp


def steady_heel(sc) -> tuple[float, str]:
    """The turn's steady heel [rad] and where it comes from: ``ship.manoeuvre.heel``, or the balance
    of the centrifugal heeling moment and the righting moment,
    ``tan phi = U r (KG - T/2) / (g GM)`` (Rawson and Tupper, Basic Ship Theory, 5th ed., 2001,
    section 12 "Heel when turning": the hull's lateral force acts near half the draught, the ship's
    inertia at G; the same lever KG - T/2 as the IMO Intact Stability Code 2008, Part A 3.1.2.4)."""
    m, ship = sc.ship.manoeuvre, sc.ship
    if m.heel is not None:
        return float(m.heel), "given (ship.manoeuvre.heel)"
    p = ship.particulars
    lever = m.kg - 0.5 * p.draught
    phi = math.atan(ship.speed * m.yaw_rate * lever / (GRAVITY * p.gm))
    text = (
        f"steady-turn heel tan(phi) = U r (KG - T/2) / (g GM) with U = {ship.speed:g} m/s, "
        f"r = {math.degrees(m.yaw_rate):g} deg/s, KG = {m.kg:g} m, T = {p.draught:g} m, GM = {p.gm:g} m"
    )
    return phi, text


def ramp_shape(m, t: np.ndarray):
    """The turn's half-cosine ramp at times ``t``: its value s in 0..1 and rate ds/dt [1/s]."""
    if m.ramp <= 0.0:
        return (t >= m.start).astype(float), np.zeros_like(t)
    tau = np.clip((t - m.start) / m.ramp, 0.0, 1.0)
    s = 0.5 * (1.0 - np.cos(np.pi * tau))
    ds = np.where((tau > 0.0) & (tau < 1.0), 0.5 * np.pi / m.ramp * np.sin(np.pi * tau), 0.0)
    return s, ds


def heading(m, t: np.ndarray):
    """Heading change psi [rad] and yaw rate r [rad/s] at times ``t`` (the integral of r s(t))."""
    r0 = m.yaw_rate
    s, _ = ramp_shape(m, t)
    if m.ramp <= 0.0:
        return r0 * np.maximum(t - m.start, 0.0), r0 * s
    tau = np.clip((t - m.start) / m.ramp, 0.0, 1.0)
    during = 0.5 * r0 * m.ramp * (tau - np.sin(np.pi * tau) / np.pi)
    after = r0 * (0.5 * m.ramp + np.maximum(t - m.start - m.ramp, 0.0))
    return np.where(tau < 1.0, during, after), r0 * s


def path(m, speed: float, t: np.ndarray):
    """Position [m] of the reference point in the frame at times ``t`` (increasing): the integrals of
    ``U (cos psi - 1)`` and ``U sin psi``; 5-point Gauss-Legendre over each interval during the ramp,
    the circle's closed form after it."""
    psi, _ = heading(m, t)
    x, y = np.zeros_like(t), np.zeros_like(t)
    t1 = m.start + m.ramp
    ramp_rows = np.flatnonzero((t > m.start) & (t <= t1))
    if ramp_rows.size:  # the integral from the previous row (or the start) to each row in the ramp
        lo, hi = np.maximum(t[ramp_rows - 1], m.start), t[ramp_rows]  # row 0 (t = 0) is never after the start
        nodes, weights = _GAUSS
        tq = 0.5 * (hi - lo)[:, None] * (nodes[None, :] + 1.0) + lo[:, None]
        pq, _ = heading(m, tq.ravel())
        pq = pq.reshape(tq.shape)
        half = 0.5 * (hi - lo)
        x[ramp_rows] = np.cumsum(half * (speed * (np.cos(pq) - 1.0) @ weights))
        y[ramp_rows] = np.cumsum(half * (speed * np.sin(pq) @ weights))
    after = t > t1
    if np.any(after):
        x1, y1 = _at_ramp_end(m, speed)
        psi1 = heading(m, np.array([t1]))[0][0]
        r0 = m.yaw_rate
        x[after] = x1 + speed / r0 * (np.sin(psi[after]) - math.sin(psi1)) - speed * (t[after] - t1)
        y[after] = y1 - speed / r0 * (np.cos(psi[after]) - math.cos(psi1))
    return x, y


def _at_ramp_end(m, speed: float) -> tuple[float, float]:
    """The reference point's position at the end of the ramp [m] (Gauss-Legendre over 64 panels)."""
    if m.ramp <= 0.0:
        return 0.0, 0.0
    edges = m.start + m.ramp * np.linspace(0.0, 1.0, 65)
    nodes, weights = _GAUSS
    half = 0.5 * np.diff(edges)
    tq = half[:, None] * (nodes[None, :] + 1.0) + edges[:-1, None]
    pq = heading(m, tq.ravel())[0].reshape(tq.shape)
    return float(np.sum(half * (speed * (np.cos(pq) - 1.0) @ weights))), float(
        np.sum(half * (speed * np.sin(pq) @ weights))
    )


def harmonic_table(sc, dt: float, n: int) -> np.ndarray:
    """The papers' harmonic roll, pitch and heave (winch paper Eq. 11) as motion-table rows at ``j dt``."""
    t = np.arange(n) * dt
    table = np.zeros((n, S.TAB_N))
    for col, h in ((S.TAB_ROLL, sc.ship.roll), (S.TAB_PITCH, sc.ship.pitch), (S.TAB_HEAVE, sc.ship.heave)):
        if h is None or h.amplitude == 0.0:
            continue
        w = 2.0 * np.pi / h.period
        table[:, col] = h.amplitude * np.sin(w * t + h.phase)
        table[:, S.TAB_RATE + col] = h.amplitude * w * np.cos(w * t + h.phase)
    return table


def turn(sc, table: np.ndarray, dt: float) -> dict:
    """Carry the motion ``table`` (rows at ``j dt``) along the turn, in place; its results.nc attributes."""
    m, speed = sc.ship.manoeuvre, sc.ship.speed
    t = np.arange(table.shape[0]) * dt
    psi, r = heading(m, t)
    s, ds = ramp_shape(m, t)
    px, py = path(m, speed, t)
    heel, heel_source = steady_heel(sc)
    c, sn = np.cos(psi), np.sin(psi)
    xs, ys = table[:, S.TAB_SURGE].copy(), table[:, S.TAB_SWAY].copy()
    vxs, vys = table[:, S.TAB_RATE + S.TAB_SURGE].copy(), table[:, S.TAB_RATE + S.TAB_SWAY].copy()
    table[:, S.TAB_SURGE] = px + c * xs - sn * ys
    table[:, S.TAB_SWAY] = py + sn * xs + c * ys
    table[:, S.TAB_RATE + S.TAB_SURGE] = speed * (c - 1.0) + c * vxs - sn * vys - r * (sn * xs + c * ys)
    table[:, S.TAB_RATE + S.TAB_SWAY] = speed * sn + sn * vxs + c * vys + r * (c * xs - sn * ys)
    table[:, S.TAB_ROLL] += heel * s
    table[:, S.TAB_RATE + S.TAB_ROLL] += heel * ds
    table[:, S.TAB_YAW] += psi
    table[:, S.TAB_RATE + S.TAB_YAW] += r
    return {
        "manoeuvre": NAME,
        "manoeuvre_start_s": m.start,
        "manoeuvre_ramp_s": m.ramp,
        "manoeuvre_yaw_rate_deg_s": math.degrees(m.yaw_rate),
        "manoeuvre_turning_radius_m": speed / abs(m.yaw_rate),
        "manoeuvre_centripetal_m_s2": speed * abs(m.yaw_rate),
        "manoeuvre_heel_deg": math.degrees(heel),
        "manoeuvre_heel_source": heel_source,
        "manoeuvre_heading_change_deg": math.degrees(float(psi[-1])),
    }


def warnings(sc, meta: dict) -> list[str]:
    """What the turn leaves as it was at its start: the synthetic wind's ship-speed part (the kernel's
    wind, winch paper Eq. 12, is V_wind - U along the start heading's x for the whole run; it loads every
    body with a wind area, also with wind.speed = 0) and the waves' heading relative to the ship."""
    out = []
    dpsi = math.radians(abs(meta["manoeuvre_heading_change_deg"]))
    if any(b.wind_area > 0.0 for b in (sc.aircraft, *sc.tractors)):
        err = 2.0 * sc.ship.speed * math.sin(0.5 * min(dpsi, math.pi))
        out.append(
            f"ship.manoeuvre: the synthetic wind (wind.speed - ship.speed along the start heading) keeps its "
            f"direction in the frame; its ship-speed part does not turn with the ship: by the end of the run the "
            f"wind over the deck is off by up to {err:.3g} m/s (heading change {math.degrees(dpsi):.3g} deg; "
            'docs/sea.md, "Manoeuvres")'
        )
    if sc.sea is not None:
        out.append(
            "ship.manoeuvre: the sea's motion is that of the start heading (sea.heading relative to the ship), "
            f"carried along the turn; the heading changes by {math.degrees(dpsi):.3g} deg over the run (docs/sea.md)"
        )
    return out


def check(sc) -> list[str]:
    """Refusals that need the run's timing and the heel: a turn that starts after the run, a heel step."""
    m = sc.ship.manoeuvre
    out = []
    if m.start >= sc.duration:
        out.append(
            f"ship.manoeuvre.start = {m.start:g} s: the rule is a start before the run's end (duration = "
            f"{sc.duration:g} s)"
        )
    heel, _ = steady_heel(sc)
    if m.ramp <= 0.0 and heel != 0.0:
        out.append(
            f"ship.manoeuvre.ramp = 0 s with a heel of {math.degrees(heel):.3g} deg: the rule is a ramp > 0 when "
            "the turn heels the ship (a heel step would move the deck by a jump)"
        )
    return out
