"""mpmath reference solutions of the drag law: the accuracy oracle of the tests and of `touchdown bench` (needs mpmath).

Independent of the kernel: the stop comes from mpmath's Lambert W at 30 digits (no series, no Newton polish), and the
stopping time from mpmath's tanh-sinh quadrature of dx / sqrt(H) with the stop singularity written in s = x* - x.
"""

from __future__ import annotations

import mpmath as mp  # a test extra: only the tests and the benchmark import this module

DIGITS = 30


def stop_reference(beta: float, gamma: float) -> tuple[float, float]:
    """Return (x_star, tau_star) for the dimensionless drag law at ``DIGITS`` significant digits."""
    if beta == 0 and gamma == 0:
        return 0.0, 0.0
    with mp.workdps(DIGITS):
        rough = 1 + gamma + mp.re(mp.lambertw((beta - 1 - gamma) * mp.exp(-1 - gamma), 0))
    # near the branch point (x* << 1) W loses about 2 log10(1/x*) digits: work with that many more
    extra = int(max(0.0, -2.0 * float(mp.log10(abs(rough) + mp.mpf(10) ** (-2 * DIGITS))))) + 5
    with mp.workdps(DIGITS + extra):
        beta, gamma = mp.mpf(beta), mp.mpf(gamma)
        r = 1 + gamma
        x_star = r + mp.re(mp.lambertw((beta - r) * mp.exp(-r), 0))

        def h(phi):
            x, s = x_star * mp.sin(phi) ** 2, x_star * mp.cos(phi) ** 2
            # H(x) = beta e^-x + r (1 - e^-x) - x about the start; about the stop: s - (r - beta) e^-x (1 - e^-s)
            if x < s:
                return beta * mp.exp(-x) - r * mp.expm1(-x) - x
            return s - (r - beta) * mp.exp(-x) * (-mp.expm1(-s))

        def integrand(phi):
            return 2 * x_star * mp.sin(phi) * mp.cos(phi) / mp.sqrt(h(phi))

        # break points where the start is steep (slow contact under gravity), so tanh-sinh sees smooth pieces
        points = [mp.mpf(0)]
        width = mp.sqrt(beta / (gamma * x_star)) if gamma > 0 and beta > 0 else mp.mpf(1)
        while width < 0.3:
            points.append(width * mp.pi / 2)
            width *= 4
        points.append(mp.pi / 2)
        tau = mp.quad(integrand, points)
        return float(x_star), float(tau)
