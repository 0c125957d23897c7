"""`touchdown trade`: a mission trade table over bodies, probes, regolith, gravity cases and contact speeds."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Annotated

import typer

from ..api._trade import FORMATS, MAX_EVALUATIONS, table_format, trade
from ..files import check_distinct, check_target, write_figure
from . import scene_options as so
from .app import app

Names = Annotated[str | None, typer.Option(help="Comma list of names, or 'all'.")]


class _Progress:
    """A rich progress bar on standard error for long interactive trades (50,000 rows or more), made on the first
    report of the trade's progress; nothing for short trades or pipes. Called as progress(done_rows, total_rows)."""

    def __init__(self):
        self.bar = self.task = None

    def __enter__(self):
        return self

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None and total >= 50_000 and sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import Progress

            self.bar = Progress(console=Console(stderr=True), transient=True)
            self.bar.start()
            self.task = self.bar.add_task("trade", total=total)
        if self.bar is not None:
            self.bar.update(self.task, completed=done)

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.stop()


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
    incidence_angle: so.IncidenceAngle = None,
    slope: so.Slope = None,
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
    check_distinct(out=out, plot=plot, file=file)
    if plot is not None:  # refuse before any work (the trade checks --out and its envelope file)
        check_target(plot, force)
    with _Progress() as progress:
        # the rows stream to --out unless the whole table is needed in memory (a figure, JSON)
        result = trade(
            probe, body, regolith, gravity_case=gravity_case, samples=samples, seed=seed, percentile=percentile,
            envelope_resolution=envelope_resolution, speed=speed, drop_height=drop_height,
            separation_speed=separation_speed, max_depth=max_depth, max_deceleration=max_deceleration,
            restitution=restitution, max_hop_time=max_hop_time, incidence_angle=incidence_angle, slope=slope,
            no_escape=no_escape, file=file, out=out, fmt=fmt, layout=layout, value=value,
            stream=False if plot is not None or as_json else None, force=force, chunk_size=chunk_size,
            workers=workers or os.cpu_count() or 1, scheduler=scheduler, progress=progress,
            max_evaluations=max_evaluations, max_memory=max_memory, fidelity=fidelity, model=model,
            gravity_model=gravity_model, gravity_exponent=gravity_exponent, catalogs=catalog or [],
        )
    if out is not None:
        rows = len(result.wide(value)) if layout == "wide" else result.rows
        typer.echo(f"{rows} rows written to {out} ({table_format(out, fmt)}, {layout})", err=True)
        if result.envelope is not None:
            typer.echo(f"design envelope written to {out.with_name(f'{out.stem}_envelope{out.suffix}')}", err=True)
    if plot is not None:
        from ..plots.trade import plot_trade

        write_figure(plot_trade(result), plot, force)
    if as_json:
        typer.echo(json.dumps(result.to_dict(), indent=1))
    elif out is None:
        typer.echo(result.report() if layout == "long" else result.wide(value).to_string(index=False))
    else:
        for line in result._fidelity_lines() if result.fidelity is not None else []:
            typer.echo(line, err=True)
        for note in result.notes:
            typer.echo(f"note: {note}", err=True)
