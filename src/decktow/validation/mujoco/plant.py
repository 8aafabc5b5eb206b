"""The forces MuJoCo has no element for, one MuJoCo twin per element kind, applied in every RK4 stage.

Each element kind of a scenario has here one twin class, built from its scenario table and the MuJoCo
model's ids, with one ``stage`` method: it reads the stage's kinematics (:class:`Stage`), applies its
forces with ``mj_applyFT`` into ``d.qfrc_passive`` and writes the derivatives of its auxiliary states
(``dyntype="user"`` activations) into the stage's ``adot``:

- :class:`BodyTwin`: a free body's wind force at its CG (its mass and inertia are MuJoCo's own);
- :class:`TowBarTwin`: a tow bar (MuJoCo's tendon carries the force; the twin gives the bar's direction
  to the wheel it steers and its force to the output);
- :class:`GearTwin`: a gear's tire-deck contact (the paper tire, or the brush tire of :mod:`.brush`), wheel
  spin, parking brake and drive share (the strut is MuJoCo's slide joint);
- :class:`WinchTwin`: rope, capstan, drum and PID of a winch;
- :class:`TieDownTwin`: a tension-only tie-down chain (an :class:`ElementTwin`: it declares what it
  models, its sites, outputs and compared quantities itself);
- :class:`ChockTwin`: a wheel chock (an :class:`ElementTwin`);
- :class:`DriveTwin`: a tractor's drive-force controller;
- :class:`PathTwin`: a path follower's progress and steering.

:class:`Plant` holds the twins, runs them in the kernel's order (bodies, tow bars, gears, winches, then
the element twins in class order, drives, paths) from MuJoCo's passive callback and records the outputs
at the output samples.
The laws are those of :mod:`.laws` and :mod:`.brush`; nothing is imported from ``decktow.physics``. Events
change the twins between steps (:mod:`.events`).
"""

from __future__ import annotations

import math

import numpy as np

from .brush import BrushLaw
from .laws import (
    END_OF_TRAVEL_BRAKE_TIME,
    _add,
    _cr,
    _dot,
    _mtv,
    _mv,
    _norm,
    _sc,
    _sub,
    arc_length_to_end,
    bezier,
    brake_torque,
    capstan,
    chain_tension,
    coulomb_spring_damper,
    deck_material_velocity,
    drive_force_rate,
    drum_acceleration,
    drum_with_end_stop,
    friction_ellipse,
    motor_envelope,
    path_progress_rate,
    pure_pursuit,
    rope_trial_tension,
    ship_kinematics,
    static_tire_loads,
    strut_force,
    table_kinematics,
    tire_normal,
    towbar_force,
    wheel_spin_acceleration,
    winch_pid,
    wind_force,
    zone_friction,
)

ZERO = (0.0, 0.0, 0.0)


def aux_states(sc) -> list[str]:
    """Names of the auxiliary states, one ``dyntype="user"`` actuator each (decktow's state names)."""
    names = []
    for b in sc.bodies:
        for g in b.gears:
            names += [f"{g.name}.deflection_x", f"{g.name}.deflection_y", f"{g.name}.spin"]
    for w in sc.winches:
        names += [f"winch_{w.name}.{s}" for s in ("free_length", "drum_speed", "pid_integral", "pid_filter")]
    for b in sc.bodies:
        if getattr(b, "drive", None) is not None:
            names += [f"drive_{b.name}.{s}" for s in ("drive_force", "pid_integral", "speed_filter")]
    for p in sc.paths:
        names += [f"path_{p.body}.u", f"path_{p.body}.steer"]
    return names


def ship_motion(sc, dt: float):
    """``t -> (R_s, origin, origin_velocity, omega)``: the papers' harmonic motion, or the six-DOF
    table of an irregular / measured sea or of a turn (decktow.elements.ship.motion_table) at this
    check's RK4 stage times (a half-step grid of ``dt``). The table comes from decktow.sea and
    decktow.elements.manoeuvre (decktow's own): the check re-derives the kinematics from it."""
    if sc.sea is None and sc.ship.manoeuvre is None:
        return lambda t: ship_kinematics(sc.ship, t)
    from ...elements.ship import motion_table

    table, _ = motion_table(sc, 0.5 * dt, 2 * int(round(sc.duration / dt)) + 1)
    return lambda t: table_kinematics(table, 2.0 / dt, t)


class Ids:
    """Name -> index lookups in the MuJoCo model (bodies, joints, sites, tendons, activations)."""

    def __init__(self, mujoco, m, sc):
        self.mj, self.m = mujoco, m
        self.act = {n: int(m.actuator_actadr[self._id(mujoco.mjtObj.mjOBJ_ACTUATOR, n)]) for n in aux_states(sc)}

    def _id(self, kind, name) -> int:
        return int(self.mj.mj_name2id(self.m, kind, name))

    def body(self, name) -> int:
        return self._id(self.mj.mjtObj.mjOBJ_BODY, name)

    def joint(self, name) -> int:
        return self._id(self.mj.mjtObj.mjOBJ_JOINT, name)

    def site(self, name) -> int:
        return self._id(self.mj.mjtObj.mjOBJ_SITE, name)

    def tendon(self, name) -> int:
        return self._id(self.mj.mjtObj.mjOBJ_TENDON, name)


class Stage:
    """One RK4 stage: the ship and deck at ``d.time``, every body's pose and velocity, MuJoCo's arrays
    as lists (read once), the force sink and the activation derivatives ``adot``."""

    def __init__(self, plant, m, d):
        self.mj, self.m, self.d = plant.mj, m, d
        self.t = d.time
        self.active = self.t >= plant.ts
        self.Rs, self.O, self.V0, self.ws = plant.ship_at(self.t)
        Rs = self.Rs
        self.n = (Rs[2], Rs[5], Rs[8])  # deck normal: the deck z axis, frame components
        self.Od = _add(self.O, _mv(Rs, plant.deck_origin))
        self.act = d.act.tolist()
        self.qvel = d.qvel.tolist()
        self.xpos = d.xpos.tolist()
        self.site = d.site_xpos.tolist()
        self.adot = plant.act_dot
        self.qfrc = d.qfrc_passive
        self.body_ids = plant.body_ids  # MuJoCo body id of each scenario body
        xmat = d.xmat.tolist()
        self.Rb, self.rb, self.vb, self.wb = [], [], [], []
        for body in plant.bodies:
            body.read(self, xmat)

    def apply(self, force, torque, point, body_id) -> None:
        """Add a force [N] and torque [N m] (frame components) at a frame point [m] of a MuJoCo body."""
        self.mj.mj_applyFT(self.m, self.d, force, torque, point, body_id, self.qfrc)

    def point_velocity(self, k, p):
        """Velocity [m/s] of the frame point p [m] fixed to body k."""
        return _add(self.vb[k], _cr(self.wb[k], _sub(p, self.rb[k])))

    def deck_fitting(self, dp):
        """Frame position [m] and velocity [m/s] of a ship-fixed point dp [m] (ship axes, from the centre)."""
        arm = _mv(self.Rs, dp)
        return _add(self.O, arm), _add(self.V0, _cr(self.ws, arm))

    def deck_relative_velocity(self, k):
        """Velocity [m/s] of body k's CG relative to the deck material under it, frame components."""
        return _sub(self.vb[k], deck_material_velocity(self.O, self.V0, self.ws, self.rb[k]))


class BodyTwin:
    """A free body (aircraft or tractor): MuJoCo integrates it; the twin reads its pose and velocity
    (free joint: world-frame linear, body-frame angular velocity) and applies the wind at its CG (Eq. 12)."""

    def __init__(self, ids, sc, body):
        self.name = body.name
        self.bid = ids.body(body.name)
        self.dof = int(ids.m.jnt_dofadr[ids.joint(body.name)])
        self.wind = wind_force(sc.wind, sc.ship.speed, body.wind_area, body.drag_coefficient)

    def read(self, s, xmat) -> None:
        R, v0, qvel = xmat[self.bid], self.dof, s.qvel
        s.Rb.append(R)
        s.rb.append(tuple(s.xpos[self.bid]))
        s.vb.append((qvel[v0], qvel[v0 + 1], qvel[v0 + 2]))  # free joint: world-frame linear velocity
        s.wb.append(_mv(R, (qvel[v0 + 3], qvel[v0 + 4], qvel[v0 + 5])))  # body-frame angular -> world

    def stage(self, s, k) -> None:
        s.apply(self.wind, ZERO, s.rb[k], self.bid)


class TowBarTwin:
    """A tow bar: MuJoCo's spatial tendon applies ``F_g = k (L - L0) + c dL/dt`` (rod paper 3.2). The twin
    gives its unit direction (towed point -> hitch) and its force; it also checks MuJoCo's tendon length and
    rate against the site kinematics (``Plant.tendon_check``)."""

    def __init__(self, ids, bar, body_names):
        self.a, self.b = body_names.index(bar.tractor), body_names.index(bar.body)
        self.sa, self.sb = ids.site(f"hitch:{bar.name}"), ids.site(f"fitting:{bar.name}")
        self.ten = ids.tendon(f"bar:{bar.name}")
        self.L0, self.k, self.c = bar.length, bar.stiffness, bar.damping

    def stage(self, s):
        """Returns (unit direction, force [N], |tendon force - site-kinematics force| [N])."""
        pa, pb = tuple(s.site[self.sa]), tuple(s.site[self.sb])
        dv = _sub(pa, pb)  # towed point -> hitch
        L = _norm(dv)
        e = _sc(dv, 1.0 / L)
        Ld = _dot(e, _sub(s.point_velocity(self.a, pa), s.point_velocity(self.b, pb)))
        F = towbar_force(float(s.d.ten_length[self.ten]), float(s.d.ten_velocity[self.ten]), self.L0, self.k, self.c)
        return e, F, abs(F - towbar_force(L, Ld, self.L0, self.k, self.c))


def _zone(z) -> tuple:
    """A deck surface zone of the scenario as laws.zone_friction reads it: (polygon, factor, a_x, a_y), a
    named surface by the packaged table's values."""
    from ...elements.deck_surface import SURFACES

    polygon = [tuple(map(float, q)) for q in z.polygon]
    if z.friction_factor is not None:
        return polygon, True, z.friction_factor, z.friction_factor
    if z.surface is not None:
        named = SURFACES[z.surface]
        return polygon, False, float(named["friction_longitudinal"]), float(named["friction_lateral"])
    return polygon, False, z.friction_longitudinal, z.friction_lateral


class GearTwin:
    """A gear: the strut is MuJoCo's slide joint (Eq. 8); the twin applies the tire-deck contact (Eq. 9, and
    Eq. 10 or the brush law of :mod:`.brush`) at the wheel centre, integrates the wheel spin, holds a braked
    wheel still and passes the drive's share to a driven wheel (an open differential: equal shares, each
    capped by mu_x F_n). ``static_load``: the tire's parked load [N] (laws.static_tire_loads)."""

    axis = (0.0, 0.0, 1.0)  # the strut axis, body axes

    def __init__(self, ids, gear, k, static_load):
        t = gear.tire
        jid = ids.joint(f"strut:{gear.name}")
        self.name, self.body = gear.name, k
        self.wid = ids.body(f"wheel:{gear.name}")
        self.q, self.v = int(ids.m.jnt_qposadr[jid]), int(ids.m.jnt_dofadr[jid])
        self.ks, self.cs = gear.strut_stiffness, gear.strut_damping
        self.R, self.kz, self.cz = t.radius, t.vertical_stiffness, t.vertical_damping
        self.kx, self.cx = t.longitudinal_stiffness, t.longitudinal_damping
        self.ky, self.cy = t.lateral_stiffness, t.lateral_damping
        self.mux, self.muy = t.friction_longitudinal, t.friction_lateral
        self.mur, self.J = t.rolling_resistance, t.spin_inertia
        self.brake, self.ellipse = bool(gear.brake), t.friction_limit == "ellipse"
        self.brush = BrushLaw(t, static_load) if t.model == "brush" else None  # else the paper's (Eq. 10)
        states = ("deflection_x", "deflection_y", "spin")
        self.a_dx, self.a_dy, self.a_sp = (ids.act[f"{gear.name}.{x}"] for x in states)
        self.steer_act = -1  # set by the path that steers it: its steering-angle activation
        self.steer_bar = -1  # set by the tow bar that steers it: the bar's index
        self.drive, self.drive_act, self.share = -1, -1, 0.0  # set by the drive of a driven wheel
        self.zones = ()  # the deck surface zones (laws.zone_friction), set by the plant

    def _rolling_direction(self, s, R, bars):
        """The wheel's heading before projection on the deck, frame components."""
        if self.steer_bar >= 0:  # rolls along the bar (rod paper 3.3; docs/assumptions.md "Tow bar")
            return bars[self.steer_bar][0]
        if self.steer_act >= 0:  # body x turned by the steering angle about the strut axis (Rodrigues)
            delta = s.act[self.steer_act]
            cd, sd = math.cos(delta), math.sin(delta)
            a = self.axis
            e_b = _add(_add(_sc((1.0, 0.0, 0.0), cd), _sc(_cr(a, (1.0, 0.0, 0.0)), sd)), _sc(a, a[0] * (1.0 - cd)))
            return _mv(R, e_b)
        return (R[0], R[3], R[6])

    def friction_at(self, s, pc) -> tuple[float, float]:
        """(mu_x, mu_y) at the contact point pc (frame [m]): of the deck surface zone there, else its own."""
        if not self.zones:
            return self.mux, self.muy
        x, y, _ = _mtv(s.Rs, _sub(pc, s.Od))  # deck axes: the ship's, from the deck origin
        return zone_friction(self.zones, x, y, self.mux, self.muy)

    def _horizontal(self, s, slip_x, slip_y, fn, mu, speed):
        """Tire forces along the rolling and lateral directions [N] and their deflection rates [m/s];
        ``speed``: the contact point's velocity along the rolling direction [m/s] (the brush law's V_x)."""
        act = s.act
        if self.brush is not None:
            return self.brush.forces((act[self.a_dx], act[self.a_dy]), (slip_x, slip_y), speed, fn, mu)
        if self.ellipse:
            return friction_ellipse(
                (act[self.a_dx], act[self.a_dy]),
                (slip_x, slip_y),
                (self.kx, self.ky),
                (self.cx, self.cy),
                (mu[0] * fn, mu[1] * fn),
            )
        fx, ddx, _ = coulomb_spring_damper(act[self.a_dx], slip_x, self.kx, self.cx, mu[0] * fn)
        fy, ddy, _ = coulomb_spring_damper(act[self.a_dy], slip_y, self.ky, self.cy, mu[1] * fn)
        return fx, fy, ddx, ddy

    def stage(self, s, bars, avail, applied):
        """Apply the tire's force and the wheel torque; returns (F_x, F_y, F_n) [N] for the output."""
        n, k = s.n, self.body
        R, w = s.Rb[k], s.wb[k]
        pw = tuple(s.xpos[self.wid])  # wheel centre (MuJoCo: body on the slide joint)
        axis_i = _mv(R, self.axis)
        vw = _add(s.point_velocity(k, pw), _sc(axis_i, s.qvel[self.v]))  # + strut sliding rate
        height = _dot(n, _sub(pw, s.Od))
        comp = self.R - height
        pc = _sub(pw, _sc(n, height))  # contact point on the deck
        vrel = _sub(vw, deck_material_velocity(s.O, s.V0, s.ws, pc))
        fn = tire_normal(comp, -_dot(n, vrel), self.kz, self.cz)
        e_i = self._rolling_direction(s, R, bars)
        e_roll = _sub(e_i, _sc(n, _dot(e_i, n)))
        e_roll = _sc(e_roll, 1.0 / _norm(e_roll))
        e_lat = _cr(n, e_roll)
        vs = _add(vrel, _cr(w, _sub(pc, pw)))  # contact material point of the wheel, spin excluded
        spin = s.act[self.a_sp]
        speed = _dot(e_roll, vs)
        slip_x = speed - height * spin  # lever arm: the loaded height
        mu = self.friction_at(s, pc)
        fx, fy, ddx, ddy = self._horizontal(s, slip_x, _dot(e_lat, vs), fn, mu, speed)
        fd = 0.0
        if self.drive >= 0:
            cap = mu[0] * fn
            fd = min(cap, max(-cap, s.act[self.drive_act] * self.share))
            avail[self.drive] += cap
            applied[self.drive] += fd
        s.adot[self.a_dx] = ddx
        s.adot[self.a_dy] = ddy
        axle = fd * height  # torque of the body on the wheel about e_lat, through the axle
        if self.brake:  # a set brake holds the wheel still: it takes the tire's torque
            axle = brake_torque(fx, fn, spin, height, self.mur)
            s.adot[self.a_sp] = 0.0
        else:
            s.adot[self.a_sp] = wheel_spin_acceleration(fx, fn, spin, height, self.mur, self.J, fd)
        flat = _sc(e_lat, fy)
        F = _add(_add(_sc(e_roll, fx), flat), _sc(n, fn))
        T = _cr(_sub(pc, pw), flat)  # the lateral force acts at the contact point
        if axle != 0.0:  # drive or brake torque on the wheel about e_lat; its reaction turns the body
            T = _sub(T, _sc(e_lat, axle))
        s.apply(F, T, pw, self.wid)
        return fx, fy, fn


class WinchTwin:
    """A winch: rope (Eq. 7) over a capstan (Eq. 6) from the ship-fixed deck point to the body's
    attachment, the drum it reels onto, its motor (speed PID, Eqs. 23-24, or constant tension) within the
    motor's envelope and the end-of-travel brake. Drums are braked before ``traction_start``."""

    def __init__(self, ids, w, body_names, deck_origin):
        c = w.control
        self.body = body_names.index(w.body)
        self.site = ids.site(f"attach:{w.name}")
        self.dp = _add(deck_origin, tuple(map(float, w.deck_point)))
        self.ea, self.tau, self.tail = w.rope.axial_stiffness, w.rope.damping_time, w.capstan.tail_tension
        self.capacity = w.capstan.tail_tension * math.exp(w.capstan.friction * w.capstan.wrap_angle)
        self.meq = w.drum.inertia / w.drum.radius**2
        self.speed_mode, self.speed = c.mode == "speed", c.speed
        self.motor_tension = c.tension - w.capstan.tail_tension
        self.kp, self.ki, self.kd, self.tf, self.fmax = c.kp, c.ki, c.kd, c.derivative_filter, c.max_force
        self.vmax, self.free_min, self.decel = c.max_line_speed, c.min_free_length, c.deceleration
        names = ("free_length", "drum_speed", "pid_integral", "pid_filter")
        self.a = [ids.act[f"winch_{w.name}.{x}"] for x in names]

    def _drum_speed(self, s) -> float:
        """The drum's surface speed [m/s]: its state; 0 before ``traction_start`` (the drums are braked)."""
        return s.act[self.a[1]] if s.active else 0.0

    def _drum(self, s, Ld, Tn, vd, L0):
        """Motor pull and drum: returns (drum acceleration [m/s^2], d int/dt [m/s], de_f/dt [m/s^2])."""
        act, (_, _, a2, a3) = s.act, self.a
        if not s.active:
            return 0.0, 0.0, 0.0
        if self.speed_mode:
            motor, dint, dfilt = winch_pid(
                self.speed + Ld, act[a2], act[a3], self.kp, self.ki, self.kd, self.tf, self.fmax
            )
        else:
            motor, dint, dfilt = self.motor_tension, 0.0, 0.0
        capped = motor_envelope(motor, vd, self.vmax)
        if capped != motor and dint * motor > 0.0:  # no integration into the envelope's cap
            dint = 0.0
        motor = capped
        dacc = drum_acceleration(motor, Tn, self.tail, self.meq)
        dacc, held = drum_with_end_stop(dacc, vd, L0, self.free_min, self.decel, END_OF_TRAVEL_BRAKE_TIME)
        if held:
            dint = 0.0  # the brake, not the PID, sets the drum: no integration
        return dacc, dint, dfilt

    def stage(self, s):
        """Apply the rope's pull at the attachment; returns the rope tension [N]."""
        k = self.body
        a0, a1, a2, a3 = self.a
        pa = tuple(s.site[self.site])
        pwch, vwch = s.deck_fitting(self.dp)
        dv = _sub(pa, pwch)
        L = _norm(dv)
        e = _sc(dv, 1.0 / L)
        Ld = _dot(e, _sub(s.point_velocity(k, pa), vwch))
        L0 = s.act[a0]
        vd = self._drum_speed(s)
        trial, kr, cr = rope_trial_tension(L, Ld, L0, vd, self.ea, self.tau)
        Tn, dL0, _ = capstan(trial, L, Ld, L0, vd, kr, cr, self.capacity)
        s.apply(_sc(e, -Tn), ZERO, pa, s.body_ids[k])
        dacc, dint, dfilt = self._drum(s, Ld, Tn, vd, L0)
        s.adot[a0], s.adot[a1], s.adot[a2], s.adot[a3] = dL0, dacc, dint, dfilt
        return Tn


#: the element twins that declare themselves (:class:`ElementTwin`), in the kernel's stage order
ELEMENT_TWINS: list = []


class ElementTwin:
    """An element kind's twin that declares everything the check needs of it, so that adding one is
    adding its class here (no list in :mod:`.mjcf` or :mod:`.comparison` to edit):

    - ``TABLE``: its scenario list (``"tie_downs"``): the twins run in class order, after the winches;
    - ``MODELLED``: {schema class: the fields it reads} (:func:`.mjcf.unmodelled`), its ``[limits]``
      keys under ``"Limits"`` and its ``TABLE`` under ``"Scenario"``;
    - :meth:`build`: its twins for a scenario; :meth:`sites`: the body sites it needs in the MJCF;
    - ``stage(s)``: apply its forces in one RK4 stage; returns its record (a tuple of floats);
    - :meth:`dataset`: its output variables from the records, with decktow's names;
    - :meth:`compared` and :meth:`histories`: its rows of the comparison (extremes and time histories).
    """

    TABLE = ""
    MODELLED: dict = {}

    def __init_subclass__(cls, register: bool = True, **kwargs):
        super().__init_subclass__(**kwargs)
        if register:  # a twin's state under an event (:mod:`.events`) is a subclass with register=False
            ELEMENT_TWINS.append(cls)

    @classmethod
    def build(cls, ids, plant, sc, model) -> list:
        """The twins of ``sc``'s elements (``model``: decktow's compiled model, for what it derives at t = 0)."""
        raise NotImplementedError

    @classmethod
    def sites(cls, sc, body) -> list:
        """(site name, point) of the body sites its forces act at: x, y from the CG in body axes, z
        above the deck (parked)."""
        return []

    @classmethod
    def dataset(cls, sc, records: list) -> tuple[dict, dict]:
        """(coords, data variables) of its outputs from the records (one list of stage records per sample)."""
        return {}, {}

    @classmethod
    def compared(cls, sc) -> list:
        """(quantity, variable, dimension, elements, kind) of its compared extremes."""
        return []

    @classmethod
    def histories(cls, sc) -> list:
        """(quantity, variable, dimension, elements) of its compared time histories."""
        return []


class TieDownTwin(ElementTwin):
    """A tie-down chain from a ship-fixed deck fitting to the body's fitting: tension only."""

    TABLE = "tie_downs"
    # pretension enters through decktow's l0 (and y0); rated_load only scales decktow's load-ratio output
    MODELLED = {
        "Scenario": {"tie_downs"},
        "Limits": {"tie_down_load"},
        "TieDown": {
            *("name", "body", "deck_point", "attachment", "stiffness", "damping", "pretension", "slack_length"),
            "rated_load",
        },
    }

    def __init__(self, ids, c, body_names, deck_origin, unstretched):
        l0 = c.slack_length if c.slack_length is not None else unstretched
        if l0 is None:
            raise ValueError(f"tie_downs.{c.name}: given by pretension, its unstretched length is needed")
        self.body = body_names.index(c.body)
        self.site = ids.site(f"tie:{c.name}")
        self.dp = _add(deck_origin, tuple(map(float, c.deck_point)))
        self.l0, self.k, self.c = float(l0), c.stiffness, c.damping

    @classmethod
    def build(cls, ids, plant, sc, model) -> list:
        names = [b.name for b in sc.bodies]
        return [
            cls(
                ids,
                c,
                names,
                plant.deck_origin,
                None if model is None else model.tie_down(c.name).params["slack_length"],
            )
            for c in sc.tie_downs
        ]

    @classmethod
    def sites(cls, sc, body) -> list:
        return [(f"tie:{c.name}", c.attachment) for c in sc.tie_downs if c.body == body.name]

    def stage(self, s):
        """Apply the chain's pull at the body fitting; returns (tension [N], length [m])."""
        k = self.body
        pa = tuple(s.site[self.site])
        pdk, vdk = s.deck_fitting(self.dp)
        dv = _sub(pa, pdk)  # deck fitting -> body fitting
        L = _norm(dv)
        e = _sc(dv, 1.0 / L)
        Tc = chain_tension(L, _dot(e, _sub(s.point_velocity(k, pa), vdk)), self.l0, self.k, self.c)
        s.apply(_sc(e, -Tc), ZERO, pa, s.body_ids[k])
        return Tc, L

    @classmethod
    def dataset(cls, sc, records: list) -> tuple[dict, dict]:
        tie = np.array(records).reshape(len(records), len(sc.tie_downs), 2)
        return {"tie_down": [c.name for c in sc.tie_downs]}, {
            "tie_down_tension": (("time", "tie_down"), tie[:, :, 0], {"units": "N"}),
            "tie_down_length": (("time", "tie_down"), tie[:, :, 1], {"units": "m"}),
            "tie_down_slack": (("time", "tie_down"), (tie[:, :, 0] <= 0.0).astype("int8"), {"units": "1"}),
        }

    @classmethod
    def compared(cls, sc) -> list:
        return [("max_tie_down_tension", "tie_down_tension", "tie_down", [c.name for c in sc.tie_downs], "max")]

    @classmethod
    def histories(cls, sc) -> list:
        return [("tie_down_tension_history", "tie_down_tension", "tie_down", [c.name for c in sc.tie_downs])]


class ChockTwin(ElementTwin):
    """A wheel chock: a deck-fixed edge against the tire's circle, compression only, acting on the wheel's
    MuJoCo body at its centre (the slide joint takes the strut's share). Its law is written again here:
    penetration delta = R - |d| with d the wheel centre from the edge across the edge, force
    max(0, k delta + c d(delta)/dt) along d. The corner and face normal (deck axes) are decktow's
    placement at t = 0 (its compiled model), so an error there would be shared."""

    TABLE = "chocks"
    MODELLED = {
        "Scenario": {"chocks"},
        "Limits": {"chock_load"},  # judges the outputs
        # side, height and gap enter through decktow's placement (the corner); rated_load scales an output
        "Chock": {"name", "gear", "side", "height", "stiffness", "damping", "gap", "rated_load"},
    }

    def __init__(self, gear, params, deck_origin):
        self.gear = gear  # the wheel's GearTwin
        self.corner = _add(deck_origin, (params["px"], params["py"], params["pz"]))
        self.normal = (params["nx"], params["ny"], 0.0)  # deck axes: the ship's
        self.k, self.c = params["k"], params["c"]

    @classmethod
    def build(cls, ids, plant, sc, model) -> list:
        if sc.chocks and model is None:
            raise ValueError("chocks: their placement at t = 0 comes from decktow's compiled model")
        wheel = {g.name: g for g in plant.gears}
        return [cls(wheel[c.gear.rpartition(".")[2]], model.chock(c.name).params, plant.deck_origin) for c in sc.chocks]

    @staticmethod
    def contact(penetration, rate, k, c) -> float:
        """The edge's push on the tire [N]: k delta + c d(delta)/dt while delta > 0 and that is positive."""
        if penetration <= 0.0:
            return 0.0
        return max(0.0, k * penetration + c * rate)

    def stage(self, s):
        """Apply the chock's push at the wheel centre; returns (horizontal, vertical, resultant [N], ride-over)."""
        g = self.gear
        k = g.body
        pw = tuple(s.xpos[g.wid])
        vw = _add(s.point_velocity(k, pw), _sc(_mv(s.Rb[k], g.axis), s.qvel[g.v]))
        pk, vk = s.deck_fitting(self.corner)
        nk = _mv(s.Rs, self.normal)
        edge = _cr(s.n, nk)
        r = _sub(pw, pk)
        d = _sub(r, _sc(edge, _dot(r, edge)))
        u = _sc(d, 1.0 / _norm(d))  # corner -> wheel centre
        F = self.contact(g.R - _norm(d), -_dot(u, _sub(vw, vk)), self.k, self.c)
        s.apply(_sc(u, F), ZERO, pw, g.wid)
        return F * _dot(u, nk), F * _dot(u, s.n), F, 1.0 if _dot(r, nk) <= 0.0 else 0.0

    @classmethod
    def dataset(cls, sc, records: list) -> tuple[dict, dict]:
        a = np.array(records).reshape(len(records), len(sc.chocks), 4)
        dims = ("time", "chock")
        return {"chock": [c.name for c in sc.chocks], "chock_component": ["horizontal", "vertical"]}, {
            "chock_force": (dims + ("chock_component",), a[:, :, :2], {"units": "N"}),
            "chock_force_resultant": (dims, a[:, :, 2], {"units": "N"}),
            "chock_ride_over": (dims, a[:, :, 3].astype("int8"), {"units": "1"}),
        }

    @classmethod
    def compared(cls, sc) -> list:
        return [("max_chock_force", "chock_force_resultant", "chock", [c.name for c in sc.chocks], "max")]

    @classmethod
    def histories(cls, sc) -> list:
        return [("chock_force_history", "chock_force_resultant", "chock", [c.name for c in sc.chocks])]


class PathTwin:
    """A path follower (winch paper 2.4): the path parameter u and the steering angle, a first-order lag
    behind the pure-pursuit command."""

    def __init__(self, ids, p, bodies, body_names):
        self.body = body_names.index(p.body)
        body = bodies[self.body]
        fixed_x = [g.position[0] for g in body.gears if g.name not in p.steer_gears and not g.steerable]
        steer_x = sum(g.position[0] for g in body.gears if g.name in p.steer_gears) / len(p.steer_gears)
        self.wheelbase = abs(steer_x - (sum(fixed_x) / len(fixed_x) if fixed_x else 0.0))
        self.pts = [tuple(map(float, c)) for c in p.control_points]
        self.a_u, self.a_s = ids.act[f"path_{p.body}.u"], ids.act[f"path_{p.body}.steer"]
        self.steer_gears = list(p.steer_gears)  # several steered wheels share one steering state
        self.lookahead, self.max_steer, self.tau = p.lookahead, p.max_steer, p.steer_time_constant

    def stage(self, s) -> None:
        k, Rs = self.body, s.Rs
        pos = _mtv(Rs, _sub(s.rb[k], s.Od))
        vel = _mtv(Rs, s.deck_relative_velocity(k))
        hx = _mtv(Rs, (s.Rb[k][0], s.Rb[k][3], s.Rb[k][6]))
        hn = math.hypot(hx[0], hx[1])
        u = s.act[self.a_u]
        curve = bezier(self.pts, u)
        s.adot[self.a_u] = path_progress_rate(curve, pos, vel)
        cmd = pure_pursuit(
            self.pts, u, curve, pos, (hx[0] / hn, hx[1] / hn), self.lookahead, self.wheelbase, self.max_steer
        )
        s.adot[self.a_s] = (cmd - s.act[self.a_s]) / self.tau


class DriveTwin:
    """A tractor's drive (rod paper 3.4): the drive force's PID on the speed along the heading relative to
    the deck, slowed to stop at its path's end; its wheels take the force (:class:`GearTwin`)."""

    def __init__(self, ids, body, k, dr, path):
        self.body, self.path = k, path
        self.speed, self.kp, self.ki, self.kd, self.tf = dr.speed, dr.kp, dr.ki, dr.kd, dr.derivative_filter
        self.decel = dr.deceleration
        self.gears = list(dr.gears)
        self.a = [ids.act[f"drive_{body.name}.{x}"] for x in ("drive_force", "pid_integral", "speed_filter")]

    def _setpoint(self, s) -> float:
        """The set speed [m/s]: 0 before traction; toward the path's end at most ``sqrt(2 a s_left)``."""
        v_set = self.speed if s.active else 0.0
        if self.path is not None and v_set > 0.0:  # stop at the path's end: v <= sqrt(2 a s_left)
            pts, u_now = self.path.pts, s.act[self.path.a_u]
            x0, y0, _, _ = bezier(pts, u_now)
            if u_now >= 1.0 or math.dist((x0, y0), pts[-1]) < v_set**2 / (2.0 * self.decel):  # chord <= arc
                s_left = arc_length_to_end(pts, u_now)
                v_set = min(v_set, math.sqrt(2.0 * self.decel * max(s_left, 0.0)))
        return v_set

    def stage(self, s, available) -> None:
        k, n = self.body, s.n
        hx = (s.Rb[k][0], s.Rb[k][3], s.Rb[k][6])
        hd = _sub(hx, _sc(n, _dot(hx, n)))
        speed = _dot(s.deck_relative_velocity(k), hd) / _norm(hd)
        a0, a1, a2 = self.a
        act = s.act
        u, dint, dvf = drive_force_rate(
            self._setpoint(s), speed, act[a1], act[a2], act[a0], available, self.kp, self.ki, self.kd, self.tf
        )
        s.adot[a0], s.adot[a1], s.adot[a2] = u, dint, dvf


# The MuJoCo twin of every schema class of an element kind the check models (with the parameter tables
# that are part of one: a gear's tire, a winch's rope, capstan, drum and control; the wind acts on the bodies)
TWINS = {
    "Aircraft": BodyTwin,
    "Tractor": BodyTwin,
    "Wind": BodyTwin,
    "Gear": GearTwin,
    "Tire": GearTwin,
    "BrushTire": GearTwin,  # the brush law's parameters (brush.BrushLaw), read with model = "brush"
    "DeckSurface": GearTwin,  # the tires' friction at their contact points
    "TowBar": TowBarTwin,
    "Winch": WinchTwin,
    "Rope": WinchTwin,
    "Capstan": WinchTwin,
    "Drum": WinchTwin,
    "WinchControl": WinchTwin,
    "Drive": DriveTwin,
    "Path": PathTwin,
    **{name: twin for twin in ELEMENT_TWINS for name in twin.MODELLED if name not in ("Scenario", "Limits")},
}
# the schema classes the check reads that are no element: the scenario and its limits (they judge outputs),
# the ship and its sea (the deck motion, :func:`ship_motion`), hard points (outputs and stops, no force)
NOT_ELEMENTS = frozenset(
    {
        "Scenario",
        "Limits",
        "Ship",
        "Sea",
        "ShipParticulars",
        "Manoeuvre",
        "AngularHarmonic",
        "LinearHarmonic",
        "Harmonic",
        "HardPoint",
        "Event",  # an event changes the twins between steps (:mod:`.events`)
    }
)


class Plant:
    """The callbacks' state: the element twins, the aux derivatives and the output records."""

    def __init__(self, mujoco, m, sc, model=None, dt=None):
        """``model``: decktow's compiled model of ``sc``, for what it derives at t = 0 (a chain's
        unstretched length l0 from its ``pretension``); a scenario whose elements need nothing from it
        may leave it out."""
        self.mj, self.m, self.sc = mujoco, m, sc
        self.ts = sc.traction_start
        self.deck_origin = tuple(float(v) for v in sc.ship.spot)
        self.ship_at = ship_motion(sc, sc.time_step if dt is None else dt)
        ids = Ids(mujoco, m, sc)
        bodies = sc.bodies
        names = [b.name for b in bodies]
        self.bodies = [BodyTwin(ids, sc, b) for b in bodies]
        load = [static_tire_loads(b) for b in bodies]  # parked, per body and gear
        self.gears = [GearTwin(ids, g, k, load[k][j]) for k, b in enumerate(bodies) for j, g in enumerate(b.gears)]
        zones = tuple(_zone(z) for z in sc.deck_surfaces)
        for g in self.gears:
            g.zones = zones
        self.paths = [PathTwin(ids, p, bodies, names) for p in sc.paths]
        self.bars = [TowBarTwin(ids, t, names) for t in sc.tow_bars]
        self.winches = [WinchTwin(ids, w, names, self.deck_origin) for w in sc.winches]
        self.drives = [
            DriveTwin(ids, b, k, b.drive, next((q for q in self.paths if q.body == k), None))
            for k, b in enumerate(bodies)
            if getattr(b, "drive", None) is not None
        ]
        self.elements = {twin.TABLE: twin.build(ids, self, sc, model) for twin in ELEMENT_TWINS}
        self._link_gears(sc)
        self.gear_names = [g.name for g in self.gears]
        self.ks = np.array([g.ks for g in self.gears])
        self.cs = np.array([g.cs for g in self.gears])
        self.body_ids = [b.bid for b in self.bodies]
        self.act_dot = [0.0] * m.na
        self.actadr = [int(a) for a in m.actuator_actadr]
        self.record = False
        self.rec = []
        self.tendon_check = 0.0  # largest |F(MuJoCo tendon length/rate) - F(site kinematics)| [N]

    def _link_gears(self, sc) -> None:
        """Tell each gear what steers it (a path's steering state, a tow bar) and which drive turns it."""
        gear = {g.name: g for g in self.gears}
        for p in self.paths:
            for name in p.steer_gears:
                gear[name].steer_act = p.a_s
        for i, t in enumerate(sc.tow_bars):
            if t.steer_gear is not None:
                gear[t.steer_gear].steer_bar = i
        for i, dr in enumerate(self.drives):
            for name in dr.gears:  # equal shares (an open differential), each capped by mu_x Fn
                gear[name].drive, gear[name].drive_act, gear[name].share = i, dr.a[0], 1.0 / len(dr.gears)

    # --- one RK4 stage ------------------------------------------------------------------------------
    def passive(self, m, d):
        """All applied forces (into qfrc_passive) and aux derivatives (into act_dot) of this stage."""
        s = Stage(self, m, d)
        for k, body in enumerate(self.bodies):
            body.stage(s, k)
        bars = []
        for bar in self.bars:
            e, F, check = bar.stage(s)
            self.tendon_check = max(self.tendon_check, check)
            bars.append((e, F))
        avail = [0.0] * len(self.drives)
        applied = [0.0] * len(self.drives)
        tires = [g.stage(s, bars, avail, applied) for g in self.gears]
        tensions = [w.stage(s) for w in self.winches]
        elements = {table: [e.stage(s) for e in twins] for table, twins in self.elements.items()}
        for i, dr in enumerate(self.drives):
            dr.stage(s, avail[i])
        for p in self.paths:
            p.stage(s)
        if self.record:  # the first stage of an output step: the state at the sample time
            self.record = False
            self._record(s, bars, tires, tensions, applied, elements)

    def _record(self, s, bars, tires, tensions, applied, elements) -> None:
        d1 = np.array([s.d.qpos[g.q] for g in self.gears])
        d1d = np.array([s.qvel[g.v] for g in self.gears])
        cg = [_mtv(s.Rs, _sub(s.rb[k], s.Od)) for k in range(len(self.bodies))]
        towed = []
        for bar, (e, Fb) in zip(self.bars, bars, strict=True):
            fb = _mtv(s.Rb[bar.b], _sc(e, Fb))
            towed.append((fb[0], fb[1], Fb))
        self.rec.append(
            dict(
                t=s.t,
                tension=tensions,
                tire=tires,
                gear=strut_force(d1, d1d, self.ks, self.cs),
                cg=cg,
                towbar=towed,
                drive=applied,
                elements=elements,
            )
        )

    def act_dyn(self, m, d, i):
        """d(act_i)/dt, computed by :meth:`passive` in this stage."""
        return self.act_dot[self.actadr[i]]
