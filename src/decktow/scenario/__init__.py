"""Scenario layer: pydantic schema (SI), unit parsing, TOML load, presets."""

from .load import ScenarioError, load_scenario, preset_names, to_toml
from .schema import Scenario

__all__ = ["Scenario", "ScenarioError", "load_scenario", "preset_names", "to_toml"]
