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
    force: Annotated[bool, typer.Option(help="Overwrite the files of an earlier run in --out.")] = False,
):
    """Benchmark the forward methods (kernel, naive closed form, brentq, solve_ivp) and the inverse fits."""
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
    write_text_atomically(out / "bench.md", text, force)
    typer.echo(text)
