"""`touchdown predict`: one scene, or a batch of scenarios from a CSV file."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from ..physics import load_model
from ..workflows import predict, predict_scenarios, read_scenarios
from . import scene_options as so
from .app import app


@app.command("predict")
def predict_command(
    body: so.Body = None,
    gravity: so.Gravity = None,
    probe: so.Probe = None,
    mass: so.Mass = None,
    diameter: so.Diameter = None,
    regolith: so.Regolith = None,
    friction: so.Friction = None,
    bulk_density: so.BulkDensity = None,
    grain_strength: so.GrainStrength = None,
    speed: so.Speed = None,
    d1: so.D1 = None,
    k: so.K = None,
    samples: Annotated[int, typer.Option(min=0, help="Monte Carlo draws over the uncertainties (0: none).")] = 0,
    seed: Annotated[int | None, typer.Option(help="Seed of the Monte Carlo draws.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON (SI values with units).")] = False,
    plot: Annotated[
        Path | None, typer.Option(help="Write a figure of z(t), v(z), a(t) to this file (.png, .pdf, .svg).")
    ] = None,
    trajectory: Annotated[
        Path | None, typer.Option(help="Write the trajectory (time, depth, velocity, acceleration) as CSV here.")
    ] = None,
    model: so.Model = None,
    catalog: so.Catalogs = None,
    scenarios: Annotated[
        Path | None, typer.Option(help="Batch: CSV of scenarios with 'name [unit]' headers (see docs/usage.md).")
    ] = None,
    out: Annotated[
        Path | None, typer.Option(help="Batch: write the results CSV here (default: standard output).")
    ] = None,
):
    """Predict how a probe penetrates a body's surface (with no options: MASCOT on Ryugu)."""
    if scenarios is not None:
        batch = predict_scenarios(read_scenarios(scenarios), load_model(model), source=str(scenarios))
        for problem in batch.problems:
            typer.echo(f"touchdown: warning: {scenarios}: {problem} (row flagged, not computed)", err=True)
        text = batch.to_csv(out)
        if out is None:
            typer.echo(text.rstrip("\n"))
        else:
            typer.echo(f"{len(batch.table)} scenarios written to {out} ({len(batch.problems)} bad cell(s))")
        return
    scene = so.scene_from_options(
        catalog,
        body=body,
        gravity=gravity,
        probe=probe,
        mass=mass,
        diameter=diameter,
        regolith=regolith,
        friction=friction,
        bulk_density=bulk_density,
        grain_strength=grain_strength,
        speed=speed,
        d1=d1,
        k=k,
    )
    result = predict(scene, load_model(model), samples=samples, seed=seed)
    if plot is not None:
        from ..plots import plot_prediction

        plot_prediction(result, plot)
    if trajectory is not None:
        result.trajectory_table().to_csv(trajectory, index=False)
    typer.echo(json.dumps(result.to_dict(), indent=2) if as_json else result.report())
