"""`touchdown simulate`: synthetic telemetry of any scene predict accepts, in the format invert reads."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..api._common import SceneRequest
from ..api._predict import predict
from ..api._simulate import QUANTITIES, simulate
from ..files import check_target, write_text_atomically
from . import scene_options as so
from .app import app


@app.command("simulate")
@so.scene_options()
def simulate_command(
    scene: SceneRequest,
    quantity: Annotated[str, typer.Option(help="depth, velocity or acceleration.")] = "depth",
    accelerometer: Annotated[bool, typer.Option(help="Acceleration as an accelerometer reads it (a - g).")] = False,
    rate: Annotated[str, typer.Option(help="Sampling rate, e.g. '12 kHz' (bare: Hz).")] = "1000 Hz",
    noise: Annotated[str | None, typer.Option(help="One-sigma noise in the quantity's unit, e.g. '30 um'.")] = None,
    bias: Annotated[str | None, typer.Option(help="Constant offset in the quantity's unit.")] = None,
    pre_contact: Annotated[str, typer.Option(help="Free-fall record before contact, e.g. '5 ms' (bare: s).")] = "0 s",
    seed: Annotated[int | None, typer.Option(min=0, help="Seed of the noise.")] = None,
    restitution: Annotated[str | None, typer.Option(
        help="Record the rebound and the contacts after it: e_n, or a case of `touchdown catalog list restitution` "
             "(default: none, one contact to rest).")] = None,
    incidence_angle: Annotated[str | None, typer.Option(
        help="An oblique contact, as for predict ('30 deg'): the record is of its normal part (the depth along the "
             "surface normal).")] = None,
    slope: Annotated[str | None, typer.Option(help="The surface's slope, as for predict ('10 deg').")] = None,
    out: Annotated[Path | None, typer.Option(help="Write the CSV here (default: standard output).")] = None,
    force: Annotated[bool, typer.Option(help="Overwrite --out if it exists.")] = False,
    model: so.Model = None,
    gravity_model: so.GravityModel = None,
    gravity_exponent: so.GravityExponent = None,
    catalog: so.Catalogs = None,
):
    """Write synthetic probe telemetry (time and one recorded quantity) from the forward model."""
    if quantity not in QUANTITIES:
        raise typer.BadParameter(f"'{quantity}' is not one of {', '.join(QUANTITIES)}", param_hint="--quantity")
    if out is not None:
        check_target(out, force)
    truth = predict(**so.keywords(scene), restitution=restitution, incidence_angle=incidence_angle, slope=slope,
                    model=model, gravity_model=gravity_model, gravity_exponent=gravity_exponent, catalogs=catalog or [])
    record = simulate(truth, quantity, accelerometer=accelerometer, rate=rate, noise=noise, bias=bias,
                      pre_contact=pre_contact, seed=seed)
    text = record.table.to_csv(index=False)
    if out is None:
        typer.echo(text.rstrip("\n"))
    else:
        write_text_atomically(out, text, force)
        typer.echo(f"{len(record.table)} samples of {quantity} written to {out}")
