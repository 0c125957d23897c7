"""`touchdown dem`: a scene run in the discrete-element engine (LAMMPS), beside the drag law's prediction."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from ..api._common import SceneRequest
from ..api._dem import (
    DEFAULT_BUDGET,
    DEPTH_PENETRATIONS,
    SERIES_BUDGET,
    SERIES_DEPTH_PENETRATIONS,
    SERIES_GRAVITIES,
    SERIES_IMPACTS,
    SERIES_MAX_FROUDE,
    SERIES_SPEEDS,
    WIDTH_DIAMETERS,
    YOUNGS_MODULUS,
    dem,
    dem_series,
    series_table,
    traces_table,
)
from ..files import check_target, write_atomically, write_text_atomically
from . import scene_options as so
from .app import app

HELP = "Run the scene in the discrete-element engine (LAMMPS) beside the drag law: depth, stop, peak, rebound."
dem_app = typer.Typer(help=HELP)
app.add_typer(dem_app, name="dem")


@dem_app.callback(invoke_without_command=True)
@so.scene_options("probe", "mass", "diameter", "body", "gravity", "regolith", "friction", "bulk_density",
                  "contact_speed")
def dem_command(
    context: typer.Context,
    scene: SceneRequest,
    width: Annotated[float, typer.Option(help="Box width in probe diameters.")] = WIDTH_DIAMETERS,
    depth: Annotated[float, typer.Option(help="Bed depth in the law's predicted depths (plus one diameter).")] = DEPTH_PENETRATIONS,
    youngs_modulus: Annotated[str, typer.Option(
        help="Softened Young's modulus of the grains [Pa], or 'matched' (the checked stiffness number: E = 1.6e4 "
             "rho_s max(v0^2, g D_p)).")] = f"{YOUNGS_MODULUS:g}",
    similar: Annotated[bool | None, typer.Option(
        "--similar/--no-similar",
        help="Run a similar scene (the probe 6 grains across, the same Froude number, density ratio and friction) and "
             "scale back; default: where the scene's own bed would be too large.")] = None,
    incidence_angle: so.IncidenceAngle = None,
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
    """Run the scene in the discrete-element engine (LAMMPS) beside the drag law: depth, stop, peak, rebound.

    `touchdown dem series` runs the project's gravity series instead (its own options)."""
    if context.invoked_subcommand is not None:
        return
    if trace is not None:
        check_target(trace, force)
    with _Bar() as bar:
        result = dem(**so.keywords(scene), width=width, depth=depth, youngs_modulus=_modulus(youngs_modulus),
                     similar=similar, incidence_angle=incidence_angle, seed=seed, impacts=impacts, processes=np_, budget=budget, cache=cache,
                     refresh=refresh, progress=bar, model=model, catalogs=catalog or [])
    if trace is not None:
        record = result.record()
        rows = "\n".join(f"{t:.12g},{z:.12g}" for t, z in zip(record.time, record.values, strict=True))
        write_text_atomically(trace, "time [s],depth [m]\n" + rows + "\n", force)
    typer.echo(json.dumps(result.to_dict(), indent=2) if as_json else result.report())


class _Bar:
    """A rich progress bar on standard error while LAMMPS runs, one task per stage (the bed's relaxation has no
    planned step count: it pulses); nothing when standard error is not a terminal. Called as bar(stage, step,
    planned)."""

    def __init__(self):
        self.bar, self.tasks = None, {}

    def __enter__(self):
        return self

    def __call__(self, stage: str, step: int, planned: int | None) -> None:
        if not sys.stderr.isatty():
            return
        if self.bar is None:
            from rich.console import Console
            from rich.progress import Progress

            self.bar = Progress(console=Console(stderr=True), transient=True)
            self.bar.start()
        if stage not in self.tasks:
            self.tasks[stage] = self.bar.add_task(f"LAMMPS {stage}", total=planned)
        self.bar.update(self.tasks[stage], completed=step if planned is None else min(step, planned))

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.stop()


def _modulus(text: str) -> float | str:
    if text.strip() == "matched":
        return "matched"
    try:
        return float(text)
    except ValueError:
        raise typer.BadParameter(f"'{text}' is neither a number of Pa nor 'matched'", param_hint="--youngs-modulus") from None


def _numbers(text: str, name: str) -> tuple[float, ...]:
    try:
        values = tuple(float(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise typer.BadParameter(f"'{text}' is not a comma-separated list of numbers", param_hint=f"--{name}") from None
    if not values:
        raise typer.BadParameter("give at least one number", param_hint=f"--{name}")
    return values


@dem_app.command("series")
def series_command(
    regolith: Annotated[str, typer.Option(help="Catalogue regolith of the bed (it needs a grain size).")] = "glass_beads",
    gravities: Annotated[str, typer.Option(help="Gravities [m/s2], comma-separated.")] = ",".join(
        f"{g:g}" for g in SERIES_GRAVITIES),
    speeds: Annotated[str, typer.Option(help="Contact speeds [m/s], comma-separated.")] = ",".join(
        f"{v:g}" for v in SERIES_SPEEDS),
    impacts: Annotated[int, typer.Option(min=1, help="Impact points per scene.")] = SERIES_IMPACTS,
    max_froude: Annotated[float, typer.Option(help="Leave out the scenes above this Froude number (inf: none).")] = (
        SERIES_MAX_FROUDE),
    depth: Annotated[float, typer.Option(help="Bed depth in the law's predicted depths (plus one probe diameter); "
                                         "deepen it for a bed softer than the law.")] = SERIES_DEPTH_PENETRATIONS,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the beds' grains.")] = 0,
    np_: Annotated[int, typer.Option("--np", min=1, help="MPI processes (mpirun -np N).")] = 1,
    budget: Annotated[float, typer.Option(help="Refuse a series estimated above this wall time [s].")] = SERIES_BUDGET,
    cache: Annotated[Path | None, typer.Option(help="Folder of cached runs (default: ~/.cache/touchdown/dem).")] = None,
    refresh: Annotated[bool, typer.Option(help="Run again, ignoring cached results.")] = False,
    out: Annotated[Path | None, typer.Option(help="Write the series table (ECSV) here.")] = None,
    traces: Annotated[Path | None, typer.Option(help="Write the probe's traces (ECSV) here.")] = None,
    force: Annotated[bool, typer.Option(help="Overwrite --out and --traces if they exist.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    model: so.Model = None,
    catalog: so.Catalogs = None,
):
    """Run the project's discrete-element gravity series: a steel sphere into one regolith at each gravity and
    speed, several points each, the law's d1 and k fitted to every trace (the calibration set of the low-gravity
    law)."""
    for target in (out, traces):
        if target is not None:
            check_target(target, force)
    series = dem_series(regolith, gravities=_numbers(gravities, "gravities"), speeds=_numbers(speeds, "speeds"),
                        impacts=impacts, max_froude=max_froude, depth=depth, seed=seed, processes=np_, budget=budget, cache=cache,
                        refresh=refresh, progress=lambda line: typer.echo(line, err=True), model=model,
                        catalogs=catalog or [])
    for target, table in ((out, series_table), (traces, traces_table)):
        if target is not None:
            write_atomically(target, lambda path, table=table(series): table.write(path, format="ascii.ecsv",
                                                                               overwrite=True), force)
    typer.echo(json.dumps(series.to_dict(), indent=2, default=str) if as_json else series.report())
