"""Scenario schema: what a user writes, validated by pydantic, held in SI units.

Every numeric field carries a :class:`Unit` marker: the SI unit it is stored in and the unit
``decktow show`` prints it in. Values may be written with units ("5 km/h") or as bare SI numbers.
Unknown keys are refused (``extra="forbid"``), as are non-physical values.

The aircraft and the tractor(s) are bodies with gears; a winch is a rope plus a capstan drum with a
controller. Adding a fourth winch is one more ``[[winches]]`` table: no code changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Literal

from annotated_types import Ge, Gt, Le, Lt
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, field_validator, model_validator

from .units import UnitError, to_si

__all__ = [
    "Unit", "Harmonic", "Ship", "Wind", "Tire", "Gear", "Aircraft", "Rope", "Capstan", "Drum",
    "WinchControl", "Winch", "Path", "Scenario",
]


@dataclass(frozen=True)
class Unit:
    """Field metadata: stored in ``si`` [SI unit], displayed in ``display``."""

    si: str
    display: str


def _converter(si: str):
    def convert(value):
        try:
            return to_si(value, si)
        except UnitError as exc:
            raise ValueError(str(exc)) from None

    return convert


def _vec_converter(si: str, n: int):
    one = _converter(si)

    def convert(value):
        if not isinstance(value, list | tuple) or len(value) != n:
            raise ValueError(f"expected a list of {n} values in {si}, got {value!r}")
        return [one(v) for v in value]

    return convert


def Q(si: str, display: str | None = None, *constraints):
    """A float quantity stored in ``si`` and displayed in ``display``."""
    return Annotated[float, BeforeValidator(_converter(si)), Unit(si, display or si), *constraints]


def V(si: str, n: int, display: str | None = None):
    """A fixed-length vector of quantities."""
    return Annotated[list[float], BeforeValidator(_vec_converter(si, n)), Unit(si, display or si)]


Length = Q("m")
PosLength = Q("m", "m", Gt(0))
Time = Q("s", "s")
PosTime = Q("s", "s", Gt(0))
Angle = Q("rad", "deg")
Speed = Q("m/s")
Force = Q("N")
NonNegForce = Q("N", "N", Ge(0))
PosMass = Q("kg", "kg", Gt(0))
NonNegMass = Q("kg", "kg", Ge(0))
PosStiffness = Q("N/m", "N/m", Gt(0))
NonNegDamping = Q("N*s/m", "N*s/m", Ge(0))
PosDamping = Q("N*s/m", "N*s/m", Gt(0))
Friction = Q("", "", Ge(0), Le(5))
PosArea = Q("m**2", "m**2", Gt(0))


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=False, frozen=False)


class Harmonic(_Model):
    """One harmonic ship motion: ``amplitude * sin(2*pi*t/period + phase)`` (winch paper Eq. 11)."""

    amplitude: float
    period: PosTime
    phase: Angle = 0.0


class AngularHarmonic(Harmonic):
    amplitude: Q("rad", "deg", Ge(0))

    @field_validator("amplitude")
    @classmethod
    def _at_most_45_deg(cls, v):
        if v > math.radians(45.0) + 1e-12:
            raise ValueError(f"{math.degrees(v):.4g} deg is not a ship motion amplitude: the rule is <= 45 deg")
        return v


class LinearHarmonic(Harmonic):
    amplitude: Q("m", "m", Ge(0), Le(20))


class Ship(_Model):
    """Harmonic roll, pitch and heave of the ship (winch paper section 2.1.4, Eq. 11)."""

    roll: AngularHarmonic
    pitch: AngularHarmonic
    heave: LinearHarmonic
    speed: Q("m/s", "m/s", Ge(0)) = 0.0
    deck_origin: V("m", 3) = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class Wind(_Model):
    """Sea wind; the load uses the synthetic wind of sea wind and ship speed (winch paper Eq. 12)."""

    speed: Q("m/s", "m/s", Ge(0), Le(100)) = 0.0
    direction: Angle = math.pi / 2  # direction the wind blows toward, from deck x towards deck y
    law: Literal["winch-paper", "drag"] = "winch-paper"
    air_density: Q("kg/m**3", "kg/m**3", Gt(0)) = 1.225


class Tire(_Model):
    """Tire: vertical spring-damper (Eq. 9), horizontal spring-dampers with Coulomb cap (Eq. 10)."""

    radius: PosLength
    vertical_stiffness: PosStiffness
    vertical_damping: NonNegDamping
    longitudinal_stiffness: PosStiffness
    longitudinal_damping: PosDamping
    lateral_stiffness: PosStiffness
    lateral_damping: PosDamping
    friction_longitudinal: Friction
    friction_lateral: Friction
    rolling_resistance: Q("", "", Ge(0), Lt(1))
    spin_inertia: Q("kg*m**2", "kg*m**2", Gt(0))


class Gear(_Model):
    """A telescopic landing gear: vertical strut spring-damper (Eq. 8) with a wheel mass sliding on it."""

    name: str
    position: V("m", 2)  # wheel centre x, y in body axes, relative to the CG
    strut_stiffness: PosStiffness
    strut_damping: NonNegDamping
    wheel_mass: PosMass
    steerable: bool = False
    tire: Tire


class Aircraft(_Model):
    """The aircraft: a 6-DOF rigid body (winch paper section 2.1.1, Table 1) on its gears."""

    name: str = "aircraft"
    mass: PosMass
    inertia: V("kg*m**2", 3)
    cg_height: PosLength  # CG height above the deck when parked: fuselage level, each gear at its static load
    initial_position: V("m", 2) = Field(default_factory=lambda: [0.0, 0.0])
    initial_heading: Angle = 0.0
    wind_area: Q("m**2", "m**2", Ge(0)) = 0.0
    drag_coefficient: Q("", "", Ge(0)) = 1.0
    gears: list[Gear] = Field(min_length=3)

    @field_validator("inertia")
    @classmethod
    def _inertia_physical(cls, v):
        if min(v) <= 0:
            raise ValueError(f"principal moments of inertia must be > 0, got {v}")
        a, b, c = v
        if a + b < c or a + c < b or b + c < a:
            raise ValueError(f"principal moments of inertia {v} violate the triangle inequality")
        return v

    @model_validator(mode="after")
    def _gears_ok(self):
        names = [g.name for g in self.gears]
        if len(set(names)) != len(names):
            raise ValueError(f"gear names must be unique, got {names}")
        for g in self.gears:
            if g.tire.radius >= self.cg_height:
                raise ValueError(f"gear {g.name}: tire radius must be below the CG height {self.cg_height} m")
        return self


class Rope(_Model):
    """Tension-only rope spring-damper (winch paper Eq. 7): k = EA / L0, c = damping_time * k."""

    axial_stiffness: Q("N", "N", Gt(0))  # EA
    damping_time: Q("s", "s", Gt(0))  # > 0: capstan slip is solved through the damper


class Capstan(_Model):
    """Capstan by Euler-Eytelwein F1 = F2 exp(mu alpha) (winch paper Eq. 6)."""

    friction: Q("", "", Gt(0), Le(2)) = 0.5
    wrap_angle: Q("rad", "deg", Gt(0))
    tail_tension: Q("N", "N", Gt(0))


class Drum(_Model):
    """Capstan drum and motor, reduced to the rope line: equivalent mass J / r**2."""

    inertia: Q("kg*m**2", "kg*m**2", Gt(0))
    radius: PosLength


class WinchControl(_Model):
    """Speed mode: PID on the rope reel-in speed (section 2.3); tension mode: constant motor pull."""

    mode: Literal["speed", "tension"]
    speed: Speed = 0.0  # reel-in speed set point [m/s], speed mode
    tension: NonNegForce = 0.0  # pull set point [N], tension mode
    kp: Q("N*s/m", "N*s/m", Ge(0)) = 0.0
    ki: Q("N/m", "N/m", Ge(0)) = 0.0
    kd: Q("N*s**2/m", "N*s**2/m", Ge(0)) = 0.0
    derivative_filter: Q("s", "s", Gt(0)) = 0.05
    max_force: Q("N", "N", Gt(0)) = 1.0e5

    @model_validator(mode="after")
    def _mode_ok(self):
        if self.mode == "speed" and self.kp == 0 and self.ki == 0:
            raise ValueError("speed mode needs kp > 0 or ki > 0")
        if self.mode == "tension" and self.tension > self.max_force:
            raise ValueError(f"tension {self.tension} N exceeds max_force {self.max_force} N")
        return self


class Winch(_Model):
    """A deck winch: capstan + drum + rope to a traction point on a body (winch paper section 2.1.2)."""

    name: str
    deck_point: V("m", 3)  # rope exit point in deck axes
    body: str = "aircraft"
    attachment: V("m", 3)  # traction point: x, y from CG in body axes; z = height above the deck
    rope: Rope
    capstan: Capstan
    drum: Drum
    control: WinchControl


class Path(_Model):
    """Bezier path in deck axes (section 2.4, Eq. 25) and the nose-wheel steering that follows it."""

    control_points: list[V("m", 2)] = Field(min_length=2)
    body: str = "aircraft"
    steer_gear: str
    lookahead: PosLength
    max_steer: Q("rad", "deg", Gt(0))
    steer_time_constant: PosTime


class Scenario(_Model):
    """A whole run: ship, wind, bodies, force elements, controllers, timing."""

    name: str = "unnamed"
    description: str = ""
    duration: PosTime
    time_step: Q("s", "ms", Gt(0), Le(0.05))
    output_step: Q("s", "ms", Gt(0))
    traction_start: Q("s", "s", Ge(0)) = 0.0
    initial_state: Literal["static", "touching"] = "static"
    ship: Ship
    wind: Wind = Field(default_factory=Wind)
    aircraft: Aircraft
    winches: list[Winch] = Field(default_factory=list)
    path: Path | None = None
    notes: dict[str, str] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _consistent(self):
        if self.path is not None and self.path.max_steer > math.radians(90.0) + 1e-12:
            raise ValueError(f"path.max_steer {math.degrees(self.path.max_steer):.4g} deg: the rule is <= 90 deg")
        if self.output_step < self.time_step:
            raise ValueError(f"output_step {self.output_step} s must be >= time_step {self.time_step} s")
        ratio = self.output_step / self.time_step
        if abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(f"output_step {self.output_step} s must be a whole multiple of time_step")
        nout = self.duration / self.output_step
        if abs(nout - round(nout)) > 1e-6:
            raise ValueError(f"duration {self.duration} s must be a whole multiple of output_step {self.output_step} s")
        if self.traction_start >= self.duration:
            raise ValueError(f"traction_start {self.traction_start} s must be before duration {self.duration} s")
        bodies = {self.aircraft.name}
        names = [w.name for w in self.winches]
        if len(set(names)) != len(names):
            raise ValueError(f"winch names must be unique, got {names}")
        for w in self.winches:
            if w.body not in bodies:
                raise ValueError(f"winch {w.name}: body {w.body!r} is not one of {sorted(bodies)}")
            # the winch's deck point must not coincide with its traction point's initial position
            x0, y0 = self.aircraft.initial_position
            h = self.aircraft.initial_heading
            ax = x0 + math.cos(h) * w.attachment[0] - math.sin(h) * w.attachment[1]
            ay = y0 + math.sin(h) * w.attachment[0] + math.cos(h) * w.attachment[1]
            d = math.dist((ax, ay, w.attachment[2]), w.deck_point)
            if d < 0.5:
                raise ValueError(
                    f"winch {w.name}: deck_point {w.deck_point} is {d:.3f} m from its traction point; "
                    "a rope needs at least 0.5 m"
                )
        if self.path is not None:
            if self.path.body not in bodies:
                raise ValueError(f"path: body {self.path.body!r} is not one of {sorted(bodies)}")
            gear_names = [g.name for g in self.aircraft.gears]
            if self.path.steer_gear not in gear_names:
                raise ValueError(f"path: steer_gear {self.path.steer_gear!r} is not one of {gear_names}")
            pts = self.path.control_points
            if all(math.dist(p, pts[0]) < 1e-9 for p in pts):
                raise ValueError("path: control points must not all coincide")
        return self
