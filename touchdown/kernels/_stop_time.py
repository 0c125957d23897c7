r"""Compiled stopping time (numba): the integrand after the smoothstep map, its panel edges and the adaptive
Gauss-Kronrod quadrature, per scene. See :mod:`touchdown.kernels.stopping` for the mathematics.
"""

from __future__ import annotations

import math

import numpy as np

from ._depth import ROOT_MAX_STEPS, ROOT_RTOL, SERIES_SMALL, chi_scalar
from ._jit import jit

#: Fingerprints of the kernel modules whose compiled code this module's cache holds (see _jit.py).
CALLS = {
    "_jit.py": "5f0a22b917b398c2",
    "_depth.py": "c9e00a49fa2a35cd",
}

_TINY = np.finfo(float).tiny
_EPS = np.finfo(float).eps

# Gauss-Kronrod 7/15 nodes on [-1, 1] and weights (Piessens et al. 1983, QUADPACK qk15), non-negative half.
_XGK = np.array(
    [
        0.991455371120812639206854697526329,
        0.949107912342758524526189684047851,
        0.864864423359769072789712788640926,
        0.741531185599394439863864773280788,
        0.586087235467691130294144838258730,
        0.405845151377397166906606412076961,
        0.207784955007898467600689403773245,
        0.0,
    ]
)
_WGK = np.array(
    [
        0.022935322010529224963732008058970,
        0.063092092629978553290700663189204,
        0.104790010322250183839876322541518,
        0.140653259715525918745189590510238,
        0.169004726639267902826583426598550,
        0.190350578064785409913256402421014,
        0.204432940075298892414161999234649,
        0.209482141084727828012999174891714,
    ]
)
_WG = np.array(
    [
        0.129484966168869693270611432679082,
        0.279705391489276667901467771423780,
        0.381830050505118944950369775488975,
        0.417959183673469387755102040816327,
    ]
)

#: Offsets of the edges after the crossover where the exponential part of H gives way to its linear part: e-folds
#: 1, 4 and 16 of the exponential, then 36, after which it is below double precision.
TRANSIENT_OFFSETS = (1.0, 4.0, 16.0, 36.0)
#: Offsets of the edges on the side of a crossover where the exponential dominates H, so that the integrand falls as
#: exp(-y/2) with the distance y from it: 2, 5, 12, 32, then 72 (36 e-folds of the integrand).
EXPONENTIAL_OFFSETS = (2.0, 5.0, 12.0, 32.0, 72.0)
#: Feature edges closer than this in x to the edge before them are dropped: every feature has a scale of an e-fold
#: or more, and two families (an inertial stop and the crossover before it) can describe one exponential twice.
MIN_EDGE_GAP = 1.0
#: The stop is inertial when a = x_* - 1 - gamma exceeds this: H = s + a expm1(s) is then dominated by its
#: exponential within two units of the stop.
INERTIAL_STOP_A = math.exp(-2.0)
MAX_EDGES = 3 + len(TRANSIENT_OFFSETS) + 2 * len(EXPONENTIAL_OFFSETS)
MAX_PANELS = 4000


@jit
def h_scalar(x, s, beta, gamma, x_star, exp_neg_xstar):
    r""":math:`H` at depth :math:`x = x_* - s`, about the start (x < s) or about the stop, each without cancellation.

    About the start, :math:`H = \beta e^{-x} + \gamma(1 - e^{-x}) - \varphi(x)`, with the series of
    :math:`\chi(-x) = e^{-x} - 1 + x` below 1/2. About the stop, for :math:`x_* \le 1`,
    :math:`H = \omega s + (\omega - 1)\chi(s)` (:math:`\omega = x_* - \gamma`); for :math:`x_* > 1`,
    :math:`H = s + (1 + \gamma - \beta)e^{-x}\,\mathrm{expm1}(-s)`. One exponential at most per call.
    """
    if x < s:
        if x < SERIES_SMALL:
            c = chi_scalar(-x)
            return beta * (1.0 - x + c) + gamma * (x - c) - c
        e = math.exp(-x)
        return beta * e + gamma * (1.0 - e) - (x - 1.0 + e)
    if x_star <= 1.0:
        omega = x_star - gamma
        return omega * s + (omega - 1.0) * chi_scalar(s)
    if s < SERIES_SMALL:
        m = math.expm1(-s)
        return s + (1.0 + gamma - beta) * exp_neg_xstar / (1.0 + m) * m
    return s + (1.0 + gamma - beta) * (exp_neg_xstar - math.exp(-x))


@jit
def integrand_scalar(u, beta, gamma, x_star, exp_neg_xstar, shift):
    r"""Stopping-time integrand :math:`6Lu(1-u)/\sqrt{H}` at u, where :math:`x + \ell = L u^2(3 - 2u)`,
    :math:`L = x_* + \ell` and :math:`\ell` is ``shift`` (see :func:`start_shift`).

    The smoothstep map has :math:`dx/du = 6Lu(1-u)`, which cancels the inverse square roots of :math:`H` at the
    stop (and at the start when :math:`\beta = 0`) with polynomials only; the shift places the slow start's
    near-zero of :math:`H`, at :math:`x \approx -\ell`, where the map cancels it too.
    """
    h = h_scalar(depth_of_u(u, x_star, shift), remaining_of_u(u, x_star, shift), beta, gamma, x_star, exp_neg_xstar)
    return 6.0 * (x_star + shift) * u * (1.0 - u) / math.sqrt(max(h, _TINY))


@jit
def depth_of_u(u, x_star, shift):
    r"""Depth :math:`x` at u under the shifted smoothstep map :math:`x + \ell = (x_* + \ell) u^2 (3 - 2u)`."""
    return (x_star + shift) * u * u * (3.0 - 2.0 * u) - shift


@jit
def remaining_of_u(u, x_star, shift):
    r"""Depth left to the stop, :math:`s = x_* - x = (x_* + \ell)(1 - u)^2 (1 + 2u)`, without cancellation near it."""
    v = 1.0 - u
    return (x_star + shift) * v * v * (1.0 + 2.0 * u)


@jit
def start_shift(beta, gamma, x_star):
    r"""Shift :math:`\ell` of the smoothstep map: under a slow start (:math:`\beta < \gamma`), H continued to
    negative depths vanishes at :math:`x = -\ell`, close to :math:`\beta/(\gamma - \beta)`, an inverse square
    root just before the start; used while :math:`\beta/(\gamma - \beta) < \min(x_*/2, 1)`, else 0 (a zero
    further off is no near singularity, or lies within the terminal transient's edges).

    H is concave and increasing there, so Newton steps from :math:`-\beta/(\gamma - \beta)`, where
    :math:`H < 0`, approach the root from below without overshoot, quadratically from an error of order
    :math:`\ell^2`: a few steps, well within ROOT_MAX_STEPS.
    """
    if not beta < gamma:
        return 0.0
    x = -beta / (gamma - beta)
    if -x >= min(0.5 * x_star, 1.0):
        return 0.0
    for _ in range(ROOT_MAX_STEPS):
        c = chi_scalar(-x)
        h = beta * (1.0 - x + c) + gamma * (x - c) - c
        slope = (gamma - beta) + (1.0 + gamma - beta) * math.expm1(-x)
        step = h / slope
        x -= step
        if abs(step) <= ROOT_RTOL * abs(x):
            break
    return -x


@jit
def start_u(x_star, shift):
    """u of the start x = 0 under the shifted map, to double precision (Newton from the small-u asymptote)."""
    if shift <= 0.0:
        return 0.0
    fraction = shift / (x_star + shift)
    u = math.sqrt(fraction / 3.0)
    for _ in range(ROOT_MAX_STEPS):
        step = (u * u * (3.0 - 2.0 * u) - fraction) / (6.0 * u * (1.0 - u))
        u -= step
        if abs(step) <= ROOT_RTOL * u:
            break
    return u


@jit
def depth_to_u(fraction):
    """Inverse of the smoothstep map: u with u^2 (3 - 2u) = fraction, for fraction in [0, 1], to about 1e-12.

    A panel edge need not be exact, only shared by the panels either side, so three Newton steps from the asymptote
    u = sqrt(fraction/3) (or its mirror about 1/2) replace the closed form's asin and sin.
    """
    small = min(fraction, 1.0 - fraction)
    if small <= 0.0:
        return 0.0 if fraction <= 0.5 else 1.0
    u = math.sqrt(small / 3.0)
    for _ in range(3):
        u -= (u * u * (3.0 - 2.0 * u) - small) / (6.0 * u * (1.0 - u))
    return u if fraction <= 0.5 else 1.0 - u


@jit
def kronrod_rule(middle, left, right, half):
    """Kronrod 15-point estimate and QUADPACK error estimate of an integral over a panel of half-width ``half``, from
    the integrand at its centre (``middle``) and at the 7 nodes either side (``left``, ``right``: centre -/+ half
    times _XGK[:7])."""
    kronrod = _WGK[7] * middle
    gauss = _WG[3] * middle
    for i in range(7):
        kronrod += _WGK[i] * (left[i] + right[i])
        if i % 2 == 1:
            gauss += _WG[i // 2] * (left[i] + right[i])
    mean = 0.5 * kronrod
    resasc = _WGK[7] * abs(middle - mean)
    for i in range(7):
        resasc += _WGK[i] * (abs(left[i] - mean) + abs(right[i] - mean))
    kronrod *= half
    gauss *= half
    resasc *= half
    error = abs(kronrod - gauss)
    if resasc > 0 and error > 0:
        ratio = 200.0 * error / resasc
        error = resasc * min(1.0, ratio * math.sqrt(ratio))  # ratio**1.5 without pow
    return kronrod, max(error, 50.0 * _EPS * abs(kronrod))


@jit
def _gauss_kronrod(lo, hi, beta, gamma, x_star, exp_neg_xstar, shift, scratch):
    """Kronrod estimate and QUADPACK error estimate of the integral on [lo, hi]; ``scratch`` holds >= 14 values."""
    center, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    left = scratch[:7]
    right = scratch[7:14]
    for i in range(7):
        left[i] = integrand_scalar(center - half * _XGK[i], beta, gamma, x_star, exp_neg_xstar, shift)
        right[i] = integrand_scalar(center + half * _XGK[i], beta, gamma, x_star, exp_neg_xstar, shift)
    middle = integrand_scalar(center, beta, gamma, x_star, exp_neg_xstar, shift)
    return kronrod_rule(middle, left, right, half)


@jit
def feature_edges_into(beta, gamma, x_star, shift, edges):
    r"""Write the sorted, distinct panel edges in u at the scales of the integrand's features (see stopping.py)
    into ``edges`` (length >= MAX_EDGES); returns how many."""
    if x_star <= 0.0:
        edges[0], edges[1], edges[2] = 0.0, 0.5, 1.0
        return 3
    span = x_star + shift
    half = 1.0 - depth_to_u(0.5 * x_star / span)  # x_*/2, where H is taken about the stop
    edges[0], edges[1], edges[2] = start_u(x_star, shift), half, 1.0
    count = 3
    if gamma > 1.0:  # the exponential part of H = A e^-x + c - x, c = 1 + gamma, against its linear part
        c = 1.0 + gamma
        ratio = abs(beta - c) / c
        cross = math.log(ratio) if ratio > 1.0 else 0.0  # where they cross (from the start when |A| <= c)
        for offset in TRANSIENT_OFFSETS:  # the decay may reach into the stop half
            if cross + offset < x_star:
                edges[count] = depth_to_u((cross + offset + shift) / span)
                count += 1
        for offset in EXPONENTIAL_OFFSETS:
            if 0.0 < cross - offset < 0.5 * x_star:
                edges[count] = depth_to_u((cross - offset + shift) / span)
                count += 1
    if x_star - 1.0 - gamma > INERTIAL_STOP_A:
        for offset in EXPONENTIAL_OFFSETS:
            if offset < 0.5 * x_star:
                edges[count] = 1.0 - depth_to_u(offset / span)
                count += 1
    # insertion sort (a few edges), then drop a feature edge within MIN_EDGE_GAP of the one kept before it
    for i in range(1, count):
        value, j = edges[i], i - 1
        while j >= 0 and edges[j] > value:
            edges[j + 1] = edges[j]
            j -= 1
        edges[j + 1] = value
    kept = 1
    for i in range(1, count):
        u, previous = edges[i], edges[kept - 1]
        if u == previous:
            continue
        gap = depth_of_u(u, x_star, shift) - depth_of_u(previous, x_star, shift)
        if gap < MIN_EDGE_GAP and u != half and i != count - 1:
            continue
        edges[kept] = u
        kept += 1
    return kept


@jit
def feature_edges(beta, gamma, x_star, shift):
    r"""Sorted panel edges in u at the scales of the integrand's start features (see stopping.py), as an array."""
    edges = np.empty(MAX_EDGES)
    return edges[: feature_edges_into(beta, gamma, x_star, shift, edges)].copy()


@jit
def stop_time_scalar(beta, gamma, x_star, rtol, work):
    """Adaptive (QAG-style: bisect the worst panel) Gauss-Kronrod integral; returns (tau, converged).

    ``work`` is a (6, MAX_PANELS) scratch array (panel ends, values, errors, edges, node values), reused across
    scenes so that no scene allocates.
    """
    if x_star == 0.0:
        return 0.0, True
    lo, hi, val, err, edges, scratch = work[0], work[1], work[2], work[3], work[4], work[5]
    shift = start_shift(beta, gamma, x_star)
    n = feature_edges_into(beta, gamma, x_star, shift, edges) - 1
    exp_neg_xstar = math.exp(-x_star)
    total = 0.0
    total_err = 0.0
    for i in range(n):
        lo[i], hi[i] = edges[i], edges[i + 1]
        val[i], err[i] = _gauss_kronrod(lo[i], hi[i], beta, gamma, x_star, exp_neg_xstar, shift, scratch)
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
        left, left_err = _gauss_kronrod(a, mid, beta, gamma, x_star, exp_neg_xstar, shift, scratch)
        right, right_err = _gauss_kronrod(mid, b, beta, gamma, x_star, exp_neg_xstar, shift, scratch)
        total += left + right - val[worst]
        total_err += left_err + right_err - err[worst]
        hi[worst], val[worst], err[worst] = mid, left, left_err
        lo[n], hi[n], val[n], err[n] = mid, b, right, right_err
        n += 1
    # recompute the sum from the panels to shed the rounding of the running updates
    total = 0.0
    for i in range(n):
        total += val[i]
    return total, True


@jit
def stop_times(beta, gamma, x_star, rtol):
    """:func:`stop_time_scalar` over 1-d arrays, with one scratch array for all scenes; returns (tau, converged)."""
    tau = np.empty(beta.size)
    ok = np.empty(beta.size, np.bool_)
    work = np.empty((6, MAX_PANELS))
    for i in range(beta.size):
        tau[i], ok[i] = stop_time_scalar(beta[i], gamma[i], x_star[i], rtol, work)
    return tau, ok


#: Gauss-Kronrod 15 nodes on [-1, 1] and their weights, full (for array code).
GK_NODES = np.concatenate([-_XGK[:-1], [0.0], _XGK[-2::-1]])
GK_WEIGHTS = np.concatenate([_WGK[:-1], [_WGK[-1]], _WGK[-2::-1]])
