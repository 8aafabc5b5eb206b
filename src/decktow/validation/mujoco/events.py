"""The scenario's timed events in the MuJoCo twin: applied between two MuJoCo steps, as decktow applies them.

decktow applies an event triggered at a time ``at`` at the first step boundary at or after it (step
``ceil(at / dt)``, exact when ``at`` is a multiple of the time step): before that step's first evaluation,
to the state of that step, so the output sample of that step already shows it. The twin does the same on
its own step grid (:meth:`TimedEvents.apply_due`, called by the MuJoCo run before each ``mj_step``; at
``time_step / 4`` its step boundary may come earlier than decktow's when ``at`` is not a multiple of the
scenario's step). Each action is written again here from its definition (docs/assumptions.md, "Events");
nothing is imported from ``decktow.physics`` or ``decktow.model.events``:

- winch ``break``: the rope parts: no force from then on, the winch's states held (:class:`PartedRope`);
- winch ``brake``: the drum held (its speed set to 0 at once, no motor, the PID held; the rope a fixed
  length while the capstan grips, :class:`HeldDrum`); ``release``: the drum runs free against the rope and
  its tail tension, also before ``traction_start`` (:class:`FreeDrum`; its speed set to 0 if the drum stood
  before traction); ``set``: a new reel-in speed or pull, the drum back under its controller (a held drum's
  speed set to 0);
- tractor ``stop``: the speed set point falls from the set speed at the stop's deceleration to 0 and stays
  there (:class:`StoppingDrive`; the drive's PID brakes through the driven wheels); ``set``: a new speed set
  point, which ends a stop;
- tow bar ``break``: MuJoCo's tendon gets zero stiffness and damping (no force); a wheel it steered keeps the
  bar's direction at the break in the towed body's axes (:class:`BrokenBar`);
- tie-down ``release`` / ``break``: the chain carries nothing (:class:`LooseChain`, also a chain given
  neither a pretension nor a slack length before its ``attach``); ``attach``: hooked on at the fittings'
  distance then, shortened by ``pretension / stiffness``;
- gear ``brake`` / ``release``: the parking brake set (the wheel's spin set to 0: it does not spin) or let go;
- wind ``gust``: from its start the wind force on every body is ``C |v| v`` with ``v`` the steady synthetic
  wind plus the gust's speed along its direction (1-cosine over the rise, the peak held, down again over the
  rise before the end; or a step) and ``C`` the body's wind law at 1 m/s (:class:`GustyBody`); a later gust
  replaces it.

An event acts by changing the parameters of its element's twin, or the twin's class to the subclass here
that holds the element's new law (a state of the element, not a new element). An element that has broken
takes no further event, and a tractor stopping already no second stop: both are logged with decktow's
``note`` (``"not applied: ..."``). An event due at the final step is applied before its outputs, as decktow
does. Events triggered by a condition on an output (``when``) and the automatic breaks
(a rope's ``breaking_load``, a tow bar's ``shear_load``, a chain's ``break_at_rated``) are refused by name
(:func:`unmodelled_events`, :mod:`.mjcf`): the check does not evaluate outputs inside a run.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

from .laws import _mtv, _mv, _norm, _sub, drum_acceleration, wind_force
from .plant import BodyTwin, DriveTwin, TieDownTwin, TowBarTwin, WinchTwin

__all__ = ["MODELLED", "TimedEvents", "unmodelled_events"]

# the event's fields the check reads (an Event is no element: it changes the twins between steps)
MODELLED = {
    "Scenario": {"events"},
    "Event": {
        *("name", "element", "action", "at", "when", "deceleration", "speed", "tension", "pretension"),
        *("rise", "duration", "shape", "direction"),
    },
}
STOP_DECELERATION = 0.5  # [m/s^2] a tractor stop's deceleration when the event gives none (docs/assumptions.md)


def unmodelled_events(scenario) -> list[str]:
    """One line per event the check does not model: those triggered by a condition (``when``), and an action
    it has no twin for (``_ACTIONS``)."""
    out = []
    for e in scenario.events:
        table, _ = _split(e.element)
        if (table, e.action) not in _ACTIONS:
            out.append(
                f"events.{e.name}.action = {e.action!r}: the MuJoCo check does not model the {e.action} of "
                f"{table}; it refuses the scenario rather than leave the event out of the comparison"
            )
        if e.when is not None:
            out.append(
                f"events.{e.name}.when = {e.when!r}: the MuJoCo check models only events at a given time ('at'); "
                "a condition trigger fires at the first step whose outputs meet it, which the check does not "
                "evaluate during its run; it refuses the scenario rather than leave the event out of the comparison"
            )
    return out


class PartedRope(WinchTwin):
    """A winch whose rope has parted: no force, its states held (the free end is not modelled)."""

    def stage(self, s):
        for a in self.a:
            s.adot[a] = 0.0
        return 0.0


class HeldDrum(WinchTwin):
    """A winch whose drum is braked: it stands, the motor and its PID are off (the PID's states held)."""

    def _drum_speed(self, s) -> float:
        return 0.0

    def _drum(self, s, Ld, Tn, vd, L0):
        return 0.0, 0.0, 0.0


class FreeDrum(WinchTwin):
    """A winch whose drum is released: no motor, the drum runs against the rope and its tail tension."""

    def _drum_speed(self, s) -> float:
        return s.act[self.a[1]]

    def _drum(self, s, Ld, Tn, vd, L0):
        return drum_acceleration(0.0, Tn, self.tail, self.meq), 0.0, 0.0


class StoppingDrive(DriveTwin):
    """A tractor's drive after an emergency stop: its set point ``min(v_set, max(0, v_0 - a (t - t_0)))``."""

    def _setpoint(self, s) -> float:
        v = super()._setpoint(s)
        return min(v, max(0.0, self.stop_speed - self.stop_decel * (s.t - self.stop_time)))


class BrokenBar(TowBarTwin):
    """A broken tow bar: no force (MuJoCo's tendon has no stiffness left); the direction a steered wheel
    rolls along is the bar's at the break, fixed in the towed body's axes (``e_body``)."""

    def stage(self, s):
        return _mv(s.Rb[self.b], self.e_body), 0.0, 0.0


class LooseChain(TieDownTwin, register=False):
    """A chain not hooked on (before its attach, or released, or broken): no force; its fittings' distance."""

    def stage(self, s):
        pdk, _ = s.deck_fitting(self.dp)
        return 0.0, _norm(_sub(tuple(s.site[self.site]), pdk))


class GustyBody(BodyTwin):
    """A body in a gust: the wind force of the steady wind plus the gust (``gust``: its parameters)."""

    def stage(self, s, k) -> None:
        g = self.gust
        if not g.start <= s.t < g.end:
            return super().stage(s, k)
        dv = g.peak
        if not g.step:  # 1-cosine
            tau = min(s.t - g.start, g.end - s.t)
            dv = g.peak if tau >= g.rise else 0.5 * g.peak * (1.0 - math.cos(math.pi * tau / g.rise))
        vx, vy = g.wind[0] + dv * g.e[0], g.wind[1] + dv * g.e[1]
        q = self.coefficient * math.hypot(vx, vy)
        s.apply((q * vx, q * vy, 0.0), (0.0, 0.0, 0.0), s.rb[k], self.bid)


class TimedEvents:
    """The scenario's events at a time, by MuJoCo step: :meth:`apply_due` changes the plant's twins (and
    MuJoCo's model and state) before the step they are due on."""

    def __init__(self, mujoco, m, plant, sc, dt: float):
        self.mj, self.m, self.plant, self.sc, self.dt = mujoco, m, plant, sc, dt
        self.broken: set[str] = set()
        due = [(int(math.ceil(e.at / dt - 1e-9)), order, e) for order, e in enumerate(sc.events) if e.at is not None]
        self.due = sorted(due, key=lambda x: x[:2])
        # {name, element, action, trigger, time_s[, note]} in the order applied (note: an action's str return,
        # an event that did nothing)
        self.applied: list[dict] = []
        for c, chain in zip(sc.tie_downs, plant.elements.get("tie_downs", []), strict=True):
            if c.pretension is None and c.slack_length is None:  # hooked on by its attach event only
                chain.__class__ = LooseChain

    def apply_due(self, step: int, d) -> None:
        """Apply every event due at or before ``step`` (``d``: MuJoCo's data at the state of that step)."""
        kinematics = False
        while self.due and self.due[0][0] <= step:
            _, _, e = self.due.pop(0)
            entry = {"name": e.name, "element": e.element, "action": e.action, "trigger": f"at {e.at:g} s"}
            entry["time_s"] = step * self.dt
            if e.element in self.broken:  # parted already: nothing more to do to it (logged as decktow does)
                if e.action != "break":
                    self.applied.append(entry | {"note": "not applied: the element has broken"})
                continue
            if not kinematics:  # sites and body frames of this state (mj_step leaves them at a stage's)
                self.mj.mj_kinematics(self.m, d)
                kinematics = True
            table, label = _split(e.element)
            note = _ACTIONS[table, e.action](self, label, e, step * self.dt, d)
            if e.action == "break":
                self.broken.add(e.element)
            self.applied.append(entry if note is None else entry | {"note": note})

    # --- the actions ------------------------------------------------------------------------------------

    def _winch(self, label):
        return self.plant.winches[[w.name for w in self.sc.winches].index(label)]

    def _winch_break(self, label, e, t, d):
        self._winch(label).__class__ = PartedRope

    def _winch_drum(self, label, e, t, d):
        w = self._winch(label)
        held = e.action == "brake"
        w.__class__ = HeldDrum if held else FreeDrum
        if held or t < self.sc.traction_start:
            d.act[w.a[1]] = 0.0  # the drum stands (before traction it stood already)

    def _winch_set(self, label, e, t, d):
        w = self._winch(label)
        if e.speed is not None:
            w.speed = e.speed
        else:
            w.motor_tension = e.tension - w.tail
        if type(w) is HeldDrum:
            d.act[w.a[1]] = 0.0
        w.__class__ = WinchTwin

    def _drive(self, label):
        k = [b.name for b in self.sc.bodies].index(label)
        return next(dr for dr in self.plant.drives if dr.body == k)

    def _tractor_stop(self, label, e, t, d):
        dr = self._drive(label)
        if type(dr) is StoppingDrive:  # the first stop's ramp goes on; logged as decktow logs it
            return "not applied: the tractor is stopping already"
        dr.stop_time, dr.stop_speed = t, dr.speed
        dr.stop_decel = STOP_DECELERATION if e.deceleration is None else e.deceleration
        dr.__class__ = StoppingDrive

    def _tractor_set(self, label, e, t, d):
        dr = self._drive(label)
        dr.speed = e.speed
        dr.__class__ = DriveTwin  # a new set point ends a stop

    def _tow_bar_break(self, label, e, t, d):
        i = [b.name for b in self.sc.tow_bars].index(label)
        bar = self.plant.bars[i]
        self.m.tendon_stiffness[bar.ten] = 0.0
        self.m.tendon_damping[bar.ten] = 0.0
        dv = _sub(tuple(d.site_xpos[bar.sa]), tuple(d.site_xpos[bar.sb]))  # towed point -> hitch
        Rb = d.xmat[self.plant.bodies[bar.b].bid].tolist()
        bar.e_body = _mtv(Rb, tuple(x / _norm(dv) for x in dv))
        bar.__class__ = BrokenBar

    def _chain(self, label):
        return self.plant.elements["tie_downs"][[c.name for c in self.sc.tie_downs].index(label)]

    def _tie_down_attach(self, label, e, t, d):
        c = self._chain(label)
        Rs, O, _, _ = self.plant.ship_at(t)
        deck = tuple(a + b for a, b in zip(O, _mv(Rs, c.dp), strict=True))
        length = _norm(_sub(tuple(d.site_xpos[c.site]), deck))
        c.l0 = length - (0.0 if e.pretension is None else e.pretension) / c.k
        c.__class__ = TieDownTwin

    def _tie_down_off(self, label, e, t, d):
        self._chain(label).__class__ = LooseChain

    def _gear(self, label, e, t, d):
        g = self.plant.gears[self.plant.gear_names.index(label)]
        g.brake = e.action == "brake"
        if g.brake:
            d.act[g.a_sp] = 0.0  # the wheel stops at once: it does not spin

    def _gust(self, label, e, t, d):
        w = self.sc.wind
        direction = w.direction if e.direction is None else e.direction
        steady = (w.speed * math.cos(w.direction) - self.sc.ship.speed, w.speed * math.sin(w.direction))
        gust = SimpleNamespace(
            start=t,
            end=t + e.duration,
            peak=e.speed,
            rise=0.5 * e.duration if e.rise is None else e.rise,
            step=e.shape == "step",
            e=(math.cos(direction), math.sin(direction)),
            wind=steady,
        )
        unit = SimpleNamespace(speed=1.0, direction=0.0, law=w.law, air_density=w.air_density)
        for twin, body in zip(self.plant.bodies, self.sc.bodies, strict=True):
            twin.coefficient = wind_force(unit, 0.0, body.wind_area, body.drag_coefficient)[0]  # Q = C V^2
            twin.gust = gust
            twin.__class__ = GustyBody


def _split(element: str) -> tuple[str, str]:
    """(table, label) of an event's element: ``"aircraft.gears.nose"`` -> ``("aircraft.gears", "nose")``."""
    if element == "wind":
        return "wind", ""
    if element.startswith("aircraft.gears."):
        return "aircraft.gears", element[len("aircraft.gears.") :]
    table, _, label = element.partition(".")
    return table, label


_ACTIONS = {
    ("winches", "break"): TimedEvents._winch_break,
    ("winches", "brake"): TimedEvents._winch_drum,
    ("winches", "release"): TimedEvents._winch_drum,
    ("winches", "set"): TimedEvents._winch_set,
    ("tractors", "stop"): TimedEvents._tractor_stop,
    ("tractors", "set"): TimedEvents._tractor_set,
    ("tow_bars", "break"): TimedEvents._tow_bar_break,
    ("tie_downs", "attach"): TimedEvents._tie_down_attach,
    ("tie_downs", "release"): TimedEvents._tie_down_off,
    ("tie_downs", "break"): TimedEvents._tie_down_off,
    ("aircraft.gears", "brake"): TimedEvents._gear,
    ("aircraft.gears", "release"): TimedEvents._gear,
    ("wind", "gust"): TimedEvents._gust,
}
