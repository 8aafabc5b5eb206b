"""Winches: rope (winch paper Eq. 7), capstan (Eq. 6), drum and controller (section 2.3)."""

from __future__ import annotations

import math

import numpy as np

from ...physics import layout as L
from ...physics import winch as W
from .base import Draw, Limit, Output, Summary, column_names, fitting, fittings_at_start
from .stability import mode_rate

KIND = "winch"
ORDER = 30
ARRAYS = {"winch_f": L.WF_N, "winch_i": L.WI_N}
PARAMS = column_names(L, "WF_", "WF_N")
RECORD, RECORD_COLUMNS = "winch", L.WO_N
TABLE = "winches"  # its scenario list (no Scenario validator changes it)

BRAKE_TIME = 0.05  # [s] the end-of-travel brake's tracking time constant tau_b; see docs/assumptions.md

capstan_capacity = W.capstan_capacity.py_func

OUTPUTS = (
    Output(
        "rope_tension",
        L.WO_TENSION,
        "N",
        "rope tension at the traction point",
        dim="winch",
        summaries=(
            Summary("max", "max_rope_tension_N"),
            Summary("time_of_max", "time_of_max_rope_tension_s"),
            # the winch paper's "traction stage" after the start surge
            Summary("max", "max_rope_tension_steady_N", window="steady"),
        ),
    ),
    Output(
        "capstan_slip",
        L.WO_SLIP,
        "1",
        "rope slipping on the capstan (1) or gripping (0)",
        dim="winch",
        dtype="int8",
        summaries=(Summary("any_flag", "capstan_slip"),),
    ),
    Output("rope_free_length", L.WO_FREE_LENGTH, "m", "unstretched rope length paid out", dim="winch"),
    Output("drum_speed", L.WO_DRUM_SPEED, "m/s", "capstan drum surface speed, reel-in positive", dim="winch"),
    Output(
        "winch_motor_force",
        L.WO_MOTOR,
        "N",
        "winch motor pull at the drum surface (the PID's output in speed mode), within the drive's torque-speed "
        "envelope",
        dim="winch",
    ),
    Output(
        "winch_end_of_travel",
        L.WO_END_OF_TRAVEL,
        "1",
        "end-of-travel brake governs the drum (1): it stops the free rope length at min_free_length",
        dim="winch",
        dtype="int8",
        summaries=(Summary("first_flag_time", "winch_end_of_travel_s", "end-of-travel brake from [s]"),),
    ),
)

LIMITS = (Limit("rope_safe_working_load", "rope_tension", "N", metric="max_rope_tension_N"),)
DRAW = (
    Draw(
        "deck_link",
        "winches",
        lambda sc: [
            {"name": w.name, "deck": w.deck_point[:2], "body": w.body, "att": fitting(sc, w.body, w.attachment)}
            for w in sc.winches
        ],
        force="rope_tension",
        peaks=True,  # the snatch at the start
        limit="rope_safe_working_load",
    ),
)


def compile(build) -> None:
    winches = build.scenario.winches
    bodies, body_names = build.scenario.bodies, build.names["body"]
    wf = np.zeros((len(winches), L.WF_N))
    wi = np.zeros((len(winches), L.WI_N), dtype=np.int64)
    for k, w in enumerate(winches):
        body = bodies[body_names.index(w.body)]
        wf[k, L.WF_DX : L.WF_DZ + 1] = w.deck_point
        wf[k, L.WF_AX], wf[k, L.WF_AY] = w.attachment[0], w.attachment[1]
        wf[k, L.WF_AZ] = w.attachment[2] - body.cg_height  # height above deck -> body axes
        wf[k, L.WF_EA], wf[k, L.WF_TAU] = w.rope.axial_stiffness, w.rope.damping_time
        wf[k, L.WF_TAIL] = w.capstan.tail_tension
        wf[k, L.WF_MEQ] = w.drum.inertia / w.drum.radius**2
        wf[k, L.WF_CAPACITY] = capstan_capacity(w.capstan.tail_tension, w.capstan.friction, w.capstan.wrap_angle)
        c = w.control
        wf[k, L.WF_SPEED] = c.speed
        wf[k, L.WF_TENSION_MOTOR] = c.tension - w.capstan.tail_tension  # tension mode: T = set point at rest
        wf[k, L.WF_KP], wf[k, L.WF_KI], wf[k, L.WF_KD], wf[k, L.WF_TF] = c.kp, c.ki, c.kd, c.derivative_filter
        wf[k, L.WF_FMAX] = c.max_force
        wf[k, L.WF_VMAX] = c.max_line_speed
        wf[k, L.WF_MIN_FREE], wf[k, L.WF_DECEL], wf[k, L.WF_BRAKE_TAU] = c.min_free_length, c.deceleration, BRAKE_TIME
        wi[k, L.WI_BODY] = body_names.index(w.body)
        wi[k, L.WI_MODE] = L.WINCH_MODE_SPEED if c.mode == "speed" else L.WINCH_MODE_TENSION
        wi[k, L.WI_STATE] = build.alloc(KIND, f"winch_{w.name}", L.WINCH_STATES)
    build.arrays["winch_f"], build.arrays["winch_i"] = wf, wi
    build.names[KIND] = [w.name for w in winches]


def initial(build, y0) -> None:
    """Ropes taut at zero tension at t = 0: free length = the attachment's distance to the rope exit."""
    wf, wi = build.arrays["winch_f"], build.arrays["winch_i"]
    for k in range(wf.shape[0]):
        _, pa, pw = fittings_at_start(
            build, y0, wi[k, L.WI_BODY], wf[k, L.WF_AX : L.WF_AZ + 1], wf[k, L.WF_DX : L.WF_DZ + 1]
        )
        y0[wi[k, L.WI_STATE]] = math.dist(pa, pw)  # taut, zero tension


def modes(build, y0) -> list:
    """Each drum on its rope at the initial free length (J / r^2, tau k, k), the PID's derivative
    filter, and the motor's torque-speed taper dF/dv = 2 F / v_max on the drum's equivalent mass."""
    wf, wi = build.arrays["winch_f"], build.arrays["winch_i"]
    out = []
    for k, name in enumerate(build.names[KIND]):
        w, i = wf[k].tolist(), wi[k].tolist()  # Python numbers, not numpy scalars: the same operations, faster
        kr = w[L.WF_EA] / float(y0[i[L.WI_STATE]])
        out.append((mode_rate(w[L.WF_MEQ], w[L.WF_TAU] * kr, kr), f"winch {name} drum on its rope"))
        out.append((1.0 / w[L.WF_TF], f"winch {name} PID derivative filter"))
        speed_mode = i[L.WI_MODE] == L.WINCH_MODE_SPEED
        pull = w[L.WF_FMAX] if speed_mode else abs(w[L.WF_TENSION_MOTOR])  # the largest pull it makes
        out.append((2.0 * pull / (w[L.WF_VMAX] * w[L.WF_MEQ]), f"winch {name} motor speed limit"))
        out.append((1.0 / w[L.WF_BRAKE_TAU], f"winch {name} end-of-travel brake"))
    return out


def coords(model) -> dict:
    return {"winch": ("winch", list(model.winch_names))}
