"""Run a discrete-element scene: its setup from the law's prediction, the cost refused above a budget, the two LAMMPS
stages cached by a hash of their inputs and the LAMMPS release (a killed run resumes after the relaxed bed)."""

from __future__ import annotations

import hashlib
import json
import os
import re
import time
from pathlib import Path

from ...exceptions import InputError, TouchdownError
from .lammps import bed_script, impact_script, run_stage, version
from .result import DemResult, read_trace
from .setup import RELAX_ENERGY_SHARE, DemSetup, dem_setup

#: Most wall time [s] a run may be estimated to take unless a budget is given (a quarter of an hour).
DEFAULT_BUDGET = 900.0


def cache_root() -> Path:
    """Where runs are kept: $TOUCHDOWN_CACHE, else $XDG_CACHE_HOME/touchdown, else ~/.cache/touchdown; 'dem' in it."""
    base = os.environ.get("TOUCHDOWN_CACHE") or Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "touchdown"
    return Path(base) / "dem"


def run_key(setup: DemSetup, lammps_version: str) -> str:
    """The cache key of a run: a hash of its two input files and the LAMMPS release."""
    text = bed_script(setup) + impact_script(setup) + lammps_version
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def run_dem(setup: DemSetup, *, processes: int = 1, budget: float = DEFAULT_BUDGET, cache: str | Path | None = None,
            refresh: bool = False) -> DemResult:
    """Run ``setup`` in LAMMPS on ``processes`` MPI ranks, or take its result from the cache (``cache``: a folder,
    default :func:`cache_root`; ``refresh`` runs again). A run estimated above ``budget`` seconds of wall time is
    refused before it starts; the relaxed bed is kept, so a killed run resumes with the impact."""
    if not (isinstance(processes, int) and processes >= 1):
        raise InputError(f"`processes` must be a whole number >= 1, got {processes!r}")
    if not budget > 0:
        raise InputError(f"`budget` must be a positive number of seconds, got {budget}")
    release = version()
    folder = Path(cache) if cache is not None else cache_root()
    folder = folder / run_key(setup, release)
    estimate = setup.estimated_seconds(processes)
    done = folder / "result.json"
    if done.exists() and not refresh:
        meta = json.loads(done.read_text())
        return read_trace(folder / "trace.txt", setup, release, meta["wall_time"], meta["grains"], cached=True)
    if estimate > budget:
        raise InputError(
            f"this run is estimated at {estimate:.3g} s of wall time on {processes} process(es) ({setup.grains:.3g} "
            f"grains x {setup.impact_steps:.3g} impact steps, and the relaxation); the budget is {budget:.3g} s: "
            "raise `budget`, give more `processes`, or a smaller scene"
        )
    folder.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    if refresh or not (folder / "bed.restart").exists():
        log = run_stage(folder, bed_script(setup), "bed", processes)
        _check_relaxed(log, folder)
    run_stage(folder, impact_script(setup), "impact", processes)
    grains = _grains(folder / "bed.log")
    wall = time.monotonic() - started
    result = read_trace(folder / "trace.txt", setup, release, wall, grains)
    done.write_text(json.dumps({"wall_time": wall, "grains": grains, "lammps": release, "setup": setup.to_dict()}))
    return result


def _check_relaxed(log: str, folder: Path) -> None:
    """:class:`TouchdownError` unless the bed's relaxation met its criterion (the restart is removed then)."""
    number = r"([-+]?[0-9.]+(?:[eE][-+]?\d+)?)"  # the printed line, not the echoed command with its ${...}
    found = re.findall(rf"TOUCHDOWN relaxed chunks (\d+) energy_per_grain {number} criterion {number}", log)
    match = found[-1] if found else None
    if match is None or not float(match[1]) < float(match[2]):
        (folder / "bed.restart").unlink(missing_ok=True)
        energy = "unknown" if match is None else match[1]
        raise TouchdownError(
            f"the bed did not relax: its kinetic energy per grain is {energy} J, above {RELAX_ENERGY_SHARE:g} m g d "
            f"after the most relaxation chunks allowed ({folder / 'bed.log'})"
        )


def _grains(log_path: Path) -> int:
    """The grain count LAMMPS created (its 'Created N atoms' line in the bed's log)."""
    text = log_path.read_text() if log_path.exists() else ""
    match = re.search(r"Created (\d+) atoms", text)
    return int(match.group(1)) if match else 0


def dem(scene, catalog, model, *, seed: int = 0, processes: int = 1, budget: float = DEFAULT_BUDGET,
        cache: str | Path | None = None, refresh: bool = False, **sizes) -> DemResult:
    """The discrete-element run of ``scene`` (a :class:`~touchdown.workflows.common.scene.Scene` with a catalogue
    regolith) on its regolith's bed: the law's prediction (``model``) sizes the box and the run, then
    :func:`run_dem`. ``sizes``: ``width_diameters``, ``depth_penetrations`` and ``youngs_modulus`` of
    :func:`~touchdown.workflows.dem.setup.dem_setup`."""
    from ..predict import predict

    version()  # LAMMPS first: without it nothing else matters
    name = scene.labels.get("regolith")
    if name is None:
        raise InputError("touchdown dem needs a catalogue regolith (its grain size makes the bed): give `regolith`")
    law = predict(scene, model)
    setup = dem_setup(scene, catalog.get("regolith", name), float(law.z_max.to_value("m")),
                      float(law.t_stop.to_value("s")), seed=seed, **sizes)
    return run_dem(setup, processes=processes, budget=budget, cache=cache, refresh=refresh)
