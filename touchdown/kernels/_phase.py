r"""One phase of the penetration with a bulk resistance (numba): W = v^2 in closed form, its zeros, and the time
over the phase by adaptive Gauss-Kronrod quadrature.

A phase is a tuple (W_0, g_e, kappa_e, a_3, lambda): in it :math:`W = \dot z^2` obeys the linear equation
:math:`W' + \lambda W = f(s)`, :math:`\lambda = 2/d_1`, with a polynomial :math:`f(s) = 2(g_e - \kappa_e s + a_3 s^2)` in
the depth s from the phase's start, so that, exactly,

.. math:: W(s) = W_0 e^{-\lambda s} + 2 g_e s\,G_1(-\lambda s) - \kappa_e s^2 G_2(-\lambda s)
          + \tfrac23 a_3 s^3 G_3(-\lambda s), \qquad G_m(y) = m!\,y^{-m}\Big(e^y - \sum_{j<m} y^j/j!\Big),

(:math:`G_m(0) = 1`) about the phase's start, and about a zero :math:`s_z` of W (r = s_z - s)

.. math:: W = -f(s_z)\,r\,G_1(\lambda r) - (\kappa_e - 2a_3 s_z)\,r^2 G_2(\lambda r) - \tfrac23 a_3 r^3 G_3(\lambda r),

within a decay length of it (:math:`\lambda r \le 1`; beyond, the particular solution's difference minus the
transient, :func:`w_stop`), each without cancellation where it is used. The two phases of a penetration are in
:mod:`touchdown.kernels._bulk`; docs/model.md, "Bulk strength", has the derivation and sources.
"""

from __future__ import annotations

import math

import numpy as np

from ._depth import ROOT_RTOL
from ._jit import jit
from ._stop_time import _XGK, EXPONENTIAL_OFFSETS, MAX_PANELS, MIN_EDGE_GAP, TRANSIENT_OFFSETS, kronrod_rule

#: Fingerprints of the kernel modules whose compiled code this module's cache holds (see _jit.py).
CALLS = {
    "_jit.py": "5f0a22b917b398c2",
    "_depth.py": "c9e00a49fa2a35cd",
    "_stop_time.py": "a74514f74f401230",
}

_TINY = np.finfo(float).tiny
#: Below this |y|, G_m(y) comes from its Taylor series (15 terms: the first left out is below 6 (1/2)^15/18! = 3e-20);
#: above it the closed forms lose at most 27 ulps (G_3 at |y| = 1/2, where e^y - 1 - y - y^2/2 cancels from 0.5 to 0.018).
G_SERIES = 0.5
_G_TERMS = 15
#: Most steps of the bracketed Newton iteration for a zero of W (bisection guarantees progress; Newton is quadratic).
ROOT_STEPS = 200


def _series_coefficients():
    """m!/(n + m)! for m = 1, 2, 3 (rows) and n = 0 .. _G_TERMS - 1 (columns)."""
    table = np.empty((3, _G_TERMS))
    for m in range(1, 4):
        for n in range(_G_TERMS):
            table[m - 1, n] = math.factorial(m) / math.factorial(n + m)
    return table


_G_COEFFS = _series_coefficients()


@jit
def g_functions(y):
    r""":math:`(G_1, G_2, G_3)(y)`, :math:`G_m(y) = m!\,y^{-m}(e^y - \sum_{j<m} y^j/j!) = \sum_{n\ge0} m!\,y^n/(n+m)!`,
    and :math:`e^y`, in one pass: the three series together by Horner's scheme below |y| = 1/2, else the closed forms
    from one expm1 (and e^y from exp)."""
    if abs(y) < G_SERIES:
        c = _G_COEFFS
        g1, g2, g3 = c[0, _G_TERMS - 1], c[1, _G_TERMS - 1], c[2, _G_TERMS - 1]
        for n in range(_G_TERMS - 2, -1, -1):
            g1 = g1 * y + c[0, n]
            g2 = g2 * y + c[1, n]
            g3 = g3 * y + c[2, n]
        return g1, g2, g3, math.exp(y)
    e = math.expm1(y)  # e^y itself from exp: 1 + expm1(y) would keep no relative precision far below y = 0
    return e / y, 2.0 * (e - y) / (y * y), 6.0 * (e - y - 0.5 * y * y) / (y * y * y), math.exp(y)


@jit
def w_start(s, w0, ge, ke, a3, lam):
    """W = v^2 at depth s from the phase's start (any s, also continued before it), in the form about the start."""
    g1, g2, g3, ey = g_functions(-lam * s)
    return w0 * ey + s * (2.0 * ge * g1 - s * (ke * g2 - (2.0 / 3.0) * a3 * s * g3))


@jit
def w_stop(r, s_zero, w0, ge, ke, a3, lam):
    r"""W at s = s_zero - r in a form about a zero s_zero of W: within a decay length of it (:math:`\lambda r \le 1`)
    the G form; further off, :math:`W = r\,P(r) - A e^{-\lambda s}\,\mathrm{expm1}(-\lambda r)` with the particular
    solution's difference :math:`P(r) = (2/\lambda)(\kappa_e - 2a_3 s_z + a_3 r) + 4a_3/\lambda^2` and the transient's
    amplitude :math:`A = W_0 - 2g_e/\lambda - 2\kappa_e/\lambda^2 - 4a_3/\lambda^3`, whose growing exponentials the G
    form would leave to cancel (the seed's kernel splits the same way at x* = 1)."""
    y = lam * r
    if y <= 1.0:
        f_zero = 2.0 * (ge - s_zero * (ke - a3 * s_zero))
        g1, g2, g3, _ = g_functions(y)
        return r * (-f_zero * g1 - r * ((ke - 2.0 * a3 * s_zero) * g2 + (2.0 / 3.0) * a3 * r * g3))
    length = 1.0 / lam
    steady = 2.0 * length * (ke - 2.0 * a3 * s_zero + a3 * r) + 4.0 * a3 * length * length
    amplitude = w0 - 2.0 * length * (ge + length * (ke + 2.0 * a3 * length))
    return r * steady - amplitude * math.exp(-lam * (s_zero - r)) * math.expm1(-y)


@jit
def w_slope(s, w, ge, ke, a3, lam):
    """dW/ds = f(s) - lambda W (twice the acceleration) at depth s where W = w."""
    return 2.0 * (ge - s * (ke - a3 * s)) - lam * w


@jit
def first_guess(w0, ge, ke, a3, lam):
    """The positive zero of W's quadratic expansion about the phase's start, W0 + W'(0) s + W''(0) s^2 / 2, or 0
    when it has none: a starting point for Newton steps near the stop of a shallow penetration."""
    slope = 2.0 * ge - lam * w0
    curvature = -2.0 * ke - lam * slope
    if curvature >= 0.0:
        return 0.0
    root = slope * slope - 2.0 * curvature * w0
    return (slope + math.sqrt(max(root, 0.0))) / -curvature


@jit
def zero_between(lo, hi, w0, ge, ke, a3, lam, start=math.nan):
    """The zero of W between lo and hi (either may be the larger) where W(lo) >= 0 > W(hi) and W has one sign change:
    Newton steps from ``start`` (hi unless it lies inside the bracket) kept inside the bracket (bisection where a step
    would leave it), to ROOT_RTOL; returns (zero, converged)."""
    x = start if min(lo, hi) < start < max(lo, hi) else hi
    for _ in range(ROOT_STEPS):
        w = w_start(x, w0, ge, ke, a3, lam)
        if w > 0.0:
            lo = x
        else:
            hi = x
        slope = w_slope(x, w, ge, ke, a3, lam)
        step = w / slope if slope != 0.0 else math.nan
        x_new = x - step
        if not min(lo, hi) < x_new < max(lo, hi):
            x_new = 0.5 * (lo + hi)
        if abs(x_new - x) <= ROOT_RTOL * abs(x_new) or abs(hi - lo) <= ROOT_RTOL * abs(x_new):
            return x_new, True
        x = x_new
    return x, False


@jit
def smoothstep(u):
    return u * u * (3.0 - 2.0 * u)


@jit
def smoothstep_inverse(fraction):
    """u in [0, 1] with u^2 (3 - 2u) = fraction, to ROOT_RTOL (Newton from the asymptote, on the nearer half)."""
    small = min(fraction, 1.0 - fraction)
    if small <= 0.0:
        return 0.0 if fraction <= 0.5 else 1.0
    u = math.sqrt(small / 3.0)
    for _ in range(2 * ROOT_STEPS):
        step = (smoothstep(u) - small) / (6.0 * u * (1.0 - u))
        u -= step
        if abs(step) <= ROOT_RTOL * u:
            break
    return u if fraction <= 0.5 else 1.0 - u


@jit
def w_mapped(u, phase, s_zero, shift, span, has_zero):
    """W at u under the map s + shift = span u^2 (3 - 2u), about the zero s_zero = span - shift in the upper half."""
    w0, ge, ke, a3, lam = phase
    if has_zero and u > 0.5:
        v = 1.0 - u
        return w_stop(span * v * v * (1.0 + 2.0 * u), s_zero, w0, ge, ke, a3, lam)
    return w_start(span * smoothstep(u) - shift, w0, ge, ke, a3, lam)


@jit
def _integrand(u, phase, s_zero, shift, span, has_zero):
    """dt/du = 6 span u (1 - u) / sqrt(W)."""
    return 6.0 * span * u * (1.0 - u) / math.sqrt(max(w_mapped(u, phase, s_zero, shift, span, has_zero), _TINY))


@jit
def panel(lo, hi, phase, s_zero, shift, span, has_zero, scratch):
    center, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    left, right = scratch[:7], scratch[7:14]
    for i in range(7):
        left[i] = _integrand(center - half * _XGK[i], phase, s_zero, shift, span, has_zero)
        right[i] = _integrand(center + half * _XGK[i], phase, s_zero, shift, span, has_zero)
    return kronrod_rule(_integrand(center, phase, s_zero, shift, span, has_zero), left, right, half)


@jit
def _add_edge(edges, count, depth, shift, span, u_lo, u_hi):
    """Append the u of ``depth`` to ``edges`` when it lies strictly inside (u_lo, u_hi); returns the new count."""
    u = smoothstep_inverse((depth + shift) / span)
    if u_lo < u < u_hi:
        edges[count] = u
        count += 1
    return count


@jit
def phase_edges(phase, end, s_zero, shift, span, has_zero, edges):
    """Panel edges in u of one phase's time integral, sorted: its ends, u = 1/2 and, where the phase spans several
    decay lengths 1/lambda, the exponential features of the seed's kernel (see stopping.py): the crossover of
    W_0 e^{-lambda s} with the steady part of W, and e-folds either side of it and before the zero. Returns how
    many."""
    w0, ge, ke, a3, lam = phase
    u_lo = smoothstep_inverse(shift / span)
    u_hi = 1.0 if has_zero and end == s_zero else smoothstep_inverse((end + shift) / span)
    edges[0], count = u_lo, 1
    if u_lo < 0.5 < u_hi:  # where W switches to its form about the zero: two panels converge sooner than one
        edges[count] = 0.5
        count += 1
    if lam * end > 2.0:
        length = 1.0 / lam
        steady = abs(ge * length + length * length * (ke + length * a3))  # the particular solution's constant
        ratio = abs(w0 - steady) / steady if steady > 0.0 else math.inf
        cross = math.log(ratio) if ratio > 1.0 else 0.0
        for offset in TRANSIENT_OFFSETS:
            count = _add_edge(edges, count, (cross + offset) * length, shift, span, u_lo, u_hi)
        for offset in EXPONENTIAL_OFFSETS:
            if cross - offset > 0.0:
                count = _add_edge(edges, count, (cross - offset) * length, shift, span, u_lo, u_hi)
            if has_zero:
                count = _add_edge(edges, count, s_zero - offset * length, shift, span, u_lo, u_hi)
    edges[count] = u_hi
    count += 1
    for i in range(1, count):  # insertion sort
        value, j = edges[i], i - 1
        while j >= 0 and edges[j] > value:
            edges[j + 1] = edges[j]
            j -= 1
        edges[j + 1] = value
    kept = 1
    for i in range(1, count):  # drop a feature edge within MIN_EDGE_GAP decay lengths of the one kept before it
        u, previous = edges[i], edges[kept - 1]
        if u == previous:
            continue
        gap = lam * span * (smoothstep(u) - smoothstep(previous))
        if gap < MIN_EDGE_GAP and u != 0.5 and i != count - 1:
            continue
        edges[kept] = u
        kept += 1
    return kept


@jit
def phase_time(phase, end, s_zero, shift, has_zero, rtol, work):
    """Time [s] to run a phase from s = 0 to s = ``end`` (its stop when ``end == s_zero``), by adaptive Gauss-Kronrod
    quadrature after the map s + shift = span u^2 (3 - 2u), span = s_zero + shift (or end + shift without a zero
    close by), which cancels the inverse square roots at the zeros of W at -shift and at s_zero. Returns (time,
    converged); ``work`` is a (6, MAX_PANELS) scratch array."""
    if end <= 0.0:
        return 0.0, True
    # the same QAG loop as _stop_time.stop_time_scalar, over this module's integrand: a cached numba function cannot
    # take the integrand as an argument, so the loop is written for each (the rule, kronrod_rule, is shared)
    span = (s_zero if has_zero else end) + shift
    lo, hi, val, err, edges, scratch = work[0], work[1], work[2], work[3], work[4], work[5]
    n = phase_edges(phase, end, s_zero, shift, span, has_zero, edges) - 1
    total, total_err = 0.0, 0.0
    for i in range(n):
        lo[i], hi[i] = edges[i], edges[i + 1]
        val[i], err[i] = panel(lo[i], hi[i], phase, s_zero, shift, span, has_zero, scratch)
        total += val[i]
        total_err += err[i]
    while total_err > rtol * abs(total):
        if n + 1 >= MAX_PANELS:
            return total, False
        worst = 0
        for i in range(1, n):
            if err[i] > err[worst]:
                worst = i
        a, b = lo[worst], hi[worst]
        mid = 0.5 * (a + b)
        left, left_err = panel(a, mid, phase, s_zero, shift, span, has_zero, scratch)
        right, right_err = panel(mid, b, phase, s_zero, shift, span, has_zero, scratch)
        total += left + right - val[worst]
        total_err += left_err + right_err - err[worst]
        hi[worst], val[worst], err[worst] = mid, left, left_err
        lo[n], hi[n], val[n], err[n] = mid, b, right, right_err
        n += 1
    total = 0.0
    for i in range(n):
        total += val[i]
    return total, True


@jit
def start_zero(phase, end):
    """Distance before the phase's start to the zero of W continued there, when a slow start puts it within
    min(end/2, 1/lambda) (a near singularity just before the start); else 0. Returns (shift, converged)."""
    w0, ge, ke, a3, lam = phase
    if w0 <= 0.0 or ge <= 0.0:
        return 0.0, True
    guess = w0 / (2.0 * ge)
    limit = 0.5 * end if lam == 0.0 else min(0.5 * end, 1.0 / lam)
    if guess >= limit or w_start(-2.0 * guess, w0, ge, ke, a3, lam) >= 0.0:
        return 0.0, True
    zero, ok = zero_between(0.0, -2.0 * guess, w0, ge, ke, a3, lam)
    return -zero, ok


@jit
def end_zero(phase, end):
    """The zero of W continued beyond the phase's end, when it lies within ``end`` of it (the probe leaves the phase
    slowly: a near singularity just after the end); returns (zero, found, converged)."""
    w0, ge, ke, a3, lam = phase
    if w_start(2.0 * end, w0, ge, ke, a3, lam) >= 0.0:
        return 0.0, False, True
    zero, ok = zero_between(end, 2.0 * end, w0, ge, ke, a3, lam)
    return zero, True, ok


@jit
def falling_zero(phase):
    """The stop of a phase whose W falls from W_0 > 0 for ever (shifted gravity <= 0, or kappa_e > 0): the zero
    bracketed by doubling from the stop of the linear deceleration. Returns (zero, converged)."""
    w0, ge, ke, a3, lam = phase
    hi = w0 / (2.0 * abs(ge)) if ge < 0.0 else math.sqrt(w0 / ke)
    for _ in range(ROOT_STEPS):
        if w_start(hi, w0, ge, ke, a3, lam) < 0.0:
            return zero_between(0.0, hi, w0, ge, ke, a3, lam)
        hi *= 2.0
    return hi, False



@jit
def rising_zero(phase):
    """The stop of a phase whose W may rise first (shifted gravity >= 0, kappa > 0): W is unimodal, so the zero
    bracketed by doubling is the only one."""
    w0, ge, ke, a3, lam = phase
    hi = max(math.sqrt(w0 / ke), 2.0 * ge / ke)
    for _ in range(ROOT_STEPS):
        if w_start(hi, w0, ge, ke, a3, lam) < 0.0:
            return zero_between(0.0, hi, w0, ge, ke, a3, lam)
        hi *= 2.0
    return hi, False


