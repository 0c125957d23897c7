"""Conversion of inputs at the unit boundary, with errors that name the parameter."""

from __future__ import annotations

import astropy.units as u
import numpy as np

from ..exceptions import InputError


def to_si(
    name: str, value, unit: u.UnitBase, *, positive: bool = True, allow_zero: bool = False, allow_inf: bool = False
):
    """Convert ``value`` (a Quantity, or a bare number read as ``unit``) to a float or array in ``unit``.

    Wrong dimensions raise astropy's ``UnitConversionError``; NaN, infinite (unless ``allow_inf``), negative or zero
    (unless ``allow_zero``) values raise :class:`InputError` naming ``name``.
    """
    number = u.Quantity(value, unit).to_value(unit) if isinstance(value, u.Quantity) else np.asarray(value, float)
    if np.any(np.isnan(number)):
        raise InputError(f"{name} is NaN")
    if not allow_inf and np.any(np.isinf(number)):
        raise InputError(f"{name} is infinite")
    if positive:
        bound = f"0 {unit:s}".strip()
        if allow_zero and np.any(number < 0):
            raise InputError(f"{name} must be >= {bound}, got {_show(number, unit)}")
        if not allow_zero and np.any(number <= 0):
            raise InputError(f"{name} must be > {bound}, got {_show(number, unit)}")
    return float(number) if np.ndim(number) == 0 else number


def _show(number, unit) -> str:
    shown = number if np.ndim(number) == 0 else np.asarray(number).ravel()[np.argmin(np.asarray(number).ravel())]
    return f"{float(shown):g} {unit:s}".strip()
