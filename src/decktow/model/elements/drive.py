"""Drives: a tractor's rear-wheel drive with the rod paper's PID on the drive-force rate (section 3.4)."""

from __future__ import annotations

import numpy as np

from ...physics import layout as L
from .base import Output, Scratch, Summary, column_names

KIND = "drive"
ORDER = 50
ARRAYS = {"drive_f": L.DF_N, "drive_i": L.DI_N}
PARAMS = column_names(L, "DF_", "DF_N")
RECORD, RECORD_COLUMNS = "drive", L.DO_N
WORK = {"drive_sum": Scratch((L.DW_N,))}  # the available traction of its wheels and the applied drive force

OUTPUTS = (
    Output(
        "drive_force",
        L.DO_FORCE,
        "N",
        "tractor drive force applied at the driven wheels (traction-capped)",
        dim="drive",
    ),
    Output(
        "drive_force_command",
        L.DO_COMMAND,
        "N",
        "tractor drive force commanded by the PID (its state F_q)",
        dim="drive",
    ),
    Output(
        "drive_traction_limit", L.DO_AVAILABLE, "N", "traction the driven tires can carry, sum of mu_x Fn", dim="drive"
    ),
    Output(
        "tractor_speed",
        L.DO_SPEED,
        "m/s",
        "tractor travel speed relative to the deck along its heading",
        dim="drive",
        summaries=(Summary("range", "tractor_speed_steady_range_m_s", window="steady"),),
    ),
    Output(
        "tractor_speed_setpoint",
        L.DO_SETPOINT,
        "m/s",
        "tractor speed set point (falls to zero at the path's end at drive.deceleration)",
        dim="drive",
    ),
    Output(
        "path_remaining_length",
        L.DO_PATH_REMAINING,
        "m",
        "arc length left to the end of the path the tractor follows (negative past it; NaN without a path)",
        dim="drive",
    ),
)


def compile(build) -> None:
    driven = [(k, b) for k, b in enumerate(build.scenario.bodies) if getattr(b, "drive", None) is not None]
    df = np.zeros((len(driven), L.DF_N))
    di = np.zeros((len(driven), L.DI_N), dtype=np.int64)
    for d, (k, b) in enumerate(driven):
        dr = b.drive
        df[d, L.DF_SPEED] = dr.speed
        df[d, L.DF_KP], df[d, L.DF_KI], df[d, L.DF_KD], df[d, L.DF_TF] = dr.kp, dr.ki, dr.kd, dr.derivative_filter
        df[d, L.DF_SHARE] = 1.0 / len(dr.gears)  # equal shares (an open differential), each capped by mu_x Fn
        df[d, L.DF_DECEL] = dr.deceleration
        di[d, L.DI_PATH] = -1  # set by the path block when the body follows a path
        di[d, L.DI_BODY] = k
        di[d, L.DI_STATE] = build.alloc(KIND, f"drive_{b.name}", L.DRIVE_STATES)
        for gname in dr.gears:
            build.arrays["gear_i"][build.index("gear", gname), L.GI_DRIVE] = d
    build.arrays["drive_f"], build.arrays["drive_i"] = df, di
    build.names[KIND] = [b.name for _, b in driven]  # one per driven body (its name)


def modes(build, y0) -> list:
    df = build.arrays["drive_f"]
    return [
        (1.0 / df[d, L.DF_TF], f"drive of {name}: speed-derivative filter") for d, name in enumerate(build.names[KIND])
    ]


def coords(model) -> dict:
    return {"drive": ("drive", list(model.drive_names))}
