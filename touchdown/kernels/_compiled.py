r"""Compiled scalar cores of the stopping-time integral (numba), and their numpy ufuncs.

The functions here evaluate one scene at a time; :func:`_stop_times` loops over scenes in machine code. Each scalar
function is also exposed as a numpy ufunc (``numba.vectorize``) so that array code elsewhere uses the very same
formulas. See :mod:`touchdown.kernels.stopping` for the mathematics.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_SERIES_SMALL = 0.5  # below this |x|, chi comes from its Taylor series
_CHI_COEFFS = np.array([1.0 / math.factorial(n) for n in range(2, 19)])  # 1/n!, n = 2..18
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

TRANSIENT_EFOLDS = 36.0  # e-folds after which an exp(-x) transient is below double precision
MAX_GRADED_EDGES = 40
MAX_PANELS = 4000

_jit = numba.njit(cache=True, nogil=True)


@_jit
def chi_scalar(x):
    r""":math:`\chi(x) = \mathrm{expm1}(x) - x = \sum_{n\ge2} x^n/n!` to full precision (series below 1/2)."""
    if abs(x) < _SERIES_SMALL:
        acc = 0.0
        for i in range(_CHI_COEFFS.size - 1, -1, -1):
            acc = _CHI_COEFFS[i] + x * acc
        return x * x * acc
    return math.expm1(x) - x


@_jit
def h_scalar(x, s, beta, gamma, x_star, exp_neg_xstar):
    r""":math:`H` at depth :math:`x = x_* - s`, about the start (x < s) or about the stop, each without cancellation.

    About the start, :math:`H = \beta e^{-x} + \gamma(1 - e^{-x}) - \varphi(x)`, with the series of
    :math:`\chi(-x) = e^{-x} - 1 + x` below 1/2. About the stop, for :math:`x_* \le 1`,
    :math:`H = \omega s + (\omega - 1)\chi(s)` (:math:`\omega = x_* - \gamma`); for :math:`x_* > 1`,
    :math:`H = s + (1 + \gamma - \beta)e^{-x}\,\mathrm{expm1}(-s)`. One exponential at most per call.
    """
    if x < s:
        if x < _SERIES_SMALL:
            c = chi_scalar(-x)
            return beta * (1.0 - x + c) + gamma * (x - c) - c
        e = math.exp(-x)
        return beta * e + gamma * (1.0 - e) - (x - 1.0 + e)
    if x_star <= 1.0:
        omega = x_star - gamma
        return omega * s + (omega - 1.0) * chi_scalar(s)
    if s < _SERIES_SMALL:
        m = math.expm1(-s)
        return s + (1.0 + gamma - beta) * exp_neg_xstar / (1.0 + m) * m
    return s + (1.0 + gamma - beta) * (exp_neg_xstar - math.exp(-x))


@_jit
def integrand_scalar(u, beta, gamma, x_star, exp_neg_xstar):
    r"""Stopping-time integrand in :math:`u \in [0, 1]`, :math:`x = x_* u^2(3 - 2u)`: :math:`6x_*u(1-u)/\sqrt{H}`.

    The smoothstep map has :math:`dx/du = 6x_*u(1-u)`, which cancels the inverse square roots of :math:`H` at the
    stop (and at the start when :math:`\beta = 0`) with polynomials only.
    """
    v = 1.0 - u
    x = x_star * u * u * (3.0 - 2.0 * u)
    s = x_star * v * v * (1.0 + 2.0 * u)
    h = h_scalar(x, s, beta, gamma, x_star, exp_neg_xstar)
    return 6.0 * x_star * u * v / math.sqrt(max(h, _TINY))


@_jit
def depth_to_u(fraction):
    """Inverse of the smoothstep map: u with u^2 (3 - 2u) = fraction, for fraction in [0, 1]."""
    return 0.5 - math.sin(math.asin(1.0 - 2.0 * fraction) / 3.0)


@_jit
def _gauss_kronrod(lo, hi, beta, gamma, x_star, exp_neg_xstar):
    """Kronrod estimate and QUADPACK error estimate of the integral on [lo, hi]."""
    center, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    values = np.empty(15)
    for i in range(7):
        values[i] = integrand_scalar(center - half * _XGK[i], beta, gamma, x_star, exp_neg_xstar)
        values[14 - i] = integrand_scalar(center + half * _XGK[i], beta, gamma, x_star, exp_neg_xstar)
    values[7] = integrand_scalar(center, beta, gamma, x_star, exp_neg_xstar)
    kronrod = _WGK[7] * values[7]
    gauss = _WG[3] * values[7]
    for i in range(7):
        kronrod += _WGK[i] * (values[i] + values[14 - i])
        if i % 2 == 1:
            gauss += _WG[i // 2] * (values[i] + values[14 - i])
    mean = 0.5 * kronrod
    resasc = _WGK[7] * abs(values[7] - mean)
    for i in range(7):
        resasc += _WGK[i] * (abs(values[i] - mean) + abs(values[14 - i] - mean))
    kronrod *= half
    gauss *= half
    resasc *= half
    error = abs(kronrod - gauss)
    if resasc > 0 and error > 0:
        error = resasc * min(1.0, (200.0 * error / resasc) ** 1.5)
    return kronrod, max(error, 50.0 * _EPS * abs(kronrod))


@_jit
def feature_edges(beta, gamma, x_star):
    r"""Sorted panel edges in u at the scales of the integrand's start features (see stopping.py)."""
    slow = beta / gamma if beta < gamma else math.inf
    terminal = 1.0 if gamma > 1.0 else math.inf
    inertial = 1.0 + math.log(beta / gamma) if beta > gamma > 0.0 else math.inf
    smallest = min(slow, terminal, inertial)
    levels = 0
    if smallest > 0 and smallest < math.inf and x_star > 0:
        levels = int(min(max(math.ceil(math.log(0.5 * x_star / smallest) / math.log(4.0)), 0.0), MAX_GRADED_EDGES))
    edges = np.empty(levels + 4)
    edges[0], edges[1] = 0.0, 1.0
    count = 2
    for j in range(1, levels + 1):
        edges[count] = depth_to_u(0.5 * 4.0 ** (-j))
        count += 1
    for end in (terminal + TRANSIENT_EFOLDS, inertial + TRANSIENT_EFOLDS):
        if x_star > 0 and end / x_star < 0.5:
            edges[count] = depth_to_u(end / x_star)
            count += 1
    return np.unique(edges[:count])


@_jit
def stop_time_scalar(beta, gamma, x_star, rtol):
    """Adaptive (QAG-style: bisect the worst panel) Gauss-Kronrod integral; returns (tau, converged)."""
    if x_star == 0.0:
        return 0.0, True
    edges = feature_edges(beta, gamma, x_star)
    exp_neg_xstar = math.exp(-x_star)
    n = edges.size - 1
    lo = np.empty(MAX_PANELS)
    hi = np.empty(MAX_PANELS)
    val = np.empty(MAX_PANELS)
    err = np.empty(MAX_PANELS)
    total = 0.0
    total_err = 0.0
    for i in range(n):
        lo[i], hi[i] = edges[i], edges[i + 1]
        val[i], err[i] = _gauss_kronrod(lo[i], hi[i], beta, gamma, x_star, exp_neg_xstar)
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
        left, left_err = _gauss_kronrod(a, mid, beta, gamma, x_star, exp_neg_xstar)
        right, right_err = _gauss_kronrod(mid, b, beta, gamma, x_star, exp_neg_xstar)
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


@numba.njit(cache=True, nogil=True)
def stop_times(beta, gamma, x_star, rtol):
    """:func:`stop_time_scalar` over 1-d arrays; returns (tau, converged)."""
    tau = np.empty(beta.size)
    ok = np.empty(beta.size, np.bool_)
    for i in range(beta.size):
        tau[i], ok[i] = stop_time_scalar(beta[i], gamma[i], x_star[i], rtol)
    return tau, ok


chi = numba.vectorize(["float64(float64)"], cache=True)(chi_scalar.py_func)
time_integrand = numba.vectorize(["float64(float64, float64, float64, float64, float64)"], cache=True)(
    integrand_scalar.py_func
)
h_function = numba.vectorize(["float64(float64, float64, float64, float64, float64, float64)"], cache=True)(
    h_scalar.py_func
)

#: Gauss-Kronrod 15 nodes on [-1, 1] and their weights, full (for array code).
GK_NODES = np.concatenate([-_XGK[:-1], [0.0], _XGK[-2::-1]])
GK_WEIGHTS = np.concatenate([_WGK[:-1], [_WGK[-1]], _WGK[-2::-1]])
