"""The catalogue read into a scene's SI values: a probe, a body's gravity and a regolith, one short function each.

predict (:func:`~.scene.build_scene`, and the batch through it), trade (its groups) and calibrate (its touchdown
table) read their entries here, so an entry means the same numbers, spreads and caveats in every job. Each function
returns a :class:`Part`: the values the entry gives (a value it does not give is left out), the Monte Carlo spread of
each that has one, and the caveats that go with them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ...catalogue.records import Body, Probe, Regolith, Value

#: The regolith's values of the drag law, every job's draws among them.
REGOLITH_VALUES = ("friction", "bulk_density", "grain_strength")
#: The gravity cases of a body: the low end of its range, its nominal gravity, or the high end (a trade's order).
GRAVITY_CASES = ("min", "nominal", "max")


@dataclass(frozen=True)
class Spread:
    """Uncertainty of one input for Monte Carlo: one-sigma error, or a plausible range [low, high] (SI)."""

    sigma: float | None = None
    low: float | None = None
    high: float | None = None


@dataclass(frozen=True)
class Part:
    """What one catalogue entry gives a scene (SI floats by scene field name)."""

    values: dict[str, float]  #: the entry's values, by scene field (kg, m, m/s, m/s2, kg/m3, Pa); absent: not given
    spreads: dict[str, Spread] = field(default_factory=dict)  #: the Monte Carlo spread of each value that has one
    notes: tuple[str, ...] = ()  #: caveats on the entry as a whole (placeholders, flags, a missing gravity range)
    assumed: tuple[str, ...] = ()  #: the values that are assumptions (a note is due where one is used)


def _si(quantity) -> float | None:
    return None if quantity is None else float(quantity.si.value)


def spread_of(value: Value) -> Spread:
    """The Monte Carlo spread (SI) of a catalogued value: its error, or its range."""
    return Spread(sigma=_si(value.error), low=_si(value.low), high=_si(value.high))


def probe_part(probe: Probe) -> Part:
    """A catalogue probe's mass [kg], contact diameter [m] and nominal contact speed [m/s] (left out when it has
    none, or a non-finite one), with a note for each value the reference marks a placeholder."""
    values = {"mass": _si(probe.mass.quantity), "diameter": _si(probe.contact_diameter.quantity)}
    speed = None if probe.contact_speed is None else _si(probe.contact_speed.quantity)
    if speed is not None and speed == speed and speed != float("inf"):
        values["contact_speed"] = speed
    notes = tuple(f"probe {probe.name}: {name} is a placeholder" for name in probe.placeholders)
    return Part(values=values, notes=notes)


def body_part(body: Body, case: str = "nominal") -> Part:
    """A catalogue body's gravity [m/s2] in one of :data:`GRAVITY_CASES`, its escape speed [m/s], radius [m] and spin
    Omega = 2 pi / P [rad/s] (from its rotation period P).

    The nominal case carries the body's gravity range as its spread; the ``min`` and ``max`` cases are the range's
    ends, and a body with no range gives its nominal gravity with a note saying so.
    """
    if case not in GRAVITY_CASES:
        raise ValueError(f"gravity case {case!r} is not one of {GRAVITY_CASES}")
    low, high = _si(body.gravity_min), _si(body.gravity_max)
    gravity, spreads, notes = _si(body.gravity.quantity), {}, ()
    if case == "nominal" and low is not None and high is not None:
        spreads["gravity"] = Spread(low=low, high=high)
    elif case != "nominal":
        bound = low if case == "min" else high
        if bound is None:
            notes = (f"body {body.name} has no gravity range: the {case} case uses the nominal gravity",)
        else:
            gravity = bound
    period = _si(body.rotation_period)
    values = {"gravity": gravity, "escape_speed": _si(body.escape_speed),
              "body_radius": None if body.radius is None else _si(body.radius.quantity),
              "spin": 2 * math.pi / period if period is not None and 0 < period < math.inf else None}
    return Part(values={k: v for k, v in values.items() if v is not None}, spreads=spreads, notes=notes)


def regolith_part(regolith: Regolith) -> Part:
    """A catalogue regolith's friction, bulk density [kg/m3] and grain strength [Pa] with their spreads, its bulk
    strength p_b [Pa] (with its range) where it has one, its smallest grain size and layer thickness [m]; its flags
    as a note, and which of the three drag values are assumptions."""
    values = {name: _si(getattr(regolith, name).quantity) for name in REGOLITH_VALUES}
    spreads = {name: spread_of(getattr(regolith, name)) for name in REGOLITH_VALUES}
    if regolith.bulk_strength is not None:
        values["bulk_strength"] = _si(regolith.bulk_strength.quantity)
        spreads["bulk_strength"] = spread_of(regolith.bulk_strength)
    extras = {"grain_size": _si(regolith.grain_size_min), "layer_thickness": _si(regolith.layer_thickness)}
    values |= {k: v for k, v in extras.items() if v is not None}
    notes = (f"regolith {regolith.name}: {regolith.flags}",) if regolith.flags else ()
    return Part(values=values, spreads=spreads, notes=notes, assumed=tuple(regolith.assumed_inputs))


def assumed_notes(kind: str, name: str, part: Part, used) -> list[str]:
    """'regolith X: friction is an assumption' for each value of ``used`` that ``part`` marks an assumption."""
    return [f"{kind} {name}: {key} is an assumption" for key in used if key in part.assumed]
