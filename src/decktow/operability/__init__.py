"""Operability studies: probabilities of an unsafe move and go / no-go envelopes (docs/operability.md)."""

from .runner import OperabilityError, run_operability
from .spec import OperabilityStudy, load_operability

__all__ = ["OperabilityError", "OperabilityStudy", "load_operability", "run_operability"]
