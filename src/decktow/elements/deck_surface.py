"""Deck surfaces: zones of the deck with their own tire friction (physics/deck_surface.py).

A ``[[deck_surfaces]]`` zone is a simple polygon in deck axes with its friction in one of three
forms: ``friction_longitudinal`` and ``friction_lateral`` (absolute coefficients for every tire),
``friction_factor`` (a factor on each tire's own coefficients) or ``surface`` (a named condition of
the packaged table, :data:`SURFACES`, docs/assumptions.md "Deck surfaces"). A tire whose contact point
lies in a zone uses its friction (the last zone in the list that holds it), outside every zone its own;
a drive's traction cap mu_x Fn follows. The kernel records each tire's zone and the friction it used:
``tire_surface`` and ``tire_friction`` in results.nc (present when the scenario has zones).
"""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from typing import Literal

import numpy as np
from annotated_types import Gt, Le
from pydantic import Field

from ..physics import deck_surface as DS
from ..physics import gear as GR
from ..quantities import Friction, Q, V, _Model
from .base import Draw, Output, column_names
from .geometry import polygon_crossing

KIND = "deck_surface"
ORDER = 21  # after the gears (its check reads their tires' friction)
ARRAYS = {"deck_surface_f": DS.DSF_N, "deck_surface_i": DS.DSI_N, "deck_surface_points": (0, 3, 2)}
PARAMS = column_names(DS, "DSF_", "DSF_N")
RECORD, RECORD_COLUMNS = None, 0  # its outputs are the tires' (the gear record): TIRE_OUTPUTS
TABLE = "deck_surfaces"  # its scenario list (no Scenario validator changes it)
MAX_VERTICES = 1000  # of one zone's polygon: a deck marking, not a survey


def _surface_table() -> dict:
    """The named surface conditions of the packaged ``deck_surfaces.toml``: name -> its entry."""
    text = resources.files(__package__).joinpath("deck_surfaces.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)["surface"]


#: the named surface conditions: name -> {friction_longitudinal, friction_lateral, basis, source}
SURFACES = _surface_table()


class DeckSurface(_Model):
    """A zone of the deck with its own tire friction: a simple polygon and one form of friction.

    Give ``friction_longitudinal`` and ``friction_lateral`` together, or ``friction_factor``, or
    ``surface``: exactly one of the three forms.
    """

    name: str  # the zone's name: its label in the outputs and the report
    # the zone's corners in deck axes, in order around it (>= 3; a simple polygon, not closed by repeating the first)
    polygon: list[V("m", 2)] = Field(min_length=3)
    # absolute friction coefficient along each tire's rolling direction in the zone (with friction_lateral)
    friction_longitudinal: Friction | None = None
    # absolute friction coefficient across each tire's wheel in the zone (with friction_longitudinal)
    friction_lateral: Friction | None = None
    # a factor on each tire's own friction coefficients in the zone
    friction_factor: Q("", "", Gt(0), Le(5)) | None = None
    # a named surface condition of the packaged table (docs/assumptions.md, "Deck surfaces")
    surface: Literal[tuple(SURFACES)] | None = None

    def friction(self) -> tuple[int, float, float]:
        """(mode, mu_x or its factor, mu_y or its factor) of the zone (physics.deck_surface SURFACE_*)."""
        if self.friction_factor is not None:
            return DS.SURFACE_FACTOR, self.friction_factor, self.friction_factor
        if self.surface is not None:
            s = SURFACES[self.surface]
            return DS.SURFACE_ABSOLUTE, float(s["friction_longitudinal"]), float(s["friction_lateral"])
        return DS.SURFACE_ABSOLUTE, self.friction_longitudinal, self.friction_lateral


#: the Scenario's field of this element: name -> (annotation, default)
FIELDS = {"deck_surfaces": (list[DeckSurface], [])}

_FORMS = "friction_longitudinal and friction_lateral (absolute), friction_factor or surface"


def _form_problem(z: DeckSurface) -> str | None:
    """Why a zone's friction is not exactly one of the three forms, or None."""
    fields = ("friction_longitudinal", "friction_lateral", "friction_factor", "surface")
    given = {name: getattr(z, name) for name in fields if getattr(z, name) is not None}
    absolute = [name in given for name in fields[:2]]
    forms = (any(absolute), "friction_factor" in given, "surface" in given)
    key = f"deck_surfaces.{z.name}"
    if sum(forms) == 0:
        return f"{key} = (no friction): the rule is exactly one of {_FORMS}"
    if sum(forms) > 1:
        shown = ", ".join(f"{k} = {v!r}" if isinstance(v, str) else f"{k} = {v:g}" for k, v in given.items())
        return f"{key} = {{{shown}}}: the rule is exactly one of {_FORMS}"
    if any(absolute) and not all(absolute):
        missing = "friction_lateral" if absolute[0] else "friction_longitudinal"
        return f"{key}.{missing} = (missing): the rule is friction_longitudinal and friction_lateral together"
    return None


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def polygon_problem(points: list) -> str | None:
    """Why ``points`` is no simple polygon (the rule it breaks), or None: finite corners, no repeated
    corner, a non-zero area, and no two edges that meet other than adjacent ones at their shared corner (the
    edges checked as the deck outline's: :func:`.geometry.polygon_crossing`)."""
    n = len(points)
    if n > MAX_VERTICES:
        return f"at most {MAX_VERTICES} corners (it has {n})"
    if not all(math.isfinite(c) for q in points for c in q):
        return "finite corners"
    for i in range(n):
        for j in range(i + 1, n):
            if math.dist(points[i], points[j]) < 1e-9:
                return f"no corner twice (corners {i + 1} and {j + 1} coincide; the polygon closes by itself)"
    far = max(points, key=lambda q: math.dist(q, points[0]))
    span = math.dist(far, points[0])
    if all(abs(_cross(points[0], far, q)) <= 1e-9 * span * span for q in points):
        return "a polygon of non-zero area (its corners lie on one line)"
    crossing = polygon_crossing(points)
    if crossing is None:
        return None
    i, j = crossing
    if j == i + 1 or (i == 0 and j == n - 1):  # neighbours share one corner: that they fold back along each other
        return f"a simple polygon: edges {i + 1} and {j + 1} fold back along each other"
    return f"a simple polygon: edges {i + 1} and {j + 1} cross or touch"


def check(scenario, bodies: dict) -> None:
    """Zone names unique; each zone a simple polygon with exactly one form of friction; a factor keeps every
    tire's friction within the tire's own rule (<= 5)."""
    names = [z.name for z in scenario.deck_surfaces]
    if len(set(names)) != len(names):
        raise ValueError(f"deck_surfaces.name = {names}: the rule is unique zone names")
    for z in scenario.deck_surfaces:
        problem = _form_problem(z)
        if problem:
            raise ValueError(problem)
        rule = polygon_problem(z.polygon)
        if rule:
            shown = ", ".join(f"[{q[0]:.6g}, {q[1]:.6g}]" for q in z.polygon[:8])
            shown += ", ..." if len(z.polygon) > 8 else ""
            raise ValueError(f"deck_surfaces.{z.name}.polygon = [{shown}] m: the rule is {rule}")
        if z.friction_factor is not None:
            for b in bodies.values():
                for g in b.gears:
                    mu = max(g.tire.friction_longitudinal, g.tire.friction_lateral)
                    if z.friction_factor * mu > 5.0:
                        raise ValueError(
                            f"deck_surfaces.{z.name}.friction_factor = {z.friction_factor:g}: the rule is a "
                            f"factor that keeps every tire's friction <= 5 ({b.name}.{g.name}: {mu:g} x "
                            f"{z.friction_factor:g})"
                        )


OUTPUTS = ()


def _with_zones(model):
    """Every tire's row when the model has deck surface zones; none (no variable) otherwise."""
    return list(range(len(model.names["gear"]))) if model.count(KIND) else []


#: the tires' deck surface outputs: columns of the gear record, declared by the gear block (elements/gear.py)
TIRE_OUTPUTS = (
    Output(
        "tire_surface",
        GR.GO_SURFACE,
        "1",
        "index of the deck surface zone the tire's contact point is in, along the deck_surface coordinate "
        "(the last zone that holds it); -1: outside every zone (the tire's own friction)",
        dim="tire",
        dtype="int16",
        rows=_with_zones,
    ),
    Output(
        "tire_friction",
        (GR.GO_MUX, GR.GO_MUY),
        "1",
        "friction coefficient the tire used: of the deck surface zone at its contact point, else its own",
        dim="tire",
        component="friction_direction",
        rows=_with_zones,
    ),
)


def tire_coords(model) -> dict:
    """The zones' names (the ``deck_surface`` coordinate) and the friction directions, when there are zones."""
    if not model.count(KIND):
        return {}
    return {
        "deck_surface": ("deck_surface", list(model.names[KIND])),
        "friction_direction": ("friction_direction", ["longitudinal", "lateral"]),
    }


def friction_text(zone: DeckSurface) -> str:
    """A zone's friction in words: ``wet-nonskid, mu 0.6 / 0.6`` (longitudinal / lateral), ``mu 0.3 / 0.2``
    or ``x 0.5 of each tire's friction``."""
    mode, mx, my = zone.friction()
    if mode == DS.SURFACE_FACTOR:
        return f"x {mx:g} of each tire's friction"
    return (f"{zone.surface}, " if zone.surface else "") + f"mu {mx:g} / {my:g}"


def _drawn(scenario) -> list[dict]:
    """Each zone's polygon (deck axes) and its friction in words."""
    return [
        {"name": z.name, "polygon": [list(q) for q in z.polygon], "label": friction_text(z)}
        for z in scenario.deck_surfaces
    ]


DRAW = (Draw("area", "deck_surfaces", _drawn),)


def compile(build) -> None:
    zones = build.scenario.deck_surfaces
    npts = max((len(z.polygon) for z in zones), default=3)
    f = np.zeros((len(zones), DS.DSF_N))
    i = np.zeros((len(zones), DS.DSI_N), dtype=np.int64)
    pts = np.zeros((len(zones), npts, 2))
    for k, z in enumerate(zones):
        mode, f[k, DS.DSF_MUX], f[k, DS.DSF_MUY] = z.friction()
        poly = np.array(z.polygon, dtype=np.float64)
        f[k, DS.DSF_XMIN], f[k, DS.DSF_YMIN] = poly.min(axis=0)
        f[k, DS.DSF_XMAX], f[k, DS.DSF_YMAX] = poly.max(axis=0)
        i[k, DS.DSI_MODE], i[k, DS.DSI_NPTS] = mode, len(poly)
        pts[k, : len(poly)] = poly
    build.arrays["deck_surface_f"], build.arrays["deck_surface_i"] = f, i
    build.arrays["deck_surface_points"] = pts
    build.names[KIND] = [z.name for z in zones]
