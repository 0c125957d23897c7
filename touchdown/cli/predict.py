"""`touchdown predict`: one scene, or a batch of scenarios from a CSV file."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from ..api._common import SceneRequest
from ..api._predict import predict, predict_batch
from ..files import check_distinct, check_target, write_figure, write_text_atomically
from . import scene_options as so
from .app import app


@app.command("predict")
@so.scene_options()
def predict_command(
    scene: SceneRequest,
    samples: Annotated[int, typer.Option(min=0, help="Monte Carlo draws over the uncertainties (0: none).")] = 0,
    seed: Annotated[int | None, typer.Option(min=0, help="Seed of the Monte Carlo draws.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON (SI values with units).")] = False,
    plot: Annotated[
        Path | None, typer.Option(help="Write a figure of z(t), v(z), a(t) to this file (.png, .pdf, .svg).")
    ] = None,
    trajectory: Annotated[
        Path | None, typer.Option(help="Write the trajectory (time, depth, velocity, acceleration) as CSV here.")
    ] = None,
    until: Annotated[
        str | None,
        typer.Option(help="Also give the depth, speed and deceleration this long after contact, e.g. '6 s' (bare: s): "
                     "where the contact was cut before the stop."),
    ] = None,
    restitution: Annotated[
        str | None,
        typer.Option(help="Rebound after the stop: e_n as '0.33' or '0.33 +- 0.05', a case of `touchdown catalog "
                     "list restitution`, or 'dem' (the scene's discrete-element run's own rebound: runs LAMMPS, "
                     "cached) (default: none, the seed's law)."),
    ] = None,
    hops: Annotated[bool, typer.Option("--hops", help="List every contact of the rebound sequence.")] = False,
    incidence_angle: so.IncidenceAngle = None,
    slope: so.Slope = None,
    fidelity: Annotated[
        str,
        typer.Option(help="Which model answers: law (the drag law), auto (the law, and where it is not trusted the "
                     "discrete-element run that would settle it, with its cost) or dem (make that run)."),
    ] = "law",
    model: so.Model = None,
    gravity_model: so.GravityModel = None,
    gravity_exponent: so.GravityExponent = None,
    catalog: so.Catalogs = None,
    scenarios: Annotated[
        Path | None, typer.Option(help="Batch: CSV of scenarios with 'name [unit]' headers (see docs/usage.md).")
    ] = None,
    out: Annotated[
        Path | None, typer.Option(help="Batch: write the results CSV here (default: standard output).")
    ] = None,
    force: Annotated[bool, typer.Option(help="Overwrite --plot, --trajectory or --out if they exist.")] = False,
):
    """Predict how a probe penetrates a body's surface (with no options: MASCOT on Ryugu)."""
    check_distinct(plot=plot, trajectory=trajectory, out=out, scenarios=scenarios)
    for target in (plot, trajectory, out):  # refuse before any work
        if target is not None:
            check_target(target, force)
    if scenarios is not None:
        given = {so.SCENE_OPTIONS[name][0]: getattr(scene, name) for name in so.SCENE_OPTIONS} | {
            "--seed": seed,
            "--plot": plot,
            "--trajectory": trajectory,
            "--samples": samples or None,
            "--json": as_json or None,
            "--until": until,
            "--restitution": restitution,
            "--hops": hops or None,
            "--incidence-angle": incidence_angle,
            "--slope": slope,
            "--fidelity": None if fidelity == "law" else fidelity,
        }
        ignored = [flag for flag, value in given.items() if value is not None]
        if ignored:
            raise typer.BadParameter(
                f"{', '.join(ignored)} cannot be used with --scenarios: every scene comes from the file's columns "
                "(the results are CSV; only --model, --catalog and --out apply)",
                param_hint="--scenarios",
            )
        batch = predict_batch(scenarios, model=model, gravity_model=gravity_model, gravity_exponent=gravity_exponent,
                              bulk_strength=scene.bulk_strength, catalogs=catalog or ())
        for problem in batch.problems:
            typer.echo(f"touchdown: warning: {scenarios}: {problem} (row flagged, not computed)", err=True)
        if out is None:
            typer.echo(batch.to_csv().rstrip("\n"))
        else:
            write_text_atomically(out, batch.to_csv(), force)
            typer.echo(f"{len(batch.table)} scenarios written to {out} ({len(batch.problems)} bad cell(s))")
        return
    if out is not None:
        raise typer.BadParameter(
            "--out is the output of --scenarios (batch); for one scene use --trajectory or --plot", param_hint="--out"
        )
    if hops and restitution is None:
        raise typer.BadParameter("--hops lists the contacts of a rebound: give --restitution", param_hint="--hops")
    if fidelity not in ("law", "auto", "dem"):
        raise typer.BadParameter(f"'{fidelity}' is not one of law, auto, dem", param_hint="--fidelity")
    result = predict(**so.keywords(scene), samples=samples, seed=seed, until=until, restitution=restitution,
                     incidence_angle=incidence_angle, slope=slope, fidelity=fidelity, model=model,
                     gravity_model=gravity_model, gravity_exponent=gravity_exponent, catalogs=catalog or [])
    if plot is not None:
        from ..plots import plot_prediction

        write_figure(plot_prediction(result), plot, force)
    if trajectory is not None:
        write_text_atomically(trajectory, result.trajectory_table().to_csv(index=False), force)
    typer.echo(json.dumps(result.to_dict(), indent=2) if as_json else result.report())
    if hops and not as_json and result.hops is not None:
        typer.echo(result.hops_table())
