"""Tie-down chains: tension-only spring-dampers from a deck fitting to a body fitting.

A chain (with its tensioner) is a straight massless link. It carries ``T = k (l - l0) + c dl/dt`` while
that is positive and nothing otherwise: a slack chain (``l <= l0``) or one unloading faster than its
damper allows pushes nothing. The force acts on the body at its fitting, along the chain toward the
deck fitting; the deck (the ship) takes the reaction.

Column layouts of the model arrays (``tie_down_f``, ``tie_down_i``) and of the outputs (``Outputs.tie_down``) are
here, beside the physics that reads them.

References
----------
Neither paper secures the aircraft; the securing arrangement and chain data of the
``secured-helicopter`` preset are assumptions (docs/assumptions.md, "The secured helicopter"). The
law is the tension-only Kelvin-Voigt link, the usual lumped model of a lashing or a taut mooring
line without sag or mass.
"""

from __future__ import annotations

from ._jit import _JIT, _STAGE, njit
from .body import add_load, pose_of
from .frames import matTvec, matvec, vadd, vcross, vdot, vnorm, vscale, vsub
from .ship import deck_point

# model arrays: float columns (tie_down_f) and integer columns (tie_down_i)
(TDF_DX, TDF_DY, TDF_DZ, TDF_AX, TDF_AY, TDF_AZ, TDF_SLACK_LENGTH, TDF_K, TDF_C, TDF_RATED) = range(10)
TDF_ATTACHED = 10  # 1.0 while the chain is hooked on, 0.0 before it is attached or once released or broken
TDF_N = 11
TDI_BODY = 0
TDI_N = 1
# outputs per chain
TDO_TENSION, TDO_LENGTH, TDO_SLACK, TDO_LOAD_RATIO = range(4)
TDO_N = 4


@njit(**_JIT)
def chain_tension(length, length_rate, slack_length, stiffness, damping):
    """Tension of a tension-only chain [N].

    Parameters
    ----------
    length : float
        l, distance between the deck fitting and the body fitting [m].
    length_rate : float
        dl/dt [m/s].
    slack_length : float
        l0, the chain's unstretched length [m] (tensioner included).
    stiffness : float
        k, axial stiffness of chain and tensioner [N/m].
    damping : float
        c, axial damping [N s/m].

    Returns
    -------
    float
        ``max(0, k (l - l0) + c dl/dt)`` for ``l > l0``, else 0 [N].
    """
    if length <= slack_length:
        return 0.0
    tension = stiffness * (length - slack_length) + damping * length_rate
    return tension if tension > 0.0 else 0.0


@njit(**_STAGE)
def tie_down_stage(y, tie_down_f, tie_down_i, ship, deck, pose, body_rhs, tie_down_out, record):
    """Every tie-down chain: tension from the fittings' distance and its rate; loads its body."""
    Rs, Os, Vs, ws, Od, n = deck
    for k in range(tie_down_f.shape[0]):
        tf = tie_down_f[k]
        b = tie_down_i[k, TDI_BODY]
        R, r, v, w = pose_of(pose, b)
        att = (tf[TDF_AX], tf[TDF_AY], tf[TDF_AZ])
        pa = vadd(r, matvec(R, att))
        va = vadd(v, matvec(R, vcross(w, att)))
        pd, vd = deck_point(ship, Rs, Os, ws, Vs, (tf[TDF_DX], tf[TDF_DY], tf[TDF_DZ]))
        d = vsub(pa, pd)  # deck fitting -> body fitting
        length = vnorm(d)
        e = vscale(d, 1.0 / length)
        tension = 0.0  # not hooked on: it carries nothing
        if tf[TDF_ATTACHED] != 0.0:
            tension = chain_tension(length, vdot(e, vsub(va, vd)), tf[TDF_SLACK_LENGTH], tf[TDF_K], tf[TDF_C])
        f_b = matTvec(R, vscale(e, -tension))  # on the body, toward the deck fitting
        add_load(body_rhs[b], f_b, vcross(att, f_b))
        if record:
            o = tie_down_out[k]
            o[TDO_TENSION], o[TDO_LENGTH] = tension, length
            o[TDO_SLACK], o[TDO_LOAD_RATIO] = (1.0 if tension <= 0.0 else 0.0), tension / tf[TDF_RATED]
