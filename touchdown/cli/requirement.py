"""`touchdown requirement`: can a sensor tell the regolith's grain strength, and what sensor would."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from ..api._common import SceneRequest
from ..api._simulate import SENSORS, requirement
from ..files import check_target, write_figure
from . import scene_options as so
from .app import app


@app.command("requirement")
@so.scene_options()
def requirement_command(
    scene: SceneRequest,
    sensor: Annotated[str, typer.Option(help="camera (records depth) or accelerometer (acceleration).")] = "camera",
    rate: Annotated[str, typer.Option(help="Sampling rate, e.g. '12 kHz' (bare: Hz).")] = "1000 Hz",
    noise: Annotated[
        str | None, typer.Option(help="One-sigma white noise, e.g. '30 um' (camera) or '0.5 m/s2' (required).")
    ] = None,
    bias: Annotated[bool, typer.Option(help="The sensor has an unknown constant offset (fitted with d1 and k).")] = False,
    duration: Annotated[str | None, typer.Option(help="Record length after contact, e.g. '5 ms' (default: to the stop).")] = None,
    pre_contact: Annotated[
        str | None, typer.Option(help="Free fall recorded before contact, e.g. '3 ms' (default: 10 frames).")
    ] = None,
    target: Annotated[float, typer.Option(help="Y_g within this factor at 95 % (e.g. 2).")] = 2.0,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the model's Monte Carlo.")] = 0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    plot: Annotated[Path | None, typer.Option(help="Write a chart of the precision over rate and noise.")] = None,
    force: Annotated[bool, typer.Option(help="Overwrite --plot if it exists.")] = False,
    model: so.Model = None,
    gravity_model: so.GravityModel = None,
    gravity_exponent: so.GravityExponent = None,
    catalog: so.Catalogs = None,
):
    """Can this sensor tell the regolith's grain strength? Expected intervals and the sensor a target needs."""
    if sensor not in SENSORS:
        raise typer.BadParameter(f"'{sensor}' is not one of {', '.join(SENSORS)}", param_hint="--sensor")
    if noise is None:
        raise typer.BadParameter("give the sensor's one-sigma noise, e.g. '30 um'", param_hint="--noise")
    if plot is not None:
        check_target(plot, force)
    scene_keywords = so.keywords(scene)
    result = requirement(scene_keywords.pop("probe", None), **scene_keywords, sensor=sensor, rate=rate, noise=noise,
                         bias=bias, duration=duration, pre_contact=pre_contact, target=target, seed=seed, model=model,
                         gravity_model=gravity_model, gravity_exponent=gravity_exponent, catalogs=catalog or [])
    if plot is not None:
        from ..plots.requirement import plot_requirement

        write_figure(plot_requirement(result), plot, force)
    typer.echo(json.dumps(result.to_dict(), indent=2) if as_json else result.report())
