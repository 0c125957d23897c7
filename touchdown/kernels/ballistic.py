r"""The flight between contacts: a vertical hop in uniform gravity, on plain floats and numpy arrays (SI).

Head-on on level ground without spin, a probe leaving the surface at :math:`v` rises and falls back at :math:`v`
(docs/model.md, After the stop). Valid while the hop height is small against the body's radius.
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
