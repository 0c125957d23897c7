r"""Formulary of the granular drag model, unit-aware (astropy Quantities in, Quantities out).

Each function converts its inputs to SI at the boundary (:func:`~touchdown.physics.validation.to_si`), calls the
plain-float kernel in :mod:`touchdown.kernels.scaling`, and reattaches the unit.

References
----------
Katsuragi, H. & Durian, D. J. 2013, Phys. Rev. E 87, 052208 (rigid-grain scaling, the seed's Eqs. 3-4).
Okubo, F. & Katsuragi, H. 2022, A&A (arXiv:2206.01037) (hierarchical grains, the seed's Eq. 7).
"""

from __future__ import annotations

import astropy.units as u

from ..kernels import scaling
from .constants import ModelConstants
from .validation import to_si

_DENSITY = u.kg / u.m**3


def equivalent_density(mass, diameter) -> u.Quantity:
    r"""Density of the equivalent sphere of a probe, :math:`\rho_p = 6m/(\pi D_p^3)`.

    Parameters
    ----------
    mass : Quantity [mass]
        Mass :math:`m` that decelerates on contact, > 0.
    diameter : Quantity [length]
        Contact diameter :math:`D_p`, > 0.

    Returns
    -------
    Quantity [kg/m3]

    Notes
    -----
    The drag model was calibrated on spheres; a probe of another shape is represented by a sphere of its contact
    diameter carrying its whole mass. Valid as far as that representation is.
    """
    m = to_si("mass", mass, u.kg)
    d = to_si("diameter", diameter, u.m)
    return scaling.equivalent_density(m, d) * _DENSITY


def inertial_length_rigid(friction, bulk_density, probe_density, diameter) -> u.Quantity:
    r"""Inertial drag length of a rigid-grain bed, :math:`d_{1s} = \frac{0.25}{\mu}\frac{\rho_p}{\rho_g}D_p`.

    Parameters
    ----------
    friction : float
        Friction coefficient :math:`\mu` of the bed (tangent of the angle of repose), > 0.
    bulk_density : Quantity [density]
        Bulk density :math:`\rho_g` of the bed, > 0.
    probe_density : Quantity [density]
        Projectile density :math:`\rho_p`, > 0.
    diameter : Quantity [length]
        Projectile diameter :math:`D_p`, > 0.

    Returns
    -------
    Quantity [m]

    Notes
    -----
    Katsuragi & Durian (2013), Eq. 3 of the seed; measured for spheres in rigid grains at 1 g. It does not depend
    on gravity. Okubo & Katsuragi (2022) find the same form with a factor ~0.5 in their small container
    (``d1_factor`` in :class:`~touchdown.physics.constants.ModelConstants`).
    """
    mu = to_si("friction", friction, u.one)
    rho_g = to_si("bulk_density", bulk_density, _DENSITY)
    rho_p = to_si("probe_density", probe_density, _DENSITY)
    d = to_si("diameter", diameter, u.m)
    return scaling.inertial_length_rigid(mu, rho_g, rho_p, d) * u.m


def depth_drag_rigid(friction, bulk_density, probe_density, mass, gravity, diameter) -> u.Quantity:
    r"""Depth-drag coefficient of a rigid-grain bed, :math:`k_s = 12\mu(\rho_g/\rho_p)^{1/2}\,mg/D_p`.

    Parameters
    ----------
    friction : float
        Friction coefficient :math:`\mu`, > 0.
    bulk_density, probe_density : Quantity [density]
        :math:`\rho_g` and :math:`\rho_p`, > 0.
    mass : Quantity [mass]
        Probe mass :math:`m`, > 0.
    gravity : Quantity [acceleration]
        Surface gravity :math:`g`, > 0.
    diameter : Quantity [length]
        :math:`D_p`, > 0.

    Returns
    -------
    Quantity [kg/s2]

    Notes
    -----
    Katsuragi & Durian (2013), Eq. 4 of the seed. :math:`k_s \propto g`: this is how the model is scaled to low
    gravity, an extrapolation from 1 g experiments (supported for the depth by Altshuler et al. 2014 and
    Murdoch et al. 2017, who find penetration depths independent of g).
    """
    mu = to_si("friction", friction, u.one)
    rho_g = to_si("bulk_density", bulk_density, _DENSITY)
    rho_p = to_si("probe_density", probe_density, _DENSITY)
    m = to_si("mass", mass, u.kg)
    g = to_si("gravity", gravity, u.m / u.s**2)
    d = to_si("diameter", diameter, u.m)
    return scaling.depth_drag_rigid(mu, rho_g, rho_p, m, g, d) * u.kg / u.s**2


def strength_number(grain_strength, probe_density, contact_speed, model: ModelConstants) -> u.Quantity:
    r"""Grain strength over impact dynamic pressure, :math:`\Pi' = (Y_g/p_{ref})\,/\,(\rho_p v_0^2/1\,\mathrm{Pa})`.

    Parameters
    ----------
    grain_strength : Quantity [pressure]
        Compression strength :math:`Y_g` of one grain, > 0.
    probe_density : Quantity [density]
        :math:`\rho_p`, > 0.
    contact_speed : Quantity [speed]
        :math:`v_0 \ge 0` (:math:`\Pi' = \infty` at rest).
    model : ModelConstants
        Supplies :math:`p_{ref}` (``reference_pressure``, 1 kPa by default).

    Returns
    -------
    Quantity [dimensionless]

    Notes
    -----
    The seed writes :math:`Y_g/\rho_p v_0^2`, but its fit constants :math:`C, \alpha` reproduce its Table 2 only with
    :math:`Y_g` in kPa and :math:`\rho_p v_0^2` in Pa, i.e. :math:`\Pi' = 10^{-3}\,Y_g/\rho_p v_0^2` in SI.
    """
    y = to_si("grain_strength", grain_strength, u.Pa)
    rho_p = to_si("probe_density", probe_density, _DENSITY)
    v0 = to_si("contact_speed", contact_speed, u.m / u.s, allow_zero=True)
    return scaling.strength_number(y, rho_p, v0, model.reference_pressure.value) * u.one


def depth_drag_ratio(pi_prime, model: ModelConstants) -> u.Quantity:
    r"""Depth drag of hierarchical grains over its rigid value, :math:`k/k_s = \max(R,\ C\,\Pi'^{-\alpha})`.

    Parameters
    ----------
    pi_prime : float or Quantity [dimensionless]
        :math:`\Pi'` from :func:`strength_number`, > 0.
    model : ModelConstants
        :math:`C` (``strength_coefficient``, 2.4 +- 0.3), :math:`\alpha` (``strength_exponent``, 0.32 +- 0.03) and
        the rigid plateau :math:`R` (``rigid_ratio``, 1 +- 0.3).

    Returns
    -------
    Quantity [dimensionless]

    Notes
    -----
    Okubo & Katsuragi (2022), Eq. 7, measured for :math:`8.5\times10^{-4} < \Pi' < 1` (fracture regime); for strong
    grains :math:`k \to k_s` (plateau). The crossover is at :math:`\Pi'_c = (C/R)^{1/\alpha}` (15 with the defaults).
    """
    p = to_si("pi_prime", pi_prime, u.one, allow_inf=True)
    return (
        scaling.depth_drag_ratio(
            p, model.strength_coefficient.value, model.strength_exponent.value, model.rigid_ratio.value
        )
        * u.one
    )


def froude_number(contact_speed, gravity, diameter) -> u.Quantity:
    r"""Impact Froude number :math:`Fr = v_0^2/(g D_p)`.

    Parameters
    ----------
    contact_speed : Quantity [speed]
        :math:`v_0 \ge 0`.
    gravity : Quantity [acceleration]
        :math:`g > 0`.
    diameter : Quantity [length]
        :math:`D_p > 0`.

    Returns
    -------
    Quantity [dimensionless]

    Notes
    -----
    Sunday et al. (2022): penetration is quasi-static below :math:`Fr \approx 1.5` and inertial above (they studied
    up to 10).
    """
    v0 = to_si("contact_speed", contact_speed, u.m / u.s, allow_zero=True)
    g = to_si("gravity", gravity, u.m / u.s**2)
    d = to_si("diameter", diameter, u.m)
    return scaling.froude_number(v0, g, d) * u.one
