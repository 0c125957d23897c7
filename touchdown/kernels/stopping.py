r"""Closed-form penetration kernel for the drag law :math:`m\ddot z = mg - m\dot z^2/d_1 - kz`.

Plain floats and numpy arrays in SI; this module never imports astropy.

Dimensionless form
------------------
With :math:`x = 2z/d_1`, :math:`b = k d_1^2/(2m)`, :math:`\beta = v_0^2/b = 2 m v_0^2/(k d_1^2)` and
:math:`\gamma = g d_1/b = 2 m g/(k d_1)`, the seed's Eq. 2 (Okubo & Katsuragi 2022; Katsuragi & Durian 2013) reads

.. math:: v^2 = b\,H(x), \qquad H(x) = \beta e^{-x} + (1+\gamma)(1-e^{-x}) - x .

The stop :math:`H(x_*) = 0` is, after multiplying by :math:`e^{x}`,

.. math:: \psi(x) - \gamma\,\mathrm{expm1}(x) = \beta, \qquad \psi(x) = 1 + (x-1)e^{x},

whose positive root is :math:`x_* = 1 + \gamma + W_0\big((\beta - 1 - \gamma) e^{-1-\gamma}\big)`
(Lambert W, principal branch). Written as :math:`x_* = \gamma + \omega` with :math:`\omega = 1 + W_0`, the sum has
no cancellation; :math:`\omega` is taken from the branch-point series where the argument nears :math:`-1/e`
(shallow penetration, :math:`z_* \ll d_1`) and from a Lambert W refined by Halley steps elsewhere, then polished
by Newton steps on a cancellation-free residual, per scene in compiled code. The stopping time is
:math:`t_* = (2k/m)^{-1/2}\int_0^{x_*} H^{-1/2}\,dx`, integrated after the smoothstep map :math:`x = x_* u^2(3-2u)`
(shifted under a slow start), which removes the inverse-square-root singularities at the stop and at the start, by
adaptive Gauss-Kronrod panels cut at the integrand's features (see :func:`stop_time_dimensionless`). The deceleration :math:`D(z) = \dot z^2/d_1 + kz/m - g` obeys :math:`dD/dz = k/m - 2D/d_1`, so it is
monotonic in depth and its peak is at contact or at the stop.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..exceptions import ConvergenceError
from . import _bulk, _compiled, _depth, _stop_time
from .scaling import Bulk

#: Relative tolerance of the Newton polish of the stopping depth, and most Newton (and Halley) steps allowed.
ROOT_RTOL = _depth.ROOT_RTOL
ROOT_MAX_STEPS = _depth.ROOT_MAX_STEPS
#: Relative tolerance (QUADPACK error estimate) of the stopping-time quadrature: the issue's 1e-10. The estimate is
#: conservative once the features have their edges: over 5.3e6 audited scenes the error it left was below 3e-15.
TIME_RTOL = 1e-10


class Penetration(NamedTuple):
    """Stopping depth, stopping time and peak deceleration of one or many scenes (SI)."""

    z_max: np.ndarray
    """Depth of the stop below the contact point [m]; ``inf`` where the probe never stops."""
    t_stop: np.ndarray
    """Time from contact to the stop [s]; ``inf`` where the probe never stops."""
    peak_deceleration: np.ndarray
    """Largest deceleration :math:`\\dot z^2/d_1 + kz/m - g` over the penetration [m/s2]."""
    peak_at_contact: np.ndarray
    """True where the peak is at contact, False where it is at the stop."""
    stops: np.ndarray
    """False where the probe never stops (k = 0 with motion)."""


def _chi(x):
    r""":math:`\chi(x) = \mathrm{expm1}(x) - x = \sum_{n\ge2} x^n/n!`, to full precision at any x (ufunc)."""
    return _compiled.ufunc("chi")(np.asarray(x, float))


def _phi(x):
    r""":math:`\varphi(x) = x + \mathrm{expm1}(-x) = \chi(-x) \ge 0`."""
    return _chi(-np.asarray(x, float))


def _require_depth_converged(ok):
    """Raise ConvergenceError naming how many scenes' stopping depths missed ROOT_RTOL."""
    if not np.all(ok):
        raise ConvergenceError(
            f"stopping depth did not converge to rtol={ROOT_RTOL:.1e} in {ROOT_MAX_STEPS} Newton steps "
            f"for {int(np.count_nonzero(~ok))} scene(s)"
        )


def _require_time_converged(ok):
    """Raise ConvergenceError naming how many scenes' stopping times missed TIME_RTOL."""
    if not np.all(ok):
        raise ConvergenceError(
            f"stopping time did not converge to rtol={TIME_RTOL:.0e} within {_stop_time.MAX_PANELS} panels "
            f"for {int(np.count_nonzero(~ok))} scene(s)"
        )


def stop_depth_dimensionless(beta, gamma):
    r"""Dimensionless stopping depth :math:`x_* = 2 z_{max}/d_1` of the drag law.

    Solves :math:`\psi(x) - \gamma\,\mathrm{expm1}(x) = \beta` for its positive root,
    :math:`x_* = \gamma + 1 + W_0\big((\beta-1-\gamma)e^{-1-\gamma}\big)`.

    Parameters
    ----------
    beta : array_like
        :math:`\beta = 2 m v_0^2/(k d_1^2) \ge 0` (dimensionless): impact energy over depth-drag scale.
    gamma : array_like
        :math:`\gamma = 2 m g/(k d_1) \ge 0` (dimensionless): gravity over depth drag.

    Returns
    -------
    ndarray
        :math:`x_*`, with relative error below ``ROOT_RTOL`` after the Newton polish.

    Raises
    ------
    ConvergenceError
        If the Newton polish has not met ``ROOT_RTOL`` within ``ROOT_MAX_STEPS`` steps.

    Notes
    -----
    Valid for any finite :math:`\beta, \gamma \ge 0`; :math:`x_* = 0` when both vanish. The residual used for
    :math:`x \le 1` is :math:`F = \psi(x) - \gamma\,\mathrm{expm1}(x) - \beta` (series-accurate at small x),
    for :math:`x > 1` it is :math:`G = x - 1 - \gamma + (1 + \gamma - \beta)e^{-x}`, which cannot overflow.
    """
    beta, gamma = np.broadcast_arrays(np.asarray(beta, float), np.asarray(gamma, float))
    x_star, ok = _depth.stop_depths(beta.ravel(), gamma.ravel())
    _require_depth_converged(ok)
    return x_star.reshape(beta.shape)


def stop_time_dimensionless(beta, gamma, x_star):
    r"""Dimensionless stopping time :math:`\tau_* = \int_0^{x_*} H(x)^{-1/2}\,dx`, so :math:`t_{stop} = \tau_*/\sqrt{2k/m}`.

    Parameters
    ----------
    beta, gamma : array_like
        As in :func:`stop_depth_dimensionless`.
    x_star : array_like
        The root returned by :func:`stop_depth_dimensionless`.

    Returns
    -------
    ndarray
        :math:`\tau_*` (dimensionless), with estimated relative error below ``TIME_RTOL``.

    Raises
    ------
    ConvergenceError
        If some integral has not met ``TIME_RTOL`` within ``MAX_PANELS`` panels.

    Notes
    -----
    The substitution :math:`x + \ell = (x_* + \ell)\,u^2(3 - 2u)` turns the inverse-square-root singularities at
    the stop (and at the start when :math:`\beta = 0`) into a smooth integrand; :math:`H` is evaluated about the
    start for :math:`x < x_*/2` and about the stop beyond, each without cancellation. The shift :math:`\ell` is
    0 except under a slow start (:math:`\beta < \gamma`, :math:`H \approx \beta + (\gamma - \beta) x`), where
    it is the distance to the zero of :math:`H` continued to negative depths (Newton steps from
    :math:`\beta/(\gamma - \beta)`, used while that is below :math:`\min(x_*/2, 1)`): the near-singularity just
    before the start then falls where the map cancels it too, and u runs from :math:`u_0` (x = 0) to 1. The zero
    must be exact: at :math:`\beta/(\gamma - \beta)` itself, a branch point stays a distance :math:`u_0` from the
    first panel and the QUADPACK estimate passed 9e-11 errors. The integral is then taken per scene by adaptive
    Gauss-Kronrod 7/15 quadrature (QUADPACK error estimate; the worst panel is bisected until the total meets the
    tolerance), compiled with numba. The first panels are cut at the integrand's features, since a feature narrower
    than the node spacing is invisible to any error estimate:

    - always at :math:`x_*/2`, where :math:`H` switches from its form about the start to its form about the stop;
    - under strong gravity (:math:`\gamma > 1`), the crossover between the exponential and the linear parts of
      :math:`H = A e^{-x} + c - x` (:math:`c = 1 + \gamma`, :math:`A = \beta - c`), at
      :math:`x_c = \ln(|A|/c)` (0 when :math:`|A| \le c`: the approach to the terminal speed
      :math:`\sqrt{g d_1}` from the start): edges at :math:`x_c` + 1, 4, 16 and 36 e-folds of the decaying
      exponential (into the stop half too), and at :math:`x_c` - 2, 5, 12, 32 and 72 on the inertial side, where the
      integrand grows as :math:`e^{x/2}`;
    - an inertial stop: with :math:`s = x_* - x` and :math:`a = x_* - 1 - \gamma`, :math:`H = s + a\,
      \mathrm{expm1}(s)`, and for :math:`a > e^{-2}` the integrand falls as :math:`e^{-s/2}` away from the stop,
      so edges at :math:`s` = 2, 5, 12, 32 and 72.

    The inertial-side edges keep to the start half, those of an inertial stop to the stop half; a feature edge less
    than one unit of x after the edge before it is dropped (two families can mark one exponential). Each family was
    found by a scene whose QUADPACK estimate passed an error far above the tolerance without its edges: 1.1e-10 at
    beta = 4374, gamma = 8.02 (terminal transient), 6.6e-11 at beta = 1.12e13, gamma = 3.9e-8 (inertial stop),
    3.2e-8 at beta = 1.05e7, gamma = 171 with a trial set of edges only after the crossover.
    """
    beta, gamma, x_star = np.broadcast_arrays(*(np.asarray(a, float) for a in (beta, gamma, x_star)))
    shape = beta.shape
    tau, ok = _stop_time.stop_times(beta.ravel(), gamma.ravel(), x_star.ravel(), TIME_RTOL)
    _require_time_converged(ok)
    return tau.reshape(shape)


def speed_at_depth(mass, d1, k, gravity, contact_speed, depth, *, bulk: Bulk | None = None):
    r"""Speed at a depth below the contact point, from the closed form of the drag law (the seed's Eq. 2).

    .. math:: v^2 = v_0^2 e^{-x} + (g d_1 + b)(1 - e^{-x}) - b x, \qquad x = 2z/d_1, \quad b = k d_1^2/(2m),

    that is :math:`v^2 = bH(x)` in the dimensionless form above; with a bulk strength, the closed form of its phase
    (:mod:`touchdown.kernels._bulk`).

    Parameters
    ----------
    mass : array_like
        Probe mass :math:`m` [kg], > 0.
    d1 : array_like
        Inertial drag length :math:`d_1` [m], > 0 and finite.
    k : array_like
        Depth-drag coefficient :math:`k` [kg/s2], >= 0.
    gravity : array_like
        Surface gravity :math:`g` [m/s2], >= 0.
    contact_speed : array_like
        Speed at contact :math:`v_0` [m/s], >= 0.
    depth : array_like
        Depth :math:`z` [m], >= 0.
    bulk : Bulk, optional
        The bulk resistance (bulk pressure :math:`p_b` [Pa] and probe diameter :math:`D` [m]), as in
        :func:`penetration`.

    Returns
    -------
    ndarray
        :math:`v` [m/s], 0 beyond the stop (where the closed form turns negative).

    Notes
    -----
    Valid from contact to the stop, while the probe moves down (Okubo & Katsuragi 2022, Eq. 2; Katsuragi & Durian
    2013). ``expm1`` keeps :math:`1 - e^{-x}` exact at shallow depths.
    """
    if bulk is not None:
        inputs = (depth, mass, d1, k, gravity, contact_speed, bulk.strength, bulk.diameter)
        arrays = np.broadcast_arrays(*(np.asarray(a, float) for a in inputs))
        return np.sqrt(_bulk.speed_squared_ufunc()(*arrays))
    x = 2.0 * np.asarray(depth, float) / d1
    b = k * np.asarray(d1, float) ** 2 / (2.0 * mass)
    squared = contact_speed**2 * np.exp(-x) - (gravity * d1 + b) * np.expm1(-x) - b * x
    return np.sqrt(np.maximum(squared, 0.0))


def compiled() -> bool:
    """Whether the compiled kernel is cached on disk for this Python (else its first call compiles it, in about
    15 s). Reads numba's cache index of :func:`penetration`'s compiled pass; does not compile anything."""
    dispatcher = _compiled.penetrations
    try:  # numba's cache layout (index file name, stats.cache_path) is not public API: if it changes, say True
        line = dispatcher.py_func.__code__.co_firstlineno
        name = f"_compiled.penetrations-{line}.py{sys.version_info[0]}{sys.version_info[1]}.nbi"
        return (Path(dispatcher.stats.cache_path) / name).is_file()
    except (AttributeError, OSError, TypeError):
        return True


def penetration(
    mass, d1, k, gravity, contact_speed, *, bulk: Bulk | None = None, stopping_time: bool = True
) -> Penetration:
    r"""Stopping depth, stopping time and peak deceleration of :math:`m\ddot z = mg - m\dot z^2/d_1 - kz`
    (the seed's law), or of that law plus a bulk resistance :math:`p_b A(z)` independent of gravity.

    Vectorized over broadcastable numpy arrays or floats, all in SI.

    Parameters
    ----------
    mass : array_like
        Probe mass :math:`m` [kg], > 0.
    d1 : array_like
        Inertial drag length :math:`d_1` [m], > 0; ``inf`` for no inertial drag.
    k : array_like
        Depth-drag coefficient :math:`k` [kg/s2], >= 0.
    gravity : array_like
        Surface gravity :math:`g` [m/s2], >= 0.
    contact_speed : array_like
        Speed at contact :math:`v_0` [m/s], >= 0, downward.
    bulk : Bulk, optional
        Keyword only. The bulk resistance: the bulk (bearing) pressure ``bulk.strength`` :math:`p_b` [Pa], >= 0,
        acting on the contact cross-section of a sphere of diameter ``bulk.diameter`` :math:`D` [m], > 0,
        :math:`A(z) = \pi(D z - z^2)` up to :math:`z = D/2` and :math:`\pi D^2/4` beyond (docs/model.md, Bulk
        strength). None is the seed's law, to the last bit (p_b = 0 gives it to rounding).
    stopping_time : bool
        Keyword only. False skips the stopping-time quadrature (most of the cost) where it is needed: ``t_stop`` is
        then NaN in the general case, for callers that read only the depth and the deceleration.

    Returns
    -------
    Penetration
        ``z_max`` [m] and ``t_stop`` [s] (``inf`` where the probe never stops, ``stops`` False there),
        ``peak_deceleration`` [m/s2], ``peak_at_contact``.

    Notes
    -----
    Special cases are evaluated in their simplest exact form: no motion (:math:`v_0 = g = 0`) gives zeros;
    :math:`k = 0` never stops; :math:`d_1 = \infty` is the harmonic oscillator
    :math:`z_{max} = (g + \sqrt{g^2 + \kappa v_0^2})/\kappa`,
    :math:`t_{stop} = (\pi - \operatorname{atan2}(v_0\sqrt{\kappa}, g))/\sqrt{\kappa}`, :math:`\kappa = k/m`.
    With a bulk strength, :math:`v^2(z)` is in closed form in each of the two phases (:mod:`touchdown.kernels._bulk`),
    the stop is its zero by bracketed Newton steps to ``ROOT_RTOL``, and the time the same quadrature to
    ``TIME_RTOL``; beyond :math:`D/2` it is the seed's law from there, under the gravity
    :math:`g - kD/(2m) - \pi p_b D^2/(4m)`, which may be negative. Inputs are not validated here; :mod:`touchdown.physics` does that.
    """
    inputs = [mass, d1, k, gravity, contact_speed]
    if bulk is not None:
        inputs += [bulk.strength, bulk.diameter]
    arrays = np.broadcast_arrays(*(np.asarray(a, float) for a in inputs))
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(a).ravel() for a in arrays]
    if bulk is None:
        results = _compiled.penetrations(*flat, TIME_RTOL, stopping_time)
    else:
        results = _bulk.bulk_penetrations(*flat, TIME_RTOL, stopping_time)
    z_max, t_stop, peak, at_contact, stops, depth_ok, time_ok = results
    _require_depth_converged(depth_ok)
    _require_time_converged(time_ok)
    return Penetration(*(a.reshape(shape) for a in (z_max, t_stop, peak, at_contact, stops)))
