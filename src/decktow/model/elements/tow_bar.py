"""Tow bars: a two-ended axial spring-damper between a tractor hitch and a towed body (rod paper 3.2)."""

from __future__ import annotations

import numpy as np

from ...physics import layout as L
from .base import Draw, Limit, Output, Scratch, Summary, column_names, fitting
from .stability import mode_rate

KIND = "tow_bar"
ORDER = 40
ARRAYS = {"tow_f": L.TF_N, "tow_i": L.TI_N}
PARAMS = column_names(L, "TF_", "TF_N")
RECORD, RECORD_COLUMNS = "tow", L.TO_N
TABLE = "tow_bars"  # its scenario list (no Scenario validator changes it)
WORK = {"tow_dir": Scratch((L.TW_N,))}  # the bar's unit vector (frame) and axial force

OUTPUTS = (
    Output(
        "towbar_force",
        (L.TO_FX, L.TO_FY, L.TO_AXIAL),
        "N",
        "tow-bar force on the towed body: longitudinal and lateral in the towed body's axes, axial (tension positive)",
        dim="tow_bar",
        component="component",
        summaries=(
            Summary("max_abs", "max_abs_towbar_force_N"),
            Summary("half_range", "towbar_force_amplitude_N", window="steady"),
        ),
    ),
    Output("towbar_length", L.TO_LENGTH, "m", "tow-bar length between its hinges", dim="tow_bar"),
    Output(
        "towbar_angle",
        L.TO_ANGLE,
        "deg",
        "tow-bar direction from the towed body's x axis in the deck plane, left positive",
        dim="tow_bar",
        scale="deg",
    ),
)

_AXIAL = (("component", "axial"),)
LIMITS = (
    Limit("towbar_tension", "towbar_force", "N", select=_AXIAL, metric="max_towbar_tension_N"),
    Limit("towbar_compression", "towbar_force", "N", select=_AXIAL, transform="neg", metric="max_towbar_compression_N"),
)
DRAW = (
    Draw(
        "body_link",
        "tow_bars",
        lambda sc: [
            {
                "name": t.name,
                "from": t.tractor,
                "from_att": fitting(sc, t.tractor, t.hitch),
                "body": t.body,
                "att": fitting(sc, t.body, t.attachment),
            }
            for t in sc.tow_bars
        ],
        force="towbar_force",
        select=_AXIAL,
        limit="towbar_tension",
    ),
)


def compile(build) -> None:
    bars = build.scenario.tow_bars
    bodies, body_names = build.scenario.bodies, build.names["body"]
    tf = np.zeros((len(bars), L.TF_N))
    ti = np.zeros((len(bars), L.TI_N), dtype=np.int64)
    for k, t in enumerate(bars):
        a, b = body_names.index(t.tractor), body_names.index(t.body)
        tf[k, L.TF_AX], tf[k, L.TF_AY] = t.hitch[0], t.hitch[1]
        tf[k, L.TF_AZ] = t.hitch[2] - bodies[a].cg_height  # height above deck -> body axes (parked)
        tf[k, L.TF_BX], tf[k, L.TF_BY] = t.attachment[0], t.attachment[1]
        tf[k, L.TF_BZ] = t.attachment[2] - bodies[b].cg_height
        tf[k, L.TF_LENGTH], tf[k, L.TF_K], tf[k, L.TF_C] = t.length, t.stiffness, t.damping
        ti[k, L.TI_BODY_A], ti[k, L.TI_BODY_B] = a, b
        if t.steer_gear is not None:
            build.arrays["gear_i"][build.index("gear", t.steer_gear), L.GI_STEER_BAR] = k
    build.arrays["tow_f"], build.arrays["tow_i"] = tf, ti
    build.names[KIND] = [t.name for t in bars]


def modes(build, y0) -> list:
    """The two bodies on each bar as a two-mass oscillator: reduced mass m_a m_b / (m_a + m_b)."""
    tf, ti, bf = build.arrays["tow_f"], build.arrays["tow_i"], build.arrays["body_f"]
    out = []
    for k, name in enumerate(build.names[KIND]):
        ma, mb = bf[ti[k, L.TI_BODY_A], L.B_MASS], bf[ti[k, L.TI_BODY_B], L.B_MASS]
        out.append((mode_rate(ma * mb / (ma + mb), tf[k, L.TF_C], tf[k, L.TF_K]), f"tow bar {name} axial mode"))
    return out


def coords(model) -> dict:
    return {
        "tow_bar": ("tow_bar", list(model.tow_bar_names)),
        "component": ("component", ["longitudinal", "lateral", "axial"]),
    }
