r"""Penetration trajectory z(t), v(t), a(t) from contact to the stop, on plain floats (SI).

Depth is sampled in :math:`u` (:math:`x + \ell = (x_* + \ell) u^2(3-2u)`, with the slow-start shift :math:`\ell`, as
for the stopping time), the speed follows in closed form from :math:`v^2 = bH(x)`, and the time at each sample is
the running Gauss-Kronrod integral of :math:`dz/v`, so the last time equals the stopping time of
:func:`touchdown.kernels.penetration` to quadrature precision. The deceleration is :math:`v^2/d_1 + kz/m - g`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _bulk
from ._compiled import ufunc
from ._stop_time import GK_NODES, GK_WEIGHTS, feature_edges, start_shift
from .scaling import Bulk, acceleration
from .stopping import penetration, stop_depth_dimensionless


class Trajectory(NamedTuple):
    """Samples of one penetration from contact (first) to the stop (last)."""

    time: np.ndarray  #: [s]
    depth: np.ndarray  #: [m], down positive
    velocity: np.ndarray  #: [m/s], down positive
    acceleration: np.ndarray  #: [m/s2], down positive (negative while decelerating)


def trajectory(mass, d1, k, gravity, contact_speed, samples=400, *, bulk: Bulk | None = None) -> Trajectory:
    """Trajectory of one scene (scalars, SI) at ``samples`` points, denser where the motion changes fastest.

    Requires a stop (k > 0, or a bulk strength that stops the probe). ``d1 = inf`` gives the harmonic oscillator in
    closed form. With ``bulk`` (a :class:`~touchdown.kernels.scaling.Bulk` of p_b [Pa] > 0 and D [m]), the law with
    the bulk resistance
    (:func:`touchdown.kernels._bulk.bulk_path`): the time is the running quadrature of each phase's closed-form
    speed, and the deceleration includes :func:`~touchdown.kernels.scaling.bulk_resistance` / m.
    """
    m, d1, k, g, v0 = (float(a) for a in (mass, d1, k, gravity, contact_speed))
    kappa = k / m
    if bulk is not None and float(bulk.strength) > 0.0:
        t, z, v = _bulk.bulk_path(m, d1, k, g, v0, float(bulk.strength), float(bulk.diameter), max(int(samples), 4))
        return Trajectory(t, z, v, acceleration(m, d1, k, g, z, v, bulk=bulk))
    if np.isinf(d1):
        omega = np.sqrt(kappa)
        t_stop = penetration(m, d1, k, g, v0).t_stop
        t = np.linspace(0.0, float(t_stop), samples)
        z = g / kappa * (1 - np.cos(omega * t)) + v0 / omega * np.sin(omega * t)
        v = g / omega * np.sin(omega * t) + v0 * np.cos(omega * t)
        return Trajectory(t, z, v, acceleration(m, d1, k, g, z, v))
    b = k * d1**2 / (2 * m)
    beta, gamma = v0**2 / b, g * d1 / b
    x_star = float(stop_depth_dimensionless(beta, gamma))
    shift = start_shift(beta, gamma, x_star)
    edges = feature_edges(beta, gamma, x_star, shift)
    exp_neg_xstar = np.exp(-x_star)
    per_panel = max(2, samples // (edges.size - 1))
    grid = np.unique(
        np.concatenate([np.linspace(lo, hi, per_panel) for lo, hi in zip(edges[:-1], edges[1:], strict=True)])
    )
    lo, hi = grid[:-1], grid[1:]
    mid, rad = 0.5 * (lo + hi), 0.5 * (hi - lo)
    nodes = mid[:, None] + rad[:, None] * GK_NODES
    steps = rad * (ufunc("time_integrand")(nodes, beta, gamma, x_star, exp_neg_xstar, shift) @ GK_WEIGHTS)
    tau = np.concatenate([[0.0], np.cumsum(steps)])
    x = np.maximum(ufunc("depth_of_u")(grid, x_star, shift), 0.0)
    s = ufunc("remaining_of_u")(grid, x_star, shift)
    h = ufunc("h_function")(x, s, beta, gamma, x_star, exp_neg_xstar)
    z = 0.5 * d1 * x
    v = np.sqrt(b * np.maximum(h, 0.0))
    v[-1] = 0.0
    t = tau / np.sqrt(2.0 * kappa)
    return Trajectory(t, z, v, acceleration(m, d1, k, g, z, v))


def sample_motion(mass, d1, k, gravity, contact_speed, times, *, bulk: Bulk | None = None):
    """Depth [m], velocity [m/s] and kinematic acceleration [m/s2] at ``times`` [s], contact at t = 0: free fall
    under gravity before it, the penetration, and rest at the stop after it (the model has no rebound); with
    ``bulk`` (a :class:`~touchdown.kernels.scaling.Bulk`), the law with the bulk resistance.

    Inside the penetration the closed-form trajectory (:func:`trajectory`, 2000 samples) is interpolated by cubic
    Hermite splines through its exact (time, depth, velocity) and (time, velocity, acceleration) samples; the
    acceleration there is the equation of motion's, g - v^2/d1 - k z/m, at the interpolated depth and speed.
    """
    from scipy.interpolate import CubicHermiteSpline

    m, g, v0 = float(mass), float(gravity), float(contact_speed)
    path = trajectory(m, d1, k, g, v0, 2000, bulk=bulk)
    t_stop, z_stop = float(path.time[-1]), float(path.depth[-1])
    times = np.asarray(times, float)
    depth, velocity, accel = (np.empty_like(times) for _ in range(3))
    before, during, after = times < 0, (times >= 0) & (times <= t_stop), times > t_stop
    tb = times[before]
    depth[before], velocity[before], accel[before] = v0 * tb + 0.5 * g * tb**2, v0 + g * tb, g
    unique = np.concatenate([[True], np.diff(path.time) > 0])
    z_of_t = CubicHermiteSpline(path.time[unique], path.depth[unique], path.velocity[unique])
    v_of_t = CubicHermiteSpline(path.time[unique], path.velocity[unique], path.acceleration[unique])
    td = times[during]
    depth[during], velocity[during] = z_of_t(td), v_of_t(td)
    accel[during] = acceleration(m, d1, k, g, depth[during], velocity[during], bulk=bulk)
    depth[after], velocity[after], accel[after] = z_stop, 0.0, 0.0
    return depth, velocity, accel
