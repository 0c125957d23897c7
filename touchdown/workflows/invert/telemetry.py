"""Reading recorded probe telemetry: a time column and one of depth, velocity or acceleration, with units.

CSV headers are ``name [unit]`` with any astropy unit (``time [ms]``, ``depth [mm]``, ``acceleration [g0]``); an ECSV
file carries its units in the header instead. Depth and velocity are positive downward. Rows with NaN or infinite
values are dropped and counted; unsorted or repeated times are an error naming the rows.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import astropy.units as u
import numpy as np
import pandas as pd
from astropy.table import Table

from ...exceptions import InputError
from ...physics.quantities import parse_unit, split_header
from ...physics.validation import read_text, readable_file

QUANTITY_UNITS = {"depth": u.m, "velocity": u.m / u.s, "acceleration": u.m / u.s**2}
#: Largest magnitude [SI] of a recorded value that the fits represent: far beyond any touchdown (10 km of depth,
#: 10 km/s, 10^7 g0; a clock of 10^8 s), near enough that no product of the fits overflows.
RECORD_LIMITS = {"time": 1e8, "depth": 1e4, "velocity": 1e4, "acceleration": 1e8}


@dataclass(frozen=True)
class Record:
    """A telemetry record in SI: sample times [s] and values of ``quantity`` in its SI unit."""

    source: str
    quantity: str
    time: np.ndarray
    values: np.ndarray
    dropped: int  # rows dropped for NaN or infinite values

    @property
    def unit(self) -> u.UnitBase:
        return QUANTITY_UNITS[self.quantity]

    @property
    def sampling_intervals(self) -> np.ndarray:
        return np.diff(self.time)

    @property
    def regular(self) -> bool:
        """True when the sampling intervals agree to 1 %."""
        steps = self.sampling_intervals
        return steps.size == 0 or float(np.ptp(steps)) <= 0.01 * float(np.median(steps))


def _columns(names, units, source) -> tuple[str, str, dict]:
    """Find the time column and the one recorded quantity; return (time header, quantity, {header: unit})."""
    found = {}
    for header, unit in zip(names, units, strict=True):
        parts = split_header(str(header))
        key = parts[0].lower() if parts else str(header).strip().lower()
        if key in ("time", *QUANTITY_UNITS):
            if key in found:
                raise InputError(f"{source}: columns '{found[key][0]}' and '{header}' both give {key}: keep one")
            if unit is None:
                unit_text = parts[1] if parts else None
                if not unit_text:
                    raise InputError(f"{source}: column '{header}' has no unit (write it as '{key} [unit]')")
                unit = parse_unit(unit_text, f"{source}: column '{header}'")
            expected = u.s if key == "time" else QUANTITY_UNITS[key]
            if not u.Quantity(1, unit).unit.is_equivalent(expected):
                raise InputError(f"{source}: column '{header}': unit '{unit}' is not convertible to {expected:s}")
            found[key] = (header, unit)
    if "time" not in found:
        raise InputError(f"{source}: missing column 'time [unit]' (columns: {', '.join(map(str, names))})")
    recorded = [q for q in QUANTITY_UNITS if q in found]
    if len(recorded) != 1:
        what = "none" if not recorded else ", ".join(recorded)
        raise InputError(f"{source}: needs exactly one of depth, velocity, acceleration columns; found {what}")
    return found["time"], recorded[0], found[recorded[0]]


def read_telemetry(path: str | Path) -> Record:
    """Read a CSV or ECSV telemetry file (see the module docstring)."""
    path = readable_file(path, "telemetry file")
    source = str(path)
    if path.stat().st_size == 0:
        raise InputError(f"{source}: the file is empty")
    if path.suffix.lower() == ".ecsv":
        try:
            table = Table.read(path, format="ascii.ecsv")
        except Exception as exc:
            raise InputError(f"{source}: not a readable ECSV file ({exc})") from None
        names = table.colnames
        units = [table[c].unit for c in names]
        raw = {c: np.asarray(table[c], dtype=object) for c in names}
    else:
        text = read_text(path, "telemetry file")
        try:
            frame = pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False, comment="#", skipinitialspace=True)
        except pd.errors.EmptyDataError:
            raise InputError(f"{source}: the file is empty") from None
        names = list(frame.columns)
        units = [None] * len(names)
        raw = {c: frame[c].to_numpy() for c in names}
    (time_header, time_unit), quantity, (value_header, value_unit) = _columns(names, units, source)
    times = pd.to_numeric(pd.Series(raw[time_header]), errors="coerce").to_numpy(float)
    values = pd.to_numeric(pd.Series(raw[value_header]), errors="coerce").to_numpy(float)
    if times.size == 0:
        raise InputError(f"{source}: no data rows")
    good = np.isfinite(times) & np.isfinite(values)
    times = (times[good] * time_unit).to_value(u.s)
    values = u.Quantity(values[good], value_unit).to_value(QUANTITY_UNITS[quantity])
    if times.size == 0:
        raise InputError(f"{source}: every row has a NaN, infinite or non-numeric value")
    rows = np.flatnonzero(good) + 1  # 1-based data rows of the kept samples
    for name, header, array, unit in (
        ("time", time_header, times, "s"),
        (quantity, value_header, values, f"{QUANTITY_UNITS[quantity]:s}"),
    ):
        beyond = np.flatnonzero(np.abs(array) > RECORD_LIMITS[name])
        if beyond.size:
            i = int(beyond[0])
            raise InputError(
                f"{source}: row {rows[i]}, column '{header}': {array[i]:g} {unit} is beyond the +-{RECORD_LIMITS[name]:g} "
                f"{unit} a {name} record may hold (wrong unit in the header?)"
            )
    steps = np.diff(times)
    if np.any(steps == 0):
        i = int(np.flatnonzero(steps == 0)[0])
        raise InputError(f"{source}: duplicate time {times[i]:g} s at rows {rows[i]} and {rows[i + 1]}")
    if np.any(steps < 0):
        i = int(np.flatnonzero(steps < 0)[0])
        raise InputError(
            f"{source}: times not sorted: row {rows[i + 1]} ({times[i + 1]:g} s) comes after "
            f"row {rows[i]} ({times[i]:g} s)"
        )
    return Record(source, quantity, times, values, int((~good).sum()))
