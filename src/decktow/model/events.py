"""A run's event schedule: the scenario's events and the automatic breaks, applied between kernel spans.

The kernel's arrays are frozen; a run with events works on its own copies of the arrays an action
changes (frozen too while the kernel runs, so that it runs the same compiled signature, and written only
between spans). A time trigger ends a span at the first step boundary at or after its time
(``ceil(at / dt)``; exact when ``at`` is a multiple of the time step); a condition trigger (and an
automatic break: a rope's breaking load, a tow bar's shear pin, a chain's rated load) is tested by the
kernel at every step's start (``physics.integrate.rk4_span``, STATUS_EVENT) and applies at the first
step where it holds. Either way the action applies before that step is taken, to the state of that
step (which a brake, a gear's brake or a chain's attach read or change).
"""

from __future__ import annotations

import math

import numpy as np

from ..elements import block
from ..elements import event as EV
from ..physics import drive as DR
from ..physics import frames as F
from ..physics import gear as GR
from ..physics import ship as S
from ..physics import system as SYS
from ..physics import tie_down as T
from ..physics import tow_bar as TB
from ..physics import winch as W
from ..physics import wind as WIND

__all__ = ["Schedule", "automatic", "schedule_for", "scheduled", "fired"]

#: the log's ``note`` of an event that did nothing (every note says why the event was not applied)
NOT_APPLIED_BROKEN = "not applied: the element has broken"
NOT_APPLIED_STOPPING = "not applied: the tractor is stopping already"
_OPS = {"<": SYS.EVENT_LT, "<=": SYS.EVENT_LE, ">": SYS.EVENT_GT, ">=": SYS.EVENT_GE}
_MUTABLE = ("glob", "winch_f", "drive_f", "tow_bar_f", "tie_down_f", "gear_i")
# the automatic breaks: trigger -> (the log's keys of the load and its limit)
AUTOMATIC = {
    "breaking_load": ("tension_N", "breaking_load_N"),
    "shear_load": ("axial_load_N", "shear_load_N"),
    "rated_load": ("tension_N", "rated_load_N"),
}


def schedule_for(model):
    """The model's :class:`Schedule`, or None when its scenario has no event and no automatic break."""
    sc = getattr(model, "scenario", None)
    if sc is None:
        return None
    if not sc.events and not EV.automatic_breaks(sc):
        return None
    return Schedule(model)


def scheduled(sc) -> list[dict]:
    """Every event a run of scenario ``sc`` can log, once per name in the scenario's order, then the
    automatic breaks: ``{name, element, action, trigger}`` (trigger: ``"at <t> s"``, ``"when <condition>"``,
    or the automatic break's ``"breaking_load"``, ``"shear_load"``, ``"rated_load"``)."""
    out: dict[str, dict] = {}
    for e in sc.events:
        trigger = f"at {e.at:g} s" if e.at is not None else f"when {e.when}"
        out.setdefault(e.name, {"name": e.name, "element": e.element, "action": e.action, "trigger": trigger})
    for c in automatic(sc):
        out.setdefault(c["name"], {k: c[k] for k in ("name", "element", "action", "trigger")})
    return list(out.values())


def fired(log: list[dict]) -> dict[str, float]:
    """``{name: time [s]}`` of each event of a run's log that was applied, its first time (an event logged
    with a ``note``, not applied because its element had broken or its tractor was stopping already, is left
    out)."""
    out: dict[str, float] = {}
    for e in log:
        if "note" not in e:
            out.setdefault(str(e["name"]), float(e["time_s"]))
    return out


def automatic(sc) -> list[dict]:
    """The conditions of the automatic breaks, ``{name, element, action: "break", trigger, _where}``: a rope
    at its breaking load, a tow bar's shear pin either way (two conditions), a chain at its rated load
    (names: :func:`decktow.elements.event.automatic_breaks`)."""
    name = {element: n for n, element, _ in EV.automatic_breaks(sc)}
    out = []
    for w in sc.winches:
        if w.rope.breaking_load is not None:
            where = (block("winch"), _output("winch", "rope_tension"), w.name, ">=", w.rope.breaking_load)
            element = f"winches.{w.name}"
            out.append({"name": name[element], "element": element, "trigger": "breaking_load", "_where": where})
    for t in sc.tow_bars:
        if t.shear_load is not None:
            axial, element = _output("tow_bar", "towbar_force"), f"tow_bars.{t.name}"
            for op, value in ((">=", t.shear_load), ("<=", -t.shear_load)):
                where = (block("tow_bar"), axial, t.name, op, value)
                out.append({"name": name[element], "element": element, "trigger": "shear_load", "_where": where,
                            "_column": TB.TO_AXIAL})  # fmt: skip
    for c in sc.tie_downs:
        if c.break_at_rated:
            where = (block("tie_down"), _output("tie_down", "tie_down_tension"), c.name, ">=", c.rated_load)
            element = f"tie_downs.{c.name}"
            out.append({"name": name[element], "element": element, "trigger": "rated_load", "_where": where})
    return [{**c, "action": "break"} for c in out]


class Schedule:
    """The events of one run: the arrays they change, the condition triggers for the kernel, the log.

    ``log``: one entry per event due, ``{name, element, action, trigger, time_s}`` in time order (one that
    did nothing with a ``note``, :data:`NOT_APPLIED_BROKEN` or :data:`NOT_APPLIED_STOPPING`)
    (summary.json ``events``); an automatic break has trigger ``"breaking_load"`` (a rope: ``tension_N``,
    ``breaking_load_N``), ``"shear_load"`` (a tow bar: ``axial_load_N``, ``shear_load_N``) or
    ``"rated_load"`` (a chain: ``tension_N``, ``rated_load_N``). ``y0``: the run's start state (an event
    at step 0 changes it, not the model's).
    """

    def __init__(self, model):
        sc = model.scenario
        self.model, self.dt = model, model.dt
        a = model.arrays
        self.arrays = a._replace(**{k: _frozen(getattr(a, k).copy()) for k in _MUTABLE})
        self.y0 = _frozen(model.y0.copy())
        self.log: list[dict] = []
        self.timed: list[tuple[int, int, dict]] = []  # (step, order, event)
        self.broken: set[str] = set()
        conditions: list[dict] = []
        for order, e in enumerate(sc.events):
            ev = {"name": e.name, "element": e.element, "action": e.action, "event": e}
            if e.at is not None:
                ev["trigger"] = f"at {e.at:g} s"
                self.timed.append((self._step_at(e.at), order, ev))
            else:
                ev["trigger"] = f"when {e.when}"
                conditions.append({**ev, "_where": EV.condition_output(sc, e.when, f"events.{e.name}.when")})
        conditions += automatic(sc)
        self.timed.sort(key=lambda x: (x[0], x[1]))
        self.conditions = conditions
        self.event_f = np.zeros((len(conditions), 1))
        self.event_i = np.zeros((len(conditions), SYS.EI_N), dtype=np.int64)
        for c, ev in enumerate(conditions):
            blk, out, label, op, value = ev["_where"]
            self.event_f[c, 0] = value
            self.event_i[c, SYS.EI_FIELD] = SYS.Outputs._fields.index(blk.RECORD)
            self.event_i[c, SYS.EI_ROW] = model.names[blk.KIND].index(label)
            self.event_i[c, SYS.EI_COLUMN] = ev.get("_column", out.column)
            self.event_i[c, SYS.EI_OP] = _OPS[op]
            self.event_i[c, SYS.EI_ARMED] = 1

    def _step_at(self, t: float) -> int:
        """The first step boundary at or after ``t`` [s]."""
        return int(math.ceil(t / self.dt - 1e-9))

    def next_step(self, first: int) -> int | None:
        """The step of the next timed event after step ``first``, or None."""
        later = [s for s, _, _ in self.timed if s > first]
        return min(later) if later else None

    def due(self, step: int) -> bool:
        """True when a timed event not applied yet is due at or before ``step``."""
        return bool(self.timed) and self.timed[0][0] <= step

    def apply_timed(self, step: int, y) -> None:
        """Apply every timed event due at or before ``step`` not applied yet (``y``: the state there)."""
        while self.timed and self.timed[0][0] <= step:
            s, _, ev = self.timed.pop(0)
            self._apply(ev, s, y)

    def apply_condition(self, index: int, step: int, out, y) -> None:
        """Apply the condition trigger ``index`` that held at ``step`` (outputs ``out``, state ``y``) and
        disarm it."""
        self.event_i[index, SYS.EI_ARMED] = 0
        ev = self.conditions[index]
        if ev["trigger"] in AUTOMATIC:
            blk, o, label, _, value = ev["_where"]
            row, column = self.event_i[index, SYS.EI_ROW], self.event_i[index, SYS.EI_COLUMN]
            load, limit = AUTOMATIC[ev["trigger"]]
            ev = {**ev, load: float(getattr(out, blk.RECORD)[row, column]), limit: abs(float(value))}
        self._apply(ev, step, y)

    def _apply(self, ev: dict, step: int, y) -> None:
        table, label = EV.split_element(ev["element"])
        t = step * self.dt
        entry = {k: ev[k] for k in ("name", "element", "action", "trigger")} | {"time_s": t}
        entry |= {k: ev[k] for pair in AUTOMATIC.values() for k in pair if k in ev}
        if ev["element"] in self.broken:  # parted already: nothing more to do to it
            if ev["action"] != "break":
                self.log.append(entry | {"note": NOT_APPLIED_BROKEN})
            return
        if step == 0:
            y = self.y0
        with _thawed(self.arrays, y):
            act = _ACTS[table, ev["action"]]
            extra = act(self, self._index(table, label), ev.get("event"), t, y)
        if ev["action"] == "break":
            self.broken.add(ev["element"])
            for c, other in enumerate(self.conditions):  # no condition of a broken element fires again
                if other["element"] == ev["element"] and other["action"] == "break":
                    self.event_i[c, SYS.EI_ARMED] = 0
        self.log.append(entry | (extra or {}))

    def _index(self, table: str, label: str) -> int:
        kind = {"winches": "winch", "tractors": "drive", "tow_bars": "tow_bar", "tie_downs": "tie_down"}
        if table == "aircraft.gears":
            return self.model.names["gear"].index(label)
        return -1 if table == "wind" else self.model.names[kind[table]].index(label)

    # --- the actions: each changes its element's arrays (and the state) and returns the log's extras ---------

    def _winch_break(self, k, e, t, y):
        self.arrays.winch_f[k, W.WF_INTACT] = 0.0

    def _winch_drum(self, k, e, t, y):
        """brake: the drum held (it stops at once; the brake's torque is not modelled); release: free."""
        held = e.action == "brake"
        self.arrays.winch_f[k, W.WF_DRUM] = W.DRUM_HELD if held else W.DRUM_FREE
        s = int(self.arrays.winch_i[k, W.WI_STATE])
        if held or t < self.model.arrays.glob[SYS.G_TRACTION_START]:
            y[s + 1] = 0.0  # the drum stands (before traction starts it stood already)

    def _winch_set(self, k, e, t, y):
        wf = self.arrays.winch_f[k]
        if e.speed is not None:
            wf[W.WF_SPEED] = e.speed
        else:
            wf[W.WF_TENSION_MOTOR] = e.tension - wf[W.WF_TAIL]  # as elements/winch.py
        if wf[W.WF_DRUM] == W.DRUM_HELD:
            y[int(self.arrays.winch_i[k, W.WI_STATE]) + 1] = 0.0
        wf[W.WF_DRUM] = W.DRUM_CONTROLLED
        return {"speed_m_s": e.speed} if e.speed is not None else {"tension_N": e.tension}

    def _tractor_stop(self, d, e, t, y):
        df = self.arrays.drive_f[d]
        if math.isfinite(df[DR.DF_STOP_TIME]):
            return {"note": NOT_APPLIED_STOPPING}  # the first stop's ramp goes on
        decel = EV.STOP_DECELERATION if e.deceleration is None else e.deceleration
        df[DR.DF_STOP_TIME], df[DR.DF_STOP_SPEED], df[DR.DF_STOP_DECEL] = t, df[DR.DF_SPEED], decel
        return {"set_point_zero_s": t + max(df[DR.DF_SPEED], 0.0) / decel}

    def _tractor_set(self, d, e, t, y):
        df = self.arrays.drive_f[d]
        df[DR.DF_SPEED], df[DR.DF_STOP_TIME] = e.speed, math.inf  # a new set point ends a stop
        return {"speed_m_s": e.speed}

    def _tow_bar_break(self, k, e, t, y):
        """The bar carries nothing; a wheel it steered keeps the bar's direction then, in its body's axes."""
        tf, ti = self.arrays.tow_bar_f[k], self.arrays.tow_bar_i[k]
        Ra, ra = _pose(self.model, y, int(ti[TB.TI_BODY_A]))
        Rb, rb = _pose(self.model, y, int(ti[TB.TI_BODY_B]))
        hitch, towed = _point(Ra, ra, tf[TB.TF_AX : TB.TF_AZ + 1]), _point(Rb, rb, tf[TB.TF_BX : TB.TF_BZ + 1])
        d = np.array(hitch) - np.array(towed)
        e_b = np.array(Rb).reshape(3, 3).T @ (d / np.linalg.norm(d))
        tf[TB.TF_EX : TB.TF_EZ + 1] = e_b
        tf[TB.TF_INTACT] = 0.0

    def _tie_down_attach(self, k, e, t, y):
        """Hooked on at the fittings' distance then, shortened by pretension / k: T = pretension at rest."""
        tf = self.arrays.tie_down_f[k]
        pre = 0.0 if e.pretension is None else e.pretension
        length = self._chain_length(k, t, y)
        tf[T.TDF_SLACK_LENGTH] = length - pre / tf[T.TDF_K]
        tf[T.TDF_ATTACHED] = 1.0
        return {"length_m": length, "pretension_N": pre}

    def _tie_down_off(self, k, e, t, y):
        self.arrays.tie_down_f[k, T.TDF_ATTACHED] = 0.0

    def _gear_brake(self, j, e, t, y):
        """brake: the parking brake set (the wheel stops at once: it does not spin); release: let go."""
        gi = self.arrays.gear_i[j]
        gi[GR.GI_DRIVE] = GR.GEAR_BRAKED if e.action == "brake" else -1
        if e.action == "brake":
            y[int(gi[GR.GI_STATE]) + 4] = 0.0

    def _gust(self, _, e, t, y):
        g = self.arrays.glob
        direction = self.model.scenario.wind.direction if e.direction is None else e.direction
        shape = WIND.GUST_STEP if e.shape == "step" else WIND.GUST_ONE_MINUS_COSINE
        rise = 0.5 * e.duration if e.rise is None else e.rise
        g[WIND.GUST_START], g[WIND.GUST_END], g[WIND.GUST_SPEED] = t, t + e.duration, e.speed
        g[WIND.GUST_RISE], g[WIND.GUST_SHAPE] = rise, shape
        g[WIND.GUST_EX], g[WIND.GUST_EY] = math.cos(direction), math.sin(direction)
        return {"end_s": t + e.duration}

    def _chain_length(self, k, t, y) -> float:
        """Chain k's fittings' distance at time t and state y [m] (the kernel's functions as plain Python)."""
        tf, b = self.arrays.tie_down_f[k], int(self.arrays.tie_down_i[k, T.TDI_BODY])
        R, r = _pose(self.model, y, b)
        a = self.model.arrays
        Rs, Os, Vs, ws, _ = S.ship_state.py_func(a.ship, a.ship_table, t)
        pd, _ = S.deck_point.py_func(a.ship, Rs, Os, ws, Vs, tuple(tf[T.TDF_DX : T.TDF_DZ + 1].tolist()))
        return math.dist(_point(R, r, tf[T.TDF_AX : T.TDF_AZ + 1]), pd)

    def timeline(self, time: np.ndarray, kind: str, start: np.ndarray, on: tuple, off: tuple) -> np.ndarray:
        """A 0/1 (time, element) flag of ``kind``: ``start`` at t = 0, 1 from an ``on`` action's step, 0
        from an ``off`` action's."""
        table = {"winch": "winches", "tow_bar": "tow_bars", "tie_down": "tie_downs"}[kind]
        names = list(self.model.names.get(kind, ()))
        out = np.tile(np.asarray(start, dtype=np.int8), (time.size, 1))
        for e in self.log:
            t_name, label = EV.split_element(e["element"])
            if t_name == table and e["action"] in on + off and "note" not in e:
                out[time >= e["time_s"] - 1e-9 * self.dt, names.index(label)] = 1 if e["action"] in on else 0
        return out

    def intact(self, time: np.ndarray) -> np.ndarray:
        """``rope_intact`` (time, winch): 1 until a rope parts, 0 from the step it parted on."""
        return self.timeline(time, "winch", np.ones(len(self.model.names.get("winch", ()))), (), ("break",))


_ACTS = {
    ("winches", "break"): Schedule._winch_break,
    ("winches", "brake"): Schedule._winch_drum,
    ("winches", "release"): Schedule._winch_drum,
    ("winches", "set"): Schedule._winch_set,
    ("tractors", "stop"): Schedule._tractor_stop,
    ("tractors", "set"): Schedule._tractor_set,
    ("tow_bars", "break"): Schedule._tow_bar_break,
    ("tie_downs", "attach"): Schedule._tie_down_attach,
    ("tie_downs", "release"): Schedule._tie_down_off,
    ("tie_downs", "break"): Schedule._tie_down_off,
    ("aircraft.gears", "brake"): Schedule._gear_brake,
    ("aircraft.gears", "release"): Schedule._gear_brake,
    ("wind", "gust"): Schedule._gust,
}


def _frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)  # as compile_model's arrays: the kernel's one compiled signature
    return a


class _thawed:
    """Within it, the schedule's own arrays and the state ``y`` (the schedule's y0, or the kernel's
    state between spans) are writeable; frozen again after."""

    def __init__(self, arrays, y):
        self.items = [getattr(arrays, k) for k in _MUTABLE] + [y]

    def __enter__(self):
        self.was = [a.flags.writeable for a in self.items]
        for a in self.items:
            a.setflags(write=True)

    def __exit__(self, *exc):
        for a, w in zip(self.items, self.was, strict=True):
            a.setflags(write=w)


def _pose(model, y, b: int):
    """Body b's rotation (body -> frame, 9-tuple) and CG position from the state ``y``."""
    s = int(model.arrays.body_i[b, 0])  # body.BI_STATE
    return F.quat_to_matrix.py_func(*y[s + 3 : s + 7].tolist()), tuple(y[s : s + 3].tolist())


def _point(R, r, fitting) -> tuple:
    """A body fitting (body axes from the CG) in the frame."""
    return F.vadd.py_func(r, F.matvec.py_func(R, tuple(float(x) for x in fitting)))


def _output(kind: str, name: str):
    return next(o for o in block(kind).OUTPUTS if o.name == name)
