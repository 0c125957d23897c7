"""The discrete-element tier (issue 22): a touchdown scene run in LAMMPS, for the scenes the drag law cannot be trusted
with. ``pip install 'touchdown-regolith[dem]'`` brings LAMMPS; every other job works without it."""

from .result import DemResult
from .run import dem, run_dem
from .setup import DemSetup, dem_setup

__all__ = ["DemResult", "DemSetup", "dem", "dem_setup", "run_dem"]
