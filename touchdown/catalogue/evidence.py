"""The reference tables a low-gravity model is held against: what experiments and simulations report about how
impact drag changes with gravity (``evidence``), real touchdowns of probes and spacecraft (``touchdowns``), and
measured and simulated rebounds (``restitution``, the coefficients a rebound model may be given by name), and the
project's own discrete-element gravity series (``dem_series`` on the seed's glass beads, written by ``touchdown dem
series``: the calibration set of the Froude-aware law; ``dem_series_s850c01h`` on the S850C01h sand, which holds the
law to a second regolith; ``dem_traces`` and ``dem_traces_s850c01h`` their probes' traces).

Read on demand from ``catalogs/experiments/`` (ECSV with units, a status and a source per value), checked for the
columns and units they must have. The published studies and the touchdowns are bounds and trends, never fitting
targets; only a restitution case named by the user enters a scene (as its e_n); the discrete-element series is the
project's own simulation, the one table a law (the Froude-aware one) is fitted on.
"""

from __future__ import annotations

import astropy.units as u
from astropy.table import Table

from .._resources import catalog_dir
from ..exceptions import CatalogError

#: The columns of a discrete-element gravity series (``touchdown dem series``; one row per impact point) and of its
#: traces (one row per kept sample), with their units.
DEM_SERIES_COLUMNS = {
    "regolith": None,
    "gravity": u.m / u.s**2,
    "contact_speed": u.m / u.s,
    "froude": None,
    "point": None,
    "probe_mass": u.kg,
    "probe_diameter": u.m,
    "z_max": u.m,
    "t_stop": u.s,
    "d1": u.m,
    "k": u.N / u.m,
    "law_z_max": u.m,
    "law_d1": u.m,
    "law_k": u.N / u.m,
    "floor_gap": u.m,
}
DEM_TRACE_COLUMNS = {
    "gravity": u.m / u.s**2,
    "contact_speed": u.m / u.s,
    "point": None,
    "time": u.s,
    "depth": u.m,
    "velocity": u.m / u.s,
}
#: Each reference table: its file, and the columns it must have with their units (None: text). The series of the
#: glass beads (``dem_series``) is the one the Froude-aware law is fitted on; the S850C01h sand's holds it.
REFERENCES = {
    "evidence": (
        "lowg_evidence.ecsv",
        {
            "study": None,
            "kind": None,
            "gravity_min": u.m / u.s**2,
            "gravity_max": u.m / u.s**2,
            "speed_min": u.m / u.s,
            "speed_max": u.m / u.s,
            "finding": None,
            "status": None,
            "what_the_law_predicts": None,
            "source": None,
        },
    ),
    "touchdowns": (
        "touchdowns.ecsv",
        {
            "event": None,
            "body": None,
            "mass": u.kg,
            "contact_diameter": u.m,
            "contact_speed": u.m / u.s,
            "penetration": u.m,
            "contact_duration": u.s,
            "contact_cut": u.s,
            "rebound_speed": u.m / u.s,
            "surface_strength": u.Pa,
            "caveat": None,
            "sources": None,
        },
    ),
    "restitution": (
        "restitution.ecsv",
        {
            "case": None,
            "kind": None,
            "gravity_min": u.m / u.s**2,
            "gravity_max": u.m / u.s**2,
            "speed_min": u.m / u.s,
            "speed_max": u.m / u.s,
            "restitution": u.one,
            "restitution_error": u.one,
            "status": None,
            "source": None,
        },
    ),
    "dem_series": ("dem_gravity_series.ecsv", DEM_SERIES_COLUMNS),
    "dem_traces": ("dem_gravity_series_traces.ecsv", DEM_TRACE_COLUMNS),
    "dem_series_s850c01h": ("dem_gravity_series_S850C01h.ecsv", DEM_SERIES_COLUMNS),
    "dem_traces_s850c01h": ("dem_gravity_series_S850C01h_traces.ecsv", DEM_TRACE_COLUMNS),
}
#: The columns a listing shows of each table.
LISTED = {
    "evidence": ("study", "kind", "gravity_min", "gravity_max", "speed_min", "speed_max", "status"),
    "touchdowns": ("event", "body", "mass", "contact_speed", "penetration", "contact_duration", "surface_strength"),
    "restitution": ("case", "kind", "gravity_max", "speed_max", "restitution", "restitution_error", "status"),
    **dict.fromkeys(("dem_series", "dem_series_s850c01h"),
                    ("regolith", "gravity", "contact_speed", "froude", "point", "z_max", "law_z_max", "d1", "k")),
    **dict.fromkeys(("dem_traces", "dem_traces_s850c01h"),
                    ("gravity", "contact_speed", "point", "time", "depth", "velocity")),
}


def read_reference(name: str) -> Table:
    """The reference table ``name`` (a key of REFERENCES), with its units checked."""
    if name not in REFERENCES:
        raise CatalogError(f"unknown reference table '{name}'; known: {', '.join(REFERENCES)}")
    filename, columns = REFERENCES[name]
    path = catalog_dir() / "experiments" / filename
    table = Table.read(path, format="ascii.ecsv")
    for column, unit in columns.items():
        if column not in table.colnames:
            raise CatalogError(f"{path}: missing column '{column}'")
        if unit is not None and (table[column].unit is None or not table[column].unit.is_equivalent(unit)):
            raise CatalogError(f"{path}: column '{column}' needs a unit convertible to {unit:s}")
    table.meta["reference_file"] = f"catalogs/experiments/{filename}"  # what a value fitted on it names as its source
    return table
