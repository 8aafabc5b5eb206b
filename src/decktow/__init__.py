"""decktow: shipboard aircraft traction on a moving deck (winches, tractor + tow bar).

Public face::

    import decktow
    scenario = decktow.load_scenario("three-winch")   # a preset name or a TOML path
    result = decktow.simulate(scenario)                 # result.data (xarray), result.summary (dict)
"""

from .result import Result
from .scenario.load import ScenarioError, load_scenario, preset_names
from .simulate import simulate

__version__ = "0.1.0"


def presets() -> list[str]:
    """Names of the built-in scenarios."""
    return preset_names()


__all__ = ["load_scenario", "simulate", "Result", "presets", "ScenarioError", "__version__"]
