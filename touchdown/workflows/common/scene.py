"""A touchdown scene: probe, gravity, regolith and contact speed, from catalogue names or explicit values."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import astropy.units as u

from ...catalogue import Catalog
from ...exceptions import InputError, UnknownNameError
from ...physics.quantities import as_quantity
from ...physics.scene_fields import SCENE_QUANTITIES
from ...physics.validation import to_si
from .resolve import REGOLITH_VALUES, Spread, assumed_notes, body_part, probe_part, regolith_part

DEFAULT_PROBE = "mascot"


@dataclass(frozen=True)
class Scene:
    """Everything the forward model needs, in SI floats, with labels saying where each value came from."""

    mass: float  # kg
    diameter: float  # m
    gravity: float  # m/s2
    contact_speed: float  # m/s
    friction: float | None = None
    bulk_density: float | None = None  # kg/m3
    grain_strength: float | None = None  # Pa
    bulk_strength: float | None = None  # Pa, bearing pressure p_b (the bulk-strength gravity model's)
    d1: float | None = None  # m, override
    k: float | None = None  # kg/s2, override
    grain_size: float | None = None  # m, smallest typical grain
    layer_thickness: float | None = None  # m
    escape_speed: float | None = None  # m/s, the body's (whether a rebound escapes)
    body_radius: float | None = None  # m, the body's (whether a hop is small against it)
    spin: float | None = None  # rad/s, the body's angular speed 2 pi / P (the Coriolis bounds of a hop)
    spreads: dict[str, Spread] = field(default_factory=dict)
    labels: dict[str, str] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    def values(self) -> dict[str, float]:
        """The scene's physical values by field name (SI floats; fields not given are left out), as the drag law's
        :meth:`~touchdown.physics.laws.DragLaw.terms` reads them."""
        names = ("mass", "diameter", "gravity", "contact_speed", "friction", "bulk_density", "grain_strength",
                 "bulk_strength", "d1", "k", "grain_size", "layer_thickness")
        return {name: getattr(self, name) for name in names if getattr(self, name) is not None}

    def inputs(self) -> dict[str, u.Quantity | str]:
        """The scene's inputs as Quantities, for reports and JSON."""
        units = REQUEST_UNITS | {"grain_size": u.m, "layer_thickness": u.m}
        values = {name: getattr(self, name) * unit for name, unit in units.items() if getattr(self, name) is not None}
        return {**values, **{f"{key}_from": text for key, text in self.labels.items()}}


@dataclass(frozen=True)
class SceneRequest:
    """What is asked for: catalogue names, and explicit values as unit strings ("0.2 m/s", "1.5e-4 m/s2", "5.5 kPa"),
    astropy Quantities or bare numbers in SI. None means not given: the catalogue or the defaults fill it
    (:func:`build_scene`). The scene options of the commands are these fields, declared once."""

    probe: str | None = None
    mass: object = None  # kg
    diameter: object = None  # m, contact diameter of the equivalent sphere
    body: str | None = None
    gravity: object = None  # m/s2
    regolith: str | None = None
    friction: object = None  # dimensionless
    bulk_density: object = None  # kg/m3
    grain_strength: object = None  # Pa
    bulk_strength: object = None  # Pa, bearing pressure p_b; replaces the regolith's
    contact_speed: object = None  # m/s
    d1: object = None  # m, override of the inertial drag length
    k: object = None  # kg/s2, override of the depth-drag coefficient


#: The unit of each quantity of a SceneRequest (bare numbers are read in it), from the scene's field table.
REQUEST_UNITS = {name: quantity.unit for name, quantity in SCENE_QUANTITIES.items()}


def _si(name: str, value):
    """``value`` of the scene quantity ``name`` in SI, checked by its field's rules (its unit, range, and whether 0 and
    inf mean something: :data:`~touchdown.physics.scene_fields.SCENE_QUANTITIES`)."""
    quantity = SCENE_QUANTITIES[name]
    return to_si(name, value, quantity.unit, allow_zero=quantity.zero, allow_inf=quantity.infinite)


def build_scene(
    catalog: Catalog,
    request: SceneRequest | None = None,
    *,
    strength_known: bool = True,
    defaults: bool = True,
    **values,
) -> Scene:
    """Assemble a scene from a :class:`SceneRequest` (or its fields as keywords, which replace the request's);
    explicit values override catalogue entries, and the defaults fill the rest.

    >>> from touchdown.catalogue import load_catalog
    >>> scene = build_scene(load_catalog(), probe="philae", contact_speed="1 m/s")
    >>> scene.mass, scene.contact_speed, scene.labels["body"]
    (100.0, 1.0, 'comet_67p')

    Defaults: probe MASCOT; the probe's home body; the regolith analogue named after the body; the probe's nominal
    contact speed. With ``defaults=False`` (an inversion, where an assumed probe or gravity gives a confident wrong
    strength) the probe (or mass and diameter) and the body (or gravity) must be given. Raises :class:`InputError`
    when a needed value can be found nowhere, or an input is unphysical or outside the range the numerics represent
    (:data:`~touchdown.physics.validation.REPRESENTABLE`). With ``strength_known=False`` (inverting for it) the
    grain strength is neither needed nor taken from the catalogue.
    """
    asked = replace(request or SceneRequest(), **values)
    for name in ("probe", "body", "regolith"):
        if getattr(asked, name) is not None and not isinstance(getattr(asked, name), str):
            raise InputError(f"`{name}` = {getattr(asked, name)!r} must be a catalogue name (a string)")
    given = {name: as_quantity(getattr(asked, name), unit, f"`{name}`") for name, unit in REQUEST_UNITS.items()}
    if not defaults and asked.probe is None and (given["mass"] is None or given["diameter"] is None):
        raise InputError("the probe is required: give `probe` (a catalogue name) or both `mass` and `diameter`")
    if not defaults and asked.body is None and given["gravity"] is None:
        raise InputError("the gravity is required: give `body` (a catalogue name) or `gravity`")
    scene: dict = {"labels": {}, "spreads": {}, "notes": []}
    probe, probe_values = _take_probe(catalog, asked.probe, given, scene)
    body = _take_gravity(catalog, asked.body or (probe.body if probe is not None else None), asked.body is not None,
                         given["gravity"], scene)
    if given["contact_speed"] is not None:
        scene["contact_speed"] = _si("contact_speed", given["contact_speed"])
    elif "contact_speed" not in probe_values:
        raise InputError("give `contact_speed`: " + ("the probe has no nominal contact speed" if probe else "no probe given"))
    else:
        scene["contact_speed"] = _si("contact_speed", probe_values["contact_speed"])
        scene["labels"]["contact_speed"] = f"nominal speed of {probe.name}"
    for name in ("bulk_strength", "d1", "k"):
        scene[name] = None if given[name] is None else _si(name, given[name])
    _take_regolith(catalog, asked.regolith, body.name if body is not None else asked.body or (probe and probe.body),
                   given, strength_known, scene)
    kinds = {"probe": "probes", "body": "bodies", "regolith": "regolith"}
    scene["notes"] += [note for key, kind in kinds.items()
                       if key in scene["labels"] and (note := catalog.replaced_note(kind, scene["labels"][key]))]
    scene["notes"] = tuple(scene["notes"])
    return Scene(**scene)


def _take_probe(catalog: Catalog, name: str | None, given: dict, scene: dict):
    """The scene's mass and diameter: given, or the catalogue probe's (MASCOT when neither is given). Returns the
    probe's entry (None if none is used) and the values it gives."""
    probe, values = None, {}
    if name is not None or (given["mass"] is None and given["diameter"] is None):
        probe = catalog.get("probes", DEFAULT_PROBE if name is None else name)
        part = probe_part(probe)
        values = part.values
        scene["labels"]["probe"] = probe.name
        scene["notes"] += part.notes
    elif given["mass"] is None or given["diameter"] is None:
        raise InputError("give `probe` (a catalogue name), or both `mass` and `diameter`")
    for key in ("mass", "diameter"):
        scene[key] = _si(key, given[key] if given[key] is not None else values[key])
    return probe, values


def _take_gravity(catalog: Catalog, body_name: str | None, named: bool, gravity, scene: dict):
    """The scene's gravity: given (a named body then names the regolith analogue only, and its escape speed and radius
    are not the scene's), or the body's nominal gravity with its range as the spread."""
    if gravity is None and body_name is None:
        raise InputError("give `body` (a catalogue name) or `gravity` (no probe to take a home body from)")
    body = None if gravity is not None and not named else catalog.get("bodies", body_name)
    if body is not None:
        scene["labels"]["body"] = body.name
    if gravity is None:
        part = body_part(body)
        scene["gravity"] = _si("gravity", part.values["gravity"])  # a catalogue value is checked as a given one
        scene["spreads"] |= part.spreads
        scene["escape_speed"] = part.values.get("escape_speed")
        scene["body_radius"] = part.values.get("body_radius")
        scene["spin"] = part.values.get("spin")
        return body
    scene["gravity"] = _si("gravity", gravity)
    if body is not None:
        scene["notes"].append(
            f"gravity {scene['gravity']:.4g} m/s2 given: it replaces the gravity of {body.name} "
            f"({body.gravity.quantity.si.value:.4g} m/s2); the body names the regolith analogue only"
        )
    return body


def _take_regolith(catalog: Catalog, name: str | None, body_name: str | None, given: dict, strength_known: bool,
                   scene: dict) -> None:
    """The scene's friction, bulk density and grain strength: given, or the catalogue regolith's (named, or the body's
    analogue), with its bulk strength (unless given), grain size and layer thickness. With ``strength_known=False``
    (inverting for it) the grain strength is neither needed nor taken."""
    explicit = {key: given[key] for key in REGOLITH_VALUES}
    scene |= dict.fromkeys(REGOLITH_VALUES)
    if scene["d1"] is not None and scene["k"] is not None:  # the regolith does not enter
        unused = [key for key, value in {**explicit, "regolith": name}.items() if value is not None]
        if unused:
            raise InputError(f"{', '.join(unused)} not used: with both d1 and k given, the regolith does not enter")
        return
    wanted = [key for key in REGOLITH_VALUES if strength_known or key != "grain_strength"]
    for key in wanted:
        if explicit[key] is not None:
            scene[key] = _si(key, explicit[key])
    if name is None and all(explicit[key] is not None for key in wanted):
        return
    entry_name = name or body_name
    if entry_name is None:
        raise InputError("give `regolith` (a catalogue name), or `friction`, `bulk_density` and `grain_strength`")
    try:
        entry = catalog.get("regolith", entry_name)
    except UnknownNameError:
        if name is not None:
            raise
        raise InputError(
            f"body '{entry_name}' has no regolith analogue in the catalogue: give `regolith` "
            f"(one of {', '.join(catalog.names('regolith'))}) or the three regolith values"
        ) from None
    part = regolith_part(entry)
    scene["labels"]["regolith"] = entry.name
    scene["notes"] += part.notes
    if scene["bulk_strength"] is None and "bulk_strength" in part.values:
        scene["bulk_strength"] = _si("bulk_strength", part.values["bulk_strength"])
        scene["spreads"]["bulk_strength"] = part.spreads["bulk_strength"]
    scene["grain_size"] = part.values.get("grain_size")
    scene["layer_thickness"] = part.values.get("layer_thickness")
    taken = [key for key in wanted if explicit[key] is None]
    for key in taken:
        scene[key] = _si(key, part.values[key])
        scene["spreads"][key] = part.spreads[key]
    scene["notes"] += assumed_notes("regolith", entry.name, part, taken)
