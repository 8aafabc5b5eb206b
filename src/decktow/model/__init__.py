"""Scenario -> frozen numeric arrays (the MuJoCo mjModel analogue)."""

from .compile import Model, compile_model

__all__ = ["Model", "compile_model"]
