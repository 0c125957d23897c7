"""Reading and validating ECSV catalogues of regolith, bodies and probes; name lookup with suggestions.

Nothing is read at import time: :func:`load_catalog` reads the shipped files (and any user files) when called.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path

import astropy.units as u
import numpy as np
from astropy.io import ascii as astropy_ascii
from astropy.table import Table

from .._resources import catalog_dir
from ..exceptions import CatalogError, InputError, UnknownNameError
from ..physics.validation import REPRESENTABLE, check_representable, readable_file
from .records import Body, Probe, Regolith, Value

KINDS = ("regolith", "bodies", "probes")
_DENSITY = u.kg / u.m**3

# column -> (unit, rule) ; rule: "positive" (> 0), "nonnegative", or None (NaN allowed, unchecked sign)
_SCHEMA: dict[str, dict[str, tuple[u.UnitBase, str | None]]] = {
    "regolith": {
        "friction": (u.one, "positive"),
        "bulk_density": (_DENSITY, "positive"),
        "grain_strength": (u.Pa, "positive"),
    },
    "bodies": {"gravity": (u.m / u.s**2, "positive")},
    "probes": {"mass": (u.kg, "positive"), "contact_diameter": (u.m, "positive")},
}
_OPTIONAL: dict[str, dict[str, tuple[u.UnitBase, str | None]]] = {
    "regolith": {
        **{
            f"{q}_{s}": (unit, "nonnegative")
            for q, unit in (
                ("friction", u.one),
                ("bulk_density", _DENSITY),
                ("grain_strength", u.Pa),
                ("packing_fraction", u.one),
            )
            for s in ("err", "low", "high")
        },
        "packing_fraction": (u.one, "nonnegative"),
        **{f"bulk_strength{s}": (u.Pa, "nonnegative") for s in ("", "_low", "_high")},
        "grain_size_min": (u.m, "nonnegative"),
        "grain_size_max": (u.m, "nonnegative"),
        "layer_thickness": (u.m, "nonnegative"),
    },
    "bodies": {
        "gravity_min": (u.m / u.s**2, "nonnegative"),
        "gravity_max": (u.m / u.s**2, "nonnegative"),
        "gm": (u.m**3 / u.s**2, "positive"),
        "radius": (u.m, "positive"),
        "bulk_density": (_DENSITY, "positive"),
        "escape_speed": (u.m / u.s, "nonnegative"),
        "rotation_period": (u.h, "positive"),
    },
    "probes": {
        "contact_speed": (u.m / u.s, "nonnegative"),
        "contact_speed_min": (u.m / u.s, "nonnegative"),
        "contact_speed_max": (u.m / u.s, "nonnegative"),
    },
}
_SHIPPED = {"regolith": "regolith.ecsv", "bodies": "bodies.ecsv", "probes": "probes.ecsv"}
#: Nominal values and the columns of their range: the nominal must lie within it, the low end below the high.
_RANGES = {
    "regolith": {
        name: (f"{name}_low", f"{name}_high")
        for name in ("friction", "bulk_density", "grain_strength", "packing_fraction", "bulk_strength")
    },
    "bodies": {"gravity": ("gravity_min", "gravity_max")},
    "probes": {"contact_speed": ("contact_speed_min", "contact_speed_max")},
}
#: Catalogue columns that enter a scene, by their name in :data:`~touchdown.physics.validation.REPRESENTABLE`.
_SCENE_INPUTS = {"contact_diameter": "diameter"} | {name: name for name in REPRESENTABLE}

#: Short names people use, mapped to catalogue keys (lookups are case-insensitive besides).
ALIASES = {
    "glass": "glass_beads",
    "beads": "glass_beads",
    "67p": "comet_67p",
    "churyumov-gerasimenko": "comet_67p",
    "67p/c-g": "comet_67p",
    "earth": "earth_lab",
    "lab": "earth_lab",
    "luna": "moon",
    "tagsam": "osiris_rex_tagsam",
    "osiris-rex": "osiris_rex_tagsam",
    "minerva": "minerva_ii_1",
    "hayabusa2": "hayabusa2_horn",
    "hayabusa": "hayabusa_horn",
    "okubo": "okubo2022_sphere",
    "sphere": "okubo2022_sphere",
}


@dataclass(frozen=True)
class Catalog:
    """Entries of the three catalogues by lower-case name. Build one with :func:`load_catalog`."""

    regolith: dict[str, Regolith] = field(default_factory=dict)
    bodies: dict[str, Body] = field(default_factory=dict)
    probes: dict[str, Probe] = field(default_factory=dict)
    #: Entries a user catalogue replaced: (kind, lower-case name) -> the file whose entry is used.
    replaced: dict[tuple[str, str], str] = field(default_factory=dict)

    def replaced_note(self, kind: str, name: str) -> str | None:
        """'probe mascot: the entry of my.ecsv, which replaces the shipped one', or None when ``name`` is shipped
        as it is (a user catalogue that overrides an entry changes every result that uses it)."""
        path = self.replaced.get((kind, name.strip().lower()))
        return None if path is None else f"{_SINGULAR[kind]} {name}: the entry of {path}, which replaces the shipped one"

    def names(self, kind: str) -> list[str]:
        """Names of one catalogue, in file order."""
        return [entry.name for entry in getattr(self, kind).values()]

    def get(self, kind: str, name: str):
        """The entry ``name`` of catalogue ``kind``; :class:`UnknownNameError` lists the closest names if absent."""
        entries = getattr(self, kind)
        key = name.strip().lower()
        key = ALIASES.get(key, key)
        if key in entries:
            return entries[key]
        close = difflib.get_close_matches(key, list(entries), n=3, cutoff=0.5)
        hint = f"; closest: {', '.join(close)}" if close else f"; known: {', '.join(entries)}"
        raise UnknownNameError(f"unknown {_SINGULAR[kind]} '{name}'{hint}")

    def find(self, name: str, kind: str | None = None) -> list[tuple[str, object]]:
        """Every (kind, entry) named ``name`` (a regolith analogue and its body share a name), or the one of
        catalogue ``kind``; :class:`UnknownNameError` lists the closest names when there is none."""
        if kind is not None:
            if kind not in KINDS:
                raise UnknownNameError(f"unknown catalogue '{kind}'; known: {', '.join(KINDS)}")
            return [(kind, self.get(kind, name))]
        found = []
        for candidate in KINDS:
            try:
                found.append((candidate, self.get(candidate, name)))
            except UnknownNameError:
                continue
        if found:
            return found
        everything = [n for kind in KINDS for n in getattr(self, kind)]
        close = difflib.get_close_matches(name.strip().lower(), everything, n=3, cutoff=0.5)
        raise UnknownNameError(f"'{name}' is in no catalogue" + (f"; closest: {', '.join(close)}" if close else ""))


_SINGULAR = {"regolith": "regolith", "bodies": "body", "probes": "probe"}


def load_catalog(extra: list[str | Path] | tuple | str | Path = ()) -> Catalog:
    """Read the shipped catalogues, then each file in ``extra`` (user catalogues: one path or a list), which add or
    override entries (an overridden entry is listed in ``Catalog.replaced``)."""
    tables = {kind: read_table(catalog_dir() / filename, kind) for kind, filename in _SHIPPED.items()}
    merged = {kind: _records(kind, table, str(table.meta["_path"])) for kind, table in tables.items()}
    if isinstance(extra, str | Path):
        extra = [extra]
    replaced = {}
    for path in extra:
        if not isinstance(path, str | Path):
            raise CatalogError(f"a catalogue is a file path (a string or a Path), got {path!r}")
        table = read_table(Path(path))
        kind = table.meta["_kind"]
        records = _records(kind, table, str(path))
        replaced |= {(kind, name): str(path) for name in records if name in merged[kind]}
        merged[kind].update(records)
    return Catalog(**merged, replaced=replaced)


def detect_kind(table: Table, path: Path) -> str:
    """Which catalogue a table is: its ``kind`` metadata, else the columns it has."""
    kind = str(table.meta.get("kind", "")).lower()
    if kind in KINDS:
        return kind
    for candidate in KINDS:
        if set(_SCHEMA[candidate]) <= set(table.colnames):
            return candidate
    raise CatalogError(
        f"{path}: cannot tell which catalogue this is: set meta 'kind' to one of {', '.join(KINDS)} or give the "
        f"columns of one ({'; '.join(k + ': name, ' + ', '.join(c) for k, c in _SCHEMA.items())})"
    )


def read_table(path: Path, kind: str | None = None) -> Table:
    """Read and validate one ECSV catalogue; every problem names the file, the row and the column."""
    path = Path(path)
    try:
        readable_file(path, "catalogue")
    except InputError as exc:
        raise CatalogError(str(exc)) from None
    try:
        table = Table.read(path, format="ascii.ecsv")
    except Exception as exc:  # astropy raises several types for malformed ECSV
        raise CatalogError(_explain_unreadable(path, exc)) from None
    kind = kind or detect_kind(table, path)
    if "name" not in table.colnames:
        raise CatalogError(f"{path}: missing column 'name'")
    for column, (unit, rule) in _SCHEMA[kind].items():
        if column not in table.colnames:
            raise CatalogError(
                f"{path}: missing column '{column}' (a {kind} catalogue needs it, in {unit or 'no unit'})"
            )
        _check_column(path, table, column, unit, rule, required=True)
    for column, (unit, rule) in _OPTIONAL[kind].items():
        if column in table.colnames:
            _check_column(path, table, column, unit, rule, required=False)
    _check_ranges(path, table, kind)
    seen: dict[str, int] = {}
    for row, name in enumerate(table["name"], start=1):
        key = str(name).strip().lower()
        if not key:
            raise CatalogError(f"{path}: row {row}, column 'name': empty name")
        if key in seen:
            raise CatalogError(f"{path}: row {row}, column 'name': duplicate name '{name}' (first in row {seen[key]})")
        seen[key] = row
    table.meta["_kind"], table.meta["_path"] = kind, str(path)
    return table


def _check_column(path, table, column, unit, rule, required):
    col = table[column]
    if col.dtype.kind not in "fiu":
        bad = next((i for i, v in enumerate(col, start=1) if not _is_number(v)), 1)
        raise CatalogError(f"{path}: row {bad}, column '{column}': '{col[bad - 1]}' is not a number")
    if unit is not None and unit != u.one:
        if col.unit is None:
            raise CatalogError(f"{path}: column '{column}' has no unit (expected one convertible to {unit:s})")
        if not col.unit.is_equivalent(unit):
            raise CatalogError(f"{path}: column '{column}' has unit '{col.unit}', not convertible to {unit:s}")
    elif col.unit is not None and not col.unit.is_equivalent(u.one):
        raise CatalogError(f"{path}: column '{column}' has unit '{col.unit}' but is dimensionless")
    values = np.asarray(col, float)
    for row, value in enumerate(values, start=1):
        name = table["name"][row - 1] if "name" in table.colnames else "?"
        where = f"{path}: row {row} ('{name}'), column '{column}'"
        if math.isnan(value):
            if required:
                raise CatalogError(f"{where}: value is missing (NaN)")
            continue
        if math.isinf(value):
            raise CatalogError(f"{where}: value is infinite")
        if rule == "positive" and value <= 0:
            raise CatalogError(f"{where}: must be > 0, got {value:g}")
        if rule == "nonnegative" and value < 0:
            raise CatalogError(f"{where}: must be >= 0, got {value:g}")


def _check_ranges(path, table, kind):
    """Each nominal value within its range (low <= nominal <= high, where given), each range in order, and each
    value that enters a scene within the range the numerics represent."""
    for row in range(len(table)):
        where = f"{path}: row {row + 1} ('{table['name'][row]}')"
        for nominal, (low_column, high_column) in _RANGES[kind].items():
            value, low, high = (_q(table, row, c) for c in (nominal, low_column, high_column))
            if low is not None and high is not None and low > high:
                raise CatalogError(f"{where}, columns '{low_column}', '{high_column}': the range is reversed ({low} > {high})")
            if value is not None and low is not None and value < low:
                raise CatalogError(f"{where}, column '{nominal}': {value} is below its range ({low_column} = {low})")
            if value is not None and high is not None and value > high:
                raise CatalogError(f"{where}, column '{nominal}': {value} is above its range ({high_column} = {high})")
        for column, key in _SCENE_INPUTS.items():
            value = _q(table, row, column)
            if value is None:
                continue
            try:
                check_representable(key, value.si.value)
            except InputError as exc:
                raise CatalogError(f"{where}, column '{column}': {exc}") from None


def _is_number(value) -> bool:
    try:
        float(value)
    except (TypeError, ValueError):
        return False
    return True


def _explain_unreadable(path: Path, exc: Exception) -> str:
    """Say which row and column of a malformed ECSV failed, when the raw data shows it."""
    try:
        raw = astropy_ascii.read(path, format="basic", guess=False, comment="#", fast_reader=False)
        header = Table.read(path, format="ascii.ecsv", data_end=0)  # may fail too: then only the message is given
        for column in header.colnames:
            if header[column].dtype.kind in "fiu" and column in raw.colnames:
                for row, value in enumerate(raw[column], start=1):
                    if not _is_number(value):
                        return f"{path}: row {row}, column '{column}': '{value}' is not a number"
    except Exception:
        pass
    return f"{path}: not a readable ECSV catalogue ({exc})"


def _q(table, row, column):
    """The cell as a Quantity, or None where the column is absent or the cell NaN."""
    if column not in table.colnames:
        return None
    value = float(table[column][row])
    if math.isnan(value):
        return None
    unit = table[column].unit or u.one
    return value * unit


def _s(table, row, column) -> str:
    if column not in table.colnames:
        return ""
    value = table[column][row]
    return "" if value is np.ma.masked else str(value)


def _value(table, row, column, status_column=None, source_column=None) -> Value:
    quantity = _q(table, row, column)
    return Value(
        quantity=quantity,
        status=_s(table, row, status_column or f"{column}_status"),
        source=_s(table, row, source_column or f"{column}_source"),
        error=_q(table, row, f"{column}_err"),
        low=_q(table, row, f"{column}_low"),
        high=_q(table, row, f"{column}_high"),
    )


def _records(kind: str, table: Table, origin: str) -> dict:
    build = {"regolith": _regolith, "bodies": _body, "probes": _probe}[kind]
    return {str(table["name"][i]).strip().lower(): build(table, i, origin) for i in range(len(table))}


def _regolith(t, i, origin) -> Regolith:
    packing = _value(t, i, "packing_fraction") if _q(t, i, "packing_fraction") is not None else None
    bulk = _value(t, i, "bulk_strength") if _q(t, i, "bulk_strength") is not None else None
    return Regolith(
        **_labels(t, i, origin),
        kind=_s(t, i, "kind"),
        friction=_value(t, i, "friction"),
        bulk_density=_value(t, i, "bulk_density"),
        grain_strength=_value(t, i, "grain_strength"),
        packing_fraction=packing,
        bulk_strength=bulk,
        grain_size_min=_q(t, i, "grain_size_min"),
        grain_size_max=_q(t, i, "grain_size_max"),
        grain_size_status=_s(t, i, "grain_size_status"),
        layer_thickness=_q(t, i, "layer_thickness"),
        layer_thickness_status=_s(t, i, "layer_thickness_status"),
        flags=_s(t, i, "flags"),
    )


def _labels(t, i, origin) -> dict:
    """The fields every record has: name, display name, notes and the file it came from."""
    name = _s(t, i, "name")
    return {"name": name, "display_name": _s(t, i, "display_name") or name, "notes": _s(t, i, "notes"), "origin": origin}


def _body(t, i, origin) -> Body:
    return Body(
        **_labels(t, i, origin),
        gravity=_value(t, i, "gravity", source_column="sources"),
        gravity_min=_q(t, i, "gravity_min"),
        gravity_max=_q(t, i, "gravity_max"),
        gm=_value(t, i, "gm", source_column="sources") if _q(t, i, "gm") is not None else None,
        radius=_value(t, i, "radius", source_column="sources") if _q(t, i, "radius") is not None else None,
        bulk_density=_q(t, i, "bulk_density"),
        escape_speed=_q(t, i, "escape_speed"),
        rotation_period=_q(t, i, "rotation_period"),
        sources=_s(t, i, "sources"),
    )


def _probe(t, i, origin) -> Probe:
    speed = _q(t, i, "contact_speed")
    return Probe(
        **_labels(t, i, origin),
        body=_s(t, i, "body"),
        mass=_value(t, i, "mass", source_column="sources"),
        contact_diameter=_value(t, i, "contact_diameter", status_column="diameter_status", source_column="sources"),
        shape=_s(t, i, "shape"),
        contact_speed=None
        if speed is None
        else _value(t, i, "contact_speed", status_column="speed_status", source_column="sources"),
        contact_speed_min=_q(t, i, "contact_speed_min"),
        contact_speed_max=_q(t, i, "contact_speed_max"),
        sources=_s(t, i, "sources"),
    )
