"""Grid specifications of a trade study: lists and ranges of values, and lists of catalogue names.

One syntax serves the command line and trade files (TOML):

- a list: ``"0.05, 0.1, 0.2 m/s"`` (a unit written once at the end applies to every bare number; an item may carry
  its own, ``"5 cm/s, 0.2 m/s"``; bare numbers with no unit anywhere are SI);
- a linear range ``"start:stop:num [unit]"`` (``num`` values from start to stop, both included), e.g.
  ``"0.05:1:20 m/s"``;
- a logarithmic range ``"log:start:stop:num [unit]"``, e.g. ``"log:1 cm/s:1 m/s:25"`` or ``"log:0.01:1:25 m/s"``.

A TOML value may also be an array of such strings or of numbers (SI).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import astropy.units as u
import numpy as np

from ...catalogue import Catalog
from ...exceptions import InputError
from ...physics.quantities import parse_quantity, split_number

#: Keyword for "every catalogue entry" in a name list.
ALL = "all"
#: Keyword pairing each probe with its home body, and each body with its regolith analogue.
HOME = "home"


def _trailing_unit(text: str) -> str:
    """The unit written after the last number of a list or range ('' if none): '0.05:1:20 m/s' -> 'm/s'."""
    last = re.split(r"[,:]", text)[-1]
    parts = split_number(last)
    return parts[1] if parts is not None else ""


def _one(text: str, default_unit: str, unit: u.UnitBase, name: str) -> float:
    item = text.strip()
    if not item:
        raise InputError(f"{name}: empty item in '{text}'")
    try:
        float(item)
        item = f"{item} {default_unit}" if default_unit else item
    except ValueError:
        pass
    return float(parse_quantity(item, unit, name).value)


#: Most values one list or range may give (8 bytes each, allocated before any work): 2e7 is 160 MB.
MAX_VALUES = 20_000_000


def parse_values(spec, unit: u.UnitBase, name: str, *, allow_zero: bool = True) -> np.ndarray:
    """The values of a list or range specification, in ``unit`` (SI), as a 1-d float array in the order given.

    Parameters
    ----------
    spec : str, number, or sequence of str/number
        See the module docstring for the forms.
    unit : astropy unit
        The SI unit the values are returned in; any convertible unit may be written.
    name : str
        The option or key, for error messages.
    allow_zero : bool
        Whether 0 is allowed (negative values never are).

    Raises
    ------
    InputError
        Empty list, zero or non-integer count, stop < start, a log range through 0, or a negative (or zero when
        not allowed) or non-finite value; wrong dimensions raise :class:`~touchdown.exceptions.QuantityFormatError`.
    """
    if isinstance(spec, int | float) and not isinstance(spec, bool):
        values = np.array([float(spec)])
    elif isinstance(spec, str):
        values = _parse_text(spec, unit, name)
    elif isinstance(spec, Sequence) and len(spec) > 0:
        values = np.concatenate([parse_values(item, unit, name, allow_zero=allow_zero) for item in spec])
    else:
        raise InputError(f"{name}: give at least one value (a list like '0.1, 0.2 m/s' or a range 'start:stop:num')")
    if not np.all(np.isfinite(values)):
        raise InputError(f"{name}: values must be finite")
    if np.any(values < 0) or (not allow_zero and np.any(values == 0)):
        bad = values[values < 0] if np.any(values < 0) else values[values == 0]
        raise InputError(f"{name}: values must be {'>=' if allow_zero else '>'} 0 {unit:s}, got {bad[0]:g}")
    return values


def _parse_text(text: str, unit: u.UnitBase, name: str) -> np.ndarray:
    body = text.strip()
    if not body:
        raise InputError(f"{name}: give at least one value (a list like '0.1, 0.2 m/s' or a range 'start:stop:num')")
    logarithmic = body.lower().startswith("log:")
    if logarithmic or ":" in body:
        return _parse_range(body[4:] if logarithmic else body, logarithmic, unit, name)
    items, default_unit = body.split(","), _trailing_unit(body)
    if any(not item.strip() for item in items):
        raise InputError(f"{name}: empty item in '{text}'")
    return np.array([_one(item, default_unit, unit, name) for item in items])


def _parse_range(text: str, logarithmic: bool, unit: u.UnitBase, name: str) -> np.ndarray:
    form = "log:start:stop:num" if logarithmic else "start:stop:num"
    parts, default_unit = text.split(":"), _trailing_unit(text)
    if len(parts) != 3:
        raise InputError(f"{name}: a range is '{form} [unit]', got '{text}'")
    start, stop = (_one(p, default_unit, unit, name) for p in parts[:2])
    count_text = (split_number(parts[2]) or (parts[2].strip(), ""))[0]
    try:
        count = int(count_text)
    except ValueError:
        raise InputError(f"{name}: the count in '{form}' must be an integer, got '{count_text}'") from None
    if count < 1:
        raise InputError(f"{name}: the count in '{form}' must be at least 1, got {count}")
    if count > MAX_VALUES:
        raise InputError(
            f"{name}: {count} values asked for, more than the {MAX_VALUES:.0e} one list may hold "
            f"({8 * count / 2**30:.2g} GiB before any work): split the study into several"
        )
    if stop < start:
        raise InputError(f"{name}: stop {stop:g} is below start {start:g} in '{text}'")
    if count == 1 and stop != start:
        raise InputError(f"{name}: a count of 1 needs start = stop, got {start:g} and {stop:g}")
    if logarithmic:
        if start <= 0:
            raise InputError(f"{name}: a log range needs start > 0, got {start:g}")
        return np.geomspace(start, stop, count)
    return np.linspace(start, stop, count)


def parse_names(catalog: Catalog, kind: str, spec, name: str, *, keywords: tuple[str, ...] = ()) -> tuple[str, ...]:
    """Catalogue names from a comma list (or sequence); ``all`` is every entry of ``kind``, in file order.

    A keyword in ``keywords`` (e.g. ``home``) may stand alone and is returned as is. Unknown names raise
    :class:`~touchdown.exceptions.UnknownNameError` with the closest names; an empty list raises :class:`InputError`.
    """
    items = [s.strip() for s in spec.split(",")] if isinstance(spec, str) else [str(s).strip() for s in spec]
    if not items or any(not item for item in items):
        raise InputError(
            f"{name}: give at least one name (a comma list, '{ALL}'" + "".join(f", '{k}'" for k in keywords) + ")"
        )
    lowered = [item.lower() for item in items]
    for keyword in keywords:
        if keyword in lowered:
            if len(items) > 1:
                raise InputError(f"{name}: '{keyword}' stands alone, not in a list")
            return (keyword,)
    if ALL in lowered:
        if len(items) > 1:
            raise InputError(f"{name}: '{ALL}' stands alone, not in a list")
        return tuple(catalog.names(kind))
    names = tuple(catalog.get(kind, item).name for item in items)
    duplicated = sorted({n for n in names if names.count(n) > 1})
    if duplicated:
        raise InputError(f"{name}: {', '.join(duplicated)} listed twice")
    return names
