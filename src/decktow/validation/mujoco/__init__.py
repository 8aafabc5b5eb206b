"""An open, repeatable check of decktow's multibody part against MuJoCo.

The same :class:`~decktow.scenario.schema.Scenario` is built as a MuJoCo model and integrated by
MuJoCo's own fixed-step RK4, then compared with ``decktow.simulate`` on the decktow output grid.

What MuJoCo does itself (native elements)
-----------------------------------------
- every body (the aircraft; each tractor) is a free body with the scenario's mass, diagonal inertia
  and its CG at the body origin; MuJoCo integrates its pose and velocity (free joint: qvel is the
  linear velocity in the world frame and the angular velocity in the body frame, which is exactly
  decktow's body state, see :func:`_initial_mujoco_state`);
- every gear is a child body on a slide joint along its strut axis, carrying the wheel mass as a
  point mass (MuJoCo needs an inertia: 1e-6 kg m^2 about each axis, ``WHEEL_POINT_INERTIA``); the
  strut spring-damper is the slide joint's own ``stiffness``/``damping`` with ``springref = 0``:
  MuJoCo's joint force ``-k q - c dq/dt`` on the wheel along the axis is decktow's Eq. 8 with
  ``q = d1`` = compression (the joint's reference position is the fully extended strut);
- every tow bar is a spatial tendon between a site on the tractor (hitch) and a site on the towed
  body (tow fitting) with ``stiffness``, ``damping`` and ``springlength``: MuJoCo's tendon force
  ``-k (L - L0) - c dL/dt`` along the line is decktow's ``F_g = k dL + c dL'`` (physics/tow_bar.py),
  linear in tension and in compression;
- gravity (``opt.gravity``) with the kernel's 9.80665 m/s^2 (the scenario has no gravity key:
  docs/assumptions.md, "Gravity").

What is applied as forces each RK4 stage (MuJoCo has no such element)
---------------------------------------------------------------------
Tire-deck contact (the paper tire, Eq. 10, or the brush tire, docs/guides/tire-models.md: :mod:`.brush`),
wheel spin and parking brakes, ropes with capstans, drums and PIDs, tie-down chains (tension-only, so not
a MuJoCo tendon spring; their deck fittings move with the ship inside each RK4 stage), the wind, the
tractor drive and the path follower's steering; their laws are written again below in plain
Python/numpy from the papers, docs/assumptions.md, docs/guides/tire-models.md and the kernel's documented
equations (nothing is imported from ``decktow.physics``; the initial state is decktow's ``y0`` from
``decktow.model.compile``, and a chain given by its ``pretension`` takes decktow's unstretched length
l0 from the compiled model, so an error there would be shared). One ``mujoco.set_mjcb_passive``
callback computes, inside every RK4 stage's forward pass (MuJoCo calls it in ``mj_passive``, after
the position and velocity stages and before actuation), all these forces -- added with
``mj_applyFT`` into ``d.qfrc_passive`` -- and the derivatives of all auxiliary states. The
auxiliary states (tire deflections, of either tire model: the brush tire's contact-patch deflections,
wheel spin, winch free length / drum speed / PID states, path parameter and steering angle, drive force
and its PID states) are activations of ``dyntype="user"`` actuators with zero gain and bias (they apply
no force); ``mujoco.set_mjcb_act_dyn`` returns their derivatives, so MuJoCo's RK4 integrates them
together with qpos and qvel. MuJoCo's collisions are off (``<flag contact="disable"/>``, every geom
``contype = conaffinity = 0``); the deck is a mocap body for display only, its kinematics are computed
from ``d.time`` in the callback.

Events triggered at a time (``[[events]]`` with ``at``) are applied by :class:`.events.TimedEvents`
between two MuJoCo steps, at the step decktow applies them (the first step boundary at or after ``at``):
each action is written again there as a change of its element's twin (a parted rope, a held or free drum,
a broken tow bar, whose MuJoCo tendon loses its stiffness, a chain hooked on or off, a tractor's stop ramp,
a parking brake, a gust). Events on a condition (``when``) and the automatic breaks are refused by name.

What the check does not model it refuses (:func:`unmodelled`): every schema field it reads is listed
in ``mjcf._MODELLED`` or declared by its element twin (``plant.ElementTwin.MODELLED``); any other
field, or an unknown value of a mode switch, set away from its default makes :func:`build_mjcf`,
:func:`compare` and :func:`validate` raise ScenarioError (the CLI's exit 2) instead of leaving an
element out of the comparison.

Checked in MuJoCo 4.0.1 (:func:`mujoco_self_check`): the passive and act-dyn callbacks run in every RK4 stage
with ``d.time`` at the stage time (t, t + h/2, t + h/2, t + h); ``act`` is integrated by RK4 (4th
order on da/dt = a); forces added to ``qfrc_passive`` in the callback reach ``qacc``; ``d.cvel`` is
the current stage's; free-joint qvel convention; slide-joint and tendon spring-damper signs.

The package's modules: :mod:`.laws` (the force laws, written again), :mod:`.brush` (the brush tire's law,
written again), :mod:`.mjcf` (the MuJoCo model,
what the check models, MuJoCo's self-check), :mod:`.plant` (one MuJoCo twin per element kind: the forces
of every RK4 stage), :mod:`.events` (the timed events) and :mod:`.comparison` (running both engines, the
rows, figures and csv).
"""

from .comparison import EXTREME_TARGET, NRMS_TARGET, compare, markdown, run_mujoco, validate
from .mjcf import build_mjcf, mujoco_available, mujoco_self_check, unmodelled

__all__ = [
    "mujoco_available",
    "mujoco_self_check",
    "build_mjcf",
    "unmodelled",
    "run_mujoco",
    "compare",
    "validate",
    "markdown",
    "EXTREME_TARGET",
    "NRMS_TARGET",
]
