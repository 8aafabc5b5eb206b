"""Hard points: body points that must clear the deck (physics/hardpoint.py; docs/criteria.md, "Hard points").

A strike (clearance <= 0) is an event in the outputs; a point deeper than its ``max_penetration``
stops the run with status ``deck_penetration``.
"""

from __future__ import annotations

import numpy as np

from ...physics import hardpoint as H
from .base import Output, Summary, column_names

KIND = "hard_point"
ORDER = 12  # after the bodies
ARRAYS = {"hard_f": H.HF_N, "hard_i": H.HI_N}
PARAMS = column_names(H, "HF_", "HF_N")
RECORD, RECORD_COLUMNS = "hard", H.HO_N

OUTPUTS = (
    Output(
        "hard_point_clearance",
        H.HO_CLEARANCE,
        "m",
        "hard point height above the deck plane (<= 0: a strike)",
        dim="hard_point",
        summaries=(Summary("strikes", "hard_point_strikes", "hard point strikes at [s]"),),
    ),
)


def names(scenario) -> list[tuple[int, str, object]]:
    """(body index, element name, hard point) of every hard point; names are ``<body>.<point>``."""
    return [(k, f"{b.name}.{h.name}", h) for k, b in enumerate(scenario.bodies) for h in b.shared_hard_points()]


def compile(build) -> None:
    bodies = build.scenario.bodies
    points = names(build.scenario)
    hf = np.zeros((len(points), H.HF_N))
    hi = np.zeros((len(points), H.HI_N), dtype=np.int64)
    for n, (k, _, h) in enumerate(points):
        hf[n, H.HF_X], hf[n, H.HF_Y] = h.position[0], h.position[1]
        hf[n, H.HF_Z] = h.position[2] - bodies[k].cg_height  # height above the deck (parked) -> body axes
        hf[n, H.HF_MAX_PENETRATION] = h.max_penetration
        hi[n, H.HI_BODY] = k
    build.arrays["hard_f"], build.arrays["hard_i"] = hf, hi
    build.names[KIND] = [name for _, name, _ in points]


def coords(model) -> dict:
    return {"hard_point": ("hard_point", list(model.names[KIND]))}
