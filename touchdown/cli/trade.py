"""`touchdown trade`: a mission trade table over bodies, probes, regolith, gravity cases and contact speeds."""

from __future__ import annotations

import json
import os
import sys
from contextlib import nullcontext
from pathlib import Path
from typing import Annotated

import astropy.units as u
import typer

from ..catalogue import load_catalog
from ..physics.quantities import parse_quantity
from ..workflows.common.files import check_distinct, check_target, write_figure
from ..workflows.trade.run import MAX_EVALUATIONS, run_trade
from ..workflows.trade.study import build_grid, load_study
from ..workflows.trade.tables import FORMATS, table_format, write_table
from . import scene_options as so
from .app import app

Names = Annotated[str | None, typer.Option(help="Comma list of names, or 'all'.")]


def _progress_bar(total: int):
    """A rich progress bar on standard error for long interactive runs; None otherwise."""
    if total < 50_000 or not sys.stderr.isatty():
        return None
    from rich.console import Console
    from rich.progress import Progress

    return Progress(console=Console(stderr=True), transient=True)


@app.command("trade")
def trade_command(
    probe: Names = None,
    body: Annotated[
        str | None, typer.Option(help="Comma list, 'all', or 'home' (each probe's home body; the default).")
    ] = None,
    regolith: Annotated[
        str | None, typer.Option(help="Comma list, 'all', or 'home' (each body's regolith analogue; the default).")
    ] = None,
    speed: Annotated[
        str | None,
        typer.Option(
            help="Contact speeds: '0.05, 0.1 m/s', 'start:stop:num m/s' or 'log:start:stop:num m/s' "
            "(default: each probe's nominal speed)."
        ),
    ] = None,
    drop_height: Annotated[
        str | None, typer.Option(help="Drop heights instead of speeds, same forms: v0 = sqrt(v_sep^2 + 2 g h).")
    ] = None,
    separation_speed: Annotated[str | None, typer.Option(help="Separation speed v_sep with --drop-height.")] = None,
    gravity_case: Annotated[
        str | None, typer.Option(help="nominal, min, max (the body's gravity range), a comma list, or all.")
    ] = None,
    file: Annotated[
        Path | None, typer.Option("--file", help="Trade file (TOML) with the same keys; options override it.")
    ] = None,
    samples: Annotated[int | None, typer.Option(min=0, help="Monte Carlo draws per scene: 5/50/95 %.")] = None,
    seed: Annotated[int | None, typer.Option(min=0, help="Seed of the Monte Carlo draws (default 0).")] = None,
    max_depth: Annotated[str | None, typer.Option(help="Envelope: depth limit, e.g. '0.1 m'.")] = None,
    max_deceleration: Annotated[
        str | None, typer.Option(help="Envelope: peak-deceleration limit, e.g. '5 g0' or '40 m/s2'.")
    ] = None,
    percentile: Annotated[
        float | None, typer.Option(help="Envelope percentile of the Monte Carlo (default 95).")
    ] = None,
    envelope_resolution: Annotated[
        float | None,
        typer.Option(help="Envelope: relative step of the speed scan (default 0.01); narrower excursions may be missed."),
    ] = None,
    restitution: Annotated[
        str | None,
        typer.Option(help="Rebound after each contact: e_n ('0.33', '0.33 +- 0.1') or a case of `touchdown catalog "
                     "list restitution`; adds first exit, hop, settle time, contacts, escapes (escape probability "
                     "with --samples)."),
    ] = None,
    max_hop_time: Annotated[
        str | None, typer.Option(help="Envelope (with --restitution): the first hop's longest flight, e.g. '10 min'.")
    ] = None,
    no_escape: Annotated[
        bool, typer.Option("--no-escape", help="Envelope (with --restitution): the first exit below the escape speed.")
    ] = False,
    out: Annotated[Path | None, typer.Option(help="Write the table here (the envelope beside it).")] = None,
    fmt: Annotated[str | None, typer.Option("--format", help=f"Table format: {', '.join(FORMATS)}.")] = None,
    layout: Annotated[str, typer.Option(help="long (one row per scene) or wide (a pivot for people).")] = "long",
    value: Annotated[str, typer.Option(help="Quantity of the wide layout's cells.")] = "z_max",
    plot: Annotated[Path | None, typer.Option(help="Write a figure here (.png, .pdf, .svg).")] = None,
    force: Annotated[bool, typer.Option(help="Overwrite --out, its envelope file and --plot.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    chunk_size: Annotated[int | None, typer.Option(min=1, help="Rows per chunk (memory; not results).")] = None,
    workers: Annotated[
        int | None, typer.Option(min=1, help="Threads (or Dask workers) evaluating chunks (default: one per core).")
    ] = None,
    scheduler: Annotated[
        str | None, typer.Option(help="Dask backend: 'local' or a scheduler address (needs touchdown[dask]).")
    ] = None,
    max_evaluations: Annotated[
        float,
        typer.Option(help="Refuse a trade of more scene evaluations (rows x draws, envelope scan included)."),
    ] = MAX_EVALUATIONS,
    max_memory: Annotated[
        str, typer.Option(help="Refuse a trade whose estimated memory is larger, e.g. '8 GiB' (bare: bytes).")
    ] = "2 GiB",
    fidelity: Annotated[
        str,
        typer.Option(help="law (the drag law answers) or auto (also list the rows the law is not trusted on, with the "
                          "discrete-element run that would settle each and their total cost)."),
    ] = "law",
    model: so.Model = None,
    gravity_model: so.GravityModel = None,
    gravity_exponent: so.GravityExponent = None,
    catalog: so.Catalogs = None,
):
    """Trade table of predicted penetration over bodies x probes x regolith x speeds, with optional envelope."""
    if layout not in ("long", "wide"):
        raise typer.BadParameter(f"--layout must be long or wide, got '{layout}'")
    if fidelity not in ("law", "auto"):
        raise typer.BadParameter(f"'{fidelity}' is not one of law, auto (a trade lists the runs; touchdown dem or "
                                 "predict --fidelity dem makes one)", param_hint="--fidelity")
    catalogue = load_catalog(catalog or [])
    study = load_study(
        catalogue,
        file,
        probe=probe,
        body=body,
        regolith=regolith,
        speed=speed,
        drop_height=drop_height,
        separation_speed=separation_speed,
        gravity_case=gravity_case,
        samples=samples,
        seed=seed,
        max_depth=max_depth,
        max_deceleration=max_deceleration,
        percentile=percentile,
        envelope_resolution=envelope_resolution,
        restitution=restitution,
        max_hop_time=max_hop_time,
        no_escape=no_escape or None,
    )
    limits = bool(study.limits)
    beside = None if out is None else out.with_name(f"{out.stem}_envelope{out.suffix}")
    check_distinct(out=out, envelope=beside if limits else None, plot=plot, file=file)
    for target in (out, beside if limits else None, plot):  # refuse before any work, and before either file
        if target is not None:
            check_target(target, force)
    if out is not None:
        table_format(out, fmt)
    grid = build_grid(catalogue, study)
    # the rows stream to --out unless the whole table is needed in memory (wide layout, a figure, JSON)
    stream = out is not None and layout == "long" and plot is None and not as_json and fidelity == "law"
    constants = so.load_model_with(model, gravity_model, gravity_exponent)
    meta = {"touchdown": "trade", "model": constants.name, "samples": study.samples, "seed": study.seed}
    bar = _progress_bar(len(grid))
    with bar or nullcontext():
        task = bar.add_task("trade", total=len(grid)) if bar else None
        result = run_trade(
            grid,
            constants,
            chunk_size=chunk_size,
            workers=workers or os.cpu_count() or 1,
            scheduler=scheduler,
            progress=(lambda done, total: bar.update(task, completed=done)) if bar else None,
            out=out if stream else None,
            fmt=fmt,
            force=force,
            meta=meta,
            max_evaluations=max_evaluations,
            max_memory=parse_quantity(max_memory, u.byte, "--max-memory").to_value(u.byte),
        )
    if fidelity == "auto":
        from ..workflows.dem.fidelity import trade_fidelity

        result = trade_fidelity(result, catalogue, constants)
    if out is not None:
        rows = result.rows
        if not stream:
            table = result.wide(value) if layout == "wide" else result.table
            write_table(table, out, fmt, force=force, meta=meta)
            rows = len(table)
        typer.echo(f"{rows} rows written to {out} ({table_format(out, fmt)}, {layout})", err=True)
        if result.envelope is not None:
            write_table(result.envelope, beside, fmt, force=force, meta=meta)
            typer.echo(f"design envelope written to {beside}", err=True)
    if plot is not None:
        from ..plots.trade import plot_trade

        write_figure(plot_trade(result, study.max_depth, study.max_deceleration), plot, force)
    if as_json:
        typer.echo(json.dumps(result.to_dict(), indent=1))
    elif out is None:
        typer.echo(result.report() if layout == "long" else result.wide(value).to_string(index=False))
    else:
        for line in result._fidelity_lines() if result.fidelity is not None else []:
            typer.echo(line, err=True)
        for note in result.notes:
            typer.echo(f"note: {note}", err=True)
