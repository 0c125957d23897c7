"""The scene options, declared once for every command that takes a scene (predict, simulate, invert), and the
options those commands share besides (model file, extra catalogues)."""

from __future__ import annotations

import functools
import inspect
from dataclasses import fields
from pathlib import Path
from typing import Annotated

import typer

from ..api._common import SCENE_NAMES, SCENE_QUANTITIES, SceneRequest

#: Each field of :class:`~touchdown.workflows.common.scene.SceneRequest`: its flag and help (the scene's field table).
SCENE_OPTIONS = {name: SCENE_NAMES.get(name) or (SCENE_QUANTITIES[name].flag, SCENE_QUANTITIES[name].help)
                 for name in (f.name for f in fields(SceneRequest))}

Model = Annotated[Path | None, typer.Option(help="Model-constants TOML file (default: the shipped okubo2022.toml).")]
GravityModel = Annotated[
    str | None,
    typer.Option(
        help="How the drag depends on gravity: lithostatic (k ~ g, the seed's; the default), exponent (k ~ g^n, with "
        "--gravity-exponent), bulk-strength (k ~ g plus the regolith's bulk pressure on the contact section, "
        "which gravity does not load; --bulk-strength or the catalogue's) or froude (d1 and k carried beyond the "
        "seed's Froude range on touchdown's discrete-element gravity series)."
    ),
]
GravityExponent = Annotated[
    float | None, typer.Option(help="n of --gravity-model exponent, 0 to 1 (0: k independent of g).")
]


def keywords(scene: SceneRequest) -> dict:
    """The scene options given on the command line as the Python API's keywords (the API says ``speed`` for the
    contact speed); options not given are left out, so the API's defaults apply."""
    given = {f.name: getattr(scene, f.name) for f in fields(scene) if getattr(scene, f.name) is not None}
    if "contact_speed" in given:
        given["speed"] = given.pop("contact_speed")
    return given


Catalogs = Annotated[list[Path] | None, typer.Option("--catalog", help="Extra ECSV catalogue (repeatable).")]
IncidenceAngle = Annotated[
    str | None,
    typer.Option(help="Oblique contact: the velocity's angle from the surface normal, e.g. '30 deg' (bare: deg; "
                 "positive: moving down the slope). The law takes the normal part (default: a vertical descent, the "
                 "slope's angle; head-on on level ground)."),
]
Slope = Annotated[
    str | None, typer.Option(help="The surface's slope from the horizontal, e.g. '10 deg' (bare: deg; default: level).")
]


def scene_options(*fields: str, help: dict[str, str] | None = None):
    """Decorator of a typer command: add the options of the SceneRequest ``fields`` (all of them by default) and
    pass the command one ``scene`` argument, the SceneRequest they make. ``help`` replaces the help of some."""
    names = fields or tuple(SCENE_OPTIONS)
    texts = {name: SCENE_OPTIONS[name][1] for name in names} | (help or {})

    def decorate(command):
        signature = inspect.signature(command, eval_str=True)  # typer reads the options from real annotations
        added = [
            inspect.Parameter(
                name,
                inspect.Parameter.KEYWORD_ONLY,
                default=None,
                annotation=Annotated[str | None, typer.Option(SCENE_OPTIONS[name][0], help=texts[name])],
            )
            for name in names
        ]
        own = [p for p in signature.parameters.values() if p.name != "scene"]
        positional = [p for p in own if p.default is inspect.Parameter.empty]  # typer arguments, such as a file
        keywords = [p.replace(kind=inspect.Parameter.KEYWORD_ONLY) for p in own if p not in positional]

        @functools.wraps(command)
        def run(*args, **options):
            request = SceneRequest(**{name: options.pop(name) for name in names})
            return command(*args, scene=request, **options)

        run.__signature__ = signature.replace(parameters=[*positional, *added, *keywords])
        run.__annotations__ = {p.name: p.annotation for p in run.__signature__.parameters.values()}
        return run

    return decorate
