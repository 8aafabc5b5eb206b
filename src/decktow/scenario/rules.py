"""Scenario rules beyond one value's type and bounds: the deck outline's shape, and the
keys a scenario gives that its chosen law or mode does not use (warnings, not refusals).

The schema (:mod:`decktow.scenario.schema`) calls the validators; :func:`unused_keys` reads a validated
scenario (the keys it was given: pydantic's ``model_fields_set``).
"""

from __future__ import annotations

import math

import numpy as np

from ..elements.geometry import polygon_crossing  # the deck surfaces' zones are checked by it too

__all__ = ["polygon_crossing", "unused_keys"]


def on_one_line(points: list) -> bool:
    """All points on one line (or one point), to a micrometre."""
    p = np.asarray(points, dtype=float)
    far = p[np.argmax(np.hypot(*(p - p[0]).T))] - p[0]
    length = math.hypot(*far)
    d = p - p[0]
    return length < 1e-6 or bool(np.abs(far[0] * d[:, 1] - far[1] * d[:, 0]).max() / length < 1e-6)


def crossing_message(crossing: tuple[int, int], n: int) -> str:
    """The refusal of a deck outline that is not a simple polygon (:func:`polygon_crossing`'s pair)."""
    i, j = crossing
    if i == j:
        return (
            f"points {i + 1} and {(i + 1) % n + 1} coincide: the rule is a simple polygon (distinct corners, edges "
            "that meet only at their shared corners)"
        )
    return (
        f"edge {i + 1} (points {i + 1}-{(i + 1) % n + 1}) and edge {j + 1} (points {j + 1}-{(j + 1) % n + 1}) cross "
        "or touch: the rule is a simple polygon (edges meet only at their shared corners, in order around the deck)"
    )


def _given(model, key: str) -> bool:
    return key in model.model_fields_set


def unused_keys(sc) -> list[str]:
    """Warnings for the keys a scenario gives (in its file, its parents or an override) that the law or
    mode it chose does not use: each names the key, the law and what uses the key."""
    out = []
    law = sc.wind.law
    if law == "winch-paper":
        users = 'only law = "drag" uses it (F = 1/2 rho Cd S V^2)'
        if _given(sc.wind, "air_density"):
            out.append(f'wind.air_density is not used by wind.law = "winch-paper" (Q = 1676 S (V/100)^2): {users}')
        for where, body in [("aircraft", sc.aircraft), *((f"tractors.{t.name}", t) for t in sc.tractors)]:
            if _given(body, "drag_coefficient"):
                out.append(
                    f'{where}.drag_coefficient is not used by wind.law = "winch-paper" (Q = 1676 S (V/100)^2): {users}'
                )
    for w in sc.winches:
        c = w.control
        unused = ("kp", "ki", "kd", "derivative_filter", "speed") if c.mode == "tension" else ("tension",)
        for key in unused:
            if _given(c, key):
                other = "speed" if c.mode == "tension" else "tension"
                out.append(
                    f'winches.{w.name}.control.{key} is not used by control.mode = "{c.mode}": only mode = "{other}" '
                    "uses it"
                )
    if sc.sea is not None:
        out.extend(_unused_sea_keys(sc.sea))
    if sc.sea is None or sc.sea.motion is not None:
        motion = "the papers' harmonic motion (sea_state, ship.roll/pitch/heave)" if sc.sea is None else "sea.motion"
        for key in ("rao", "particulars"):
            if _given(sc.ship, key):
                out.append(f"ship.{key} is not used by {motion}: only an irregular sea (a [sea] spectrum) uses it")
    return out


_SPECTRUM_KEYS = ("spectrum", "gamma", "heading", "spreading", "components", "seed", "random_amplitudes")
_PERIOD_OF = {"jonswap": "tp", "pierson-moskowitz": "tp", "bretschneider": "tp", "ittc": "t1", "table": None}


def _unused_sea_keys(sea) -> list[str]:
    if sea.motion is not None:
        return [
            f"sea.{k} is not used with sea.motion (a measured motion file): only a spectrum uses it"
            for k in _SPECTRUM_KEYS
            if _given(sea, k)
        ]
    out = []
    if _given(sea, "gamma") and sea.spectrum != "jonswap":
        out.append(f'sea.gamma is not used by sea.spectrum = "{sea.spectrum}": only spectrum = "jonswap" uses it')
    for period in ("tp", "t1"):
        if getattr(sea, period) is not None and _PERIOD_OF[sea.spectrum] != period:
            uses = " and ".join(f'"{s}"' for s, k in _PERIOD_OF.items() if k == period)
            out.append(f'sea.{period} is not used by sea.spectrum = "{sea.spectrum}": only spectrum = {uses} uses it')
    return out
