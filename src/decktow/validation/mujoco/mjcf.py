"""The MuJoCo model of a scenario (MJCF), what the check models, and the MuJoCo behaviour it relies on.

MuJoCo's own elements carry the bodies (free joints), the struts (slide joints with their native
spring-damper) and the tow bars (spatial tendons); everything else is a force of :mod:`.plant`. The
auxiliary states are ``dyntype="user"`` actuators with zero gain (:func:`aux_states`). The check
refuses a scenario it does not model in full (:func:`unmodelled`).
"""

from __future__ import annotations

import math

import numpy as np

from ...scenario.schema import Limits
from .events import MODELLED as EVENTS_MODELLED
from .events import unmodelled_events
from .laws import GRAVITY, static_strut_geometry
from .plant import ELEMENT_TWINS, aux_states

WHEEL_POINT_INERTIA = 1e-6  # [kg m^2] per axis: MuJoCo needs one; decktow's wheel is a point mass


def mujoco_available() -> bool:
    """True if the ``mujoco`` python package can be imported."""
    try:
        import mujoco  # noqa: F401
    except Exception:  # ImportError, or a broken binary wheel
        return False
    return True


# Every schema field the check reads (or that changes nothing of the dynamics: names, notes, limits, the
# steady-stage start of decktow's metrics), by schema class (decktow.scenario.schema). Anything else --
# a field of a class not listed, or a listed field's value not in _MODELLED_VALUES -- set to other than
# its default is refused by :func:`unmodelled`: the check never silently leaves an element out.
_BODY = {"name", "mass", "inertia", "cg_height", "initial_position", "initial_heading", "wind_area"}
_BODY |= {"drag_coefficient", "gears", "hard_points"}  # hard points: outputs and stops only, no force
_HARMONIC = {"amplitude", "period", "phase"}
_MODELLED = {
    "Scenario": {
        *("name", "description", "notes", "limits", "duration", "time_step", "output_step", "traction_start"),
        *("steady_start", "initial_state", "sea_state", "ship", "sea", "wind", "aircraft", "tractors", "tow_bars"),
        *("winches", "path", "deck_surfaces"),
    },
    # the tires' friction at their contact points (plant.GearTwin.friction_at, laws.zone_friction)
    "DeckSurface": {"name", "polygon", "friction_longitudinal", "friction_lateral", "friction_factor", "surface"},
    # the verdict's limits (every key the element modules declare) judge the outputs and change nothing
    # of the dynamics
    "Limits": set(Limits.model_fields),
    # the deck's outline only flags what lies off the deck
    "Ship": {"roll", "pitch", "heave", "speed", "spot", "rao", "particulars", "deck_outline", "manoeuvre"},
    # a turn is rows of the motion table, which the check reads as decktow does
    "Manoeuvre": {"start", "yaw_rate", "ramp", "heel", "kg"},
    # the sea and the RAOs only make the motion table, which the check reads as decktow does
    "Sea": {
        *("spectrum", "hs", "tp", "t1", "gamma", "table", "heading", "spreading", "components", "seed"),
        *("random_amplitudes", "ramp", "motion"),
    },
    "ShipParticulars": {*("length", "beam", "draught", "block_coefficient", "gm", "roll_period", "roll_damping")},
    "AngularHarmonic": _HARMONIC,
    "LinearHarmonic": _HARMONIC,
    "Harmonic": _HARMONIC,
    "Wind": {"speed", "direction", "law", "air_density"},
    "Aircraft": _BODY,
    "Tractor": _BODY | {"drive"},
    "HardPoint": {"name", "position", "max_penetration"},
    "Gear": {"name", "position", "strut_stiffness", "strut_damping", "wheel_mass", "steerable", "brake", "tire"},
    "Tire": {
        *("radius", "vertical_stiffness", "vertical_damping", "longitudinal_stiffness", "longitudinal_damping"),
        *("lateral_stiffness", "lateral_damping", "friction_longitudinal", "friction_lateral"),
        *("rolling_resistance", "spin_inertia", "friction_limit", "model", "brush"),
    },
    # read by the brush tire (model = "brush", brush.BrushLaw); inert on a paper tire
    "BrushTire": {
        *("cornering_stiffness_coefficient", "longitudinal_stiffness_coefficient", "relaxation_length_lateral"),
        *("relaxation_length_longitudinal", "nominal_load", "stiffness_load_sensitivity", "friction_load_sensitivity"),
    },
    "Drive": {"gears", "speed", "kp", "ki", "kd", "derivative_filter", "deceleration"},
    "TowBar": {"name", "tractor", "hitch", "body", "attachment", "length", "stiffness", "damping", "steer_gear"},
    "Winch": {"name", "deck_point", "body", "attachment", "rope", "capstan", "drum", "control"},
    "Rope": {"axial_stiffness", "damping_time"},
    "Capstan": {"friction", "wrap_angle", "tail_tension"},
    "Drum": {"inertia", "radius"},
    "WinchControl": {
        *("mode", "speed", "tension", "kp", "ki", "kd", "derivative_filter", "max_force", "max_line_speed"),
        *("min_free_length", "deceleration"),
    },
    "Path": {"control_points", "body", "steer_gear", "lookahead", "max_steer", "steer_time_constant"},
}  # and what each element twin declares it models (plant.ElementTwin.MODELLED): :func:`modelled`
# the values of the switches the check implements (a new mode would otherwise fall to an else branch)
_MODELLED_VALUES = {
    ("Scenario", "initial_state"): {"static", "touching"},  # through decktow's y0
    ("Wind", "law"): {"winch-paper", "drag"},
    ("WinchControl", "mode"): {"speed", "tension"},
    ("Tire", "friction_limit"): {"ellipse", "independent"},
    ("Tire", "model"): {"paper", "brush"},  # plant.GearTwin: laws.friction_ellipse / brush.BrushLaw
}


def _brief(value) -> str:
    from pydantic import BaseModel

    if isinstance(value, list | tuple) and value and all(isinstance(v, BaseModel) for v in value):
        return "[" + ", ".join(str(getattr(v, "name", type(v).__name__)) for v in value) + "]"
    if isinstance(value, BaseModel):
        return f"a {type(value).__name__}"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def modelled() -> dict[str, set]:
    """{schema class: the fields the check reads}: ``_MODELLED``, each element twin's own ``MODELLED`` and
    the events' (:mod:`.events`)."""
    out = {cls: set(fields) for cls, fields in _MODELLED.items()}
    for declared in [*(twin.MODELLED for twin in ELEMENT_TWINS), EVENTS_MODELLED]:
        for cls, fields in declared.items():
            out.setdefault(cls, set()).update(fields)
    return out


# why a field is not modelled, where more can be said than that it is not
_REASONS = {
    ("Rope", "breaking_load"): "a rope parting at its breaking load is an event on a condition; the check models "
    "only events at a given time",
    ("TowBar", "shear_load"): "a shear pin that breaks at its load is an event on a condition; the check models "
    "only events at a given time",
    ("TieDown", "break_at_rated"): "a chain parting at its rated load is an event on a condition; the check "
    "models only events at a given time",
}


def unmodelled(scenario) -> list[str]:
    """What the MuJoCo check does not model in ``scenario``: one line per schema field it would ignore.

    A field is modelled if its schema class and name are in :func:`modelled` (and, for a switch, its value in
    ``_MODELLED_VALUES``); any other field is accepted only at its default value (an empty list, None...),
    so a new element or option added to the schema is refused here until the check implements it.
    """
    from pydantic import BaseModel

    out, table = [], modelled()

    def walk(obj, where):
        cls = type(obj).__name__
        known = table.get(cls, set())
        for name, field in type(obj).model_fields.items():
            value = getattr(obj, name)
            path = f"{where}.{name}" if where else name
            if name not in known:
                if field.is_required() or value != field.get_default(call_default_factory=True):
                    why = f" ({_REASONS[cls, name]})" if (cls, name) in _REASONS else ""
                    out.append(
                        f"{path} = {_brief(value)}: the MuJoCo check does not model {cls}.{name}{why}; it refuses "
                        "the scenario rather than leave it out of the comparison"
                    )
                continue
            allowed = _MODELLED_VALUES.get((cls, name))
            if allowed is not None and value not in allowed:
                why = f" ({_REASONS[cls, name]})" if (cls, name) in _REASONS else ""
                out.append(
                    f"{path} = {value!r}: the MuJoCo check models only {sorted(allowed)}{why}; it refuses the "
                    "scenario rather than compare something else"
                )
            items = value if isinstance(value, list | tuple) else [value]
            for i, item in enumerate(items):
                if isinstance(item, BaseModel):
                    label = getattr(item, "name", None) if isinstance(value, list | tuple) else None
                    sub = path if item is value else f"{path}.{label if isinstance(label, str) else i}"
                    walk(item, sub)

    walk(scenario, "")
    return out + unmodelled_events(scenario)


def require_modelled(scenario) -> None:
    """Raise ScenarioError (the CLI's exit 2) listing what the check does not model, if anything."""
    problems = unmodelled(scenario)
    if problems:
        from ...errors import ScenarioError

        raise ScenarioError([f"{scenario.name}: {p}" for p in problems])


def _f(*v) -> str:
    return " ".join(f"{float(x):.17g}" for x in v)


def _site(name, p, cg_height) -> str:
    """A site fixed to a body at body-axes point p [m] (measured from the deck level under the CG)."""
    return f'      <site name="{name}" pos="{_f(p[0], p[1], p[2] - cg_height)}"/>'


def _element_sites(sc, b) -> list[str]:
    """The sites of body b that the elements attach to: rope attachments, tow-bar hitches and fittings,
    and those the element twins declare, e.g. tie-down fittings (the forces of :mod:`.plant` and the
    tendons act there)."""
    out = [_site(f"attach:{w.name}", w.attachment, b.cg_height) for w in sc.winches if w.body == b.name]
    for t in sc.tow_bars:
        if t.tractor == b.name:
            out.append(_site(f"hitch:{t.name}", t.hitch, b.cg_height))
        if t.body == b.name:
            out.append(_site(f"fitting:{t.name}", t.attachment, b.cg_height))
    out += [_site(name, p, b.cg_height) for twin in ELEMENT_TWINS for name, p in twin.sites(sc, b)]
    return out


def _gear_body(g, z) -> list[str]:
    """A wheel: a child body on a slide joint along the strut (native spring-damper, q = compression)."""
    return [
        f'      <body name="wheel:{g.name}" pos="{_f(g.position[0], g.position[1], z)}">',
        f'        <joint name="strut:{g.name}" type="slide" axis="0 0 1" stiffness="{g.strut_stiffness:.17g}" '
        f'damping="{g.strut_damping:.17g}" springref="0" ref="0" armature="0" frictionloss="0" '
        'limited="false"/>',
        f'        <inertial pos="0 0 0" mass="{g.wheel_mass:.17g}" diaginertia="{_f(*(3 * [WHEEL_POINT_INERTIA]))}"/>',
        f'        <geom type="cylinder" size="{_f(g.tire.radius, 0.1)}" euler="1.5707963267948966 0 0" '
        'contype="0" conaffinity="0" rgba="0.1 0.1 0.1 1"/>',
        "      </body>",
    ]


def _body(sc, b) -> list[str]:
    """A free body (aircraft or tractor) with its CG at the body origin, its sites and its wheels."""
    out = [
        f'    <body name="{b.name}" pos="{_f(b.initial_position[0], b.initial_position[1], b.cg_height)}">',
        f'      <freejoint name="{b.name}"/>',
        f'      <inertial pos="0 0 0" mass="{b.mass:.17g}" diaginertia="{_f(*b.inertia)}"/>',
    ]
    half = (3.0, 1.0, 0.6) if b is sc.aircraft else (1.4, 0.8, 0.3)
    out.append(f'      <geom type="box" size="{_f(*half)}" contype="0" conaffinity="0" rgba="0.8 0.8 0.85 0.6"/>')
    out += _element_sites(sc, b)
    for g, z in zip(b.gears, static_strut_geometry(b), strict=True):
        out += _gear_body(g, z)
    out.append("    </body>")
    return out


def _tow_bar_tendons(sc) -> list[str]:
    """Each tow bar as a spatial tendon hitch -> fitting: MuJoCo's native spring-damper, both ways."""
    if not sc.tow_bars:
        return []
    out = ["  <tendon>"]
    for t in sc.tow_bars:
        out.append(
            f'    <spatial name="bar:{t.name}" stiffness="{t.stiffness:.17g}" damping="{t.damping:.17g}" '
            f'springlength="{t.length:.17g}" limited="false" width="0.05">'
        )
        out += [f'      <site site="hitch:{t.name}"/>', f'      <site site="fitting:{t.name}"/>', "    </spatial>"]
    out.append("  </tendon>")
    return out


def build_mjcf(scenario, time_step: float | None = None) -> str:
    """MJCF text of the scenario: free bodies, strut slide joints, tow-bar tendons, aux actuators.

    Raises ScenarioError if the scenario holds anything the check does not model (:func:`unmodelled`).
    """
    sc = scenario
    require_modelled(sc)
    dt = sc.time_step if time_step is None else time_step
    out = [
        f'<mujoco model="decktow-{sc.name}">',
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="{dt:.17g}" integrator="RK4" gravity="0 0 {-GRAVITY:.17g}" density="0" viscosity="0">',
        '    <flag contact="disable"/>',
        "  </option>",
        '  <visual><global offwidth="1280" offheight="720"/></visual>',
        "  <worldbody>",
        '    <light pos="0 0 50" dir="0 0 -1" directional="true"/>',
        '    <body name="deck" mocap="true">',
        '      <geom name="deck" type="box" size="120 30 0.02" pos="40 0 -0.02" contype="0" conaffinity="0" '
        'rgba="0.45 0.47 0.5 1"/>',
        "    </body>",
    ]
    for b in sc.bodies:
        out += _body(sc, b)
    out.append("  </worldbody>")
    out += _tow_bar_tendons(sc)
    first_strut = f"strut:{sc.aircraft.gears[0].name}"
    out.append("  <actuator>")
    for name in aux_states(sc):
        out.append(
            f'    <general name="{name}" joint="{first_strut}" dyntype="user" gaintype="fixed" gainprm="0" '
            'biastype="none" ctrllimited="false" actlimited="false"/>'
        )
    out.append("  </actuator>")
    out.append("</mujoco>")
    return "\n".join(out) + "\n"


_CHECK_MJCF = """
<mujoco>
  <compiler inertiafromgeom="false"/>
  <option timestep="0.01" integrator="RK4" gravity="0 0 0"><flag contact="disable"/></option>
  <worldbody>
    <body name="b" pos="0 0 1" quat="0.9238795325112867 0.3826834323650898 0 0">
      <freejoint name="fj"/>
      <inertial pos="0 0 0" mass="2" diaginertia="1 2 3"/>
      <site name="s1" pos="1 0 0"/>
      <body name="w" pos="0.5 0 -0.5">
        <joint name="sl" type="slide" axis="0 0 1" stiffness="100" damping="3" springref="0"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
      </body>
    </body>
    <body name="b2" pos="3 0 1"><freejoint/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/><site name="s2"/></body>
  </worldbody>
  <tendon>
    <spatial name="bar" stiffness="50" damping="2" springlength="1.5"><site site="s1"/><site site="s2"/></spatial>
  </tendon>
  <actuator>
    <general joint="sl" dyntype="user" gaintype="fixed" gainprm="0" biastype="none"/>
  </actuator>
</mujoco>"""


def mujoco_self_check() -> dict[str, bool]:
    """Check the MuJoCo behaviour this comparison relies on, in the installed MuJoCo; {check: ok}.

    - ``rk4_stage_times``: with mjINT_RK4 the passive callback runs 4 times per step, d.time = t,
      t + h/2, t + h/2, t + h;
    - ``act_rk4``: act with da/dt = a (act-dyn callback) integrated over 1 s at h = 0.01 s is e to
      RK4 accuracy (|error| < 1e-8; explicit Euler would be off by 1e-2);
    - ``qfrc_passive_reaches_qacc``: a force added with mj_applyFT into qfrc_passive in the callback
      is in qacc of the same forward pass;
    - ``free_joint_velocity``: free-joint qvel[0:3] is the world-frame linear velocity and qvel[3:6]
      the body-frame angular velocity;
    - ``slide_spring_sign`` / ``tendon_spring_law``: joint force -k q - c dq/dt; tendon force
      -k (L - L0) - c dL/dt along the tendon.
    """
    import mujoco

    m = mujoco.MjModel.from_xml_string(_CHECK_MJCF)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    ok = {}
    times = []
    b2 = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "b2")
    push = [0.0]

    def passive(m_, d_):
        times.append(float(d_.time))
        if push[0]:
            mujoco.mj_applyFT(m_, d_, [push[0], 0.0, 0.0], [0.0, 0.0, 0.0], d_.xpos[b2].copy(), b2, d_.qfrc_passive)

    try:
        mujoco.set_mjcb_passive(passive)
        mujoco.set_mjcb_act_dyn(lambda m_, d_, i: float(d_.act[i]))
        d = mujoco.MjData(m)
        d.act[0] = 1.0
        mujoco.mj_step(m, d)
        ok["rk4_stage_times"] = np.allclose(times[:4], [0.0, 0.005, 0.005, 0.01], atol=1e-15) and len(times) == 4
        for _ in range(99):
            mujoco.mj_step(m, d)
        ok["act_rk4"] = abs(d.act[0] - math.e) < 1e-8
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        dof = m.body_dofadr[b2]
        a0 = float(d.qacc[dof])
        push[0] = 1.0
        mujoco.mj_forward(m, d)
        ok["qfrc_passive_reaches_qacc"] = abs(float(d.qacc[dof]) - a0 - 1.0) < 1e-9  # mass 1 kg, no coupling
        push[0] = 0.0
    finally:
        mujoco.set_mjcb_passive(None)
        mujoco.set_mjcb_act_dyn(None)
    d = mujoco.MjData(m)
    d.qvel[0:6] = [0.3, -0.2, 0.1, 0.0, 1.0, 0.0]
    d.qpos[7] = 0.1
    d.qvel[6] = 0.2
    mujoco.mj_forward(m, d)
    res = np.zeros(6)
    mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, 1, res, 0)
    R = d.xmat[1].reshape(3, 3)
    ok["free_joint_velocity"] = np.allclose(res[:3], R @ [0.0, 1.0, 0.0]) and np.allclose(res[3:], [0.3, -0.2, 0.1])
    ok["slide_spring_sign"] = math.isclose(d.qfrc_spring[6], -10.0) and math.isclose(d.qfrc_damper[6], -0.6)
    s1, s2 = d.site_xpos[0], d.site_xpos[1]
    e = (s2 - s1) / np.linalg.norm(s2 - s1)
    f = -(50.0 * (d.ten_length[0] - 1.5) + 2.0 * d.ten_velocity[0]) * e  # on b2 (the second site)
    dof = m.body_dofadr[b2]
    ok["tendon_spring_law"] = np.allclose(d.qfrc_spring[dof : dof + 3] + d.qfrc_damper[dof : dof + 3], f)
    return {k: bool(v) for k, v in ok.items()}
