"""Reading quantities written as strings such as "0.11 m/s", "12 cm" or "1.2e-4 m/s2" (command line, trade files)."""

from __future__ import annotations

import numbers
import re

import astropy.units as u
import numpy as np
from astropy.constants import g0

from ..exceptions import InputError, QuantityFormatError

#: Standard gravity g0 [m/s2] (CODATA, through astropy), the one definition in touchdown, and its unit 'g0'.
STANDARD_GRAVITY = float(g0.si.value)
_G0 = u.def_unit("g0", STANDARD_GRAVITY * u.m / u.s**2, doc="standard gravity, 9.80665 m/s2")
_EXTRA_UNITS = {"g0": _G0, "g_0": _G0}


_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[(.*)\])?\s*$")


def parse_unit(text: str, name: str = "unit") -> u.UnitBase:
    """An astropy unit from its name, with ``g0`` (standard gravity) besides astropy's own; ``name`` says where
    the unit was written, for the error."""
    text = text.strip()
    if text in _EXTRA_UNITS:
        return _EXTRA_UNITS[text]
    try:
        return u.Unit(text)
    except ValueError:
        raise InputError(f"{name}: unknown unit '{text}'") from None


def split_header(text: str) -> tuple[str, str | None] | None:
    """A column header 'name [unit]' -> ('name', 'unit'); 'name' -> ('name', None); None if it is not of that form
    (the one parser of the headers of batch files, telemetry and tables)."""
    match = _HEADER.match(str(text))
    if match is None:
        return None
    unit = match.group(2)
    return match.group(1), None if unit is None else unit.strip()


_NUMBER = re.compile(r"^([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*)$")


def split_number(text: str) -> tuple[str, str] | None:
    """'0.2 m/s' -> ('0.2', 'm/s'); '20' -> ('20', ''); None when ``text`` does not start with a number."""
    match = _NUMBER.match(text.strip())
    return None if match is None else (match.group(1), match.group(2).strip())


def parse_quantity(text: str | None, unit: u.UnitBase, name: str) -> u.Quantity | None:
    """``text`` as a Quantity convertible to ``unit``; a bare number is read in ``unit`` (SI)."""
    if text is None:
        return None
    raw = text.strip()
    try:
        return float(raw) * unit
    except ValueError:
        pass
    match = _NUMBER.match(raw)
    if match is None:
        raise QuantityFormatError(f"{name}: '{text}' is not a number followed by a unit (e.g. '1.5 {unit:s}')")
    value, unit_text = float(match.group(1)), match.group(2).strip()
    try:
        quantity = value * parse_unit(unit_text, name)
    except InputError as exc:  # on the command line: a usage error
        raise QuantityFormatError(str(exc)) from None
    if not quantity.unit.is_equivalent(unit):
        raise QuantityFormatError(
            f"{name}: '{text}' is not {_kind(unit)} (expected a value convertible to {unit:s})"
        )
    return quantity.to(unit)


def _kind(unit: u.UnitBase) -> str:
    """'a speed', 'a pressure', 'a dimensionless number': the physical type of ``unit`` with its article."""
    if unit == u.one:
        return "a dimensionless number"
    names = str(unit.physical_type).split("/")
    kind = "pressure" if "pressure" in names else names[0]
    return ("an " if kind[0] in "aeiou" else "a ") + kind


def as_quantity(value, unit: u.UnitBase, name: str) -> u.Quantity | None:
    """A value given as a unit string ('0.2 m/s', parsed by :func:`parse_quantity`), an astropy Quantity (kept: a
    wrong unit is astropy's error when it is converted), or a bare number read in ``unit`` (SI); None stays None.
    What the Python API takes wherever the command line takes a quantity string: one real value (an array, a
    complex number or another type is an :class:`InputError` naming ``name``).

    >>> as_quantity("20 cm/s", u.m / u.s, "speed")
    <Quantity 0.2 m / s>
    >>> as_quantity(0.2, u.m / u.s, "speed"), as_quantity("1 g0", u.m / u.s**2, "gravity")
    (<Quantity 0.2 m / s>, <Quantity 9.80665 m / s2>)
    """
    if value is None:
        return None
    if isinstance(value, str):
        return parse_quantity(value, unit, name)
    if isinstance(value, bool) or not isinstance(value, u.Quantity | numbers.Number | np.ndarray | list | tuple):
        raise InputError(f"{name}: {value!r} is not a number, a Quantity or a unit string such as '1.5 {unit:s}'")
    quantity = value if isinstance(value, u.Quantity) else u.Quantity(np.asarray(value), unit)
    if quantity.ndim != 0:
        raise InputError(
            f"{name}: one value is taken here, got an array of shape {quantity.shape} "
            "(call once per value, or give many scenes as a batch file: touchdown predict --scenarios)"
        )
    if np.iscomplexobj(quantity.value):
        raise InputError(f"{name}: {value!r} is complex; a physical input is a real number")
    if not np.issubdtype(quantity.dtype, np.number):
        raise InputError(f"{name}: {value!r} is not a number")
    return quantity


def parse_number(text: str | None, name: str) -> float | None:
    """A dimensionless number (a bare number, or one with a dimensionless unit)."""
    q = parse_quantity(text, u.one, name)
    return None if q is None else float(q.value)


__all__ = ["STANDARD_GRAVITY", "QuantityFormatError", "as_quantity", "parse_number", "parse_quantity", "parse_unit", "split_header", "split_number"]
