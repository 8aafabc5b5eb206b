"""The analytic set's rows of all groups and its markdown section for docs/validation.md."""

from __future__ import annotations

import time

import numpy as np

from .common import GROUP_CAPSTAN, GROUP_FREE, GROUP_MODES, GROUP_STATIC, GROUPS
from .dynamics import free_body_rows, natural_frequency_rows
from .statics import capstan_rows, static_gear_load_rows


def analytic_rows(fast: bool = False) -> list[dict]:
    """All rows of the four groups, in :data:`GROUPS` order.

    Parameters
    ----------
    fast : bool
        Shorter runs (settling 4 s instead of 5 s, the ringing run 20 s instead of 40 s, the free
        body 5 s instead of 10 s, the capstan 2 s instead of 3 s): the same checks, for tests.

    Returns
    -------
    list of dict
        Keys ``group, quantity, element, decktow, closed_form, unit, relative_difference, tolerance,
        pass, note``.
    """
    rows = []
    for build in (static_gear_load_rows, natural_frequency_rows, free_body_rows, capstan_rows):
        rows += build(fast)
    return rows


_GROUP_TEXT = {
    GROUP_STATIC: (
        "The winch paper's aircraft (Table 1: 13,000 kg, nose gear 4.6 m ahead of the CG, main gears 2 m "
        "behind it, 150 kg wheels) on a calm, level deck with no wind, ropes or path, released from "
        "'touching' (struts extended, tires just touching) and settled; and the rod paper's tractor "
        "(Table 5, 4000 kg, axles 2.0 m ahead and 0.37 m behind the CG, docs/assumptions.md) settled the "
        "same way in the calm `rod-traction` scenario, the drive holding still. Each wheel hangs below its "
        "strut, so the strut carries the body's share and the tire that plus the wheel's weight (lever "
        r"rule): $S_f = m g\, (-x_r) / (x_f - x_r) / n_f$, $S_r = m g\, x_f / (x_f - x_r) / n_r$, $F_n = S + m_w g$ "
        "(`lever_rule_gear_loads`; rigid-body equilibrium, e.g. Meriam & Kraige, Statics, ch. 3)."
    ),
    GROUP_MODES: (
        "The aircraft parked at its static state with every strut and tire damping set to 1 N s/m and the "
        "tire friction to 0, kicked (heave, roll and pitch rates, two strut rates) and left to ring; "
        "frequencies are the peaks of Hann-windowed, zero-padded spectra (parabolic interpolation). Wheel "
        r"hop, the wheel between its strut and tire springs with the body held still: $f = \sqrt{(k_s + k_z) "
        r"/ m_w} / 2\pi$ (winch paper Eqs. 8-9; quarter-car unsprung resonance, Gillespie, Fundamentals of "
        r"Vehicle Dynamics, ch. 5). Body modes: the undamped eigenfrequencies $\det(K - \omega^2 M) = 0$ of a "
        "9-DOF Lagrangian linearisation (surge, sway, heave, roll, pitch, yaw, three strut strokes) with the "
        r"wheel masses on their struts and the preloaded gears' geometric stiffness $-S \lvert a\rvert$ "
        "(`linear_9dof_matrices`; Goldstein, Classical Mechanics, ch. 6)."
    ),
    GROUP_FREE: (
        "One rigid body through the kernel's RK4 and right-hand side, with no gears, ropes or wind and "
        "gravity 0 (a model tuple built by hand, as tests/validation/test_torque_free_body.py does). "
        r"Torque-free, $E = \frac{1}{2}\, \omega \cdot I \omega$ and the inertial angular momentum $H = R I \omega$ "
        "are constant (Goldstein, "
        "Classical Mechanics, 3rd ed., 5.5-5.6); the Table 1 body spun mostly about its intermediate "
        "axis tumbles, and its rates are compared with Euler's equations integrated independently. For an "
        r"axisymmetric body ($I_1 = I_2 = I_t$) Euler's equations have the closed form $\omega_3$ = const, "
        r"$\omega_1 + i \omega_2 = (\omega_1 + i \omega_2)(0)\, e^{i \Omega t}$, "
        r"$\Omega = (I_3 - I_t)\, \omega_3 / I_t$ "
        r"(`axisymmetric_body_rates`; the table writes $\omega$ as w). With gravity on, $z = -g t^2 / 2$ "
        "(`free_fall`)."
    ),
    GROUP_CAPSTAN: (
        r"The three baseline winches of the `three-winch` preset ($\mu = 0.5$, two turns, $\alpha$ = 720 deg, "
        r"tail tension $T_2$ = 150 N) with their drums braked, the aircraft on a calm deck kicked aft at 3 m/s "
        "(the front rope reaches the capstan's capacity and slips, flag `capstan_slip`) and, in a second "
        "run, forward at 3 m/s (the rear ropes do); each winch is judged in the run where it slips longer. "
        r"Euler-Eytelwein: the tight side holds at most $T_1 = T_2 \exp(\mu\alpha)$, "
        r"$T_1/T_2 = \exp(2\pi) = 535.49$ (winch paper Eqs. 5-6; Meriam & Kraige, Statics, flexible belts). "
        "decktow clamps the rope tension at that capacity while slipping, so the T1/T2 rows check the "
        "capacity and the clamp; the bound rows check that no gripping sample exceeds it."
    ),
}


def _fmt(x):
    if not np.isfinite(x):
        return str(x)
    if x == 0.0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.6e}"
    return f"{x:.7g}"


def analytic_markdown(rows) -> str:
    """A markdown section: per group a paragraph (closed form, equation, source) and its table."""
    npass = sum(r["pass"] for r in rows)
    out = [
        "## Analytic checks",
        "",
        "Each value decktow computes beside its closed form, generated by "
        "`decktow.validation.analytic.analytic_rows()` (every decktow value measured from a run, every "
        "closed form from the documented functions of that module with the run's own parameters). "
        r"*rel. diff.* is $\lvert x_{decktow} - x_{closed} \rvert / \lvert x_{closed} \rvert$ "
        r"($x_{closed}$ the closed form) "
        "unless the note says otherwise; a row "
        f"passes when it is at most the tolerance, taken from the existing validation tests. {npass} of "
        f"{len(rows)} rows pass.",
        "",
    ]
    for number, group in enumerate(GROUPS, start=1):
        group_rows = [r for r in rows if r["group"] == group]
        if not group_rows:
            continue
        out += [f"### {number}. {group}", "", _GROUP_TEXT[group], ""]
        out += [
            "| quantity | element | decktow | closed form | unit | rel. diff. | tolerance | pass | note |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for r in group_rows:
            quantity, note = (str(r[k]).replace("|", "\\|") for k in ("quantity", "note"))
            out.append(
                f"| {quantity} | {r['element']} | {_fmt(r['decktow'])} | {_fmt(r['closed_form'])} | "
                f"{r['unit']} | {r['relative_difference']:.2e} | {r['tolerance']:.1e} | "
                f"{'yes' if r['pass'] else '**no**'} | {note} |"
            )
        out.append("")
    return "\n".join(out)


def main() -> None:  # pragma: no cover - `python -m decktow.validation.analytic`
    import sys

    t0 = time.perf_counter()
    rows = analytic_rows(fast="--fast" in sys.argv)
    print(analytic_markdown(rows))
    print(f"<!-- {len(rows)} rows, {sum(r['pass'] for r in rows)} pass, {time.perf_counter() - t0:.1f} s -->")
