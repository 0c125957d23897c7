"""Physical invariants of the kernel, as hypothesis property tests (derandomized: seeded by the test's name)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.kernels import penetration
from touchdown.kernels.energy import energy_budget
from touchdown.kernels.trajectory import trajectory

#: Energy balance closes to this relative precision (closed-form integrals of double-precision terms).
ENERGY_RTOL = 1e-9
#: The peak and the trajectory's ends are the same closed forms, evaluated apart: agreement to rounding.
PEAK_RTOL = 1e-12

log_uniform = lambda lo, hi: st.floats(lo, hi).map(lambda e: 10.0**e)  # noqa: E731
scene = st.tuples(log_uniform(-3, 3), log_uniform(-4, 0), log_uniform(-3, 3), log_uniform(-5, 1), log_uniform(-3, 1))


@settings(max_examples=200, derandomize=True, deadline=None)
@given(scene, st.floats(1.01, 3.0))
def test_depth_grows_with_speed_and_d1_and_falls_with_k(s, factor):
    m, d1, k, g, v0 = s
    # weakly: deep under gravity (2mg/(k d1) >> 1) the speed's effect falls below double precision
    base = penetration(m, d1, k, g, v0).z_max
    assert penetration(m, d1, k, g, v0 * factor).z_max >= base
    assert penetration(m, d1 * factor, k, g, v0).z_max >= base
    assert penetration(m, d1, k * factor, g, v0).z_max <= base


@settings(max_examples=200, derandomize=True, deadline=None)
@given(scene)
def test_energy_balance_closes(s):
    m, d1, k, g, v0 = s
    z = penetration(m, d1, k, g, v0).z_max
    e = energy_budget(m, d1, k, g, v0, z)
    supplied = e.kinetic + e.gravity_work
    assert abs(supplied - e.inertial_drag - e.depth_drag) <= ENERGY_RTOL * supplied
    assert e.inertial_drag >= 0 and e.depth_drag >= 0


@settings(max_examples=100, derandomize=True, deadline=None)
@given(scene)
def test_peak_deceleration_is_the_largest_along_the_trajectory(s):
    """The reported peak is the largest deceleration of the trajectory (an independent evaluation: z and v from the
    closed form at 400 depths), reached at one of its ends, as dD/dz = k/m - 2D/d1 implies."""
    m, d1, k, g, v0 = s
    r = penetration(m, d1, k, g, v0)
    deceleration = -trajectory(m, d1, k, g, v0).acceleration
    rounding = PEAK_RTOL * (g + abs(r.peak_deceleration))  # D = v^2/d1 + k z/m - g cancels to rounding of g
    assert r.peak_deceleration == pytest.approx(deceleration.max(), rel=PEAK_RTOL, abs=rounding)
    assert deceleration.max() <= max(deceleration[0], deceleration[-1]) + rounding


def test_vectorized_equals_scalar():
    rng = np.random.default_rng(7)
    args = [10 ** rng.uniform(-3, 1, 50) for _ in range(5)]
    vector = penetration(*args)
    for i in range(50):
        scalar = penetration(*(a[i] for a in args))
        assert scalar.z_max == pytest.approx(vector.z_max[i], rel=4e-16)  # extra Newton steps move an ulp
        assert scalar.t_stop == pytest.approx(vector.t_stop[i], rel=1e-13)  # summation order of panels differs


def test_one_deceleration_serves_every_trajectory():
    """The kernels' one equation of motion (scaling.acceleration) is what the trajectory reports at its samples, with
    and without the bulk resistance, and without inertial drag (d1 = inf)."""
    from touchdown.kernels.scaling import Bulk, acceleration, bulk_resistance
    from touchdown.kernels.trajectory import trajectory

    for args, bulk in (((0.001126, 0.0046, 87.9, 9.8, 1.77), None), ((1.0, np.inf, 10.0, 1e-4, 0.1), None),
                       ((10.0, 0.05, 3.0, 1.5e-4, 0.11), Bulk(1000.0, 0.3))):
        m, d1, k, g, _ = args
        path = trajectory(*args, 400, bulk=bulk)
        expected = g - path.velocity**2 / d1 - k / m * path.depth
        if bulk:
            expected = expected - bulk_resistance(*bulk, path.depth) / m
        assert np.array_equal(path.acceleration, expected)
        assert np.array_equal(acceleration(m, d1, k, g, path.depth, path.velocity, bulk=bulk), path.acceleration)
