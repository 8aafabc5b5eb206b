"""Ship and globals: gravity, traction start, the papers' harmonic deck motion (winch paper Eq. 11)."""

from __future__ import annotations

import numpy as np

from ...physics import layout as L
from ...physics import ship as S
from .base import Output

KIND = "ship"
ORDER = 0
ARRAYS = {}  # glob and ship have fixed sizes (layout.G_NPARAM, ship.SHIP_NPARAM)
PARAMS = None
RECORD, RECORD_COLUMNS = "ship", L.SO_N
GRAVITY = 9.80665  # [m/s^2] standard gravity

_ROW = 0  # the one ship: its variables have no element dimension
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
_DOF_UNITS = "surge: m, sway: m, heave: m, roll: deg, pitch: deg, yaw: deg"
_SCALE6 = (1.0, 1.0, 1.0, "deg", "deg", "deg")
_DECK = (L.SO_DECK_X, L.SO_DECK_Y, L.SO_DECK_Z, L.SO_ROLL, L.SO_PITCH, L.SO_YAW)
OUTPUTS = (
    Output(
        "deck_motion",
        _DECK,
        "m, m, m, deg, deg, deg",
        "deck origin motion: displacement from its mean position (surge, sway, heave) [m] and the deck's "
        "roll, pitch, yaw [deg]",
        dim="ship",
        component="dof",
        scale=_SCALE6,
        rows=lambda model: _ROW,
        attrs={"units_by_dof": _DOF_UNITS},
        # 2 x the standard deviation over the run (DNV-RP-C205 3.3: significant amplitude of a
        # narrow-band Gaussian process); for a harmonic motion it is sqrt(2) x its amplitude
        summaries=(("significant_amplitude", "deck_significant_amplitude", "deck significant amplitude"),),
    ),
    Output(
        "ship_motion",
        (L.SO_SURGE, L.SO_SWAY, L.SO_HEAVE, L.SO_ROLL, L.SO_PITCH, L.SO_YAW),
        "m, m, m, deg, deg, deg",
        "ship motion at its motion reference point: surge, sway, heave [m], roll, pitch, yaw [deg]",
        dim="ship",
        component="dof",
        scale=_SCALE6,
        rows=lambda model: _ROW,
        attrs={"units_by_dof": _DOF_UNITS},
    ),
    Output(
        "deck_velocity",
        (L.SO_DECK_VX, L.SO_DECK_VY, L.SO_DECK_VZ),
        "m/s",
        "velocity of the deck origin (frame axes)",
        dim="ship",
        component="axis",
        rows=lambda model: _ROW,
    ),
    # the deck's roll, pitch and heave one per variable, for CF tools that need a single unit per variable
    Output(
        "deck_roll",
        L.SO_ROLL,
        "deg",
        "ship deck roll angle (winch paper Eq. 11)",
        dim="ship",
        scale="deg",
        rows=lambda model: _ROW,
    ),
    Output(
        "deck_pitch",
        L.SO_PITCH,
        "deg",
        "ship deck pitch angle (winch paper Eq. 11)",
        dim="ship",
        scale="deg",
        rows=lambda model: _ROW,
    ),
    Output(
        "deck_heave",
        L.SO_DECK_Z,
        "m",
        "heave of the deck origin (winch paper Eq. 11 with the deck origin on the rotation centre)",
        dim="ship",
        rows=lambda model: _ROW,
    ),
)


def compile(build) -> None:
    sc = build.scenario
    glob = np.zeros(L.G_NPARAM)
    glob[L.G_GRAVITY] = GRAVITY
    glob[L.G_TRACTION_START] = sc.traction_start
    ship = np.zeros(S.SHIP_NPARAM)
    for base, h in (
        (S.SHIP_ROLL_AMP, sc.ship.roll),
        (S.SHIP_PITCH_AMP, sc.ship.pitch),
        (S.SHIP_HEAVE_AMP, sc.ship.heave),
    ):
        ship[base], ship[base + 1], ship[base + 2] = h.amplitude, h.period, h.phase
    ship[S.SHIP_DECK_X : S.SHIP_DECK_Z + 1] = sc.ship.spot
    ship[S.SHIP_SPEED] = sc.ship.speed
    ship[S.SHIP_MODE] = S.SHIP_MODE_HARMONIC
    table = np.zeros((1, S.TAB_N))  # read only in table mode
    build.arrays["glob"], build.arrays["ship"], build.arrays["ship_table"] = glob, ship, table
    build.names[KIND] = ["ship"]


def coords(model) -> dict:
    return {"dof": ("dof", list(DOFS)), "axis": ("axis", ["x", "y", "z"])}
