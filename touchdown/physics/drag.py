"""The drag law with a set of model constants: SI arrays in, SI arrays out (vectorized for Monte Carlo and batches)."""

from __future__ import annotations

import numpy as np

from ..kernels import scaling
from .constants import ModelConstants

_CONSTANTS = ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor")


def drag_parameters(
    model: ModelConstants, mass, diameter, gravity, contact_speed, friction, bulk_density, grain_strength, **constants
):
    """d1 [m], k [kg/s2], d1s [m], k_s [kg/s2], k/k_s and Pi' from SI inputs (see docs/model.md).

    ``constants`` may replace any of C, alpha, R and the d1 factor by name (e.g. arrays of Monte Carlo draws).
    """
    values = {name: constants.get(name, getattr(model, name).value) for name in _CONSTANTS}
    return scaling.drag_parameters(
        mass,
        diameter,
        gravity,
        contact_speed,
        friction,
        bulk_density,
        grain_strength,
        values["strength_coefficient"],
        values["strength_exponent"],
        values["rigid_ratio"],
        values["d1_factor"],
        model.reference_pressure.value,
    )


def fractured(model: ModelConstants, pi_prime):
    """True where C Pi'^-alpha exceeds the rigid plateau R: the grains fracture (array of bool, or bool)."""
    with np.errstate(divide="ignore"):
        law = model.strength_coefficient.value * np.asarray(pi_prime, float) ** (-model.strength_exponent.value)
    return law > model.rigid_ratio.value


def strength_regime(model: ModelConstants, pi_prime):
    """'fracture' where C Pi'^-alpha exceeds the rigid plateau R, else 'rigid' (array of str, or str)."""
    regime = np.where(fractured(model, pi_prime), "fracture", "rigid")
    return str(regime) if regime.ndim == 0 else regime.astype(object)


def outside_calibration(model: ModelConstants, pi_prime, density_ratio, contact_speed):
    """True where Pi', rho_p/rho_g or the contact speed lies more than the domain's ``outside_factor`` beyond the
    range of the calibration experiments (the same test as the warnings of a single prediction)."""
    domain, factor = model.domain, float(model.domain.get("outside_factor", 10.0))
    outside = np.zeros(np.broadcast(pi_prime, density_ratio, contact_speed).shape, bool)
    for key, value in (
        ("strength_number", pi_prime),
        ("density_ratio", density_ratio),
        ("contact_speed", contact_speed),
    ):
        low, high = domain.get(key, (None, None))
        if low is not None:
            value = np.asarray(value, float)
            outside |= (value < low / factor) | (value > high * factor)
    return outside
