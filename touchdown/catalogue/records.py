"""Typed catalogue records: every physical value an astropy Quantity with its status and source."""

from __future__ import annotations

from dataclasses import dataclass

import astropy.units as u


@dataclass(frozen=True)
class Value:
    """A catalogued quantity with its one-sigma error or plausible range, its status and its source."""

    quantity: u.Quantity
    status: str = ""
    source: str = ""
    error: u.Quantity | None = None
    low: u.Quantity | None = None
    high: u.Quantity | None = None

    @property
    def assumed(self) -> bool:
        """True for a value chosen only to make an entry usable (status 'assumed'/'assumption')."""
        return self.status.lower().startswith("assum")

    @property
    def placeholder(self) -> bool:
        """True for a value the reference marks unknown (status U): a placeholder."""
        return self.status.strip().upper().startswith("U")

    def describe(self) -> str:
        """One line: value, error or range, and status, with assumed/placeholder values marked."""
        text = f"{self.quantity:.4g}"
        if self.error is not None:
            text += f" +- {self.error.to_value(self.quantity.unit):.3g}"
        if self.low is not None or self.high is not None:
            lo = "?" if self.low is None else f"{self.low.to_value(self.quantity.unit):.3g}"
            hi = "?" if self.high is None else f"{self.high.to_value(self.quantity.unit):.3g}"
            text += f" (range {lo} to {hi})"
        if self.assumed:
            text += " [ASSUMED]"
        elif self.placeholder:
            text += " [PLACEHOLDER]"
        return text


@dataclass(frozen=True)
class Regolith:
    """A granular material: the three model inputs (friction, bulk density, grain strength) and context."""

    name: str
    display_name: str
    kind: str
    friction: Value
    bulk_density: Value
    grain_strength: Value
    packing_fraction: Value | None = None
    bulk_strength: Value | None = None  # the bearing pressure p_b of the bulk-strength gravity model (NaN: None)
    grain_size_min: u.Quantity | None = None
    grain_size_max: u.Quantity | None = None
    grain_size_status: str = ""
    layer_thickness: u.Quantity | None = None
    layer_thickness_status: str = ""
    flags: str = ""
    notes: str = ""
    origin: str = ""

    @property
    def assumed_inputs(self) -> list[str]:
        """Names of the model inputs whose value is an assumption."""
        return [n for n in ("friction", "bulk_density", "grain_strength") if getattr(self, n).assumed]


@dataclass(frozen=True)
class Body:
    """A body where probes touch down."""

    name: str
    display_name: str
    gravity: Value
    gravity_min: u.Quantity | None = None
    gravity_max: u.Quantity | None = None
    gm: Value | None = None
    radius: Value | None = None
    bulk_density: u.Quantity | None = None
    escape_speed: u.Quantity | None = None
    rotation_period: u.Quantity | None = None
    notes: str = ""
    sources: str = ""
    origin: str = ""


@dataclass(frozen=True)
class Probe:
    """A probe, lander or instrument, modelled as an equivalent sphere of its contact diameter."""

    name: str
    display_name: str
    body: str
    mass: Value
    contact_diameter: Value
    shape: str = ""
    contact_speed: Value | None = None
    contact_speed_min: u.Quantity | None = None
    contact_speed_max: u.Quantity | None = None
    notes: str = ""
    sources: str = ""
    origin: str = ""

    @property
    def placeholders(self) -> list[str]:
        """Names of the values the reference marks unknown (placeholders)."""
        values = {"mass": self.mass, "contact_diameter": self.contact_diameter, "contact_speed": self.contact_speed}
        return [n for n, v in values.items() if v is not None and v.placeholder]
