"""`touchdown calibrate`: refit the model constants from laboratory drops and write a model file."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from ..catalogue import load_catalog
from ..physics import load_model
from ..workflows.calibrate.calibration import calibrate
from ..workflows.calibrate.experiments import load_experiments
from ..workflows.common.files import check_distinct, check_target, write_text_atomically
from .app import app


@app.command("calibrate")
def calibrate_command(
    data: Annotated[
        Path | None,
        typer.Argument(
            help="Drop table (ECSV like catalogs/experiments/okubo2022_table2.ecsv); default: the seed's Table 2."
        ),
    ] = None,
    out: Annotated[
        Path | None, typer.Option(help="Write the refitted model-constants TOML here (use with predict --model).")
    ] = None,
    bootstrap: Annotated[
        int, typer.Option(min=0, help="Bootstrap resamples for the intervals (0: none; else at least 20).")
    ] = 1000,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the bootstrap.")] = 0,
    fracture_below: Annotated[
        float, typer.Option(help="Rows with Pi' below this are fitted with the fracture law.")
    ] = 1.0,
    force: Annotated[bool, typer.Option(help="Overwrite --out if it exists.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    model: Annotated[Path | None, typer.Option(help="Model file supplying p_ref and the domain factor.")] = None,
    catalog: Annotated[
        list[Path] | None, typer.Option("--catalog", help="Extra ECSV catalogue with the targets' grains (repeatable).")
    ] = None,
):
    """Refit C, alpha, the rigid plateau R and the d1 factor; bootstrap intervals; leave-one-material-out score."""
    check_distinct(data=data, out=out, model=model)
    if out is not None:
        check_target(out, force)  # before the fit, which takes seconds
    result = calibrate(
        load_experiments(load_catalog(catalog or []), data),
        load_model(model),
        bootstrap=bootstrap,
        seed=seed,
        fracture_below=fracture_below,
    )
    if out is not None:
        write_text_atomically(out, result.to_toml(), force)
    typer.echo(json.dumps(result.to_dict(), indent=2) if as_json else result.report())
