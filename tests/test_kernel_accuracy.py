"""The penetration kernel against the mpmath oracle, across the whole domain and in each known failure region."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from touchdown.kernels import penetration, stop_depth_dimensionless, stop_time_dimensionless
from touchdown.workflows.bench.oracle import stop_reference

#: Tolerances required by the forward-model issue: z_max to 1e-12, t_stop to 1e-10 (relative).
DEPTH_RTOL = 1e-12
TIME_RTOL = 1e-10
#: With each feature given its panel edges, the quadrature's error is at rounding level (below 3e-15 over 5.3e6
#: audited scenes), far under its 1e-10 estimate; the scenes that once passed 1e-10-level errors must stay there.
FEATURE_RTOL = 1e-13

# Domain: g d1/v0^2 in [1e-12, 1e3] and k d1^2/(2 m v0^2) = 1/beta in [1e-12, 1e12]; gamma = (g d1/v0^2) beta.
GRID = [(10.0**-lb, 10.0**lr * 10.0**-lb) for lb in np.linspace(-12, 12, 9) for lr in np.linspace(-12, 3, 6)]
AT_REST = [(0.0, g) for g in (1e-12, 1e-6, 1e-2, 1.0, 1e3)]  # v0 = 0
SHALLOW = [(b, g) for b in (1e-12, 1e-10, 1e-8, 1e-6) for g in (0.0, 1e-14, 1e-9)]  # near the W branch point
HUGE_EXPONENTS = [(1e12, 1e15), (1e4, 1e7), (1e8, 1e5), (1e12, 1e6), (1e-3, 900.0)]  # e^{-x} under/overflow


def _check(cases):
    beta = np.array([c[0] for c in cases])
    gamma = np.array([c[1] for c in cases])
    x = stop_depth_dimensionless(beta, gamma)
    tau = stop_time_dimensionless(beta, gamma, x)
    for i, (b, g) in enumerate(cases):
        x_ref, tau_ref = stop_reference(b, g)
        assert x[i] == pytest.approx(x_ref, rel=DEPTH_RTOL, abs=0), (b, g)
        assert tau[i] == pytest.approx(tau_ref, rel=TIME_RTOL, abs=0), (b, g)


def _mission_like(n: int, seed: int):
    """(beta, gamma) of seeded mission-like scenes (the benchmark's distribution: catalogue-like probes, regolith,
    gravity 1e-5-10 m/s2, contact speed 1 cm/s-3 m/s), where the grid above is sparse."""
    from touchdown.workflows.bench.throughput import mission_like_scenes

    m, d1, k, g, v0 = mission_like_scenes(n, seed)
    scale = k * d1**2 / (2 * m)
    return list(zip(v0**2 / scale, g * d1 / scale, strict=True))


@pytest.mark.slow
def test_mission_like_scenes_against_mpmath():
    _check(_mission_like(120, seed=11))


@pytest.mark.slow
def test_whole_domain_against_mpmath():
    _check(GRID)


@pytest.mark.parametrize("cases", [AT_REST, SHALLOW, HUGE_EXPONENTS], ids=["v0=0", "shallow", "huge-exponents"])
def test_failure_regions_against_mpmath(cases):
    _check(cases)


def test_naive_lambert_formula_really_fails_where_we_do_not():
    """The seed's Eq. 2 solved naively (x = r + W0(q)) loses digits near the branch point; the kernel must not."""
    from scipy.special import lambertw

    beta, gamma = 1e-10, 0.0
    naive = 1 + gamma + lambertw((beta - 1 - gamma) * np.exp(-1 - gamma)).real
    x_ref, _ = stop_reference(beta, gamma)
    assert abs(naive - x_ref) / x_ref > 1e-8  # the trap is real
    assert stop_depth_dimensionless(beta, gamma) == pytest.approx(x_ref, rel=DEPTH_RTOL)


def test_no_stop_is_flagged_not_silent():
    result = penetration(1.0, 0.01, 0.0, 1.0, 1.0)
    assert not result.stops[()] and np.isinf(result.z_max) and np.isinf(result.t_stop)
    assert not np.isnan(result.peak_deceleration)


def test_at_rest_without_gravity_does_nothing():
    result = penetration(1.0, 0.01, 5.0, 0.0, 0.0)
    assert result.z_max == 0 and result.t_stop == 0


def test_no_inertial_drag_is_the_harmonic_oscillator():
    m, k, g, v0 = 2.0, 8.0, 1.5, 0.7
    kappa = k / m
    result = penetration(m, np.inf, k, g, v0)
    assert result.z_max == pytest.approx((g + np.sqrt(g**2 + kappa * v0**2)) / kappa, rel=1e-15)
    # stop time: v(t) = g/w sin wt + v0 cos wt = 0
    w = np.sqrt(kappa)
    t = result.t_stop
    assert g / w * np.sin(w * t) + v0 * np.cos(w * t) == pytest.approx(0, abs=1e-14)


def test_at_rest_depth_independent_of_gravity_when_k_scales_with_g():
    """Altshuler et al. 2014: a sphere released at rest sinks to a depth independent of g (k proportional to g)."""
    depths = [penetration(0.1, 0.02, 30.0 * g, g, 0.0).z_max for g in (9.81, 1.62, 1e-4)]
    assert np.ptp(depths) / np.mean(depths) < 1e-12


@pytest.mark.parametrize(
    "m, d1, k, g, v0",
    [
        (1.126e-3, 2e-3, 20.0, 9.8, 1.2),
        (10.0, 0.05, 0.04, 1.5e-4, 0.11),
        (100.0, 0.3, 2.0, 2.4e-4, 1.0),
        (1.0, 1e-3, 1e3, 9.8, 0.0),
    ],
)
def test_ode_cross_check(m, d1, k, g, v0):
    """An independent path: scipy solve_ivp (DOP853, tight tolerances) with a terminal event at v = 0."""
    result = penetration(m, d1, k, g, v0)

    def rhs(t, y):
        return [y[1], g - y[1] ** 2 / d1 - k / m * y[0]]

    def stopped(t, y):
        return y[1] if t > 0 else 1.0

    stopped.terminal, stopped.direction = True, -1
    if v0 == 0:  # start a hair after rest, where the motion is known in series
        t0 = 1e-6 * float(result.t_stop)
        y0 = [0.5 * g * t0**2, g * t0]
    else:
        t0, y0 = 0.0, [0.0, v0]
    sol = solve_ivp(rhs, (t0, 100 * float(result.t_stop)), y0, method="DOP853", rtol=1e-12, atol=1e-15, events=stopped)
    assert sol.t_events[0][0] == pytest.approx(result.t_stop, rel=1e-7)
    assert sol.y_events[0][0][0] == pytest.approx(result.z_max, rel=1e-9)
    # the peak deceleration is at contact or at the stop
    a_stop = k / m * sol.y_events[0][0][0] - g
    a_contact = v0**2 / d1 - g
    assert result.peak_deceleration == pytest.approx(max(a_stop, a_contact), rel=1e-8)


@pytest.mark.parametrize(
    ("beta", "gamma"),
    [
        (4373.572057357453, 8.017318531337335),  # the transient to the terminal speed: 1.1e-10 without its edges
        (83.50551125057368, 9.48681369163398),
        (11233318074997.283, 3.895782243790184e-08),  # an inertial stop: 6.6e-11 without the edges before the stop
        (10526134.639000045, 171.38465940662985),  # inertial to terminal: 3.2e-8 with a trial edge set
        (8.43e-14, 2.56e-4),  # a slow start: 9e-11 with the map's shift at beta/(gamma - beta), not at the zero of H
    ],
)
def test_stopping_time_through_each_transient(beta, gamma):
    """Scenes where the QUADPACK estimate once passed errors far above its tolerance, because a feature narrower
    than the node spacing had no panel edges of its own."""
    x_star = stop_depth_dimensionless(beta, gamma)
    tau = stop_time_dimensionless(beta, gamma, x_star)
    _, reference = stop_reference(beta, gamma)
    assert abs(tau / reference - 1) <= FEATURE_RTOL


@pytest.mark.parametrize(("beta", "gamma"), [(1e-12, 1e-3), (1e-6, 0.5), (0.2, 0.9), (3.0, 40.0), (1e-9, 1e4)])
def test_slow_start_shift_is_the_zero_of_h(beta, gamma):
    """The smoothstep map's shift puts the zero of H continued to negative depths at u = 0 (see
    stop_time_dimensionless); H there must vanish to rounding, relative to H(0) = beta."""
    from touchdown.kernels import _stop_time

    x_star = float(stop_depth_dimensionless(beta, gamma))
    shift = _stop_time.start_shift(beta, gamma, x_star)
    assert 0.0 < shift < min(0.5 * x_star, 1.0)
    h = _stop_time.h_scalar(-shift, x_star + shift, beta, gamma, x_star, np.exp(-x_star))
    assert abs(h) <= 8 * np.finfo(float).eps * beta


@pytest.mark.parametrize(
    "scene", [(10.0, 0.05, 0.2, 1e-4, 0.11), (1.0, 0.01, 5.0, 9.8, 0.3), (0.001, 0.001, 0.01, 9.8, 2.3)]
)
def test_speed_at_depth_is_the_trajectory_speed(scene):
    """The closed-form v(z) (used by the v(z) fit) equals the trajectory's speed at its depths: v0 at contact, 0 at
    the stop, and the quadrature-free speed of every sample between (their H forms differ, hence 1e-9 there)."""
    from touchdown.kernels import speed_at_depth
    from touchdown.kernels.trajectory import trajectory

    path = trajectory(*scene)
    speed = speed_at_depth(*scene, path.depth)
    assert speed[0] == pytest.approx(scene[4], rel=1e-14)
    assert speed_at_depth(*scene, path.depth[-1]) == pytest.approx(0.0, abs=1e-6 * scene[4])
    inside = path.velocity > 1e-3 * scene[4]
    np.testing.assert_allclose(speed[inside], path.velocity[inside], rtol=1e-9)
