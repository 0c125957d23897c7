"""touchdown dem as a function."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import astropy.units as u
import numpy as np

from ..catalogue import load_catalog
from ..physics import ModelConstants
from ..physics.constants import load_model_with
from ..physics.quantities import as_quantity
from ..workflows.common.scene import build_scene
from ..workflows.dem import DemResult
from ..workflows.dem import dem as _dem
from ..workflows.dem.run import DEFAULT_BUDGET
from ..workflows.dem.series import (
    SERIES_GRAVITIES,
    SERIES_IMPACTS,
    SERIES_MAX_FROUDE,
    SERIES_SPEEDS,
    Series,
    SeriesPlan,
    run_series,
    series_table,
    traces_table,
)
from ..workflows.dem.setup import DEPTH_PENETRATIONS, WIDTH_DIAMETERS, YOUNGS_MODULUS
from ._common import scene_request, warns_at_caller

__all__ = ["DEFAULT_BUDGET", "DEPTH_PENETRATIONS", "SERIES_BUDGET", "SERIES_GRAVITIES", "SERIES_IMPACTS",
           "SERIES_MAX_FROUDE", "SERIES_SPEEDS", "WIDTH_DIAMETERS", "YOUNGS_MODULUS", "dem", "dem_series",
           "series_table", "traces_table"]

#: The most estimated wall time [s] a gravity series may take unless a budget is given (four hours).
SERIES_BUDGET = 4 * 3600.0


@warns_at_caller
def dem(
    probe: str | None = None,
    *,
    speed=None,
    mass=None,
    diameter=None,
    body: str | None = None,
    gravity=None,
    regolith: str | None = None,
    friction=None,
    bulk_density=None,
    width: float = WIDTH_DIAMETERS,
    depth: float = DEPTH_PENETRATIONS,
    youngs_modulus=YOUNGS_MODULUS,
    similar: bool | None = None,
    seed: int = 0,
    impacts: int = 1,
    processes: int = 1,
    budget: float = DEFAULT_BUDGET,
    cache: str | Path | None = None,
    refresh: bool = False,
    progress: Callable[[str, int, int | None], None] | None = None,
    model: str | Path | ModelConstants | None = None,
    catalogs=(),
) -> DemResult:
    """Run a scene grain by grain in LAMMPS beside the drag law: ``touchdown dem`` as a function (``pip install
    'touchdown-regolith[dem]'``). The scene is given as for :func:`predict` (its regolith must be a catalogue entry with a grain
    size); ``width`` and ``depth`` size the box in probe diameters and the law's predicted depths, ``youngs_modulus``
    [Pa] is the grains' softened modulus (or "matched": the checked stiffness number, E = 1.6e4 rho_s max(v0^2,
    g D_p), for a similar scene), ``similar`` runs a similar scene (the probe 6 grains across, the same Froude
    number, density ratio and friction) and scales its results back: True always, False never, None (the default)
    where the scene's own bed would hold more than 2e6 grains; ``impacts`` the impact points on one bed, ``processes`` the MPI ranks, ``budget`` [s] the most estimated wall time,
    ``cache`` the folder of cached runs, ``progress(stage, step, planned)`` called every few seconds while LAMMPS runs
    (the stage 'bed' or 'impact 1 of 3', its last step, its planned steps or None for the bed's relaxation). Returns a :class:`~touchdown.workflows.dem.DemResult` (its ``record()`` is a
    depth record :func:`invert` reads)."""
    catalog = load_catalog(catalogs)
    scene = build_scene(catalog, scene_request(locals(), contact_speed=speed))
    modulus = ("matched" if isinstance(youngs_modulus, str) and youngs_modulus.strip() == "matched"
               else as_quantity(youngs_modulus, u.Pa, "`youngs_modulus`").to_value(u.Pa))
    return _dem(scene, catalog, load_model_with(model), seed=seed, impacts=impacts, processes=processes, budget=budget,
                cache=cache,
                refresh=refresh, progress=progress, width_diameters=width, depth_penetrations=depth,
                youngs_modulus=modulus, similar=similar)


@warns_at_caller
def dem_series(
    regolith: str = "glass_beads",
    *,
    gravities=SERIES_GRAVITIES,
    speeds=SERIES_SPEEDS,
    impacts: int = SERIES_IMPACTS,
    max_froude: float = SERIES_MAX_FROUDE,
    seed: int = 0,
    processes: int = 1,
    budget: float = SERIES_BUDGET,
    cache: str | Path | None = None,
    refresh: bool = False,
    progress: Callable[[str], None] | None = None,
    model: str | Path | ModelConstants | None = None,
    catalogs=(),
) -> Series:
    """Run the project's discrete-element gravity series: ``touchdown dem series`` as a function. A steel sphere into
    ``regolith`` at each of ``gravities`` [m/s2, or unit strings] and ``speeds`` [m/s, or unit strings], ``impacts``
    points each, the scenes above ``max_froude`` left out (and, where the ladder holds it, the Froude-collapse
    scene); the law's d1 and k fitted to every trace. ``budget`` [s] bounds the whole series' estimated wall time;
    ``progress`` is called with a line per scene. Returns the series (``series_table``/``traces_table`` of
    :mod:`touchdown.workflows.dem.series` are its ECSV tables)."""

    def values(given, unit, name):
        items = [given] if isinstance(given, (str, float, int)) or np.ndim(given) == 0 else list(given)
        parts = [part for item in items for part in (str(item).split(",") if isinstance(item, str) else [item])]
        return tuple(float(as_quantity(p.strip() if isinstance(p, str) else p, unit, f"`{name}`").to_value(unit))
                     for p in parts if not (isinstance(p, str) and not p.strip()))

    plan = SeriesPlan(regolith=regolith, gravities=values(gravities, u.m / u.s**2, "gravities"),
                      speeds=values(speeds, u.m / u.s, "speeds"), impacts=impacts, seed=seed, max_froude=max_froude)
    return run_series(plan, load_catalog(catalogs), load_model_with(model), processes=processes, budget=budget,
                      cache=cache, refresh=refresh, progress=progress)
