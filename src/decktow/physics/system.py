"""The kernel contract (named model arrays, work and outputs) and the right-hand side as a sequence of stages.

``rhs(t, y, dy, model, work, out, record)`` evaluates dy/dt for the whole state vector. ``model`` is a
:class:`ModelArrays` of frozen arrays built by :mod:`decktow.model.compile`, ``work`` a :class:`Work` of
scratch arrays, ``out`` an :class:`Outputs` that receives the per-element outputs of this evaluation
when ``record`` is true (so the integrator samples them without a second evaluation). The three are
``typing.NamedTuple`` s: numba compiles and caches them, and every consumer reads them by name. Their
element arrays are named ``<element kind>_<attr>`` as in MuJoCo's mjModel (the kind is the element module's
``KIND``, e.g. ``tie_down_f``); each element's column layout is in its own module beside its law
(``physics/<kind>.py``). The run-wide constants are here: the columns of ``glob`` and the status codes.

Order of the stages: ship kinematics -> bodies (pose, weight, wind) -> tow bars -> gears (strut, tire with
the friction of the deck surface at its contact point, drive torque, bar steering) -> winches (rope, capstan,
drum, controller) -> tie-down chains -> wheel chocks -> drives (PID) -> path followers (steering) -> body
solves -> struts -> tip-over stability -> hard points. Each stage is one function in its element's module.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._jit import _JIT, njit
from .body import body_stage, solve_stage
from .chock import chock_stage
from .drive import drive_reset, drive_stage
from .gear import gear_stage, strut_stage
from .hard_point import hard_point_stage
from .path import path_stage
from .ship import deck_point, ship_record, ship_state_cached
from .tie_down import tie_down_stage
from .tipover import tipover_stage
from .tow_bar import tow_bar_stage
from .winch import winch_stage

# run-wide parameters (ModelArrays.glob) -----------------------------------------------------
G_GRAVITY, G_TRACTION_START = 0, 1
G_NPARAM = 11  # then a gust's columns (physics/wind.py, GUST_*)

# status codes of rhs and integrate.rk4_span, and the element kinds of the offending element's
# code (1000 kind + index) --------------------------------------------------------------------
STATUS_OK, STATUS_NONFINITE, STATUS_PENETRATION, STATUS_SINGULAR = 0, 1, 2, 3
STATUS_OVERTURNED, STATUS_DECK_PENETRATION = 4, 5  # physics/tipover.py, physics/hard_point.py
ELEMENT_STATE, ELEMENT_GEAR, ELEMENT_BODY, ELEMENT_HARD_POINT = 0, 1, 2, 3
# a condition trigger holds at a step's start: the span returns with the trigger's index as the element
STATUS_EVENT = 50
EI_FIELD, EI_ROW, EI_COLUMN, EI_OP, EI_ARMED = range(5)
EI_N = 5
EVENT_LT, EVENT_LE, EVENT_GT, EVENT_GE = 0, 1, 2, 3

__all__ = ["ModelArrays", "Work", "Outputs", "rhs"]


class ModelArrays(NamedTuple):
    """Constant arrays of one model (read-only). ``*_f``: float parameters, ``*_i``: integer indices."""

    glob: np.ndarray  # (G_NPARAM,) gravity, traction start, a gust (physics/wind.py)
    ship: np.ndarray  # (ship.SHIP_NPARAM,) motion source, harmonic deck motion, deck origin (spot)
    ship_table: np.ndarray  # (n, ship.TAB_N) six-DOF motion table at the RK4 stage times (table mode)
    body_f: np.ndarray  # (nbody, B_NF)
    body_i: np.ndarray  # (nbody, B_NI)
    gear_f: np.ndarray  # (ngear, GF_N)
    gear_i: np.ndarray  # (ngear, GI_N)
    winch_f: np.ndarray  # (nwinch, WF_N)
    winch_i: np.ndarray  # (nwinch, WI_N)
    path_f: np.ndarray  # (npath, PF_N)
    path_i: np.ndarray  # (npath, PI_N)
    path_points: np.ndarray  # (npath, max control points, 2)
    tow_bar_f: np.ndarray  # (ntow_bar, TF_N)
    tow_bar_i: np.ndarray  # (ntow_bar, TI_N)
    drive_f: np.ndarray  # (ndrive, DF_N)
    drive_i: np.ndarray  # (ndrive, DI_N)
    tie_down_f: np.ndarray  # (ntie_down, tie_down.TDF_N)
    tie_down_i: np.ndarray  # (ntie_down, tie_down.TDI_N)
    support_f: np.ndarray  # (nbody, tipover.SF_N) static tip-ratio geometry
    support_i: np.ndarray  # (nbody, tipover.SI_N) support polygon: vertex count, gear indices
    hard_point_f: np.ndarray  # (nhard_point, hard_point.HF_N)
    hard_point_i: np.ndarray  # (nhard_point, hard_point.HI_N)
    chock_f: np.ndarray  # (nchock, chock.CKF_N)
    chock_i: np.ndarray  # (nchock, chock.CKI_N)
    deck_surface_f: np.ndarray  # (nzone, deck_surface.DSF_N) friction and bounding box of each deck surface zone
    deck_surface_i: np.ndarray  # (nzone, deck_surface.DSI_N) its friction mode and polygon vertex count
    deck_surface_points: np.ndarray  # (nzone, max vertices, 2) its polygon in deck axes


class Work(NamedTuple):
    """Scratch arrays of one run, overwritten by every evaluation."""

    body_matrix: np.ndarray  # (nbody, 6, 6) Newton-Euler system (lower triangle)
    body_rhs: np.ndarray  # (nbody, 6) its right-hand side; after the solve (a, alpha) in body axes
    gear_h: np.ndarray  # (ngear, GW_N) the wheel's axial right-hand side h_j
    pose: np.ndarray  # (nbody, POSE_N) per-body pose and deck quantities shared by its elements
    ship_cache: np.ndarray  # (SHIP_CACHE_N,) ship kinematics of the last time evaluated
    tow_bar_dir: np.ndarray  # (ntow_bar, TW_N) bar unit vector (frame) and axial force
    drive_sum: np.ndarray  # (ndrive, DW_N) available traction and applied drive force
    rk4_stages: np.ndarray  # (6, nstate) RK4's state, its four slopes and the trial state (integrate.rk4)
    gear_contact: np.ndarray  # (ngear, GC_N) contact point and tire force, body axes (physics/tipover.py)
    # condition triggers of events (simulate.run_kernel, physics/integrate.py): per trigger its threshold
    # (event_f) and its Outputs field, row, column, comparison (EVENT_*) and armed flag (event_i)
    event_f: np.ndarray  # (ncondition, 1)
    event_i: np.ndarray  # (ncondition, EI_N)


class Outputs(NamedTuple):
    """Per-element outputs of one evaluation, (n_element, n_column) each; the samples add a leading axis.

    Every field is a 2-D float64 array, so the integrator copies them all in one loop.
    """

    gear: np.ndarray  # (ngear, GO_N)
    winch: np.ndarray  # (nwinch, WO_N)
    body: np.ndarray  # (nbody, BO_N)
    ship: np.ndarray  # (1, SO_N)
    path: np.ndarray  # (npath, PO_N)
    tow_bar: np.ndarray  # (ntow_bar, TO_N)
    drive: np.ndarray  # (ndrive, DO_N)
    tie_down: np.ndarray  # (ntie_down, tie_down.TDO_N)
    hard_point: np.ndarray  # (nhard_point, hard_point.HO_N)
    chock: np.ndarray  # (nchock, chock.CKO_N)


@njit(inline="always", **_JIT)  # inlined at rk4's one call site (physics/integrate.py)
def rhs(t, y, dy, model, work, out, record, check):
    """Evaluate dy/dt [state units / s] at time t [s]; if ``record``, fill ``out`` with element outputs.

    ``check``: also test the stop events that need more than this evaluation's forces (overturn, hard
    point below its depth); the integrator sets it once per step, at the step's start.
    Returns a status code (STATUS_*) and the offending element's code (1000 kind + index, or -1).
    """
    m = model
    active = t >= m.glob[G_TRACTION_START]
    Rs, Os, Vs, ws, motion = ship_state_cached(m.ship, m.ship_table, t, work.ship_cache)
    Od, Vd = deck_point(m.ship, Rs, Os, ws, Vs, (0.0, 0.0, 0.0))
    if record:
        ship_record(m.ship, motion, Od, Vd, out.ship)
    deck = (Rs, Os, Vs, ws, Od, (Rs[2], Rs[5], Rs[8]))  # the last: deck normal, frame components
    body_stage(t, y, m.body_f, m.body_i, m.glob, deck, work.pose, work.body_matrix, work.body_rhs, out.body, record)
    tow_bar_stage(m.tow_bar_f, m.tow_bar_i, work.pose, deck[5], work.body_rhs, work.tow_bar_dir, out.tow_bar, record)
    drive_reset(work.drive_sum)
    tire = gear_stage(
        y,
        dy,
        m.gear_f,
        m.gear_i,
        m.drive_f,
        m.drive_i,
        work.pose,
        deck,
        (m.deck_surface_f, m.deck_surface_i, m.deck_surface_points),
        work.tow_bar_dir,
        work.drive_sum,
        work.body_matrix,
        work.body_rhs,
        work.gear_h,
        work.gear_contact,
        out.gear,
        record,
    )
    winch_stage(active, y, dy, m.winch_f, m.winch_i, m.ship, deck, work.pose, work.body_rhs, out.winch, record)
    tie_down_stage(y, m.tie_down_f, m.tie_down_i, m.ship, deck, work.pose, work.body_rhs, out.tie_down, record)
    chock_stage(
        y,
        m.gear_f,
        m.gear_i,
        m.chock_f,
        m.chock_i,
        m.ship,
        deck,
        work.pose,
        work.body_rhs,
        work.gear_h,
        out.chock,
        record,
    )
    drive_stage(t, active, y, dy, m.drive_f, m.drive_i, m.path_i, m.path_points, work.pose, deck, work.drive_sum,
                out.drive, record)  # fmt: skip
    path_stage(y, dy, m.path_f, m.path_i, m.path_points, work.pose, deck, out.path, record)
    body = solve_stage(y, dy, m.body_i, work.body_matrix, work.body_rhs, work.pose)
    strut_stage(y, dy, m.gear_f, m.gear_i, work.body_rhs, work.gear_h)
    tipped = tipover_stage(
        m.support_f, m.support_i, m.body_f, m.gear_f, m.gear_i, work.gear_contact, work.pose, out.body, record, check
    )
    struck = hard_point_stage(m.hard_point_f, m.hard_point_i, work.pose, out.hard_point, record, check)
    if body >= 0:
        return STATUS_SINGULAR, ELEMENT_BODY * 1000 + body
    if tire >= 0:
        return STATUS_PENETRATION, ELEMENT_GEAR * 1000 + tire
    if tipped >= 0:
        return STATUS_OVERTURNED, ELEMENT_BODY * 1000 + tipped
    if struck >= 0:
        return STATUS_DECK_PENETRATION, ELEMENT_HARD_POINT * 1000 + struck
    return STATUS_OK, -1
