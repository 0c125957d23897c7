r"""Scaling laws of the drag parameters, on plain floats and numpy arrays in SI (arrays broadcast).

The one documented place of each formula. :mod:`touchdown.physics.formulary` wraps each in a unit-aware function
(Quantities in any unit in, an SI Quantity out) and :func:`touchdown.physics.drag.drag_parameters` combines them
with a set of model constants.

References
----------
Katsuragi, H. & Durian, D. J. 2013, Phys. Rev. E 87, 052208 (rigid-grain scaling, the seed's Eqs. 3-4).
Okubo, F. & Katsuragi, H. 2022, A&A, arXiv:2206.01037 (hierarchical grains, the seed's Eq. 7: "the seed").
Sunday, C. et al. 2022, A&A 658, A118 (low-gravity DEM penetration and the Froude number).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Bulk(NamedTuple):
    r"""The bulk resistance as a term of the equation of motion: the pressure :math:`p_b` [Pa] acting on the contact
    section of a sphere of diameter :math:`D` [m] (:func:`bulk_resistance`; docs/model.md, Bulk strength). Floats or
    arrays that broadcast with the scene's. The kernels take it by keyword (``bulk=Bulk(p_b, D)``); None is the
    seed's law."""

    strength: object
    diameter: object


def equivalent_density(mass, diameter):
    r"""Density of the equivalent sphere of a probe, :math:`\rho_p = 6m/(\pi D_p^3)`.

    Parameters
    ----------
    mass : array_like
        Mass :math:`m` that decelerates on contact [kg], > 0.
    diameter : array_like
        Contact diameter :math:`D_p` [m], > 0.

    Returns
    -------
    ndarray
        :math:`\rho_p` [kg/m3].

    Notes
    -----
    The drag model was calibrated on spheres; a probe of another shape is represented by a sphere of its contact
    diameter carrying its whole mass. Valid as far as that representation is.
    """
    return 6.0 * np.asarray(mass, float) / (np.pi * np.asarray(diameter, float) ** 3)


def inertial_length_rigid(friction, bulk_density, probe_density, diameter):
    r"""Inertial drag length of a rigid-grain bed, :math:`d_{1s} = \frac{0.25}{\mu}\frac{\rho_p}{\rho_g}D_p`.

    Parameters
    ----------
    friction : array_like
        Friction coefficient :math:`\mu` of the bed (tangent of the angle of repose), > 0.
    bulk_density : array_like
        Bulk density :math:`\rho_g` of the bed [kg/m3], > 0.
    probe_density : array_like
        Projectile density :math:`\rho_p` [kg/m3], > 0.
    diameter : array_like
        Projectile diameter :math:`D_p` [m], > 0.

    Returns
    -------
    ndarray
        :math:`d_{1s}` [m].

    Notes
    -----
    Katsuragi & Durian (2013), Eq. 3 of the seed; measured for spheres in rigid grains at 1 g. It does not depend
    on gravity. Okubo & Katsuragi (2022) find the same form with a factor ~0.5 in their small container
    (``d1_factor`` in :class:`~touchdown.physics.constants.ModelConstants`).
    """
    return (
        0.25
        / np.asarray(friction, float)
        * np.asarray(probe_density, float)
        / np.asarray(bulk_density, float)
        * diameter
    )


def depth_drag_rigid(friction, bulk_density, probe_density, mass, gravity, diameter):
    r"""Depth-drag coefficient of a rigid-grain bed, :math:`k_s = 12\mu(\rho_g/\rho_p)^{1/2}\,mg/D_p`.

    Parameters
    ----------
    friction : array_like
        Friction coefficient :math:`\mu`, > 0.
    bulk_density, probe_density : array_like
        :math:`\rho_g` and :math:`\rho_p` [kg/m3], > 0.
    mass : array_like
        Probe mass :math:`m` [kg], > 0.
    gravity : array_like
        Surface gravity :math:`g` [m/s2], > 0.
    diameter : array_like
        :math:`D_p` [m], > 0.

    Returns
    -------
    ndarray
        :math:`k_s` [kg/s2].

    Notes
    -----
    Katsuragi & Durian (2013), Eq. 4 of the seed, measured at 1 g. :math:`k_s \propto g` is how the model reaches
    low gravity, an extrapolation: it makes the penetration Froude-scaled, which DEM supports for cohesionless grains
    (Sunday et al. 2022) while the one instrumented low-gravity experiment (Murdoch et al. 2017) finds depths
    independent of g, as k independent of g would give (docs/validation.md).
    """
    ratio = np.asarray(bulk_density, float) / np.asarray(probe_density, float)
    return 12.0 * np.asarray(friction, float) * np.sqrt(ratio) * np.asarray(mass, float) * gravity / diameter


def strength_number(grain_strength, probe_density, contact_speed, reference_pressure):
    r"""Grain strength over impact dynamic pressure, :math:`\Pi' = (Y_g/p_{ref})\,/\,(\rho_p v_0^2/1\,\mathrm{Pa})`.

    Parameters
    ----------
    grain_strength : array_like
        Compression strength :math:`Y_g` of one grain [Pa], > 0.
    probe_density : array_like
        :math:`\rho_p` [kg/m3], > 0.
    contact_speed : array_like
        :math:`v_0` [m/s], >= 0 (:math:`\Pi' = \infty` at rest).
    reference_pressure : float
        :math:`p_{ref}` [Pa] (``reference_pressure`` of the model, 1 kPa).

    Returns
    -------
    ndarray
        :math:`\Pi'` (dimensionless); inf at :math:`v_0 = 0`.

    Notes
    -----
    The seed writes :math:`Y_g/\rho_p v_0^2`, but its fit constants :math:`C, \alpha` reproduce its Table 2 only with
    :math:`Y_g` in kPa and :math:`\rho_p v_0^2` in Pa, i.e. :math:`\Pi' = 10^{-3}\,Y_g/\rho_p v_0^2` in SI.
    """
    dynamic = np.asarray(probe_density, float) * np.asarray(contact_speed, float) ** 2
    with np.errstate(divide="ignore", over="ignore"):  # inf at rest, and where the dynamic pressure underflows
        return (np.asarray(grain_strength, float) / reference_pressure) / dynamic


def depth_drag_ratio(pi_prime, coefficient, exponent, rigid_ratio):
    r"""Depth drag of hierarchical grains over its rigid value, :math:`k/k_s = \max(R,\ C\,\Pi'^{-\alpha})`.

    Parameters
    ----------
    pi_prime : array_like
        :math:`\Pi'` from :func:`strength_number`, > 0 (inf gives the plateau).
    coefficient, exponent : array_like
        :math:`C` (2.4 +- 0.3) and :math:`\alpha` (0.32 +- 0.03) of the seed's fracture law.
    rigid_ratio : array_like
        The plateau :math:`R` of strong grains (1 +- 0.3).

    Returns
    -------
    ndarray
        :math:`k/k_s` (dimensionless).

    Notes
    -----
    Okubo & Katsuragi (2022), Eq. 7, measured for :math:`8.5\times10^{-4} < \Pi' < 1` (fracture regime); for strong
    grains :math:`k \to k_s` (plateau). The crossover is at :math:`\Pi'_c = (C/R)^{1/\alpha}` (15 with the defaults).
    """
    with np.errstate(divide="ignore"):
        fracture = coefficient * np.asarray(pi_prime, float) ** (-exponent)
    return np.maximum(rigid_ratio, fracture)


def froude_number(contact_speed, gravity, diameter):
    r"""Impact Froude number :math:`Fr = v_0^2/(g D_p)`.

    Parameters
    ----------
    contact_speed : array_like
        :math:`v_0` [m/s], >= 0.
    gravity : array_like
        :math:`g` [m/s2], > 0 (inf at g = 0).
    diameter : array_like
        :math:`D_p` [m], > 0.

    Returns
    -------
    ndarray
        :math:`Fr` (dimensionless).

    Notes
    -----
    Sunday et al. (2022): penetration is quasi-static below :math:`Fr \approx 1.5` and inertial above (they studied
    up to 10). The seed's drops span Fr of about 1 to 50.
    """
    with np.errstate(divide="ignore"):
        return np.asarray(contact_speed, float) ** 2 / (np.asarray(gravity, float) * diameter)


#: Bearing capacity factor of a deep circular footing on a cohesive (undrained) soil, Skempton (1951); the same
#: factor as the mean pressure under a plastic spherical indenter, about 3 times the yield stress 2c (Tabor 1951).
BEARING_FACTOR = 6.0


def bearing_pressure(cohesion, bearing_factor=BEARING_FACTOR):
    r"""Bulk (bearing) pressure of a cohesive regolith on a penetrating probe, :math:`p_b = N_c\,c`.

    Parameters
    ----------
    cohesion : array_like
        Cohesion :math:`c` of the regolith [Pa], >= 0.
    bearing_factor : array_like
        :math:`N_c` (dimensionless), 6 by default (:data:`BEARING_FACTOR`).

    Returns
    -------
    ndarray
        :math:`p_b` [Pa].

    Notes
    -----
    The pressure at which a cohesive soil yields under a circular punch well below its surface: Prandtl (1920) gives
    :math:`N_c = \pi + 2 = 5.14` for a strip at the surface, Skempton (1951) about 6 for a circle and up to 9 at
    depth; the mean pressure under a plastically indenting sphere is about 3 times the uniaxial yield stress
    (Tabor 1951), 3 x 2c for a Tresca material. Valid where the grains' cohesion, not their weight, sets the
    failure: at small-body gravity :math:`\rho_g g z \ll c` (docs/model.md, Bulk strength). The catalogue's
    bulk strengths from a cohesion are this with :math:`N_c = 6`.
    """
    return np.asarray(bearing_factor, float) * np.asarray(cohesion, float)


def bulk_resistance(bulk_strength, diameter, depth):
    r"""Force of the bulk pressure on a sphere's contact cross-section,
    :math:`F_b = p_b\,\pi(D z - z^2)` for :math:`z \le D/2`, :math:`p_b\,\pi D^2/4` beyond.

    Parameters
    ----------
    bulk_strength : array_like
        Bulk (bearing) pressure :math:`p_b` [Pa], >= 0.
    diameter : array_like
        Sphere diameter :math:`D` [m], > 0.
    depth : array_like
        Depth :math:`z` of the sphere's lowest point below the surface [m], >= 0.

    Returns
    -------
    ndarray
        :math:`F_b` [N].

    Notes
    -----
    :math:`\pi(Dz - z^2)` is the area of the circle where a sphere sunk to depth z cuts the surface plane; beyond
    the equator the section is the full disc. The pressure acts on the projected area, as in spherical indentation
    (Tabor 1951) and the bearing capacity of a footing (Terzaghi 1943), without the rise of N_c with depth.
    """
    z = np.minimum(np.asarray(depth, float), 0.5 * np.asarray(diameter, float))
    return np.asarray(bulk_strength, float) * np.pi * (diameter * z - z * z)


def acceleration(mass, d1, k, gravity, depth, velocity, *, bulk: Bulk | None = None):
    r"""Kinematic acceleration of the probe in the bed, down positive: the equation of motion of the seed's law,

    .. math:: \ddot z = g - \frac{\dot z^2}{d_1} - \frac{k}{m} z \; \left[ - \frac{F_b(z)}{m} \right]

    with the bulk resistance :math:`F_b` of :func:`bulk_resistance` when ``bulk`` (a :class:`Bulk`) is given.
    ``mass`` [kg], ``d1`` [m] (inf: no inertial drag), ``k`` [kg/s2], ``gravity`` [m/s2], ``depth`` [m]
    and ``velocity`` [m/s] (arrays broadcast). Valid while the probe moves down (v >= 0); Okubo & Katsuragi (2022),
    Eq. 1. The one deceleration every trajectory, simulated record and fit evaluates.
    """
    kappa = k / mass
    out = gravity - velocity**2 / d1 - kappa * depth
    if bulk is not None:
        out = out - bulk_resistance(bulk.strength, bulk.diameter, depth) / mass
    return out
