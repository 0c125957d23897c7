r"""The formulary of the drag model, unit-aware: Quantities in any unit in, an SI Quantity out.

Each function converts its inputs to SI at the boundary (:func:`~touchdown.physics.validation.to_si`, which names a
NaN, infinite, negative or out-of-range input; a wrong unit is astropy's ``UnitConversionError``), calls its
plain-float twin in :mod:`touchdown.kernels.scaling` (where the formula, its symbols, validity and sources are
documented, once) and reattaches the unit. The workflows call the twins directly on arrays.

>>> import astropy.units as u
>>> rho_p = equivalent_density(1.126 * u.g, 12.7 * u.mm)  # the seed's polyethylene sphere
>>> print(f"{rho_p:.0f}")
1050 kg / m3
>>> print(f"{froude_number(1.2 * u.m / u.s, 9.80665 * u.m / u.s**2, 12.7 * u.mm):.3g}")
11.6
"""

from __future__ import annotations

import astropy.units as u

from ..kernels import scaling
from .constants import ModelConstants
from .validation import to_si

_DENSITY = u.kg / u.m**3


def equivalent_density(mass, diameter) -> u.Quantity:
    """Unit-aware :func:`touchdown.kernels.scaling.equivalent_density`, rho_p = 6 m/(pi D_p^3) [kg/m3]."""
    m = to_si("mass", mass, u.kg)
    d = to_si("diameter", diameter, u.m)
    return scaling.equivalent_density(m, d) * _DENSITY


def inertial_length_rigid(friction, bulk_density, probe_density, diameter) -> u.Quantity:
    """Unit-aware :func:`touchdown.kernels.scaling.inertial_length_rigid`, d1s = (0.25/mu)(rho_p/rho_g) D_p [m]."""
    mu = to_si("friction", friction, u.one)
    rho_g = to_si("bulk_density", bulk_density, _DENSITY)
    rho_p = to_si("probe_density", probe_density, _DENSITY)
    d = to_si("diameter", diameter, u.m)
    return scaling.inertial_length_rigid(mu, rho_g, rho_p, d) * u.m


def depth_drag_rigid(friction, bulk_density, probe_density, mass, gravity, diameter) -> u.Quantity:
    """Unit-aware :func:`touchdown.kernels.scaling.depth_drag_rigid`, k_s = 12 mu (rho_g/rho_p)^(1/2) m g / D_p
    [kg/s2]."""
    mu = to_si("friction", friction, u.one)
    rho_g = to_si("bulk_density", bulk_density, _DENSITY)
    rho_p = to_si("probe_density", probe_density, _DENSITY)
    m = to_si("mass", mass, u.kg)
    g = to_si("gravity", gravity, u.m / u.s**2)
    d = to_si("diameter", diameter, u.m)
    return scaling.depth_drag_rigid(mu, rho_g, rho_p, m, g, d) * u.kg / u.s**2


def strength_number(grain_strength, probe_density, contact_speed, model: ModelConstants) -> u.Quantity:
    """Unit-aware :func:`touchdown.kernels.scaling.strength_number`, Pi' = (Y_g/p_ref)/(rho_p v0^2 / 1 Pa), with
    p_ref from ``model`` (dimensionless)."""
    y = to_si("grain_strength", grain_strength, u.Pa)
    rho_p = to_si("probe_density", probe_density, _DENSITY)
    v0 = to_si("contact_speed", contact_speed, u.m / u.s, allow_zero=True)
    return scaling.strength_number(y, rho_p, v0, model.reference_pressure.value) * u.one


def depth_drag_ratio(pi_prime, model: ModelConstants) -> u.Quantity:
    """Unit-aware :func:`touchdown.kernels.scaling.depth_drag_ratio`, k/k_s = max(R, C Pi'^-alpha), with C, alpha
    and R from ``model`` (dimensionless)."""
    p = to_si("pi_prime", pi_prime, u.one, allow_inf=True)
    constants = model.strength_coefficient.value, model.strength_exponent.value, model.rigid_ratio.value
    return scaling.depth_drag_ratio(p, *constants) * u.one


def froude_number(contact_speed, gravity, diameter) -> u.Quantity:
    """Unit-aware :func:`touchdown.kernels.scaling.froude_number`, Fr = v0^2/(g D_p) (dimensionless)."""
    v0 = to_si("contact_speed", contact_speed, u.m / u.s, allow_zero=True)
    g = to_si("gravity", gravity, u.m / u.s**2)
    d = to_si("diameter", diameter, u.m)
    return scaling.froude_number(v0, g, d) * u.one
