"""Parse values written with units ("5 km/h", "370.7 N/mm", "5 deg") into SI floats.

Only the scenario layer uses this module, at load time; the kernel sees SI floats only.

Rules
-----
* A string is parsed by pint and converted to the SI unit of the field. A dimension mismatch
  ("5 kg" for a length) is an error that names the expected unit.
* A bare number (``5`` or ``5.0``) is taken to be already in the field's SI unit (metres, newtons,
  seconds, radians for angles). ``decktow show`` always prints values with explicit units.
"""

from __future__ import annotations

import functools
import math

__all__ = ["to_si", "format_quantity", "UnitError"]


class UnitError(ValueError):
    """A value cannot be read in the unit its field needs."""


@functools.lru_cache(maxsize=1)
def _registry():
    import pint  # imported lazily: pint costs ~0.3 s to import

    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    return ureg


@functools.lru_cache(maxsize=4096)
def _parse_cached(text: str, si_unit: str) -> float:
    ureg = _registry()
    try:
        quantity = ureg.Quantity(text)
    except Exception as exc:  # pint raises several error types for garbage text
        raise UnitError(f"cannot read {text!r} as a quantity ({exc.__class__.__name__})") from None
    target = ureg.Unit(si_unit) if si_unit not in ("", "1") else ureg.dimensionless
    if not isinstance(quantity, ureg.Quantity):  # a plain number written as a string
        return float(quantity)
    try:
        value = quantity.to(target).magnitude
    except Exception:
        raise UnitError(
            f"{text!r} has units of [{quantity.dimensionality}] but this value needs units "
            f"convertible to {si_unit or 'dimensionless'}"
        ) from None
    return float(value)


def to_si(value, si_unit: str) -> float:
    """Return ``value`` as a float in ``si_unit``.

    Parameters
    ----------
    value : str or float or int
        "5 km/h" style text, or a bare number already in ``si_unit``.
    si_unit : str
        The SI unit the caller needs, in pint syntax ("m", "m/s", "N/m", "rad", "" for dimensionless).

    Returns
    -------
    float
        The magnitude in ``si_unit``.
    """
    if isinstance(value, bool):
        raise UnitError(f"expected a number or a quantity string, got the boolean {value!r}")
    if isinstance(value, int | float):
        result = float(value)
    elif isinstance(value, str):
        result = _parse_cached(value.strip(), si_unit)
    else:
        raise UnitError(f"expected a number or a quantity string such as '5 {si_unit}', got {value!r}")
    if not math.isfinite(result):
        raise UnitError(f"{value!r} is not a finite number")
    return result


def format_quantity(si_value: float, display_unit: str, si_unit: str) -> str:
    """Format an SI value in ``display_unit`` as text that :func:`to_si` reads back exactly."""
    if display_unit in ("", "1"):
        return repr(float(si_value))
    if display_unit == si_unit:
        magnitude = float(si_value)
    else:
        ureg = _registry()
        magnitude = float(ureg.Quantity(si_value, si_unit).to(display_unit).magnitude)
        # round-trip noise from unit factors: keep 12 significant digits
        magnitude = float(f"{magnitude:.12g}")
    return f"{magnitude:.12g} {display_unit}"
