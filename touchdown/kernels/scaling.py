"""Drag-parameter scaling laws on plain floats and arrays (SI). Documented in :mod:`touchdown.physics.formulary`."""

from __future__ import annotations

import numpy as np


def equivalent_density(mass, diameter):
    """rho_p = 6 m / (pi D_p^3) [kg/m3] from mass [kg] and diameter [m]."""
    return 6.0 * np.asarray(mass, float) / (np.pi * np.asarray(diameter, float) ** 3)


def inertial_length_rigid(friction, bulk_density, probe_density, diameter):
    """d1s = (0.25/mu) (rho_p/rho_g) D_p [m]."""
    return (
        0.25
        / np.asarray(friction, float)
        * np.asarray(probe_density, float)
        / np.asarray(bulk_density, float)
        * diameter
    )


def depth_drag_rigid(friction, bulk_density, probe_density, mass, gravity, diameter):
    """k_s = 12 mu (rho_g/rho_p)^(1/2) m g / D_p [kg/s2]."""
    ratio = np.asarray(bulk_density, float) / np.asarray(probe_density, float)
    return 12.0 * np.asarray(friction, float) * np.sqrt(ratio) * np.asarray(mass, float) * gravity / diameter


def strength_number(grain_strength, probe_density, contact_speed, reference_pressure):
    """Pi' = (Y_g / p_ref) / (rho_p v0^2 / 1 Pa) (dimensionless); inf at v0 = 0."""
    dynamic = np.asarray(probe_density, float) * np.asarray(contact_speed, float) ** 2
    with np.errstate(divide="ignore"):
        return (np.asarray(grain_strength, float) / reference_pressure) / dynamic


def depth_drag_ratio(pi_prime, coefficient, exponent, rigid_ratio):
    """k/k_s = max(R, C Pi'^-alpha) (dimensionless)."""
    with np.errstate(divide="ignore"):
        fracture = coefficient * np.asarray(pi_prime, float) ** (-exponent)
    return np.maximum(rigid_ratio, fracture)


def froude_number(contact_speed, gravity, diameter):
    """Fr = v0^2 / (g D_p) (dimensionless); inf at g = 0."""
    with np.errstate(divide="ignore"):
        return np.asarray(contact_speed, float) ** 2 / (np.asarray(gravity, float) * diameter)
