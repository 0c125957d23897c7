"""Laboratory drop tables (the seed's Table 2 by default): read, checked row by row, and joined with the regolith
catalogue's grains, as the calibration and the reproduction take them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import astropy.units as u
import numpy as np
from astropy.table import Table

from ..._resources import catalog_dir
from ...catalogue import Catalog
from ...exceptions import InputError
from ...physics.constants import ModelConstants
from ...physics.drag import drag_parameters
from ...physics.validation import readable_file

DEFAULT_EXPERIMENTS = "okubo2022_table2.ecsv"
_COLUMNS = {"target": None, "contact_speed": u.m / u.s, "z_max": u.m, "d1": u.m, "k": u.kg / u.s**2}


@dataclass(frozen=True)
class Experiments:
    """Laboratory drops in SI, one entry per row, with the grain properties of each row's target."""

    source: str
    target: np.ndarray
    contact_speed: np.ndarray
    contact_speed_err: np.ndarray
    z_max: np.ndarray
    d1: np.ndarray
    k: np.ndarray
    k_err: np.ndarray
    friction: np.ndarray
    bulk_density: np.ndarray
    grain_strength: np.ndarray
    grain_strength_err: np.ndarray
    mass: float
    diameter: float
    gravity: float

    @property
    def fitted(self) -> np.ndarray:
        """Rows with fitted d1 and k."""
        return np.isfinite(self.d1) & np.isfinite(self.k)

    def drag_parameters(self, model: ModelConstants, **constants):
        """The DragParameters of every row from its grains (:func:`touchdown.physics.drag.drag_parameters`)."""
        return drag_parameters(
            model,
            self.mass,
            self.diameter,
            self.gravity,
            self.contact_speed,
            self.friction,
            self.bulk_density,
            self.grain_strength,
            **constants,
        )

    def subset(self, rows) -> Experiments:
        arrays = {
            name: getattr(self, name)[rows]
            for name in self.__dataclass_fields__
            if isinstance(getattr(self, name), np.ndarray)
        }
        return Experiments(source=self.source, mass=self.mass, diameter=self.diameter, gravity=self.gravity, **arrays)


#: What each numeric column of a drop table must hold, checked row by row before any fit.
_ROW_RULES = {
    "contact_speed": "positive",
    "z_max": "positive",
    "d1": "positive or missing",
    "k": "positive or missing",
    "contact_speed_err": "nonnegative",
    "k_err": "nonnegative",
}
def load_experiments(catalog: Catalog, path: str | Path | None = None) -> Experiments:
    """Read a drop table (default: the seed's Table 2); targets are looked up in the regolith catalogue."""
    path = Path(path) if path is not None else catalog_dir() / "experiments" / DEFAULT_EXPERIMENTS
    readable_file(path, "drop table")
    try:
        table = Table.read(path, format="ascii.ecsv")
    except Exception as exc:
        raise InputError(f"{path}: not a readable ECSV table ({exc})") from None
    for column, unit in _COLUMNS.items():
        if column not in table.colnames:
            raise InputError(f"{path}: missing column '{column}'")
        if unit is not None and (table[column].unit is None or not table[column].unit.is_equivalent(unit)):
            raise InputError(f"{path}: column '{column}' needs a unit convertible to {unit:s}")
    projectile = table.meta.get("projectile", {})
    try:
        mass, diameter = float(projectile["mass_kg"]), float(projectile["diameter_m"])
        gravity = float(table.meta["gravity_m_s2"])
    except (KeyError, TypeError, ValueError):
        raise InputError(f"{path}: metadata needs projectile.mass_kg, projectile.diameter_m and gravity_m_s2") from None
    if not (mass > 0 and diameter > 0 and gravity > 0):
        raise InputError(f"{path}: projectile mass, diameter and gravity must be > 0")
    if len(table) == 0:
        raise InputError(f"{path}: no rows")

    def si(column, unit, default=np.nan):
        if column not in table.colnames:
            return np.full(len(table), default)
        return np.asarray(table[column].quantity.to_value(unit), float)

    for column, rule in _ROW_RULES.items():
        if column not in table.colnames:
            continue
        if table[column].dtype.kind not in "fiu":
            raise InputError(f"{path}: column '{column}' is not numeric")
        values = np.asarray(table[column], float)
        bad = np.isinf(values) | ((values < 0) if rule == "nonnegative" else (values <= 0))  # NaN compares False
        if rule == "positive":
            bad |= np.isnan(values)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            need = {"positive": "> 0", "positive or missing": "> 0 (or missing: not fitted)", "nonnegative": ">= 0"}
            raise InputError(f"{path}: row {row + 1}, column '{column}': {values[row]:g} must be {need[rule]}")
    grains = [catalog.get("regolith", str(name)) for name in table["target"]]

    def grain(attr, unit, error=False):
        values = []
        for g in grains:
            value = getattr(g, attr)
            q = value.error if error else value.quantity
            values.append(np.nan if q is None else q.to_value(unit))
        return np.array(values)

    return Experiments(
        source=str(path),
        target=np.array([g.name for g in grains]),
        contact_speed=si("contact_speed", u.m / u.s),
        contact_speed_err=si("contact_speed_err", u.m / u.s, 0.0),
        z_max=si("z_max", u.m),
        d1=si("d1", u.m),
        k=si("k", u.kg / u.s**2),
        k_err=si("k_err", u.kg / u.s**2, 0.0),
        friction=grain("friction", u.one),
        bulk_density=grain("bulk_density", u.kg / u.m**3),
        grain_strength=grain("grain_strength", u.Pa),
        grain_strength_err=np.nan_to_num(grain("grain_strength", u.Pa, True)),
        mass=mass,
        diameter=diameter,
        gravity=gravity,
    )
