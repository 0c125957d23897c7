"""The forward methods that the benchmark compares with the default kernel (all on the dimensionless problem).

Each takes arrays (beta, gamma) and returns (x_star, tau_star), or NaN where it fails: ``naive_lambert`` is the seed's
Eq. 2 solved as printed (x* = 1 + gamma + W0(q) with scipy's lambertw) with the time by scipy quad; ``naive_brentq``
brackets the root of the printed Eq. 2 with brentq; ``ode`` integrates the equation of motion with scipy solve_ivp
and a terminal event at v = 0 (the stop).
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq
from scipy.special import lambertw

#: A solve_ivp run that has not stopped by this many multiples of the time scale, or within this wall-clock budget
#: per scene [s], counts as a failure (no stop found within a bounded time).
ODE_HORIZON = 1e4
ODE_BUDGET = 0.2


def _h_naive(x, beta, gamma):
    return beta * np.exp(-x) + (1 + gamma) * (1 - np.exp(-x)) - x


def _tau_naive(x_star, beta, gamma):
    """int_0^x* H^-1/2 dx by scipy quad on the naive integrand (singular at the stop)."""
    if not np.isfinite(x_star) or x_star <= 0:
        return np.nan
    value, _ = quad(lambda x: 1 / np.sqrt(max(_h_naive(x, beta, gamma), 1e-300)), 0, x_star, limit=200)
    return value


def naive_lambert(beta, gamma):
    """x* = 1 + gamma + W0((beta - 1 - gamma) e^-(1+gamma)) as printed, scipy lambertw; tau by scipy quad."""
    out = []
    for b, g in zip(np.atleast_1d(beta), np.atleast_1d(gamma), strict=True):
        with np.errstate(all="ignore"):
            x = float(np.real(1 + g + lambertw((b - 1 - g) * np.exp(-1 - g))))
        out.append((x, _tau_naive(x, b, g)))
    return np.array(out).T


def naive_brentq(beta, gamma):
    """The root of the printed Eq. 2 by brentq on (0, beta + 2 + gamma]; tau by scipy quad."""
    out = []
    for b, g in zip(np.atleast_1d(beta), np.atleast_1d(gamma), strict=True):
        upper = b + 1 + g + 1.0  # H(x) <= beta + 1 + gamma - x
        try:
            with np.errstate(all="ignore"):
                x = brentq(_h_naive, 1e-300, upper, args=(b, g), xtol=1e-300, rtol=4 * np.finfo(float).eps)
        except (ValueError, RuntimeError):
            x = np.nan
        out.append((x, _tau_naive(x, b, g)))
    return np.array(out).T


def ode(beta, gamma, method="DOP853", rtol=1e-8, budget=ODE_BUDGET):
    """solve_ivp in dimensionless form: with w = dx/dtau (tau = t sqrt(2k/m)), w^2 = H(x) and
    dw/dtau = H'(x)/2 = (gamma - x - w^2)/2; the stop is the event w = 0 (decreasing)."""
    out = []
    for b, g in zip(np.atleast_1d(beta), np.atleast_1d(gamma), strict=True):

        def rhs(s, y, g=g):
            return (y[1], 0.5 * (g - y[0] - y[1] * y[1]))

        def stopped(s, y):
            return y[1]

        deadline = time.perf_counter() + budget

        def out_of_time(s, y, deadline=deadline):
            return deadline - time.perf_counter()

        stopped.terminal, stopped.direction = True, -1
        out_of_time.terminal = True
        try:
            sol = solve_ivp(
                rhs,
                (0.0, ODE_HORIZON * (1 + np.sqrt(b) + g)),
                (0.0, np.sqrt(b)),
                method=method,
                rtol=rtol,
                atol=rtol * 1e-6 * (1e-3 + np.sqrt(b)),
                events=(stopped, out_of_time),
            )
            ok = sol.t_events[0].size > 0
            out.append((sol.y_events[0][0][0], sol.t_events[0][0]) if ok else (np.nan, np.nan))
        except (ValueError, RuntimeError, OverflowError):
            out.append((np.nan, np.nan))
    return np.array(out).T
