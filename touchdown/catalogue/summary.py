"""Flat views of catalogue entries for listing and showing (no formatting: the CLI formats)."""

from __future__ import annotations

import math
from dataclasses import fields

import astropy.units as u

from .records import Body, Probe, Regolith, Value

_COLUMNS = {
    "regolith": ("friction", "bulk_density", "grain_strength"),
    "bodies": ("gravity", "gravity_min", "gravity_max", "escape_speed"),
    "probes": ("body", "mass", "contact_diameter", "contact_speed"),
}


def _plain(value):
    if isinstance(value, Value):
        return value.quantity
    return value


def list_rows(catalog, kind: str) -> list[dict]:
    """One dict per entry: name, display name, the key values (Quantities) and a 'flags' text.

    The flags say which values are assumptions or placeholders, so that no listing hides them.
    """
    rows = []
    for entry in getattr(catalog, kind).values():
        row = {"name": entry.name, "display_name": entry.display_name}
        for column in _COLUMNS[kind]:
            row[column] = _plain(getattr(entry, column))
        row["flags"] = "; ".join(_flags(entry))
        rows.append(row)
    return rows


def _flags(entry) -> list[str]:
    out = []
    if isinstance(entry, Regolith):
        out += [f"{n} assumed" for n in entry.assumed_inputs]
        if entry.flags:
            out.append(entry.flags)
    if isinstance(entry, Probe):
        out += [f"{n} placeholder" for n in entry.placeholders]
    if isinstance(entry, Body) and entry.gravity.placeholder:
        out.append("gravity placeholder")
    return out


def show_fields(entry) -> list[dict]:
    """Every field of one entry: name, value (with unit), error or range, status and source."""
    rows = []
    for f in fields(entry):
        value = getattr(entry, f.name)
        if isinstance(value, Value):
            rows.append(
                {
                    "field": f.name,
                    "value": value.quantity,
                    "error": value.error,
                    "low": value.low,
                    "high": value.high,
                    "status": value.status,
                    "source": value.source,
                    "assumed": value.assumed,
                    "placeholder": value.placeholder,
                }
            )
        elif value not in (None, ""):
            rows.append(
                {
                    "field": f.name,
                    "value": value,
                    "error": None,
                    "low": None,
                    "high": None,
                    "status": "",
                    "source": "",
                    "assumed": False,
                    "placeholder": False,
                }
            )
    return rows


def jsonable(value):
    """Quantities as {"value", "unit"} (a value that is not known, NaN, as None: JSON has no NaN); everything else
    unchanged."""
    if isinstance(value, u.Quantity):
        number = float(value.value)
        return {"value": number if math.isfinite(number) else None, "unit": value.unit.to_string()}
    return value
