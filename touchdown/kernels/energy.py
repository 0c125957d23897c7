r"""Energy budget of a penetration on plain floats (SI).

From contact to the stop, :math:`\tfrac12 m v_0^2 + m g z_* = W_{inertial} + \tfrac12 k z_*^2`, with
:math:`W_{inertial} = \int_0^{z_*} m v^2/d_1\,dz = \tfrac{m b}{2}\int_0^{x_*} H\,dx` and
:math:`\int_0^{x_*} H\,dx = \beta(1-e^{-x_*}) + \gamma\varphi(x_*) + (\varphi(x_*) - x_*^2/2)`.
The inertial work is integrated in closed form, not taken as the remainder, so the balance is a real check.
With a bulk strength (:func:`touchdown.kernels.scaling.bulk_resistance`) its work
:math:`W_{bulk} = \int_0^{z_*} F_b\,dz = \pi p_b (D z^2/2 - z^3/3)` to :math:`z = D/2`, then
:math:`\pi p_b (D^3/12 + (z - D/2) D^2/4)`, enters the balance, and the inertial work is its remainder (in that law
the balance is the integral of the equation of motion, which the kernel solves exactly).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .scaling import Bulk
from .stopping import _phi

_TAIL_COEFFS = tuple((-1.0) ** n / np.prod(np.arange(1.0, n + 1.0)) for n in range(3, 20))


def _phi_minus_half_square(x):
    r""":math:`\varphi(x) - x^2/2 = \sum_{n\ge3} (-x)^n/n!`, series below 1/2."""
    x = np.asarray(x, float)
    small = np.abs(x) < 0.5
    xs = np.where(small, x, 0.0)
    series = np.zeros_like(xs)
    for c in reversed(_TAIL_COEFFS):
        series = c + xs * series
    return np.where(small, xs**3 * series, _phi(x) - 0.5 * x * x)


class EnergyBudget(NamedTuple):
    """Energies from contact to the stop [J]."""

    kinetic: np.ndarray
    gravity_work: np.ndarray
    inertial_drag: np.ndarray
    depth_drag: np.ndarray
    bulk_resistance: np.ndarray | float = 0.0

    def shares(self) -> dict[str, np.ndarray]:
        """Each energy as a share of the energy supplied (kinetic at contact plus gravity work): the inertial and
        depth drag shares (and the bulk resistance's) add up to 1; NaN where nothing is supplied."""
        with np.errstate(invalid="ignore", divide="ignore"):
            supplied = np.asarray(self.kinetic + self.gravity_work, float)
            return {
                name: np.asarray(getattr(self, name)) / supplied
                for name in ("inertial_drag", "depth_drag", "bulk_resistance", "gravity_work", "kinetic")
            }


def energy_budget(mass, d1, k, gravity, contact_speed, z_max, *, bulk: Bulk | None = None) -> EnergyBudget:
    """Kinetic energy at contact, gravity work, and the work of the inertial and depth drags up to ``z_max`` (and of
    the bulk resistance, given ``bulk``, a :class:`~touchdown.kernels.scaling.Bulk` of p_b [Pa] and D [m]).

    Inputs as in :func:`touchdown.kernels.penetration` (k > 0) plus ``z_max`` [m] from it; energies in J.
    """
    m, d1, k, g, v0, z = np.broadcast_arrays(
        *(np.asarray(a, float) for a in (mass, d1, k, gravity, contact_speed, z_max))
    )
    kinetic = 0.5 * m * v0**2
    gravity_work = m * g * z
    depth = 0.5 * k * z**2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x = 2.0 * z / d1
        b = k * d1**2 / (2.0 * m)
        beta, gamma = v0**2 / b, g * d1 / b
        integral = -beta * np.expm1(-x) + gamma * _phi(x) + _phi_minus_half_square(x)
        inertial = 0.5 * m * b * integral
    # no inertial drag at d1 = inf, no work without motion; k = 0 never stops and has no finite budget
    inertial = np.where(np.isinf(d1) | (z == 0), 0.0, inertial)
    if bulk is None:
        return EnergyBudget(kinetic, gravity_work, inertial, depth, np.zeros_like(depth))
    p_b, diameter = np.broadcast_arrays(np.asarray(bulk.strength, float), np.asarray(bulk.diameter, float))
    half = 0.5 * diameter
    within = np.minimum(z, half)
    bulk = np.pi * p_b * (within**2 * (0.5 * diameter - within / 3.0) + np.maximum(z - half, 0.0) * half**2)
    inertial = np.where(np.isinf(d1) | (z == 0), 0.0, kinetic + gravity_work - depth - bulk)
    return EnergyBudget(kinetic, gravity_work, inertial, depth, bulk)
