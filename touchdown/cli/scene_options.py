"""Options that describe a scene, shared by the commands that take one (predict, simulate)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import astropy.units as u
import typer

from ..catalogue import load_catalog
from ..physics.quantities import parse_number, parse_quantity
from ..workflows import build_scene

Body = Annotated[str | None, typer.Option(help="Body name (default: the probe's home body).")]
Gravity = Annotated[str | None, typer.Option(help="Surface gravity, e.g. '1.2e-4 m/s2' or '0.38 g0' (bare: m/s2).")]
Probe = Annotated[str | None, typer.Option(help="Probe name (default: mascot).")]
Mass = Annotated[str | None, typer.Option(help="Probe mass, e.g. '10 kg' (bare: kg).")]
Diameter = Annotated[str | None, typer.Option(help="Contact diameter, e.g. '32.5 cm' (bare: m).")]
Regolith = Annotated[str | None, typer.Option(help="Regolith name (default: the body's analogue).")]
Friction = Annotated[str | None, typer.Option(help="Friction coefficient mu (dimensionless).")]
BulkDensity = Annotated[str | None, typer.Option(help="Bulk density, e.g. '1.5 g/cm3' (bare: kg/m3).")]
GrainStrength = Annotated[str | None, typer.Option(help="Grain strength Y_g, e.g. '240 kPa' (bare: Pa).")]
Speed = Annotated[
    str | None, typer.Option(help="Contact speed, e.g. '0.11 m/s' (bare: m/s; default: the probe's nominal).")
]
D1 = Annotated[str | None, typer.Option(help="Override the inertial drag length d1 (bare: m).")]
K = Annotated[str | None, typer.Option(help="Override the depth-drag coefficient k (bare: kg/s2).")]
Model = Annotated[Path | None, typer.Option(help="Model-constants TOML file (default: the shipped okubo2022.toml).")]
Catalogs = Annotated[list[Path] | None, typer.Option("--catalog", help="Extra ECSV catalogue (repeatable).")]


def scene_from_options(
    catalog,
    *,
    body,
    gravity,
    probe,
    mass,
    diameter,
    regolith,
    friction,
    bulk_density,
    grain_strength=None,
    speed=None,
    d1=None,
    k=None,
    strength_known=True,
    defaults=True,
):
    """Parse the scene options (strings with units) and build the scene (see build_scene for the defaults)."""
    return build_scene(
        load_catalog(catalog or []),
        probe=probe,
        body=body,
        regolith=regolith,
        gravity=parse_quantity(gravity, u.m / u.s**2, "--gravity"),
        mass=parse_quantity(mass, u.kg, "--mass"),
        diameter=parse_quantity(diameter, u.m, "--diameter"),
        friction=parse_number(friction, "--friction"),
        bulk_density=parse_quantity(bulk_density, u.kg / u.m**3, "--bulk-density"),
        grain_strength=parse_quantity(grain_strength, u.Pa, "--grain-strength"),
        contact_speed=parse_quantity(speed, u.m / u.s, "--speed"),
        d1=parse_quantity(d1, u.m, "--d1"),
        k=parse_quantity(k, u.kg / u.s**2, "--k"),
        strength_known=strength_known,
        defaults=defaults,
    )
