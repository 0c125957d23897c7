r"""The whole penetration kernel in one compiled pass per scene (numba), and numpy ufuncs of its scalar formulas.

:func:`penetrations` evaluates every scene of :func:`touchdown.kernels.stopping.penetration`; the ufuncs
(``numba.vectorize``, through :func:`ufuncs`) let array code elsewhere use the very same formulas.
"""

from __future__ import annotations

import functools
import math
from types import SimpleNamespace

import numpy as np

from ._depth import chi_scalar, stop_depth_scalar
from ._jit import jit, vectorize
from ._stop_time import MAX_PANELS, depth_of_u, h_scalar, integrand_scalar, remaining_of_u, stop_time_scalar

#: Fingerprints of the kernel modules whose compiled code this module's cache holds (see _jit.py).
CALLS = {
    "_jit.py": "5f0a22b917b398c2",
    "_depth.py": "c9e00a49fa2a35cd",
    "_stop_time.py": "c17127085394db27",
}


@jit
def penetrations(mass, d1, k, gravity, contact_speed, rtol, with_time):
    """Every scene of :func:`touchdown.kernels.stopping.penetration` in one compiled pass over 1-d arrays (SI).

    Returns (z_max, t_stop, peak_deceleration, peak_at_contact, stops, depth_converged, time_converged), with the
    special cases of ``penetration`` in their closed forms and the general one through :func:`stop_depth_scalar`
    and :func:`stop_time_scalar`. Without ``with_time`` the general case skips the quadrature (about seven eighths
    of the cost) and its t_stop is NaN.
    """
    n = mass.size
    z_max, t_stop, peak = np.empty(n), np.empty(n), np.empty(n)
    at_contact, stops = np.empty(n, np.bool_), np.empty(n, np.bool_)
    depth_ok, time_ok = np.ones(n, np.bool_), np.ones(n, np.bool_)
    work = np.empty((6, MAX_PANELS))
    for i in range(n):
        m, drag_length, spring, g, v0 = mass[i], d1[i], k[i], gravity[i], contact_speed[i]
        kappa = spring / m
        still = v0 == 0.0 and g == 0.0
        stops[i] = still or spring != 0.0
        if still:
            z_max[i], t_stop[i] = 0.0, 0.0
        elif not stops[i]:
            z_max[i], t_stop[i] = math.inf, math.inf
        elif math.isinf(drag_length):  # the harmonic oscillator
            root = math.sqrt(kappa)
            z_max[i] = (g + math.sqrt(g * g + kappa * v0 * v0)) / kappa
            t_stop[i] = (math.pi - math.atan2(v0 * root, g)) / root
        else:
            scale = spring * drag_length * drag_length / (2.0 * m)
            beta, gamma = v0 * v0 / scale, g * drag_length / scale
            x_star, depth_ok[i] = stop_depth_scalar(beta, gamma)
            z_max[i] = 0.5 * drag_length * x_star
            if with_time:
                tau, time_ok[i] = stop_time_scalar(beta, gamma, x_star, rtol, work)
                t_stop[i] = tau / math.sqrt(2.0 * spring / m)
            else:
                t_stop[i] = math.nan
        contact = (0.0 if math.isinf(drag_length) else v0 * v0 / drag_length) - g
        if still:
            at_stop = -g
        elif not stops[i]:
            at_stop = -math.inf
        else:
            at_stop = kappa * z_max[i] - g
        at_contact[i] = contact >= at_stop
        peak[i] = contact if at_contact[i] else at_stop
    return z_max, t_stop, peak, at_contact, stops, depth_ok, time_ok


@functools.cache
def ufuncs() -> SimpleNamespace:
    """numpy ufuncs of :func:`chi_scalar`, :func:`integrand_scalar`, :func:`h_scalar`, :func:`depth_of_u` and
    :func:`remaining_of_u` (``chi``, ``time_integrand``, ``h_function``, ``depth_of_u``, ``remaining_of_u``), built
    on first use rather than at import."""
    three = ["float64(float64, float64, float64)"]
    return SimpleNamespace(
        depth_of_u=vectorize(three)(depth_of_u.py_func),
        remaining_of_u=vectorize(three)(remaining_of_u.py_func),
        chi=vectorize(["float64(float64)"])(chi_scalar.py_func),
        time_integrand=vectorize(["float64(float64, float64, float64, float64, float64, float64)"])(
            integrand_scalar.py_func
        ),
        h_function=vectorize(["float64(float64, float64, float64, float64, float64, float64)"])(h_scalar.py_func),
    )
