r"""The whole penetration kernel in one compiled pass per scene (numba), and numpy ufuncs of its scalar formulas.

:func:`penetrations` evaluates every scene of :func:`touchdown.kernels.stopping.penetration`; the ufuncs
(``numba.vectorize``, through :func:`ufunc`) let array code elsewhere use the very same formulas.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ._depth import chi_scalar, stop_depth_scalar
from ._jit import jit, vectorize
from ._stop_time import MAX_PANELS, depth_of_u, h_scalar, integrand_scalar, remaining_of_u, stop_time_scalar

#: Fingerprints of the kernel modules whose compiled code this module's cache holds (see _jit.py).
CALLS = {
    "_jit.py": "5f0a22b917b398c2",
    "_depth.py": "c9e00a49fa2a35cd",
    "_stop_time.py": "a74514f74f401230",
}


@jit
def scene(m, drag_length, spring, g, v0, rtol, with_time, work):
    """One scene of :func:`touchdown.kernels.stopping.penetration` (SI scalars): returns (z_max, t_stop,
    peak_deceleration, peak_at_contact, stops, depth_converged, time_converged), with the special cases in their
    closed forms and the general one through :func:`stop_depth_scalar` and :func:`stop_time_scalar` (``work``: a
    (6, MAX_PANELS) scratch array). Without ``with_time`` the general case skips the quadrature and t_stop is NaN.
    """
    kappa = spring / m
    still = v0 == 0.0 and g == 0.0
    stops = still or spring != 0.0
    depth_ok, time_ok = True, True
    if still:
        z_max, t_stop = 0.0, 0.0
    elif not stops:
        z_max, t_stop = math.inf, math.inf
    elif math.isinf(drag_length):  # the harmonic oscillator
        root = math.sqrt(kappa)
        z_max = (g + math.sqrt(g * g + kappa * v0 * v0)) / kappa
        t_stop = (math.pi - math.atan2(v0 * root, g)) / root
    else:
        scale = spring * drag_length * drag_length / (2.0 * m)
        beta, gamma = v0 * v0 / scale, g * drag_length / scale
        x_star, depth_ok = stop_depth_scalar(beta, gamma)
        z_max = 0.5 * drag_length * x_star
        t_stop = math.nan
        if with_time:
            tau, time_ok = stop_time_scalar(beta, gamma, x_star, rtol, work)
            t_stop = tau / math.sqrt(2.0 * spring / m)
    contact = (0.0 if math.isinf(drag_length) else v0 * v0 / drag_length) - g
    if still:
        at_stop = -g
    elif not stops:
        at_stop = -math.inf
    else:
        at_stop = kappa * z_max - g
    at_contact = contact >= at_stop
    return z_max, t_stop, contact if at_contact else at_stop, at_contact, stops, depth_ok, time_ok


@jit
def penetrations(mass, d1, k, gravity, contact_speed, rtol, with_time):
    """Every scene of :func:`touchdown.kernels.stopping.penetration` in one compiled pass over 1-d arrays (SI):
    :func:`scene` per element, with one scratch array for all. Returns (z_max, t_stop, peak_deceleration,
    peak_at_contact, stops, depth_converged, time_converged); without ``with_time`` the general case skips the
    quadrature (about seven eighths of the cost) and its t_stop is NaN.
    """
    n = mass.size
    z_max, t_stop, peak = np.empty(n), np.empty(n), np.empty(n)
    at_contact, stops = np.empty(n, np.bool_), np.empty(n, np.bool_)
    depth_ok, time_ok = np.empty(n, np.bool_), np.empty(n, np.bool_)
    work = np.empty((6, MAX_PANELS))
    for i in range(n):
        z_max[i], t_stop[i], peak[i], at_contact[i], stops[i], depth_ok[i], time_ok[i] = scene(
            mass[i], d1[i], k[i], gravity[i], contact_speed[i], rtol, with_time, work
        )
    return z_max, t_stop, peak, at_contact, stops, depth_ok, time_ok


_SIX = ["float64(float64, float64, float64, float64, float64, float64)"]
#: The numpy ufuncs of the scalar formulas, by name: (the compiled scalar function, its signatures).
_UFUNCS = {
    "chi": (chi_scalar, ["float64(float64)"]),
    "depth_of_u": (depth_of_u, ["float64(float64, float64, float64)"]),
    "remaining_of_u": (remaining_of_u, ["float64(float64, float64, float64)"]),
    "time_integrand": (integrand_scalar, _SIX),
    "h_function": (h_scalar, _SIX),
}


@functools.cache
def ufunc(name: str):
    """The numpy ufunc of one scalar formula (``chi``: :func:`chi_scalar`, ``depth_of_u``, ``remaining_of_u``,
    ``time_integrand``: :func:`integrand_scalar`, ``h_function``: :func:`h_scalar`), so that array code elsewhere
    uses the very same formula; built on first use of that one (each costs about 50 ms to load), not at import."""
    function, signatures = _UFUNCS[name]
    return vectorize(signatures)(function.py_func)
