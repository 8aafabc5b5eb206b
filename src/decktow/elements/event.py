"""Events: a rope, tow bar or chain that parts, a tractor's stop, brakes, set points, chains hooked on, a gust.

The scenario's ``[[events]]`` tables (``FIELDS``, read by the scenario schema; not an element block of
its own: an event has no arrays, states or outputs, it changes other elements' arrays between kernel
spans, :func:`decktow.simulate.run_kernel`). Each event names an element (``"winches.front"``,
``"tractors.tractor"``, ``"tow_bars.tow_bar"``, ``"tie_downs.front_left"``, ``"aircraft.gears.gear_2"``,
``"wind"``), an action of that element's kind (:data:`ACTIONS`) with that action's keys only
(:data:`KEYS`) and one trigger: ``at``, a time, or ``when``, a condition
``"<output>.<element> <op> <value with unit>"`` (:func:`parse_when`; parsed, never evaluated).
docs/assumptions.md, "Events", defines each action.
"""

from __future__ import annotations

import math
import re
from typing import Literal

from annotated_types import Ge, Gt
from pydantic import Field

from ..quantities import MAX_DRIVE_SPEED, Angle, Q, _Model

__all__ = ["ACTIONS", "Event", "FIELDS", "KEYS", "automatic_breaks", "check", "condition_output", "parse_when"]

#: the actions by element table ("aircraft.gears": a gear of the aircraft; "wind": the scenario's wind)
ACTIONS = {
    "winches": ("break", "brake", "release", "set"),
    "tractors": ("stop", "set"),
    "tow_bars": ("break",),
    "tie_downs": ("attach", "release", "break"),
    "aircraft.gears": ("brake", "release"),
    "wind": ("gust",),
}
#: the keys beyond name, element, action and the trigger an action takes, by (table, action)
KEYS = {
    ("tractors", "stop"): ("deceleration",),
    ("tractors", "set"): ("speed",),
    ("winches", "set"): ("speed", "tension"),
    ("tie_downs", "attach"): ("pretension",),
    ("wind", "gust"): ("speed", "rise", "duration", "shape", "direction"),
}
#: the element kinds whose outputs a condition reads, and the scenario's names of their elements
CONDITION_KINDS = ("winch", "drive", "tow_bar", "tie_down", "body")
_OPTIONAL = ("deceleration", "speed", "tension", "pretension", "rise", "duration", "shape", "direction")
_OPS = ("<=", ">=", "<", ">")
_WHEN = re.compile(r"^\s*([a-z_][a-z0-9_]*)\.([A-Za-z0-9_\-]+)\s*(<=|>=|<|>)\s*(\S.*?)\s*$")


class Event(_Model):
    """One event: ``element`` does ``action`` at time ``at`` or when the condition ``when`` first holds."""

    # the event's name: its label in the outputs; unique, and not the name of an automatic break the scenario has
    # (the winch's name + "_rope_parts", the tow bar's + "_shear_pin_breaks", the chain's + "_parts")
    name: str
    # the element it acts on: "winches.<name>", "tractors.<name>", "tow_bars.<name>", "tie_downs.<name>",
    # "aircraft.gears.<name>" or "wind"
    element: str
    # winch: break, brake, release, set; tractor: stop, set; tow bar: break; tie-down: attach, release, break;
    # gear: brake, release; wind: gust (docs/assumptions.md, "Events")
    action: Literal["break", "stop", "brake", "release", "set", "attach", "gust"]
    # time trigger, before duration: the event applies at the first time step boundary at or after it (the final
    # step's too, before its outputs, the last sample)
    at: Q("s", "s", Ge(0)) | None = None
    # condition trigger, "<output>.<element> <op> <value with unit>", op one of < <= > >=
    when: str | None = None
    # a stop's deceleration of the speed set point (limited by the driven tires' friction); none: 0.5 m/s^2
    deceleration: Q("m/s**2", "m/s**2", Gt(0)) | None = None
    # set: the new speed set point (a winch's reel-in speed, a tractor's travel speed); gust: its peak added speed
    speed: Q("m/s", "m/s") | None = None
    # set: a tension-mode winch's new pull set point
    tension: Q("N", "kN", Ge(0)) | None = None
    # attach: the tension the chain is hooked on with (its length then, shortened by pretension / stiffness)
    pretension: Q("N", "kN", Ge(0)) | None = None
    # gust: the time from its start to its peak ("1-cosine"); none: duration / 2
    rise: Q("s", "s", Gt(0)) | None = None
    # gust: its whole length, from its start until it has died away
    duration: Q("s", "s", Gt(0)) | None = None
    # gust: "1-cosine" (a discrete gust, with a plateau when duration > 2 rise) or "step" (on for its duration)
    shape: Literal["1-cosine", "step"] | None = None
    # gust: the direction it blows toward, from deck x toward deck y; none: the wind's direction
    direction: Angle | None = None


STOP_DECELERATION = 0.5  # [m/s^2] a stop's deceleration when not given (docs/assumptions.md, "Events")

FIELDS = {"events": (list[Event], Field(default_factory=list))}


def parse_when(text: str) -> tuple[str, str, str, str]:
    """``(output, element, op, value text)`` of a condition, or ValueError naming the rule."""
    m = _WHEN.match(text)
    if not m:
        raise ValueError("the rule is '<output>.<element> <op> <value with unit>', op one of < <= > >=")
    return m.group(1), m.group(2), m.group(3), m.group(4)


def _labels(scenario, kind: str) -> list[str]:
    if kind == "winch":
        return [w.name for w in scenario.winches]
    if kind == "drive":
        return [t.name for t in scenario.tractors if getattr(t, "drive", None) is not None]
    if kind == "body":
        return [b.name for b in scenario.bodies]
    return [x.name for x in getattr(scenario, f"{kind}s", [])]


def _outputs() -> dict:
    """Outputs a condition may read: ``{name: (block, Output)}``, one value per element and sample."""
    from . import BLOCKS

    found = {}
    for blk in BLOCKS:
        if blk.KIND not in CONDITION_KINDS or blk.RECORD is None:
            continue
        for o in blk.OUTPUTS:
            if isinstance(o.column, int) and o.scale == 1.0 and o.rows is None and o.dim == blk.KIND:
                found[o.name] = (blk, o)
    return found


def condition_output(scenario, text: str, key: str):
    """``(block, Output, element label, op, value in the output's SI unit)`` of a condition, or ValueError."""
    from ..units import to_si

    try:
        name, label, op, value = parse_when(text)
    except ValueError as exc:
        raise ValueError(f"{key} = {text!r}: {exc}") from None
    outputs = _outputs()
    if name not in outputs:
        raise ValueError(f"{key} = {text!r}: the rule is an output of {', '.join(CONDITION_KINDS)}: {sorted(outputs)}")
    blk, out = outputs[name]
    labels = _labels(scenario, blk.KIND)
    if label not in labels:
        raise ValueError(f"{key} = {text!r}: the rule is an element of {name}: {labels}")
    try:
        si = to_si(value, out.units)
    except Exception:
        raise ValueError(
            f"{key} = {text!r}: the rule is a value in units of {out.units} (e.g. '1 {out.units}')"
        ) from None
    return blk, out, label, op, si


def _tables(scenario) -> dict[str, list[str]]:
    """The element labels an event may name, by table."""
    return {
        "winches": [w.name for w in scenario.winches],
        "tractors": [t.name for t in scenario.tractors],
        "tow_bars": [t.name for t in getattr(scenario, "tow_bars", [])],
        "tie_downs": [c.name for c in getattr(scenario, "tie_downs", [])],
        "aircraft.gears": [g.name for g in scenario.aircraft.gears],
        "wind": [""],
    }


def split_element(element: str) -> tuple[str, str]:
    """``(table, label)`` of an event's element: ``"aircraft.gears.nose"`` -> ``("aircraft.gears", "nose")``,
    ``"wind"`` -> ``("wind", "")``."""
    if element == "wind":
        return "wind", ""
    if element.startswith("aircraft.gears."):
        return "aircraft.gears", element[len("aircraft.gears.") :]
    table, _, label = element.partition(".")
    return table, label


def _unit(key: str) -> str:
    return {"deceleration": " m/s^2", "speed": " m/s", "tension": " N", "pretension": " N", "rise": " s"}.get(
        key, " s" if key == "duration" else ""
    )


def _show(key: str, value) -> str:
    if key == "direction":
        return f"{math.degrees(value):g} deg"
    return repr(value) if isinstance(value, str) else f"{value:g}{_unit(key)}"


def _keys_fit(e: Event, key: str, table: str) -> None:
    """Each key beyond the trigger belongs to the event's action (``KEYS``)."""
    allowed = KEYS.get((table, e.action), ())
    for k in _OPTIONAL:
        value = getattr(e, k)
        if value is not None and k not in allowed:
            actions = sorted({a for (_, a), ks in KEYS.items() if k in ks})
            tables = sorted({t for (t, _), ks in KEYS.items() if k in ks})
            raise ValueError(
                f"{key}.{k} = {_show(k, value)}: the rule is a key of "
                f"{' or '.join(('an ' if a[0] in 'aeiou' else 'a ') + a for a in actions)} only "
                f"({', '.join(tables)})"
            )


def _check_set(scenario, e: Event, key: str, table: str, label: str) -> None:
    """A winch's ``set``: the set point of its mode; a tractor's: a travel speed."""
    if table == "tractors":
        if e.speed is None:
            raise ValueError(f"{key}: the rule is a set with a speed (the tractor's new travel speed set point)")
        if not 0.0 <= e.speed <= MAX_DRIVE_SPEED:
            raise ValueError(f"{key}.speed = {e.speed:g} m/s: the rule is 0 .. {MAX_DRIVE_SPEED:g} m/s (forward)")
        return
    c = next(w for w in scenario.winches if w.name == label).control
    given = "speed" if e.speed is not None else "tension" if e.tension is not None else None
    wanted = "speed" if c.mode == "speed" else "tension"
    if given != wanted or (e.speed is not None and e.tension is not None):
        raise ValueError(f"{key}: the rule is a set with a {wanted} only (winches.{label} is in {c.mode} mode)")
    if e.speed is not None and not 0.0 <= e.speed < 0.5 * c.max_line_speed:
        raise ValueError(
            f"{key}.speed = {e.speed:g} m/s: the rule is 0 <= speed < max_line_speed / 2 = "
            f"{0.5 * c.max_line_speed:g} m/s (a reel-in speed below the drive's taper)"
        )
    if e.tension is not None and e.tension > c.max_force:
        raise ValueError(f"{key}.tension = {e.tension:g} N: the rule is at most max_force = {c.max_force:g} N")


def _check_gust(scenario, e: Event, key: str) -> None:
    """A gust: a peak speed and a duration; a 1-cosine gust's rise at most half its duration."""
    if e.speed is None or e.duration is None:
        raise ValueError(f"{key}: the rule is a gust with a speed (its peak added speed) and a duration")
    if not 0.0 < e.speed <= 100.0:
        raise ValueError(f"{key}.speed = {e.speed:g} m/s: the rule is 0 < speed <= 100 m/s (the peak added speed)")
    if e.shape == "step" and e.rise is not None:
        raise ValueError(f"{key}.rise = {e.rise:g} s: the rule is a key of a 1-cosine gust only (a step has none)")
    if e.rise is not None and e.rise > 0.5 * e.duration:
        raise ValueError(
            f"{key}.rise = {e.rise:g} s: the rule is rise <= duration / 2 = {0.5 * e.duration:g} s "
            "(the gust rises and dies away within its duration)"
        )


def _check_gusts_apart(scenario) -> None:
    """Timed gusts do not overlap (one gust blows at a time; a gust on a condition replaces one blowing)."""
    gusts = [e for e in scenario.events if e.action == "gust" and e.at is not None]
    timed = sorted((e.at, e.at + e.duration, e.name) for e in gusts)
    for (_, end, first), (start, _, name) in zip(timed, timed[1:], strict=False):
        if start < end:
            raise ValueError(
                f"events.{name}.at = {start:g} s: the rule is one gust at a time (events.{first} blows until {end:g} s)"
            )


def automatic_breaks(scenario) -> list[tuple[str, str, str]]:
    """``(name, element, what)`` of each automatic break the scenario has, in its log's name: a rope at its
    breaking load (``<winch>_rope_parts``), a tow bar's shear pin (``<tow bar>_shear_pin_breaks``), a chain at
    its rated load (``<chain>_parts``)."""
    out = [
        (f"{w.name}_rope_parts", f"winches.{w.name}", "rope breaking load")
        for w in scenario.winches
        if w.rope.breaking_load is not None
    ]
    out += [
        (f"{t.name}_shear_pin_breaks", f"tow_bars.{t.name}", "shear load")
        for t in getattr(scenario, "tow_bars", [])
        if t.shear_load is not None
    ]
    out += [
        (f"{c.name}_parts", f"tie_downs.{c.name}", "rated load (break_at_rated)")
        for c in getattr(scenario, "tie_downs", [])
        if c.break_at_rated
    ]
    return out


def check(scenario) -> None:
    """Names unique, none an automatic break's; each element exists with its action and that action's keys;
    one trigger, within the run; conditions parsed."""
    names = [e.name for e in scenario.events]
    if len(set(names)) != len(names):
        raise ValueError(f"events: names must be unique, got {names}")
    automatic = {name: (element, what) for name, element, what in automatic_breaks(scenario)}
    for name in names:
        if name in automatic:
            element, what = automatic[name]
            raise ValueError(
                f"events.{name}.name = {name!r}: the rule is a name no automatic break has ({element}'s {what})"
            )
    tables = _tables(scenario)
    for e in scenario.events:
        key = f"events.{e.name}"
        table, label = split_element(e.element)
        if table not in ACTIONS or label not in tables[table]:
            known = [f"{t}.{n}" if n else t for t in ACTIONS for n in tables[t]]
            raise ValueError(f"{key}.element = {e.element!r}: the rule is an element of {known}")
        if e.action not in ACTIONS[table]:
            raise ValueError(f"{key}.action = {e.action!r}: the rule is one of {list(ACTIONS[table])} for {table}")
        if table == "tractors" and _labels(scenario, "drive").count(label) == 0:
            raise ValueError(f"{key}.element = {e.element!r}: the rule is a tractor with a drive")
        _keys_fit(e, key, table)
        if e.action == "set":
            _check_set(scenario, e, key, table, label)
        if e.action == "gust":
            _check_gust(scenario, e, key)
        if (e.at is None) == (e.when is None):
            raise ValueError(f"{key}: the rule is one trigger, 'at' (a time) or 'when' (a condition)")
        if e.at is not None and e.at >= scenario.duration:
            raise ValueError(f"{key}.at = {e.at:g} s: the rule is at < duration (duration = {scenario.duration:g} s)")
        if e.when is not None:
            condition_output(scenario, e.when, f"{key}.when")
    _check_gusts_apart(scenario)
