"""Catalogues of regolith, bodies and probes (astropy ECSV) as typed records with Quantities."""

from .loader import ALIASES, KINDS, Catalog, load_catalog, read_table
from .records import Body, Probe, Regolith, Value

__all__ = ["ALIASES", "KINDS", "Catalog", "load_catalog", "read_table", "Body", "Probe", "Regolith", "Value"]
