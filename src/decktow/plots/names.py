"""What a run knows of its figures without matplotlib: their file names, which it claims in
``--out/figures`` before it simulates (:func:`figure_names`), and how many processes draw them
(:func:`figure_renderers`). The figures themselves are in :mod:`.figures`; ``tests/plots`` checks that
these names are its plans' names."""

from __future__ import annotations

__all__ = ["WINCH_PAPER", "ROD_PAPER", "FATIGUE_FILE", "MAX_RENDERERS", "figure_names", "figure_renderers"]

#: the winch paper's figure set (section 3), in the order :func:`decktow.plots.figures._paper_plan` draws it
WINCH_PAPER = (
    "fig12_front_rope_force.png",
    "fig13a_gear_force.png",
    "fig13b_tire_vertical_force.png",
    "fig13c_tire_friction_force.png",
    "fig13d_tire_lateral_force.png",
    "fig14a_cg_displacement.png",
    "fig14b_cg_velocity.png",
    "fig14c_euler_angles.png",
    "sideslip_offground.png",
    "deck_motion.png",
)
#: the rod paper's figure set (Figs. 7-10) and a tow-bar run's other figures (:func:`.figures._rod_plan`)
ROD_PAPER = (
    "fig7_euler_angles.png",
    "fig8_towbar_force.png",
    "fig9_aircraft_tire_lateral_force.png",
    "fig10_tractor_tire_lateral_force.png",
    "tire_vertical_force.png",
    "gear_force.png",
    "tractor_speed_drive_force.png",
    "sideslip_offground.png",
    "deck_motion.png",
)
#: the fatigue elements' load spectra (:mod:`.fatigue`)
FATIGUE_FILE = "fatigue_spectra.png"


def figure_names() -> list[str]:
    """Every file name a run may write into ``figures/``: both papers' sets, the figures element blocks
    declare with their outputs (``Output.figure``) and the load spectra."""
    from ..elements import BLOCKS

    declared = [o.figure[0] for blk in BLOCKS for o in blk.OUTPUTS if o.figure is not None]
    return sorted({*WINCH_PAPER, *ROD_PAPER, *declared, FATIGUE_FILE})


#: the most processes that draw a run's figures (about a dozen figures of 0.1 to 0.35 s of CPU each)
MAX_RENDERERS = 4


def figure_renderers() -> int:
    """The processes that draw a run's figures (``decktow run``, a run's report): one per CPU this process
    can use (:func:`decktow.budget.available_cpus`), at most :data:`MAX_RENDERERS`."""
    from ..budget import available_cpus

    return min(MAX_RENDERERS, available_cpus())
