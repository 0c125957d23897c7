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
from ..workflows.common.oblique import incidence_of
from ..workflows.common.scene import build_scene
from ..workflows.dem import DemResult
from ..workflows.dem import dem as _dem
from ..workflows.dem.run import DEFAULT_BUDGET
from ..workflows.dem.series import (
    SERIES_DEPTH_PENETRATIONS,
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

__all__ = ["DEFAULT_BUDGET", "DEPTH_PENETRATIONS", "SERIES_BUDGET", "SERIES_DEPTH_PENETRATIONS", "SERIES_GRAVITIES", "SERIES_IMPACTS",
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
    incidence_angle=None,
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
    'touchdown-regolith[dem]'``).

    The bed is made from the regolith (grain sizes, density, friction), relaxed at the scene's gravity, and the probe
    dropped into it at the contact speed; docs/model.md (The discrete-element tier) says what is modelled and what
    similarity keeps. Runs are cached by a hash of their inputs and the LAMMPS release, and an interrupted run resumes.

    Parameters
    ----------
    probe, body, regolith : str, optional
        Catalogue probe, body and regolith as for :func:`predict`; the regolith needs a grain size.
    speed, mass, diameter, gravity, friction, bulk_density : str or Quantity, optional
        Overrides of the catalogue's values, with the units and ranges of :func:`predict`.
    width : float, default 8.0
        Box width in probe diameters (narrower is warned and reported).
    depth : float, default 3.0
        Bed depth in the law's predicted depths (plus one probe diameter).
    youngs_modulus : str, Quantity or float, default 1e7
        The grains' softened Young's modulus [Pa], or "matched": E = 1.6e4 rho_s max(v0^2, g D_p), the stiffness
        number checked not to change the result (docs/model.md).
    similar : bool, optional
        Run a similar scene (the probe 6 grains across, the same Froude number, density ratio and friction) and scale
        its results back: True always, False never, None (the default) where the scene's own bed would hold more
        than 2e6 grains.
    incidence_angle : str or Quantity, optional
        The probe's path from the level bed's normal ("30 deg"; default head-on): the law beside it takes the normal
        part, and the run reports the slide along the bed to the stop and the speed along it then.
    seed : int, default 0
        Seed of the bed's grains.
    impacts : int, default 1
        Impact points on one bed (their scatter is reported).
    processes : int, default 1
        MPI ranks (``mpirun -np``).
    budget : float, default 900
        The most estimated wall time [s]; a costlier run is refused before it starts.
    cache : str or Path, optional
        Folder of cached runs (default: ``$TOUCHDOWN_CACHE`` or ~/.cache/touchdown/dem).
    refresh : bool, default False
        Run again, ignoring cached results.
    progress : callable, optional
        ``progress(stage, step, planned)``, called every few seconds while LAMMPS runs: the stage ('bed' or 'impact 1
        of 3'), its last step, and its planned steps (None for the bed's relaxation).
    model : str, Path or ModelConstants, optional
        Model constants for the law beside the run (default: the shipped okubo2022).
    catalogs : sequence of str or Path, default ()
        Extra ECSV catalogues.

    Returns
    -------
    DemResult
        ``z_max``, ``t_stop``, ``peak_deceleration``, ``rebound_speed``, ``energy_left``, the trace (``time``,
        ``depth``, ``velocity``, ``deceleration``), ``floor_limited`` (the probe came within a diameter of the
        floor), ``notes`` (a box narrower than the tier's minimum, the similarity's scaling, the floor), and
        ``record()``: a depth record :func:`invert` reads.

    Raises
    ------
    InputError
        LAMMPS is not installed (with the line that installs it), the regolith has no grain size, the estimated cost
        exceeds ``budget``, or a scene input is out of range.
    TouchdownError
        A bed that does not relax, a probe missing from its bed, or a LAMMPS run that fails (its log's last lines).

    See Also
    --------
    predict : the law alone (``fidelity="auto"`` says whether this run is needed and what it costs).
    dem_series : the project's gravity series.

    Examples
    --------
    >>> import touchdown
    >>> run = touchdown.dem("okubo2022_sphere", speed="1 m/s", regolith="glass_beads", gravity="9.81 m/s2")  # doctest: +SKIP
    >>> print(run.report())  # doctest: +SKIP
    """
    catalog = load_catalog(catalogs)
    scene = build_scene(catalog, scene_request(locals(), contact_speed=speed))
    modulus = ("matched" if isinstance(youngs_modulus, str) and youngs_modulus.strip() == "matched"
               else as_quantity(youngs_modulus, u.Pa, "`youngs_modulus`").to_value(u.Pa))
    incidence = None if incidence_angle is None else incidence_of(incidence_angle, None)
    return _dem(scene, catalog, load_model_with(model), seed=seed, impacts=impacts, processes=processes, budget=budget,
                cache=cache, refresh=refresh, progress=progress, incidence=incidence, width_diameters=width,
                depth_penetrations=depth, youngs_modulus=modulus, similar=similar)


@warns_at_caller
def dem_series(
    regolith: str = "glass_beads",
    *,
    gravities=SERIES_GRAVITIES,
    speeds=SERIES_SPEEDS,
    impacts: int = SERIES_IMPACTS,
    max_froude: float = SERIES_MAX_FROUDE,
    depth: float = SERIES_DEPTH_PENETRATIONS,
    seed: int = 0,
    processes: int = 1,
    budget: float = SERIES_BUDGET,
    cache: str | Path | None = None,
    refresh: bool = False,
    progress: Callable[[str], None] | None = None,
    model: str | Path | ModelConstants | None = None,
    catalogs=(),
) -> Series:
    """Run the project's discrete-element gravity series: ``touchdown dem series`` as a function.

    A steel sphere five mean grains across is dropped into ``regolith`` at each gravity and speed, ``impacts`` points
    each, and the law's d1 and k are fitted to every trace (over the motion and the rest after it). It is the
    calibration set of the Froude-aware law; cached runs are reused.

    Parameters
    ----------
    regolith : str, default "glass_beads"
        Catalogue regolith of the bed (it needs a grain size).
    gravities : str, float, Quantity or sequence of them, default (9.81, 1, 0.1, 0.01, 0.001)
        Gravities [m/s2]; a string may list several, comma-separated.
    speeds : str, float, Quantity or sequence of them, default (0.1, 0.2)
        Contact speeds [m/s].
    impacts : int, default 3
        Impact points per scene.
    max_froude : float, default 1500
        Scenes above this Froude number v0^2/(g D_p) are left out (inf: none); a scene's cost grows with it.
    depth : float, default 2.5
        Bed depth in the law's predicted depths (plus one probe diameter); deepen it for a regolith whose bed is
        softer than the law, since a scene whose probe comes near the floor stops the series.
    seed : int, default 0
        Seed of the beds' grains.
    processes : int, default 1
        MPI ranks.
    budget : float, default 14400
        The most estimated wall time [s] of the whole series; a costlier series is refused before it starts.
    cache : str or Path, optional
        Folder of cached runs.
    refresh : bool, default False
        Run again, ignoring cached results.
    progress : callable, optional
        Called with a line per scene (its gravity, speed, grains and estimated time).
    model : str, Path or ModelConstants, optional
        Model constants of the law fitted to each trace.
    catalogs : sequence of str or Path, default ()
        Extra ECSV catalogues.

    Returns
    -------
    Series
        ``plan``, ``scenes`` (each with its setup and per-point rows), ``rows`` and ``provenance`` (LAMMPS release,
        touchdown version, date, machine, wall time); ``series_table`` and ``traces_table`` of
        :mod:`touchdown.workflows.dem.series` make its ECSV tables.

    Raises
    ------
    InputError
        LAMMPS is not installed, the regolith has no grain size, a gravity or speed that is not a positive number, or
        an estimated cost beyond ``budget``.
    TouchdownError
        A scene whose probe came within a probe diameter of its floor (give a larger ``depth``), or a failed run.

    See Also
    --------
    dem : one scene.
    reproduce : the Froude-aware law's fit on the shipped series.

    Examples
    --------
    >>> import touchdown
    >>> series = touchdown.dem_series("glass_beads", gravities="9.81,1", speeds="0.1", impacts=1)  # doctest: +SKIP
    >>> print(series.report())  # doctest: +SKIP
    """

    def values(given, unit, name):
        items = [given] if isinstance(given, (str, float, int)) or np.ndim(given) == 0 else list(given)
        parts = [part for item in items for part in (str(item).split(",") if isinstance(item, str) else [item])]
        return tuple(float(as_quantity(p.strip() if isinstance(p, str) else p, unit, f"`{name}`").to_value(unit))
                     for p in parts if not (isinstance(p, str) and not p.strip()))

    plan = SeriesPlan(regolith=regolith, gravities=values(gravities, u.m / u.s**2, "gravities"),
                      speeds=values(speeds, u.m / u.s, "speeds"), impacts=impacts, seed=seed, max_froude=max_froude,
                      depth_penetrations=depth)
    return run_series(plan, load_catalog(catalogs), load_model_with(model), processes=processes, budget=budget,
                      cache=cache, refresh=refresh, progress=progress)
