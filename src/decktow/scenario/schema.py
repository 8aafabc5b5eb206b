"""Scenario schema: what a user writes, validated by pydantic, held in SI units.

Every numeric field carries a :class:`Unit` marker: the SI unit it is stored in and the unit
``decktow show`` prints it in. Values may be written with units ("5 km/h") or as bare SI numbers.
Unknown keys are refused (``extra="forbid"``), as are non-physical values.

This module holds the ship, the sea and the wind, and assembles the :class:`Scenario` and its
:class:`Limits` from the element modules (:mod:`decktow.elements`): each declares its scenario tables
(``FIELDS``), its cross-checks (``check``, and ``place`` for what it places before the checks) and its
limits (``LIMITS``, each with its ``[limits]`` key's type). The aircraft and the tractor(s) are bodies
with gears; a winch is a rope plus a capstan drum with a controller. Adding a fourth winch is one more
``[[winches]]`` table: no code changes.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from annotated_types import Ge, Gt, Le, Lt
from pydantic import Field, create_model, field_validator, model_validator

from ..elements import BLOCKS
from ..elements import event as EV
from ..elements import fatigue as FT
from ..elements.body import Body
from ..elements.deck_surface import MAX_VERTICES
from ..elements.path import Path
from ..quantities import (
    Angle,
    N,
    PosTime,
    Q,
    Unit,
    V,
    _Model,
)
from .rules import crossing_message, on_one_line, polygon_crossing
from .sea_states import SEA_STATES, sea_state_motion

__all__ = ["Unit", "Harmonic", "Manoeuvre", "Ship", "ShipParticulars", "Sea", "Wind", "Limits", "Scenario"]


class Harmonic(_Model):
    """One harmonic ship motion: ``amplitude * sin(2*pi*t/period + phase)`` (winch paper Eq. 11)."""

    # the motion's amplitude
    amplitude: float
    # the motion's period
    period: PosTime
    # the phase at t = 0 of amplitude * sin(2 pi t / period + phase)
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


class ShipParticulars(_Model):
    """Main particulars of a ship for the parametric RAO model (decktow.sea.parametric, docs/sea.md):
    closed-form heave and pitch (Jensen, Mansour and Olsen 2004) and a single-DOF roll oscillator."""

    length: Q("m", "m", Gt(0), Le(500))  # length between perpendiculars
    # moulded breadth
    beam: Q("m", "m", Gt(0), Le(100))
    # mean draught
    draught: Q("m", "m", Gt(0), Le(40))
    # displaced volume over length x beam x draught
    block_coefficient: Q("", "", Gt(0.3), Le(1.0))
    gm: Q("m", "m", Gt(0), Le(20))  # transverse metacentric height
    roll_period: Q("s", "s", Gt(0), Le(60))  # natural roll period
    roll_damping: Q("", "", Gt(0), Lt(1)) = 0.05  # roll damping ratio (fraction of critical)


class Manoeuvre(_Model):
    """A steady turn (docs/sea.md, "Manoeuvres"): from ``start`` the yaw rate grows over ``ramp`` (a
    half-cosine) to ``yaw_rate`` and stays; the heel follows the same ramp to ``heel``, or to the
    steady-turn heel of ``[ship.particulars]`` and ``kg`` (tan phi = U r (KG - T/2) / (g GM))."""

    start: Q("s", "s", Ge(0)) = 0.0  # when the turn begins
    # the steady yaw rate, signed: positive turns to port (the turn's centre on the port side)
    yaw_rate: Q("rad/s", "deg/s", Ge(-math.radians(10.0)), Le(math.radians(10.0)))
    ramp: Q("s", "s", Ge(0)) = 0.0  # time over which the yaw rate and the heel grow (half-cosine)
    # the steady heel, signed as the roll (positive: starboard down, outward in a turn to port)
    heel: Q("rad", "deg", Ge(-math.radians(30.0)), Le(math.radians(30.0))) | None = None
    # height of the ship's centre of gravity above the keel, for the steady-turn heel of [ship.particulars]
    kg: Q("m", "m", Gt(0), Le(60)) | None = None

    @model_validator(mode="after")
    def _one_heel(self):
        if self.yaw_rate == 0.0:
            raise ValueError("ship.manoeuvre.yaw_rate = 0 deg/s: the rule is a turn, a non-zero yaw rate")
        if self.heel is not None and self.kg is not None:
            raise ValueError(
                "ship.manoeuvre.heel and ship.manoeuvre.kg are two sources of the heel: the rule is one of them"
            )
        return self


class Ship(_Model):
    """The ship's motion and where the deck origin is on it.

    Either the papers' harmonic roll, pitch and heave (winch paper section 2.1.4, Eq. 11), given here
    or by the scenario's ``sea_state`` (rod paper Table 6), or an irregular sea (the scenario's
    ``[sea]`` table) through the ship's motion transfer functions: a packaged or user RAO set
    (``rao``) or the parametric model of ``[ship.particulars]``; or a measured motion file
    (``sea.motion``).

    ``spot``: the deck origin (the aircraft's start point, origin of every deck coordinate) relative
    to the ship's motion reference point, in ship axes (x forward, y to port, z up) [m]. The papers'
    presets put it on the rotation centre (0, 0, 0); ``deck_origin`` is accepted as its old name.
    ``speed``: the ship's forward speed: the synthetic wind (winch paper Eq. 12) and, in an
    irregular sea, the encounter frequencies and the RAO's speed.
    ``deck_outline``: optional, the deck's edges as a polygon (at least 3 ``[x, y]`` points in deck
    axes, from the deck origin) [m], drawn in the report's top view; the model has no deck edge.
    """

    roll: AngularHarmonic | None = None
    pitch: AngularHarmonic | None = None
    heave: LinearHarmonic | None = None
    speed: Q("m/s", "m/s", Ge(0), Le(30)) = 0.0
    spot: V("m", 3) | None = None  # None: the default of the motion source (see DEFAULT_SPOTS)
    # packaged RAO set ("supply", "s175") or a RAO file: .nc (decktow or Capytaine), .csv, .re1 (VERES),
    # .4 (WAMIT, with its .out); docs/ship-data.md
    rao: str | None = None
    particulars: ShipParticulars | None = None
    # the deck's edges: a polygon of [x, y] points in deck axes (from the deck origin, x forward, y to
    # port) [m]; drawn by the report's top view, not a model boundary (nothing stops at it)
    deck_outline: list[V("m", 2)] | None = Field(None, min_length=3)
    # a steady turn with its heel (docs/sea.md, "Manoeuvres"); none: the ship keeps its heading
    manoeuvre: Manoeuvre | None = None

    @model_validator(mode="before")
    @classmethod
    def _old_name(cls, data):
        if isinstance(data, dict) and "deck_origin" in data:
            if "spot" in data:
                raise ValueError("give ship.spot or its old name ship.deck_origin, not both")
            data = {("spot" if k == "deck_origin" else k): v for k, v in data.items()}
        return data

    @field_validator("deck_outline", mode="before")
    @classmethod
    def _few_corners(cls, pts):
        """At most MAX_VERTICES corners, the zones' limit, refused before any unit or edge is looked at
        (the edge check is O(n^2))."""
        if isinstance(pts, list | tuple) and len(pts) > MAX_VERTICES:
            raise ValueError(f"the rule is at most {MAX_VERTICES} corners (it has {len(pts)})")
        return pts

    @field_validator("deck_outline")
    @classmethod
    def _a_polygon(cls, pts):
        if pts is None:
            return pts
        far = [p for p in pts if max(abs(p[0]), abs(p[1])) > 1000.0]
        if far:
            raise ValueError(
                f"point {far[0]} m is farther than 1000 m from the deck origin; the rule is a polygon of [x, y] "
                "points in deck axes within 1000 m"
            )
        crossing = polygon_crossing(pts)
        area = 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, pts[1:] + pts[:1], strict=True))
        if abs(area) < 1e-6 and (crossing is None or on_one_line(pts)):
            raise ValueError(
                "the points enclose no area (they coincide or lie on one line); the rule is a polygon of at "
                "least 3 [x, y] points in deck axes"
            )
        if crossing is not None:
            raise ValueError(crossing_message(crossing, len(pts)))
        return pts

    @model_validator(mode="after")
    def _one_rao(self):
        if self.rao is not None and self.particulars is not None:
            raise ValueError("ship.rao and [ship.particulars] are two RAO sources: the rule is one of them")
        if self.spot is not None and any(abs(v) > 500.0 for v in self.spot):
            raise ValueError(f"ship.spot = {self.spot} m: the rule is within 500 m of the motion reference point")
        m = self.manoeuvre
        if m is not None and self.speed <= 0.0:
            raise ValueError(
                f"ship.manoeuvre.yaw_rate = {math.degrees(m.yaw_rate):g} deg/s with ship.speed = 0 m/s: the rule is a "
                "forward speed for a turn (the deck's centripetal acceleration is ship.speed x yaw_rate)"
            )
        if m is not None and m.heel is None and (m.kg is None or self.particulars is None):
            raise ValueError(
                "ship.manoeuvre has no heel: the rule is ship.manoeuvre.heel, or ship.manoeuvre.kg with "
                "[ship.particulars] (draught, gm) for the steady-turn heel"
            )
        return self


# ship.spot when it is not given. The papers' harmonic motion and a measured record: (0, 0, 0) (the
# rotation centre; the record's own point). A packaged RAO set: a deck-handling spot on its ship
# (docs/sea.md, "The spot"). A user RAO file or [ship.particulars]: none, ship.spot is required.
DEFAULT_SPOTS = {
    # 82.8 m supply vessel: the aft working deck, 25 m aft of the reference point (the LCG, 5.4 m aft of
    # midships) and 2 m above it (reference point at the 6.0 m waterline, main deck about 8 m above keel)
    "supply": (-25.0, 0.0, 2.0),
    # S-175 container ship (Lpp 175 m, depth 15.4 m, draught 9.5 m): a spot on the after deck 70 m aft
    # of midships (67.5 m aft of the reference point at the LCG) at the main deck, 5.85 m above the
    # reference point (which is at the 9.55 m VCG)
    "s175": (-67.5, 0.0, 5.85),
}

SPECTRA = ("jonswap", "pierson-moskowitz", "bretschneider", "ittc", "table")


class Sea(_Model):
    """An irregular sea (docs/sea.md): a wave spectrum and direction, synthesised with random
    phases through the ship's RAOs into a six-degree-of-freedom motion; or a measured motion file.

    ``heading``: where the waves come from, measured from the bow: 180 deg head seas, 90 deg beam seas
    from starboard, 0 deg following seas. It is also the waves' direction of travel measured from
    the ship's x axis toward y (port), the convention of ``wind.direction``: a wind along the waves
    has ``wind.direction = sea.heading``. ``spreading``: exponent s of cos^2s spreading about it (0:
    long-crested). ``ramp``: when given (> 0), the motion grows from zero over this time (a half-cosine),
    so the bodies, placed at rest on the deck at t = 0, do not start with a jolt; the summary's
    statistics include it. Not given (0 s): the motion, synthesised or measured, is used as it is from
    t = 0 (a measured record is replayed as measured); docs/sea.md, "The ramp".
    """

    # the wave spectrum: jonswap, pierson-moskowitz, bretschneider, ittc or a table
    spectrum: Literal[SPECTRA] = "jonswap"
    hs: Q("m", "m", Gt(0), Le(20)) | None = None  # significant wave height (not with a table: its own)
    tp: Q("s", "s", Gt(0), Le(40)) | None = None  # peak period (JONSWAP, Pierson-Moskowitz, Bretschneider)
    t1: Q("s", "s", Gt(0), Le(40)) | None = None  # mean period (ITTC two-parameter)
    gamma: N(Ge(1), Le(10)) = 3.3  # JONSWAP peak enhancement
    table: str | None = None  # spectrum = "table": CSV file of omega_rad_per_s, s_m2_s
    heading: Angle = math.pi
    spreading: N(Ge(0), Le(50)) = 0.0
    # number of wave components synthesised (jittered frequencies: the record does not repeat)
    components: Annotated[int, Ge(50), Le(5000)] = 300
    # the random phases' seed: the same seed gives the same motion bit for bit
    seed: Annotated[int, Ge(0)] = 1
    random_amplitudes: bool = False  # Rayleigh amplitudes instead of deterministic ones
    ramp: Q("s", "s", Ge(0)) = 0.0  # no ramp unless one is given (docs/sea.md, "The ramp")
    motion: str | None = None  # measured deck-motion file (CSV or NetCDF) instead of a spectrum

    @model_validator(mode="after")
    def _complete(self):
        if self.motion is not None:
            given = [k for k in ("hs", "tp", "t1", "table") if getattr(self, k) is not None]
            if given:
                raise ValueError(
                    f"sea.motion is a measured motion file; sea.{', sea.'.join(given)} describe a spectrum: "
                    "the rule is one of the two"
                )
            return self
        if self.spectrum == "table":
            if self.table is None:
                raise ValueError('sea.table: required key for spectrum = "table" is missing (a CSV file)')
            if self.hs is not None:
                raise ValueError('sea.hs with spectrum = "table": the table is used as given (Hs = 4 sqrt(m0))')
            return self
        if self.hs is None:
            raise ValueError("sea.hs: required key is missing (or give sea.motion, a measured motion file)")
        need = {"jonswap": "tp", "pierson-moskowitz": "tp", "bretschneider": "tp", "ittc": "t1", "table": "table"}
        key = need[self.spectrum]
        if getattr(self, key) is None:
            raise ValueError(f"sea.{key}: required key for spectrum = {self.spectrum!r} is missing")
        return self


class Wind(_Model):
    """Sea wind; the load uses the synthetic wind of sea wind and ship speed (winch paper Eq. 12)."""

    # the steady wind speed over the deck
    speed: Q("m/s", "m/s", Ge(0), Le(100)) = 0.0
    direction: Angle = math.pi / 2  # direction the wind blows toward, from deck x towards deck y
    # "winch-paper": the winch paper's Eq. 12 force; "drag": 0.5 rho Cd A v^2 on each body
    law: Literal["winch-paper", "drag"] = "winch-paper"
    # air density for the drag law
    air_density: Q("kg/m**3", "kg/m**3", Gt(0)) = 1.225


class _Core(_Model):
    """The part of a :class:`Scenario` that is no element: its name, timing, ship, sea and wind."""

    # the scenario's name: in the outputs, the reports and a study's cases
    name: str = "unnamed"
    # one or two sentences on what the run is (a --set adds what it changed)
    description: str = ""
    # simulated time from t = 0 (the parked start) to the end of the run
    duration: PosTime
    # the fixed RK4 step; checked against the stiffest mode and the ship's forcing before a run
    time_step: Q("s", "ms", Gt(0), Le(0.05))
    # the interval of the recorded samples: a whole multiple of time_step
    output_step: Q("s", "ms", Gt(0))
    # when the winches and drives start pulling; before it the aircraft settles on its gears
    traction_start: Q("s", "s", Ge(0)) = 0.0
    # start of the steady stage for the steady-stage metrics; None: halfway from traction_start to the end
    steady_start: Q("s", "s", Ge(0)) | None = None
    # "static": parked at the gears' static loads; "touching": tires just touching the deck, unloaded
    initial_state: Literal["static", "touching"] = "static"
    sea_state: Annotated[int, Ge(0), Le(max(SEA_STATES))] | None = None  # rod paper Table 6 level
    ship: Ship
    sea: Sea | None = None  # irregular sea or measured motion (instead of the harmonic motion)
    wind: Wind = Field(default_factory=Wind)

    @model_validator(mode="before")
    @classmethod
    def _sea_state_defaults(cls, data):
        """With ``sea_state``, a partly written ship.roll / pitch / heave takes the rest from the sea
        state, so that the conflict check below names the real problem."""
        if not isinstance(data, dict) or not isinstance(data.get("ship"), dict):
            return data
        level = data.get("sea_state")
        if isinstance(level, bool) or not isinstance(level, int) or level not in SEA_STATES:
            return data
        table = sea_state_motion(level)
        ship = dict(data["ship"])
        for dof in ("roll", "pitch", "heave"):
            given = ship.get(dof)
            if isinstance(given, dict):
                amplitude, period = table[dof]
                ship[dof] = {"amplitude": amplitude, "period": period, **given}
        return {**data, "ship": ship}

    @field_validator("sea_state", mode="before")
    @classmethod
    def _sea_state_known(cls, v):
        if v is None:
            return v
        if isinstance(v, bool) or not isinstance(v, int) or v not in SEA_STATES:
            raise ValueError(
                f"unknown sea state {v!r}: the rule is an integer {min(SEA_STATES)}-{max(SEA_STATES)} "
                "(rod paper Table 6 levels 1-5; 0 is a calm sea)"
            )
        return v

    @property
    def paths(self) -> list[Path]:
        if self.path is None:
            return []
        return [self.path] if isinstance(self.path, Path) else list(self.path)

    @property
    def bodies(self) -> list[Body]:
        """The aircraft first, then the tractors: the kernel's body order."""
        return [self.aircraft, *self.tractors]

    def _check_sea(self):
        """``[sea]`` replaces the harmonic motion: refuse the two together; a spectrum needs RAOs."""
        harmonic = [f"ship.{d}" for d in ("roll", "pitch", "heave") if getattr(self.ship, d) is not None]
        if self.sea_state is not None:
            harmonic.insert(0, "sea_state")
        if harmonic:
            raise ValueError(
                f"[sea] and {', '.join(harmonic)} together: the rule is either an irregular sea or measured "
                "motion ([sea]) or the papers' harmonic motion (sea_state or ship.roll/pitch/heave), not both"
            )
        if self.sea.motion is None and self.ship.rao is None and self.ship.particulars is None:
            raise ValueError(
                'an irregular sea needs the ship\'s RAOs: give ship.rao (e.g. "supply") or [ship.particulars]'
            )
        if self.ship.spot is None:
            if self.sea.motion is not None:
                self.ship.spot = [0.0, 0.0, 0.0]
            elif self.ship.rao in DEFAULT_SPOTS:
                self.ship.spot = list(DEFAULT_SPOTS[self.ship.rao])
                self.notes.setdefault(
                    "ship.spot",
                    f"default for ship.rao = {self.ship.rao!r}: a deck-handling spot on that ship (docs/sea.md).",
                )
            else:
                raise ValueError(
                    "ship.spot: required with a user RAO file or [ship.particulars] (the deck origin relative to "
                    'the motion reference point, x forward, y port, z up, e.g. spot = ["-30 m", "0 m", "6 m"] for '
                    "a flight deck 30 m aft and 6 m above it): the deck motion depends on it"
                )

    def _apply_sea_state(self):
        """Fill ship.roll / pitch / heave from ``sea_state``; refuse a conflicting explicit value."""
        if self.sea is not None:
            self._check_sea()
            return
        if self.ship.spot is None:
            self.ship.spot = [0.0, 0.0, 0.0]  # the papers: the deck origin on the rotation centre
        if self.sea_state is None:
            for dof in ("roll", "pitch", "heave"):
                if getattr(self.ship, dof) is None:
                    raise ValueError(f"ship.{dof}: required key is missing (or give sea_state = 0..5)")
            return
        table = sea_state_motion(self.sea_state)
        for dof, cls in (("roll", AngularHarmonic), ("pitch", AngularHarmonic), ("heave", LinearHarmonic)):
            amplitude, period = table[dof]
            given = getattr(self.ship, dof)
            if given is None:
                setattr(self.ship, dof, cls(amplitude=amplitude, period=period, phase=0.0))
            elif not (
                math.isclose(given.amplitude, amplitude, rel_tol=1e-9, abs_tol=1e-12)
                and math.isclose(given.period, period, rel_tol=1e-9)
            ):
                unit, k = ("m", 1.0) if dof == "heave" else ("deg", 180.0 / math.pi)
                raise ValueError(
                    f"ship.{dof} = {given.amplitude * k:.6g} {unit} / {given.period:.6g} s conflicts with sea_state = "
                    f"{self.sea_state} ({amplitude * k:.6g} {unit} / {period:.6g} s, rod paper Table 6): the rule is "
                    "to give either sea_state or ship.roll/pitch/heave"
                )

    @model_validator(mode="after")
    def _consistent(self):
        self._apply_sea_state()
        out, dt = f"{self.output_step * 1e3:.6g} ms", f"{self.time_step * 1e3:.6g} ms"  # their display unit
        if self.output_step < self.time_step:
            raise ValueError(f"output_step = {out}: the rule is output_step >= time_step (time_step = {dt})")
        ratio = self.output_step / self.time_step
        if abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(f"output_step = {out}: the rule is a whole multiple of time_step (time_step = {dt})")
        nout = self.duration / self.output_step
        if abs(nout - round(nout)) > 1e-6:
            raise ValueError(
                f"duration = {self.duration:.6g} s: the rule is a whole multiple of output_step (output_step = {out})"
            )
        if self.traction_start >= self.duration:
            raise ValueError(
                f"traction_start = {self.traction_start:.6g} s: the rule is traction_start < duration "
                f"(duration = {self.duration:.6g} s)"
            )
        if self.steady_start is not None and not self.traction_start <= self.steady_start < self.duration:
            mid = 0.5 * (self.traction_start + self.duration)
            raise ValueError(
                f"steady_start = {self.steady_start:g} s: the rule is traction_start <= steady_start < duration "
                f"(here traction_start = {self.traction_start:g} s, duration = {self.duration:g} s; a shorter run "
                f'needs its own steady_start, e.g. --set steady_start="{mid:g} s")'
            )
        names = [b.name for b in self.bodies]
        if len(set(names)) != len(names):
            raise ValueError(f"body names (aircraft and tractors) must be unique, got {names}")
        bodies = {b.name: b for b in self.bodies}
        for blk in BLOCKS:  # what an element places (a tractor on its tow bar), then every element's checks
            if hasattr(blk, "place"):
                blk.place(self, bodies)
        for blk in BLOCKS:
            if hasattr(blk, "check"):
                blk.check(self, bodies)
        for t in self.tractors:
            if t.initial_position is None:
                raise ValueError(f"tractors.{t.name}.initial_position: required when no tow bar places the tractor")
        EV.check(self)
        FT.check(self)
        return self


LIMITS_DOC = """Load and motion limits a run is judged against (``decktow.analysis.criteria``, docs/criteria.md).

Every key is optional: a limit left out is not checked. Its keys are those the element modules declare
(``LIMITS``, :class:`decktow.elements.Limit`): a key with a rated default (``tie_down_load``) takes
each element's own rating when not given. The strut, tire, sideslip, sliding and lift-off limits
apply to the aircraft's gears and tires, ``tractor_tire_load`` to the tractors' tires; the stability
margin and the relative roll and pitch to every body (aircraft and tractors), relative to the deck.
"""


#: the modules that declare ``LIMITS``: the element blocks, then the fatigue table's
LIMIT_MODULES = (*BLOCKS, FT)


def _limit_fields() -> dict:
    """``{[limits] key: (its type or None, None)}`` from the element modules' limits, in their order."""
    fields: dict = {}
    for blk in LIMIT_MODULES:
        for lim in getattr(blk, "LIMITS", ()):
            if lim.quantity is not None and lim.key not in fields:
                fields[lim.key] = (lim.quantity | None, Field(None, description=lim.doc))
        # a block's settings of how its limits are judged (gear: which sideslip test the flag is)
        for key, spec in getattr(blk, "LIMIT_SETTINGS", {}).items():
            if key in fields:
                raise TypeError(f"[limits] key {key!r} declared twice (element {blk.KIND})")
            fields[key] = spec
    return fields


#: the ``[limits]`` table: one optional key per declared limit
Limits = create_model("Limits", __base__=_Model, __module__=__name__, __doc__=LIMITS_DOC, **_limit_fields())


def _element_fields() -> dict:
    """The element modules' scenario tables (``FIELDS``) in block order; then the limits and the notes."""
    fields: dict = {}
    for blk in BLOCKS:
        for name, spec in getattr(blk, "FIELDS", {}).items():
            if name in fields or name in _Core.model_fields:
                raise TypeError(f"scenario table {name!r} declared twice (element {blk.KIND})")
            fields[name] = spec
    fields.update(EV.FIELDS)  # events act on the elements: after them (elements/event.py)
    fields.update(FT.fields())  # fatigue counts the elements' loads (elements/fatigue.py)
    fields["limits"] = (Limits, Field(default_factory=Limits, description="the limits the run is judged against"))
    fields["notes"] = (
        dict[str, str],
        Field(default_factory=dict, description="where each value comes from: key = its source (table, assumption)"),
    )
    return fields


Scenario = create_model(
    "Scenario",
    __base__=_Core,
    __module__=__name__,
    __doc__="A whole run: its timing, ship, sea, wind, bodies, force elements, controllers and limits.",
    **_element_fields(),
)
