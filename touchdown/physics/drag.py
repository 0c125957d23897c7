"""The drag law with a set of model constants: SI arrays in, SI arrays out (vectorized for Monte Carlo and batches)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..kernels import scaling
from .constants import ModelConstants

_CONSTANTS = ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor")


class DragParameters(NamedTuple):
    """The parameters of the hierarchical drag law for one scene or many (SI floats or arrays)."""

    d1: np.ndarray
    """Inertial drag length d1 = f d1s [m]."""
    k: np.ndarray
    """Depth-drag coefficient k = (k/k_s) k_s [kg/s2]."""
    d1s: np.ndarray
    """d1 of the rigid-grain scaling, (0.25/mu)(rho_p/rho_g) D_p [m]."""
    ks: np.ndarray
    """k of the rigid-grain scaling, 12 mu (rho_g/rho_p)^(1/2) m g / D_p [kg/s2]."""
    k_over_ks: np.ndarray
    """max(R, C Pi'^-alpha) (dimensionless)."""
    pi_prime: np.ndarray
    """Pi' = (Y_g/p_ref)/(rho_p v0^2 / 1 Pa) (dimensionless; inf at rest)."""


def rigid_depth_drag(model: ModelConstants, friction, bulk_density, probe_density, mass, gravity, diameter,
                     contact_speed=np.nan, **values):
    r"""k_s at gravity g under the model's drag law: :func:`touchdown.kernels.scaling.depth_drag_rigid` as the law
    scales it (:meth:`~touchdown.physics.laws.DragLaw.rigid_drag`; for k ~ g^n, times :math:`(g/g_{lab})^{n-1}`,
    g_lab = 9.8 m/s2, the seed's). The seed's law leaves it unchanged to the last bit. ``values`` may replace the
    law's constants by name (Monte Carlo draws of ``gravity_exponent``). See docs/model.md, Gravity scaling. Arrays
    broadcast; SI."""
    ks = scaling.depth_drag_rigid(friction, bulk_density, probe_density, mass, gravity, diameter)
    scene = {"gravity": gravity, "diameter": diameter, "mass": mass, "contact_speed": contact_speed}
    return model.law.rigid_drag(np.nan, ks, scene, values)[1]


def drag_parameters(
    model: ModelConstants, mass, diameter, gravity, contact_speed, friction, bulk_density, grain_strength, **constants
) -> DragParameters:
    """d1, k (and their rigid-grain values, k/k_s and Pi') of SI inputs, arrays broadcast (see docs/model.md).

    ``constants`` may replace any of the model's C (``strength_coefficient``), alpha (``strength_exponent``), R
    (``rigid_ratio``) and d1 factor (``d1_factor``), and any of its law's own (``gravity_exponent``), by name, e.g.
    with arrays of Monte Carlo draws. The gravity scaling is the model's law's
    (:meth:`~touchdown.physics.laws.DragLaw.rigid_drag`). The formulas are
    those of :mod:`touchdown.kernels.scaling` (Katsuragi & Durian 2013; Okubo & Katsuragi 2022, Eq. 7).
    """
    unknown = set(constants) - set(_CONSTANTS) - set(model.law.constants())
    if unknown:  # a constant the law does not have would be ignored: say so
        raise TypeError(f"drag_parameters() got constants the model's law ({model.gravity_model}) has not: {sorted(unknown)}")
    values = {name: constants.get(name, getattr(model, name).value) for name in _CONSTANTS}
    density = scaling.equivalent_density(mass, diameter)
    scene = {"mass": mass, "diameter": diameter, "gravity": gravity, "contact_speed": contact_speed}
    d1s, ks = model.law.rigid_drag(
        scaling.inertial_length_rigid(friction, bulk_density, density, diameter),
        scaling.depth_drag_rigid(friction, bulk_density, density, mass, gravity, diameter),
        scene,
        {name: value for name, value in constants.items() if name not in _CONSTANTS},
    )
    pi_prime = scaling.strength_number(grain_strength, density, contact_speed, model.reference_pressure.value)
    ratio = scaling.depth_drag_ratio(
        pi_prime, values["strength_coefficient"], values["strength_exponent"], values["rigid_ratio"]
    )
    return DragParameters(values["d1_factor"] * d1s, ratio * ks, d1s, ks, ratio, pi_prime)


def fractured(model: ModelConstants, pi_prime):
    """True where C Pi'^-alpha exceeds the rigid plateau R: the grains fracture (array of bool, or bool)."""
    with np.errstate(divide="ignore"):
        law = model.strength_coefficient.value * np.asarray(pi_prime, float) ** (-model.strength_exponent.value)
    return law > model.rigid_ratio.value


#: Froude number v0^2/(g D_p) below which penetration is quasi-static rather than inertial (Sunday et al. 2022).
QUASI_STATIC_FROUDE = 1.5


def flow_regime(froude):
    """'quasi-static' where Fr = v0^2/(g D_p) < 1.5, else 'inertial' (Sunday et al. 2022, DEM of low-gravity
    penetration: the depth and duration collapse on Fr, and the motion is quasi-static below about 1.5)."""
    regime = np.where(np.asarray(froude, float) < QUASI_STATIC_FROUDE, "quasi-static", "inertial")
    return str(regime) if regime.ndim == 0 else regime.astype(object)


def strength_regime(model: ModelConstants, pi_prime):
    """'fracture' where C Pi'^-alpha exceeds the rigid plateau R, else 'rigid' (array of str, or str)."""
    regime = np.where(fractured(model, pi_prime), "fracture", "rigid")
    return str(regime) if regime.ndim == 0 else regime.astype(object)


#: The quantities checked against the calibration experiments' ranges, by their key in the model's [domain] table:
#: Pi', rho_p/rho_g, the contact speed [m/s] and the Froude number v0^2/(g D_p).
DOMAIN_KEYS = ("strength_number", "density_ratio", "contact_speed", "froude")


def outside_by_quantity(model: ModelConstants, factor: float | None = None, **values) -> dict[str, np.ndarray]:
    """For each domain key given (:data:`DOMAIN_KEYS`), True where the value lies more than ``factor`` (default: the
    domain's ``outside_factor``, "far outside") beyond the calibration experiments' range; ``factor=1`` marks any
    value outside the range (extrapolated). NaN and keys without a range are never outside."""
    domain = model.law.domain(model.domain)  # the law's own calibrated range (the Froude-aware law's is wider)
    factor = float(domain.get("outside_factor", 10.0)) if factor is None else float(factor)
    out = {}
    for key, value in values.items():
        low, high = domain.get(key, (None, None))
        value = np.asarray(value, float)
        out[key] = np.zeros(value.shape, bool) if low is None else (value < low / factor) | (value > high * factor)
    return out
