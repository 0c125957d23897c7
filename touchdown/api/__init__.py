"""The Python API: every command's job as a function, taking what the command line takes (unit strings such as
"0.2 m/s", astropy Quantities, or bare numbers in SI) and returning the result objects the commands print. The
command line is a thin layer over these functions (an import-linter contract keeps it so).

``import touchdown`` exposes them lazily (``touchdown.predict``, ``touchdown.invert``, ...); each is imported from its
job's module when first asked for, so a command starts up with its own imports only.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # a type checker sees the signatures; at run time each is imported on first use
    from ._bench import bench as bench
    from ._calibrate import calibrate as calibrate
    from ._calibrate import reproduce as reproduce
    from ._catalog import catalog_entries as catalog_entries
    from ._catalog import catalog_entry as catalog_entry
    from ._catalog import reference_table as reference_table
    from ._catalog import validate_catalog as validate_catalog
    from ._dem import dem as dem
    from ._dem import dem_series as dem_series
    from ._invert import invert as invert
    from ._invert import invert_joint as invert_joint
    from ._kernels import kernels_compiled as kernels_compiled
    from ._predict import predict as predict
    from ._predict import predict_batch as predict_batch
    from ._simulate import requirement as requirement
    from ._simulate import simulate as simulate
    from ._trade import trade as trade

#: Each public function and the module of the job it belongs to.
MODULES = {
    "predict": "_predict", "predict_batch": "_predict",
    "simulate": "_simulate", "requirement": "_simulate", "invert": "_invert", "invert_joint": "_invert",
    "trade": "_trade",
    "dem": "_dem", "dem_series": "_dem",
    "calibrate": "_calibrate", "reproduce": "_calibrate",
    "bench": "_bench", "kernels_compiled": "_kernels",
    "catalog_entries": "_catalog", "catalog_entry": "_catalog", "reference_table": "_catalog",
    "validate_catalog": "_catalog",
}
__all__ = sorted(MODULES)


def __dir__() -> list[str]:
    return list(__all__)


def __getattr__(name: str):
    """The API functions, imported from their job's module when first asked for."""
    if name in MODULES:
        return getattr(importlib.import_module(f".{MODULES[name]}", __name__), name)
    raise AttributeError(f"module 'touchdown.api' has no attribute '{name}'")
