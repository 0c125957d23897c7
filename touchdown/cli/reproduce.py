"""`touchdown reproduce`: the seed's Figures 5, 7, 8 and a predicted-against-measured table, regenerated."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from ..catalogue import load_catalog
from ..physics import load_model
from ..plots.reproduce import plot_reproduction
from ..workflows.reproduce import reproduce
from .app import app


@app.command("reproduce")
def reproduce_command(
    out: Annotated[Path, typer.Option(help="Directory for the figures, table.md and table.csv.")] = Path("reproduce"),
    bootstrap: Annotated[int, typer.Option(min=0, help="Bootstrap resamples of the refit.")] = 1000,
    seed: Annotated[int, typer.Option(help="Seed of the bootstrap.")] = 0,
    model: Annotated[Path | None, typer.Option(help="Model-constants file (default: the shipped one).")] = None,
):
    """Regenerate the seed's Figures 5, 7 and 8 and the z_max comparison of every Table 2 row."""
    result = reproduce(load_catalog(), load_model(model), bootstrap=bootstrap, seed=seed)
    paths = plot_reproduction(result, out)
    (out / "table.md").write_text(result.markdown() + "\n")
    result.table.to_csv(out / "table.csv", index=False)
    typer.echo(
        json.dumps(
            {
                "summary": result.summary(),
                "calibration": result.calibration.to_dict(),
                "files": [str(p) for p in paths] + [str(out / "table.md"), str(out / "table.csv")],
            },
            indent=2,
        )
    )
