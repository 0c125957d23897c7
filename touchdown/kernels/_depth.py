r"""Compiled stopping depth (numba): the chi series, the principal Lambert W and the Newton polish, per scene.

See :mod:`touchdown.kernels.stopping` for the mathematics; the compile options are :data:`touchdown.kernels._jit.jit`.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit

#: Fingerprints of the kernel modules whose compiled code this module's cache holds (see _jit.py).
CALLS = {
    "_jit.py": "5f0a22b917b398c2",
}

#: Below this |x|, chi (and H near either end of the interval) comes from the Taylor series.
SERIES_SMALL = 0.5
_CHI_COEFFS = np.array([1.0 / math.factorial(n) for n in range(2, 16)])  # 1/n!, n = 2..15: x^16/16! < 6e-18 x^2/2
_EPS = np.finfo(float).eps

#: Relative tolerance of the Newton polish of the stopping depth, and most steps allowed (also for Lambert W).
ROOT_RTOL = 4.0 * _EPS
ROOT_MAX_STEPS = 12


@jit
def chi_scalar(x):
    r""":math:`\chi(x) = \mathrm{expm1}(x) - x = \sum_{n\ge2} x^n/n!` to full precision (series below 1/2).

    The series (n = 2..15) is summed by Estrin's scheme, pairs of terms combined in a tree, so that its
    multiply-adds do not wait on one another as Horner's do.
    """
    if abs(x) < SERIES_SMALL:
        c = _CHI_COEFFS
        x2 = x * x
        x4 = x2 * x2
        low = (c[0] + c[1] * x) + (c[2] + c[3] * x) * x2 + ((c[4] + c[5] * x) + (c[6] + c[7] * x) * x2) * x4
        high = (c[8] + c[9] * x) + (c[10] + c[11] * x) * x2 + (c[12] + c[13] * x) * x4
        return x2 * (low + high * (x4 * x4))
    return math.expm1(x) - x


_BRANCH_P = 0.05  # below this branch-point distance p, omega = 1 + W0 comes from its series
_INV_E = math.exp(-1.0)


@jit
def _lambert_w0(q):
    """Principal Lambert W for q >= -1/e: a starting guess refined by Halley steps to double precision."""
    if q == 0.0:
        return 0.0
    if q < 0.0:
        p = math.sqrt(max(2.0 * (1.0 + math.e * q), 0.0))
        w = -1.0 + p * (1.0 - p * (1.0 / 3.0 - p * 11.0 / 72.0))
    elif q < math.e:
        w = math.log1p(q) * (1.0 - 0.2 * math.log1p(q) / (1.0 + math.log1p(q)))
    else:
        big = math.log(q)
        small = math.log(big)
        w = big - small + small / big
    for _ in range(ROOT_MAX_STEPS):
        ew = math.exp(w)
        f = w * ew - q
        if w == -1.0 or f == 0.0:
            break
        step = f / (ew * (w + 1.0) - (w + 2.0) * f / (2.0 * w + 2.0))
        w -= step
        if abs(step) <= 4.0 * _EPS * (1.0 + abs(w)):
            break
    return w


@jit
def stop_depth_scalar(beta, gamma):
    r"""Dimensionless stopping depth :math:`x_* = \gamma + \omega`, :math:`\omega = 1 + W_0(q)`, polished by Newton
    steps on a cancellation-free residual (see stopping.py); returns (x_star, converged)."""
    if beta == 0.0 and gamma == 0.0:
        return 0.0, True
    p = math.inf
    if gamma < 1.0:
        p = math.sqrt(2.0 * math.exp(-gamma) * (chi_scalar(gamma) + beta))
    if p < _BRANCH_P:
        omega = p * (1 - p * (1 / 3 - p * (11 / 72 - p * (43 / 540 - p * (769 / 17280)))))
    else:
        r = 1.0 + gamma
        q = (beta - r) * math.exp(-r)
        omega = 1.0 + _lambert_w0(max(q, -_INV_E))
    x = gamma + omega
    for _ in range(ROOT_MAX_STEPS):
        if x <= 1.0:
            ex = math.exp(x)
            f = ex * chi_scalar(-x) - gamma * math.expm1(x) - beta
            d = ex * (x - gamma)
        else:
            emx = math.exp(-x)
            f = x - 1.0 - gamma + (1.0 + gamma - beta) * emx
            d = 1.0 - (1.0 + gamma - beta) * emx
        step = f / d if d != 0.0 else 0.0
        if not math.isfinite(step):
            step = 0.0
        # Newton from the closed form approaches from either side; never step below the turning point gamma
        x_new = max(x - step, 0.5 * (x + gamma))
        if abs(x_new - x) <= ROOT_RTOL * abs(x_new):
            return x_new, True
        x = x_new
    return x, False


@jit
def stop_depths(beta, gamma):
    """:func:`stop_depth_scalar` over 1-d arrays; returns (x_star, converged)."""
    x = np.empty(beta.size)
    ok = np.empty(beta.size, np.bool_)
    for i in range(beta.size):
        x[i], ok[i] = stop_depth_scalar(beta[i], gamma[i])
    return x, ok
