"""Run a discrete-element scene: its setup from the law's prediction, the cost refused above a budget, the two LAMMPS
stages cached by a hash of their inputs and the LAMMPS release (a killed run resumes after the relaxed bed)."""

from __future__ import annotations

import hashlib
import json
import os
import re
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

from ...exceptions import InputError, TouchdownError
from .lammps import bed_script, impact_points, impact_script, run_stage, version
from .result import DemResult, read_trace
from .setup import (
    LEVEL_COLUMNS,
    LEVEL_TOLERANCE,
    RELAX_ENERGY_SHARE,
    RELAX_FALLING_SHARE,
    RELAX_HOTTEST_SHARE,
    DemSetup,
    dem_setup,
)

#: Most wall time [s] a run may be estimated to take unless a budget is given (a quarter of an hour).
DEFAULT_BUDGET = 900.0
#: A running stage's progress: (the stage, e.g. 'bed' or 'impact 2 of 3', its last step, its planned steps or None).
Progress = Callable[[str, int, "int | None"], None]


def cache_root() -> Path:
    """Where runs are kept: $TOUCHDOWN_CACHE, else $XDG_CACHE_HOME/touchdown, else ~/.cache/touchdown; 'dem' in it."""
    base = os.environ.get("TOUCHDOWN_CACHE") or Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "touchdown"
    return Path(base) / "dem"


def stage_key(script: str, lammps_version: str) -> str:
    """The cache key of a stage: a hash of its input file and the LAMMPS release."""
    return hashlib.sha256((script + lammps_version).encode()).hexdigest()[:20]


def run_dem(setup: DemSetup, *, impacts: int = 1, processes: int = 1, budget: float = DEFAULT_BUDGET,
            cache: str | Path | None = None, refresh: bool = False, progress: Progress | None = None) -> DemResult:
    """Run ``setup`` in LAMMPS on ``processes`` MPI ranks: one relaxed bed, and ``impacts`` impacts on it at points
    along its diagonal (:func:`~touchdown.workflows.dem.lammps.impact_points`), each from a fresh copy of the bed.
    Stages are cached (``cache``: a folder, default :func:`cache_root`; ``refresh`` runs again): the bed by a hash of
    its input file and the LAMMPS release, each impact in the bed's folder by its own; a killed run resumes at the
    first impact without a result. A run estimated above ``budget`` seconds of wall time is refused before it
    starts. The result is the first impact's, with every point's summary in ``points``."""
    results, wall, cached = run_impacts(setup, impacts=impacts, processes=processes, budget=budget, cache=cache,
                                        refresh=refresh, progress=progress)
    points = tuple(
        (x, y, r.z_max, r.t_stop, r.peak_deceleration, r.rebound_speed)
        for (x, y), r in zip(impact_points(setup, impacts), results, strict=True)
    )
    return replace(results[0], points=points, wall_time=wall, cached=cached)


def run_impacts(setup: DemSetup, *, impacts: int = 1, processes: int = 1, budget: float = DEFAULT_BUDGET,
                cache: str | Path | None = None, refresh: bool = False,
                progress: Progress | None = None) -> tuple[list[DemResult], float, bool]:
    """The runs of :func:`run_dem`: every impact's result (in the order of its points), the wall time spent in this
    call [s], and whether everything came from the cache. ``progress`` is told each running stage's last step (the
    bed's relaxation has no planned count: None; an impact's is its planned steps, before any extension)."""

    def told(stage: str, planned: int | None):
        return None if progress is None else (lambda step: progress(stage, step, planned))

    for name, value in (("impacts", impacts), ("processes", processes)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise InputError(f"`{name}` must be a whole number >= 1, got {value!r}")
    if not budget > 0:
        raise InputError(f"`budget` must be a positive number of seconds, got {budget}")
    release = version()
    bed = bed_script(setup)
    folder = (Path(cache) if cache is not None else cache_root()) / stage_key(bed, release)
    scripts = [impact_script(setup, point) for point in impact_points(setup, impacts)]
    stages = [folder / f"impact-{stage_key(script, release)}" for script in scripts]
    missing = [stage for stage in stages if refresh or not (stage / "result.json").exists()]
    # the bed is needed only by an impact still to run: a cache whose impacts are all done (its restart files pruned
    # to carry it elsewhere) is read without relaxing the bed again
    fresh_bed = refresh or (bool(missing) and not (folder / "bed.restart").exists())
    estimate = setup.estimated_seconds(processes, bed=fresh_bed, impacts=len(missing))
    if estimate > budget:
        raise InputError(
            f"this run is estimated at {estimate:.3g} s of wall time on {processes} process(es) ({setup.grains:.3g} "
            f"grains x {setup.impact_steps:.3g} impact steps x {len(missing)} impact(s)"
            + (", and the relaxation" if fresh_bed else "") + f"); the budget is {budget:.3g} s: raise `budget`, "
            "give more `processes`, or a smaller scene"
        )
    folder.mkdir(parents=True, exist_ok=True)

    def make_bed():
        started = time.monotonic()
        _check_relaxed(run_stage(folder, bed, "bed", processes, told("bed", None)), folder)
        (folder / "bed.json").write_text(json.dumps({"wall_time": time.monotonic() - started}))

    if fresh_bed:
        fresh_bed = run_once(folder / "bed.lock", folder / "bed.restart", make_bed, refresh)
    grains = _grains(folder / "bed.log")
    results = []
    for number, (script, stage) in enumerate(zip(scripts, stages, strict=True), 1):
        done = stage / "result.json"

        def make_impact(stage=stage, script=script, done=done, number=number):
            started = time.monotonic()
            run_stage(stage, script, "impact", processes, told(f"impact {number} of {len(stages)}", setup.impact_steps))
            done.write_text(json.dumps({"wall_time": time.monotonic() - started, "lammps": release,
                                        "setup": setup.to_dict()}))

        ran = False
        if stage in missing:
            stage.mkdir(exist_ok=True)
            ran = run_once(stage / "lock", done, make_impact, refresh)
        wall = json.loads(done.read_text())["wall_time"]
        results.append(read_trace(stage / "trace.txt", setup, release, wall, grains, cached=not ran))
    bed_wall = json.loads((folder / "bed.json").read_text())["wall_time"] if (folder / "bed.json").exists() else 0.0
    wall = bed_wall * fresh_bed + sum(r.wall_time for r in results if not r.cached)
    return results, wall, not fresh_bed and all(r.cached for r in results)


def run_once(lock: Path, product: Path, make: Callable[[], None], refresh: bool = False) -> bool:
    """Make ``product`` with ``make()`` unless it exists, holding an exclusive lock on the file ``lock`` meanwhile:
    a second process asking for the same stage of one cache waits for the first and reads its product instead of
    running the stage again (two ``dem series`` on one cache once wrote one stage together). ``refresh`` makes it
    again whatever exists. Returns whether this call made it. The lock is POSIX ``flock``; where the platform has none,
    stages are not locked."""
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock
        fcntl = None
    with open(lock, "a") as handle:
        if fcntl is not None:
            fcntl.flock(handle, fcntl.LOCK_EX)  # released when the file is closed
        if product.exists() and not refresh:  # made while this process waited
            return False
        make()
        return True


def _check_relaxed(log: str, folder: Path) -> None:
    """:class:`TouchdownError` unless the bed's relaxation met its criterion, its surface is level and the probe was
    placed above it (the restart is removed then: a bed without its probe would run an impact of nothing and report a
    depth of 0, a heaped one a depth that is the heap's)."""
    number = r"([-+]?[0-9.]+(?:[eE][-+]?\d+)?)"  # the printed line, not the echoed command with its ${...}
    found = re.findall(rf"TOUCHDOWN relaxed chunks {number} energy_per_grain {number} criterion {number} "
                       rf"hottest_grain {number} limit {number}(?: fastest_fall {number} limit {number})?$", log, re.M)
    # each stage (pour, ease) must pass, on the mean and on the hottest grain; the pour also on the fastest fall
    failed = [match for match in found if not (float(match[1]) < float(match[2]) and float(match[3]) < float(match[4])
                                               and (not match[5] or float(match[5]) < float(match[6])))]
    if not found or failed:
        (folder / "bed.restart").unlink(missing_ok=True)
        energy, hottest, fall = (failed[0][1], failed[0][3], failed[0][5] or "-") if failed else ("unknown",) * 3
        raise TouchdownError(
            f"the bed did not relax: its kinetic energy per grain is {energy} J (at most {RELAX_ENERGY_SHARE:g} m g d), "
            f"its hottest grain's {hottest} J (at most {RELAX_HOTTEST_SHARE:g} m g d) and its fastest grain moves at "
            f"{fall} of its damped terminal speed (at most {RELAX_FALLING_SHARE:g}: none may still be falling) "
            f"after the most relaxation chunks allowed ({folder / 'bed.log'})"
        )
    # every bed.in prints it (a log without it is a bed from before the check, whose cache key is not today's)
    level = re.findall(rf"^TOUCHDOWN level high {number} low {number} limit {number}$", log, re.M)
    if level and float(level[-1][0]) - float(level[-1][1]) > float(level[-1][2]):
        (folder / "bed.restart").unlink(missing_ok=True)
        high, low, limit = (float(value) for value in level[-1])
        raise TouchdownError(
            f"the bed's surface is not level: the tops of its {LEVEL_COLUMNS} x {LEVEL_COLUMNS} columns span "
            f"{1e3 * (high - low):.3g} mm ({1e3 * low:.4g}-{1e3 * high:.4g} mm), more than {LEVEL_TOLERANCE:g} of its "
            f"largest grains ({1e3 * limit:.3g} mm; {folder / 'bed.log'}): the probe would strike a heap, not the bed"
        )
    placed = re.findall(r"^(\d+) atoms in group probe", log, re.M)
    if not placed or int(placed[-1]) != 1:
        (folder / "bed.restart").unlink(missing_ok=True)
        raise TouchdownError(
            f"the probe could not be placed above the bed ({placed[-1] if placed else 'no'} probe atoms created; "
            f"{folder / 'bed.log'}): its position lies outside the box"
        )


def _grains(log_path: Path) -> int:
    """The grain count of the bed: LAMMPS's first 'Created N atoms' line in the bed's log, less the fliers it
    deleted ('Deleted N atoms')."""
    text = log_path.read_text() if log_path.exists() else ""
    match = re.search(r"Created (\d+) atoms", text)
    deleted = sum(int(n) for n in re.findall(r"Deleted (\d+) atoms", text))
    return int(match.group(1)) - deleted if match else 0


def dem(scene, catalog, model, *, seed: int = 0, impacts: int = 1, processes: int = 1, budget: float = DEFAULT_BUDGET,
        cache: str | Path | None = None, refresh: bool = False, progress: Progress | None = None, incidence=None,
        **sizes) -> DemResult:
    """The discrete-element run of ``scene`` (a :class:`~touchdown.workflows.common.scene.Scene` with a catalogue
    regolith) on its regolith's bed: the law's prediction (``model``) sizes the box and the run, then
    :func:`run_dem` (``impacts`` points on one bed). ``sizes``: ``width_diameters``, ``depth_penetrations``, ``youngs_modulus``, ``impact_stops`` and ``similar`` of
    :func:`~touchdown.workflows.dem.setup.dem_setup`. ``incidence`` (an
    :class:`~touchdown.workflows.common.oblique.Incidence`; None: head-on) strikes the level bed at its angle; the
    tier has no slope (a tilted periodic bed is an infinite slope that flows past its angle of repose): a slope is an
    :class:`InputError`."""
    from ..predict import predict

    version()  # LAMMPS first: without it nothing else matters
    name = scene.labels.get("regolith")
    if name is None:
        raise InputError("touchdown dem needs a catalogue regolith (its grain size makes the bed): give `regolith`")
    angle = 0.0
    if incidence is not None:
        if incidence.slope != 0.0:
            raise InputError("touchdown dem strikes a level bed: a `slope` is not run (a tilted periodic bed is an "
                             "infinite slope, which flows past its angle of repose); give the incidence angle alone")
        angle = incidence.incidence_angle
    law = predict(scene, model, incidence=incidence) if angle else predict(scene, model)
    setup = dem_setup(scene, catalog.get("regolith", name), float(law.z_max.to_value("m")),
                      float(law.t_stop.to_value("s")), seed=seed, incidence_angle=angle, **sizes)
    return run_dem(setup, impacts=impacts, processes=processes, budget=budget, cache=cache, refresh=refresh,
                   progress=progress)
