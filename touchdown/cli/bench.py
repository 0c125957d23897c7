"""`touchdown bench`: speed against accuracy of the forward and inverse methods, with charts."""

from __future__ import annotations

import os
import platform
from pathlib import Path
from typing import Annotated

import typer

from ..plots.bench import FIGURES, plot_bench
from ..workflows.bench.suite import run
from ..workflows.common.files import check_folder_target, write_figure, write_text_atomically
from .app import app


@app.command("bench")
def bench_command(
    quick: Annotated[bool, typer.Option(help="Small samples: finishes within about a minute (run by CI).")] = False,
    out: Annotated[Path, typer.Option(help="Directory for bench.md and the charts.")] = Path("bench"),
    seed: Annotated[int, typer.Option(min=0, help="Seed of the scenes and records.")] = 0,
    throughput: Annotated[
        bool, typer.Option(help="Add the throughput section: 10^6 mission-like scenes against solve_ivp, an inversion.")
    ] = False,
    trade: Annotated[
        bool, typer.Option(help="With --throughput: add the trade-table and streaming benchmarks (about 4 min).")
    ] = False,
    force: Annotated[bool, typer.Option(help="Overwrite the files of an earlier run in --out.")] = False,
):
    """Benchmark the forward methods (kernel, naive closed form, brentq, solve_ivp) and the inverse fits."""
    if trade and not throughput:
        raise typer.BadParameter("--trade is part of the throughput section: give --throughput too", param_hint="--trade")
    check_folder_target(out, (*FIGURES, "bench.md"), force)
    try:
        result = run(quick=quick, seed=seed)
    except ModuleNotFoundError as exc:
        raise typer.BadParameter(f"touchdown bench needs {exc.name} (pip install 'touchdown[test]')") from None
    out.mkdir(exist_ok=True)
    paths = [write_figure(figure, out / name, force) for name, figure in plot_bench(result).items()]
    machine = f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    text = (
        f"# touchdown bench{' (quick)' if quick else ''}\n\nMeasured in one run on {machine}; ratios are the "
        f"figures to compare.\n\n{result.markdown()}\n\n" + "".join(f"![{p.stem}]({p.name})\n" for p in paths)
    )
    if throughput:
        from ..workflows.bench.throughput import throughput as measure

        text += "\n## Throughput\n\n" + measure(trade=trade) + "\n"
    write_text_atomically(out / "bench.md", text, force)
    typer.echo(text)
