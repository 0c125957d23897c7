"""`touchdown predict`: one scene, or a batch of scenarios from a CSV file."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import astropy.units as u
import typer

from ..catalogue import load_catalog
from ..physics import load_model
from ..workflows import build_scene, predict, predict_scenarios, read_scenarios
from .app import app
from .quantities import parse_number, parse_quantity

_ACCEL = u.m / u.s**2


@app.command("predict")
def predict_command(
    body: Annotated[str | None, typer.Option(help="Body name (default: the probe's home body).")] = None,
    gravity: Annotated[
        str | None, typer.Option(help="Surface gravity, e.g. '1.2e-4 m/s2' or '0.38 g0' (bare: m/s2).")
    ] = None,
    probe: Annotated[str | None, typer.Option(help="Probe name (default: mascot).")] = None,
    mass: Annotated[str | None, typer.Option(help="Probe mass, e.g. '10 kg' (bare: kg).")] = None,
    diameter: Annotated[str | None, typer.Option(help="Contact diameter, e.g. '32.5 cm' (bare: m).")] = None,
    regolith: Annotated[str | None, typer.Option(help="Regolith name (default: the body's analogue).")] = None,
    friction: Annotated[str | None, typer.Option(help="Friction coefficient mu (dimensionless).")] = None,
    bulk_density: Annotated[str | None, typer.Option(help="Bulk density, e.g. '1.5 g/cm3' (bare: kg/m3).")] = None,
    grain_strength: Annotated[str | None, typer.Option(help="Grain strength Y_g, e.g. '240 kPa' (bare: Pa).")] = None,
    speed: Annotated[
        str | None, typer.Option(help="Contact speed, e.g. '0.11 m/s' (bare: m/s; default: the probe's nominal).")
    ] = None,
    d1: Annotated[str | None, typer.Option(help="Override the inertial drag length d1 (bare: m).")] = None,
    k: Annotated[str | None, typer.Option(help="Override the depth-drag coefficient k (bare: kg/s2).")] = None,
    samples: Annotated[int, typer.Option(min=0, help="Monte Carlo draws over the uncertainties (0: none).")] = 0,
    seed: Annotated[int | None, typer.Option(help="Seed of the Monte Carlo draws.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON (SI values with units).")] = False,
    plot: Annotated[
        Path | None, typer.Option(help="Write a figure of z(t), v(z), a(t) to this file (.png, .pdf, .svg).")
    ] = None,
    trajectory: Annotated[
        Path | None, typer.Option(help="Write the trajectory (time, depth, velocity, acceleration) as CSV here.")
    ] = None,
    model: Annotated[
        Path | None, typer.Option(help="Model-constants TOML file (default: the shipped okubo2022.toml).")
    ] = None,
    catalog: Annotated[list[Path] | None, typer.Option("--catalog", help="Extra ECSV catalogue (repeatable).")] = None,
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
    scene = build_scene(
        load_catalog(catalog or []),
        probe=probe,
        body=body,
        regolith=regolith,
        gravity=parse_quantity(gravity, _ACCEL, "--gravity"),
        mass=parse_quantity(mass, u.kg, "--mass"),
        diameter=parse_quantity(diameter, u.m, "--diameter"),
        friction=parse_number(friction, "--friction"),
        bulk_density=parse_quantity(bulk_density, u.kg / u.m**3, "--bulk-density"),
        grain_strength=parse_quantity(grain_strength, u.Pa, "--grain-strength"),
        contact_speed=parse_quantity(speed, u.m / u.s, "--speed"),
        d1=parse_quantity(d1, u.m, "--d1"),
        k=parse_quantity(k, u.kg / u.s**2, "--k"),
    )
    result = predict(scene, load_model(model), samples=samples, seed=seed)
    if plot is not None:
        from ..plots import plot_prediction

        plot_prediction(result, plot)
    if trajectory is not None:
        result.trajectory_table().to_csv(trajectory, index=False)
    typer.echo(json.dumps(result.to_dict(), indent=2) if as_json else result.report())
