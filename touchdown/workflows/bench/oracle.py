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


def _bulk_phase(w0, ge, ke, a3, lam):
    """W = v^2 of one phase of the bulk-strength law in mpmath, written from its particular polynomial solution plus
    the homogeneous exponential (not the kernel's G functions): returns (W about the start at s, W at s_z - r about
    a zero s_z)."""
    if lam == 0:

        def start(s):
            return w0 + s * (2 * ge - s * (ke - 2 * a3 * s / 3))

        def about(s_zero, r):  # the cubic's exact Taylor expansion about its zero
            slope, curvature = 2 * (ge - ke * s_zero + a3 * s_zero**2), -2 * ke + 4 * a3 * s_zero
            return -slope * r + curvature / 2 * r**2 - 4 * a3 / 6 * r**3

        return start, about
    c2 = 2 * a3 / lam
    c1 = (-2 * ke - 2 * c2) / lam
    c0 = (2 * ge - c1) / lam
    amplitude = w0 - c0

    def start(s):
        return w0 + s * (c1 + c2 * s) + amplitude * mp.expm1(-lam * s)

    def about(s_zero, r):
        return r * (-c1 - 2 * c2 * s_zero + c2 * r) + amplitude * mp.exp(-lam * s_zero) * mp.expm1(lam * r)

    return start, about


def _phase_time(start, about, end, stops, lam, near_start, near_end):
    """Time over [0, end] of dt = ds/sqrt(W), s = end sin^2(phi) (both end singularities removed), by tanh-sinh on
    pieces cut geometrically towards the near zeros of W before the start and after the end, and every 4 decay lengths
    where the phase spans many."""
    if end == 0:
        return mp.mpf(0)

    def integrand(phi):
        s, r = end * mp.sin(phi) ** 2, end * mp.cos(phi) ** 2
        w = about(end, r) if stops and s > r else start(s)
        return 2 * end * mp.sin(phi) * mp.cos(phi) / mp.sqrt(w)

    depths = set()
    for near, from_start in ((near_start, True), (near_end, False)):
        width = near
        while 0 < width < end / 4:
            depths.add(width if from_start else end - width)
            width *= 4
    if lam * end > 4:
        count = min(int(lam * end / 4), 400)
        depths.update(end * (j + 1) / (count + 1) for j in range(count))
    points = [mp.mpf(0)] + sorted(mp.asin(mp.sqrt(d / end)) for d in depths) + [mp.pi / 2]
    return mp.quad(integrand, points)


def _zero(start, lo, hi):
    """The zero of W between lo (W >= 0) and hi (W < 0), by bisection to the working precision."""
    for _ in range(4 * mp.mp.prec):
        mid = (lo + hi) / 2
        if mid in (lo, hi):
            break
        lo, hi = (mid, hi) if start(mid) > 0 else (lo, mid)
    return lo


def bulk_reference(mass, d1, k, gravity, contact_speed, bulk_strength, diameter, digits: int = DIGITS):
    """(z_max, t_stop) of the bulk-strength law m z'' = mg - m z'^2/d1 - kz - p_b pi (D z - z^2) (to z = D/2, then
    p_b pi D^2/4) at ``digits`` significant digits, by bisection and tanh-sinh quadrature in mpmath. Working
    precision grows with the cancellation of the particular solution at shallow depths (3 digits per decade of
    d1/D). Returns (inf, inf) where the probe never stops."""
    inf = float("inf")
    with mp.workdps(digits):
        scale = float(diameter) / (inf if d1 == inf else float(d1))
    extra = 3 * max(0, int(-mp.log10(scale))) + 10 if 0 < scale < 1 else 10
    with mp.workdps(digits + extra):
        m, k, g, v0, pb, D = (mp.mpf(x) for x in (mass, k, gravity, contact_speed, bulk_strength, diameter))
        lam = mp.mpf(0) if d1 == inf else 2 / mp.mpf(d1)
        kappa, a, half = k / m, mp.pi * pb / m, D / 2
        start, about = _bulk_phase(v0**2, g, kappa + a * D, a, lam)
        near_start = v0**2 / (2 * g) if g > 0 else mp.mpf(0)
        if start(half) <= 0:
            z = _zero(start, mp.mpf(0), half)
            return float(z), float(_phase_time(start, about, z, True, lam, near_start, 0))
        w_half = start(half)
        slope = 2 * (g - half * (kappa + a * D - a * half)) - lam * w_half
        t1 = _phase_time(start, about, half, False, lam, near_start, w_half / -slope if slope < 0 else 0)
        shifted = g - kappa * half - a * half**2
        if kappa == 0 and shifted >= 0:
            return inf, inf
        start, about = _bulk_phase(w_half, shifted, kappa, mp.mpf(0), lam)
        hi = half
        while start(hi) >= 0:
            hi *= 2
        z2 = _zero(start, mp.mpf(0), hi)
        t2 = _phase_time(start, about, z2, True, lam, w_half / (2 * shifted) if shifted > 0 else 0, 0)
        return float(half + z2), float(t1 + t2)
