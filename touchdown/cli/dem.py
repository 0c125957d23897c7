"""`touchdown dem`: a scene run in the discrete-element engine (LAMMPS), beside the drag law's prediction."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from ..catalogue import load_catalog
from ..workflows.common.files import check_target, write_text_atomically
from ..workflows.common.scene import SceneRequest, build_scene
from ..workflows.dem import dem
from ..workflows.dem.run import DEFAULT_BUDGET
from ..workflows.dem.setup import DEPTH_PENETRATIONS, WIDTH_DIAMETERS, YOUNGS_MODULUS
from . import scene_options as so
from .app import app


@app.command("dem")
@so.scene_options("probe", "mass", "diameter", "body", "gravity", "regolith", "friction", "bulk_density",
                  "contact_speed")
def dem_command(
    scene: SceneRequest,
    width: Annotated[float, typer.Option(help="Box width in probe diameters.")] = WIDTH_DIAMETERS,
    depth: Annotated[float, typer.Option(help="Bed depth in the law's predicted depths (plus one diameter).")] = DEPTH_PENETRATIONS,
    youngs_modulus: Annotated[float, typer.Option(help="Softened Young's modulus of the grains [Pa].")] = YOUNGS_MODULUS,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the bed's grains.")] = 0,
    impacts: Annotated[int, typer.Option(min=1, help="Impact points on one bed (their scatter is reported).")] = 1,
    np_: Annotated[int, typer.Option("--np", min=1, help="MPI processes (mpirun -np N).")] = 1,
    budget: Annotated[float, typer.Option(help="Refuse a run estimated above this wall time [s].")] = DEFAULT_BUDGET,
    cache: Annotated[Path | None, typer.Option(help="Folder of cached runs (default: ~/.cache/touchdown/dem).")] = None,
    refresh: Annotated[bool, typer.Option(help="Run again, ignoring a cached result.")] = False,
    trace: Annotated[Path | None, typer.Option(help="Write the probe's trace as a depth record (CSV) here.")] = None,
    force: Annotated[bool, typer.Option(help="Overwrite --trace if it exists.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    model: so.Model = None,
    catalog: so.Catalogs = None,
):
    """Run the scene in the discrete-element engine (LAMMPS) beside the drag law: depth, stop, peak, rebound."""
    if trace is not None:
        check_target(trace, force)
    constants = so.load_model_with(model, None, None)
    catalogue = load_catalog(catalog or [])
    result = dem(build_scene(catalogue, scene), catalogue, constants, seed=seed,
                 impacts=impacts, processes=np_, budget=budget, cache=cache, refresh=refresh, width_diameters=width,
                 depth_penetrations=depth, youngs_modulus=youngs_modulus)
    if trace is not None:
        record = result.record()
        rows = "\n".join(f"{t:.12g},{z:.12g}" for t, z in zip(record.time, record.values, strict=True))
        write_text_atomically(trace, "time [s],depth [m]\n" + rows + "\n", force)
    typer.echo(json.dumps(result.to_dict(), indent=2) if as_json else result.report())
