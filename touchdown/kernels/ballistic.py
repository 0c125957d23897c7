r"""The flight between contacts: a vertical hop in uniform gravity, on plain floats and numpy arrays (SI).

Head-on on level ground without spin, a probe leaving the surface at :math:`v` rises and falls back at :math:`v`
(docs/model.md, After the stop). Valid while the hop height is small against the body's radius. The body's spin
enters as first-order bounds (:func:`coriolis_drift`, :func:`eotvos_share`), not as a path.
"""

from __future__ import annotations

import numpy as np


def hop_time(exit_speed, gravity):
    r"""Time of flight of a vertical hop, :math:`t_{hop} = 2 v / g`.

    Parameters
    ----------
    exit_speed : array_like
        Speed leaving the surface :math:`v` [m/s], >= 0.
    gravity : array_like
        Surface gravity :math:`g` [m/s2], > 0 (uniform over the hop).

    Returns
    -------
    ndarray
        :math:`t_{hop}` [s].

    Notes
    -----
    Uniform gravity: valid for :math:`h = v^2/(2g) \ll R`, the body's radius; the radial two-body flight is longer.
    """
    return 2.0 * np.asarray(exit_speed, float) / np.asarray(gravity, float)


def hop_height(exit_speed, gravity):
    r"""Height of a vertical hop, :math:`h = v^2 / (2 g)`.

    Parameters
    ----------
    exit_speed : array_like
        Speed leaving the surface :math:`v` [m/s], >= 0.
    gravity : array_like
        Surface gravity :math:`g` [m/s2], > 0.

    Returns
    -------
    ndarray
        :math:`h` [m].

    Notes
    -----
    Uniform gravity, as :func:`hop_time`.
    """
    return np.asarray(exit_speed, float) ** 2 / (2.0 * np.asarray(gravity, float))


def leaves_crater(exit_speed, gravity, depth):
    r"""Whether a rebound at :math:`v` lifts the probe out of the crater of depth :math:`z` it made,
    :math:`v^2 > 2 g z` (else it settles in it: the end of the hop sequence; docs/model.md, After the stop).

    Parameters
    ----------
    exit_speed : array_like
        Rebound speed :math:`v = e_n v_{in}` [m/s], >= 0.
    gravity : array_like
        Surface gravity :math:`g` [m/s2], >= 0.
    depth : array_like
        The contact's stopping depth :math:`z_{max}` [m], >= 0.

    Returns
    -------
    ndarray of bool
    """
    return np.asarray(exit_speed, float) ** 2 > 2.0 * np.asarray(gravity, float) * np.asarray(depth, float)


def coriolis_drift(exit_speed, gravity, spin):
    r"""Westward drift of a vertical hop on a spinning body, at the equator, to first order in :math:`\Omega t_{hop}`:

    .. math::

        \Delta x = \frac{4}{3} \frac{\Omega v^3}{g^2}.

    Parameters
    ----------
    exit_speed : array_like
        Speed leaving the surface :math:`v` [m/s], >= 0 (vertical).
    gravity : array_like
        Surface gravity :math:`g` [m/s2], > 0, the centrifugal part included (uniform over the hop).
    spin : array_like
        The body's angular speed :math:`\Omega = 2\pi / P` [rad/s], >= 0.

    Returns
    -------
    ndarray
        :math:`\Delta x` [m] (westward; at latitude :math:`\phi` it is :math:`\cos\phi` times this: a bound).

    Notes
    -----
    The Coriolis deflection of a body thrown vertically upward in uniform gravity (Landau & Lifshitz, Mechanics,
    section 39; Goldstein, Classical Mechanics, section 4.10). Valid for :math:`\Omega t_{hop} \ll 1`: the next
    term is of relative order :math:`(\Omega t_{hop})^2` (docs/model.md, After the stop).
    """
    v, g = np.asarray(exit_speed, float), np.asarray(gravity, float)
    return 4.0 / 3.0 * np.asarray(spin, float) * v**3 / g**2


def eotvos_share(along_speed, gravity, spin):
    r"""Share by which the Coriolis force's vertical part changes the gravity a hop feels, at the equator:

    .. math::

        s = \frac{2 \Omega |u|}{g},

    an eastward hop feeling :math:`g (1 - s)` (a longer flight), a westward one :math:`g (1 + s)`.

    Parameters
    ----------
    along_speed : array_like
        Speed along the surface :math:`u` [m/s] (its sign does not matter: the heading is not known).
    gravity : array_like
        Gravity normal to the surface :math:`g` [m/s2], > 0.
    spin : array_like
        The body's angular speed :math:`\Omega` [rad/s], >= 0.

    Returns
    -------
    ndarray
        :math:`s` (dimensionless; the flight :math:`2 v / g` lies within :math:`[1/(1+s), 1/(1-s)]` of itself).

    Notes
    -----
    The Eotvos effect, first order in :math:`\Omega t_{hop}`; as :math:`s \to 1` the Coriolis force's vertical part
    is as large as gravity and the bound fails (docs/model.md, After the stop).
    """
    return 2.0 * np.asarray(spin, float) * np.abs(np.asarray(along_speed, float)) / np.asarray(gravity, float)
