r"""Compiled penetration with a bulk (bearing) resistance independent of gravity (numba), per scene.

The equation of motion adds to the seed's law the force of a bulk pressure :math:`p_b` on the contact cross-section
of a sphere of diameter :math:`D`, :math:`\pi(Dz - z^2)` up to :math:`z = D/2` and :math:`\pi D^2/4` beyond:

.. math:: \ddot z = g - \dot z^2/d_1 - \kappa z - a\,(Dz - z^2) \quad (z \le D/2), \qquad
          \ddot z = g - a D^2/4 - \dot z^2/d_1 - \kappa z \quad (z > D/2),

with :math:`\kappa = k/m`, :math:`a = \pi p_b/m`: two phases in the sense of :mod:`touchdown.kernels._phase`,
phase 1 with :math:`g_e = g`, :math:`\kappa_e = \kappa + aD`, :math:`a_3 = a`, and phase 2 (s = z - D/2) with
:math:`g_e = g - \kappa D/2 - aD^2/4`, :math:`\kappa_e = \kappa`, :math:`a_3 = 0`. Phase 2 is the seed's law from
z = D/2 with that gravity, which may be negative (the resistance at D/2 exceeds the weight: a probe at rest there is
supported); where it is not negative, phase 2 is solved by the seed's kernel itself. See docs/model.md, "Bulk
strength", for the derivation and sources.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ._compiled import scene
from ._jit import jit, vectorize
from ._phase import (
    end_zero,
    falling_zero,
    first_guess,
    panel,
    phase_time,
    rising_zero,
    smoothstep,
    smoothstep_inverse,
    start_zero,
    w_mapped,
    w_start,
    zero_between,
)
from ._stop_time import MAX_PANELS

#: Fingerprints of the kernel modules whose compiled code this module's cache holds (see _jit.py).
CALLS = {
    "_jit.py": "5f0a22b917b398c2",
    "_depth.py": "c9e00a49fa2a35cd",
    "_stop_time.py": "a74514f74f401230",
    "_compiled.py": "1e298bbf26ad2b55",
    "_phase.py": "16d4643ffbabd8de",
}


@jit
def bulk_scene(m, d1, k, g, v0, pressure, diameter, rtol, with_time, work):
    """One scene with the bulk resistance (SI scalars); the same returns as :func:`touchdown.kernels._compiled.scene`
    (z_max, t_stop, peak_deceleration, peak_at_contact, stops, depth_converged, time_converged)."""
    if pressure == 0.0 or (v0 == 0.0 and g == 0.0):
        return scene(m, d1, k, g, v0, rtol, with_time, work)
    kappa, a = k / m, math.pi * pressure / m
    lam = 0.0 if math.isinf(d1) else 2.0 / d1
    half = 0.5 * diameter
    depth_ok, time_ok = True, True
    t_stop = 0.0
    # phase 1: the contact section grows, 0 <= z <= D/2
    first = (v0 * v0, g, kappa + a * diameter, a, lam)
    w_half = w_start(half, v0 * v0, g, kappa + a * diameter, a, lam)
    if w_half <= 0.0:
        guess = first_guess(v0 * v0, g, kappa + a * diameter, a, lam)
        z_max, depth_ok = zero_between(0.0, half, v0 * v0, g, kappa + a * diameter, a, lam, guess)
        if with_time:
            shift, ok_shift = start_zero(first, z_max)
            t_stop, time_ok = phase_time(first, z_max, z_max, shift, True, rtol, work)
            depth_ok = depth_ok and ok_shift
        at_stop = kappa * z_max + a * z_max * (diameter - z_max) - g
        stops = True
    else:
        if with_time:
            shift, ok_shift = start_zero(first, half)
            zero, found, ok_zero = end_zero(first, half)
            t_stop, time_ok = phase_time(first, half, zero if found else half, shift, found, rtol, work)
            depth_ok = ok_shift and ok_zero
        # phase 2: the full section, the seed's law from D/2 under the shifted gravity g - kappa D/2 - a D^2/4
        shifted = g - kappa * half - a * half * half
        if kappa > 0.0 and shifted >= 0.0:  # the seed's kernel (its harmonic closed form at d1 = inf)
            z2, t2, _, _, stops, ok2, time_ok2 = scene(m, d1, k, shifted, math.sqrt(w_half), rtol, with_time, work)
        elif kappa == 0.0 and shifted >= 0.0:
            z2, t2, stops, ok2, time_ok2 = math.inf, math.inf, False, True, True
        else:  # a negative shifted gravity: the seed's forms assume g >= 0 (its harmonic z_max would cancel)
            second = (w_half, shifted, kappa, 0.0, lam)
            z2, ok2 = falling_zero(second)
            t2, time_ok2, stops = 0.0, True, True
            if with_time:
                t2, time_ok2 = phase_time(second, z2, z2, 0.0, True, rtol, work)
        z_max = half + z2
        t_stop = t_stop + t2 if with_time else math.nan
        depth_ok, time_ok = depth_ok and ok2, time_ok and time_ok2
        at_stop = kappa * z_max + a * half * half - g if stops else -math.inf
    if not with_time:
        t_stop = math.nan
    # the deceleration: at contact, at an interior maximum of phase 1, at D/2 (phase 2 relaxes monotonically), at the stop
    contact = (0.0 if lam == 0.0 else v0 * v0 / d1) - g
    peak, at_contact = contact, True
    if at_stop > peak:
        peak, at_contact = at_stop, False
    if lam > 0.0:
        settle = 0.5 * a * d1 * d1  # D - T relaxes to this, T = (d1/2)(kappa + a(D - 2z)) the moving target
        lag = contact - 0.5 * d1 * (kappa + a * diameter)
        if lag < 0.0:
            z_peak = 0.5 * d1 * math.log1p(-lag / settle)
            if z_peak < min(half, z_max):
                inside = 0.5 * d1 * (kappa + a * (diameter - 2.0 * z_peak))
                if inside > peak:
                    peak, at_contact = inside, False
    if w_half > 0.0:
        passing = (0.0 if lam == 0.0 else w_half / d1) + kappa * half + a * half * half - g
        if passing > peak:
            peak, at_contact = passing, False
    return z_max, t_stop, peak, at_contact, stops, depth_ok, time_ok


@jit
def bulk_penetrations(mass, d1, k, gravity, contact_speed, pressure, diameter, rtol, with_time):
    """:func:`bulk_scene` over 1-d arrays (SI), one scratch array for all; the returns of ``penetrations``."""
    n = mass.size
    z_max, t_stop, peak = np.empty(n), np.empty(n), np.empty(n)
    at_contact, stops = np.empty(n, np.bool_), np.empty(n, np.bool_)
    depth_ok, time_ok = np.empty(n, np.bool_), np.empty(n, np.bool_)
    work = np.empty((6, MAX_PANELS))
    for i in range(n):
        z_max[i], t_stop[i], peak[i], at_contact[i], stops[i], depth_ok[i], time_ok[i] = bulk_scene(
            mass[i], d1[i], k[i], gravity[i], contact_speed[i], pressure[i], diameter[i], rtol, with_time, work
        )
    return z_max, t_stop, peak, at_contact, stops, depth_ok, time_ok


@jit
def speed_squared(depth, m, d1, k, g, v0, pressure, diameter):
    """v^2 [m2/s2] at ``depth`` below the contact point in the closed form of its phase; 0 beyond the stop."""
    kappa, a = k / m, math.pi * pressure / m
    lam = 0.0 if math.isinf(d1) else 2.0 / d1
    half = 0.5 * diameter
    if depth <= half:
        return max(w_start(depth, v0 * v0, g, kappa + a * diameter, a, lam), 0.0)
    w_half = w_start(half, v0 * v0, g, kappa + a * diameter, a, lam)
    if w_half <= 0.0:
        return 0.0
    return max(w_start(depth - half, w_half, g - kappa * half - a * half * half, kappa, 0.0, lam), 0.0)


@jit
def _phase_path(phase, end, s_zero, shift, has_zero, offset, t0, points, times, depths, speeds, first):
    """Write ``points`` samples of one phase (its time from t0, depth from ``offset``) from index ``first``, the
    time being the running Gauss-Kronrod integral over the panels between samples; returns the time at its end."""
    span = (s_zero if has_zero else end) + shift
    u_lo = smoothstep_inverse(shift / span)
    u_hi = 1.0 if has_zero and end == s_zero else smoothstep_inverse((end + shift) / span)
    scratch = np.empty(14)
    t, previous = t0, u_lo
    for j in range(points):
        u = u_lo + (u_hi - u_lo) * j / (points - 1)
        if j > 0:
            t += panel(previous, u, phase, s_zero, shift, span, has_zero, scratch)[0]
        previous = u
        times[first + j] = t
        depths[first + j] = offset + min(max(span * smoothstep(u) - shift, 0.0), end)
        speeds[first + j] = math.sqrt(max(w_mapped(u, phase, s_zero, shift, span, has_zero), 0.0))
    speeds[first + points - 1] = 0.0 if has_zero and end == s_zero else speeds[first + points - 1]
    return t


@jit
def bulk_path(m, d1, k, g, v0, pressure, diameter, samples):
    """(time, depth, speed) of one penetration with the bulk resistance at about ``samples`` points from contact to
    the stop, sampled evenly in u of each phase's smoothstep map (dense where the motion starts and ends); the phases
    as in :func:`bulk_scene`, phase 2 in its own closed form whatever the sign of its shifted gravity. Requires a
    stop. Returns arrays (SI)."""
    kappa, a = k / m, math.pi * pressure / m
    lam = 0.0 if math.isinf(d1) else 2.0 / d1
    half = 0.5 * diameter
    first = (v0 * v0, g, kappa + a * diameter, a, lam)
    w_half = w_start(half, v0 * v0, g, kappa + a * diameter, a, lam)
    count = samples if w_half <= 0.0 else samples // 2
    times, depths, speeds = np.empty(samples), np.empty(samples), np.empty(samples)
    if w_half <= 0.0:
        z_stop, _ = zero_between(0.0, half, v0 * v0, g, kappa + a * diameter, a, lam)
        shift, _ = start_zero(first, z_stop)
        _phase_path(first, z_stop, z_stop, shift, True, 0.0, 0.0, count, times, depths, speeds, 0)
        return times, depths, speeds
    shift, _ = start_zero(first, half)
    zero, found, _ = end_zero(first, half)
    t_half = _phase_path(first, half, zero if found else half, shift, found, 0.0, 0.0, count, times, depths, speeds, 0)
    second = (w_half, g - kappa * half - a * half * half, kappa, 0.0, lam)
    z2, _ = falling_zero(second) if second[1] < 0.0 else rising_zero(second)
    shift, _ = start_zero(second, z2)
    rest = samples - count
    _phase_path(second, z2, z2, shift, True, half, t_half, rest + 1, times, depths, speeds, count - 1)
    return times, depths, speeds


@functools.cache
def speed_squared_ufunc():
    """:func:`speed_squared` as a numpy ufunc (built on first use, about 50 ms; cached on disk)."""
    return vectorize(["float64(" + ", ".join(["float64"] * 8) + ")"])(speed_squared.py_func)
