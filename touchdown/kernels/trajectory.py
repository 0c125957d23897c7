r"""Penetration trajectory z(t), v(t), a(t) from contact to the stop, on plain floats (SI).

Depth is sampled in :math:`\varphi` (:math:`x = x_*\sin^2\varphi`, as for the stopping time), the speed follows in
closed form from :math:`v^2 = bH(x)`, and the time at each sample is the running Gauss-Kronrod integral of
:math:`dz/v`, so the last time equals the stopping time of :func:`touchdown.kernels.penetration` to quadrature
precision. The deceleration is :math:`v^2/d_1 + kz/m - g`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .stopping import (
    _GK_NODES,
    _GK_WEIGHTS,
    _feature_edges,
    _h_end,
    _h_start,
    penetration,
    stop_depth_dimensionless,
    time_integrand,
)


class Trajectory(NamedTuple):
    """Samples of one penetration from contact (first) to the stop (last)."""

    time: np.ndarray  #: [s]
    depth: np.ndarray  #: [m], down positive
    velocity: np.ndarray  #: [m/s], down positive
    acceleration: np.ndarray  #: [m/s2], down positive (negative while decelerating)


def trajectory(mass, d1, k, gravity, contact_speed, samples=400) -> Trajectory:
    """Trajectory of one scene (scalars, SI) at ``samples`` points, denser where the motion changes fastest.

    Requires k > 0 (a stop). ``d1 = inf`` gives the harmonic oscillator in closed form.
    """
    m, d1, k, g, v0 = (float(a) for a in (mass, d1, k, gravity, contact_speed))
    kappa = k / m
    if np.isinf(d1):
        omega = np.sqrt(kappa)
        t_stop = penetration(m, d1, k, g, v0).t_stop
        t = np.linspace(0.0, float(t_stop), samples)
        z = g / kappa * (1 - np.cos(omega * t)) + v0 / omega * np.sin(omega * t)
        v = g / omega * np.sin(omega * t) + v0 * np.cos(omega * t)
        return Trajectory(t, z, v, g - kappa * z)
    b = k * d1**2 / (2 * m)
    beta, gamma = v0**2 / b, g * d1 / b
    x_star = float(stop_depth_dimensionless(beta, gamma))
    edges = np.unique(_feature_edges(np.array([beta]), np.array([gamma]), np.array([x_star]))[0])
    per_panel = max(2, samples // (edges.size - 1))
    phi = np.unique(
        np.concatenate([np.linspace(lo, hi, per_panel) for lo, hi in zip(edges[:-1], edges[1:], strict=True)])
    )
    lo, hi = phi[:-1], phi[1:]
    mid, rad = 0.5 * (lo + hi), 0.5 * (hi - lo)
    nodes = mid[:, None] + rad[:, None] * _GK_NODES
    steps = rad * (time_integrand(nodes, beta, gamma, x_star) @ _GK_WEIGHTS)
    tau = np.concatenate([[0.0], np.cumsum(steps)])
    x = x_star * np.sin(phi) ** 2
    s = x_star * np.cos(phi) ** 2
    with np.errstate(under="ignore"):
        h = np.where(x < s, _h_start(x, beta, gamma), _h_end(s, x, x_star, beta, gamma))
    z = 0.5 * d1 * x
    v = np.sqrt(b * np.maximum(h, 0.0))
    v[-1] = 0.0
    t = tau / np.sqrt(2.0 * kappa)
    return Trajectory(t, z, v, g - v**2 / d1 - kappa * z)
