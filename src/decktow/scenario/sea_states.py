"""Named sea states: harmonic ship motion per level (rod paper Table 6) and wind ranges (Table 7).

Levels 1-4 of the rod paper's Table 6 are identical to the winch paper's Table 6 (L1-L4); the rod
paper adds level 5. Level 0 (Table 1: "no wave") is a calm deck. Phases are not given: zero.

References
----------
Nan et al. 2026 (the rod paper), Aerospace 13:107, Tables 1, 6 and 7;
Nan et al. 2025 (the winch paper), Aerospace 12(7):579, Tables 6 and 7.
"""

from __future__ import annotations

import math

__all__ = ["SEA_STATES", "SEA_STATE_WIND", "sea_state_motion"]

#: level: (roll amplitude [deg], roll period [s], pitch amplitude [deg], pitch period [s],
#:         heave amplitude [m], heave period [s]); rod paper Table 6
SEA_STATES: dict[int, tuple[float, float, float, float, float, float]] = {
    0: (0.0, 10.0, 0.0, 10.0, 0.0, 10.0),  # Table 1 level 0 "no wave": no motion (periods arbitrary)
    1: (3.25, 10.0, 1.15, 14.0, 0.19, 14.0),
    2: (6.33, 8.0, 2.10, 12.0, 0.29, 12.0),
    3: (9.10, 6.0, 3.25, 10.0, 0.30, 10.0),
    4: (13.52, 6.0, 4.09, 10.0, 0.42, 10.0),
    5: (17.55, 4.0, 5.05, 8.0, 0.51, 8.0),
}

#: level: (lowest, highest) wind speed of the corresponding wind level [m/s]; rod paper Table 7
SEA_STATE_WIND: dict[int, tuple[float, float]] = {
    0: (0.0, 0.2),
    1: (0.3, 3.3),
    2: (1.6, 7.9),
    3: (5.5, 10.7),
    4: (8.0, 17.1),
    5: (13.9, 20.7),
}


def sea_state_motion(level: int) -> dict[str, tuple[float, float]]:
    """``{"roll": (amplitude [rad], period [s]), "pitch": (...), "heave": (amplitude [m], period [s])}``."""
    if level not in SEA_STATES:
        raise ValueError(f"unknown sea state {level!r}: the rule is an integer {min(SEA_STATES)}-{max(SEA_STATES)}")
    phi, t1, theta, t2, z, t3 = SEA_STATES[level]
    return {"roll": (math.radians(phi), t1), "pitch": (math.radians(theta), t2), "heave": (z, t3)}
