"""Physical invariants of the kernel, as hypothesis property tests (derandomized: seeded by the test's name)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.kernels import penetration
from touchdown.kernels.energy import energy_budget

#: Energy balance closes to this relative precision (closed-form integrals of double-precision terms).
ENERGY_RTOL = 1e-9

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
def test_peak_deceleration_is_the_larger_end(s):
    m, d1, k, g, v0 = s
    r = penetration(m, d1, k, g, v0)
    assert r.peak_deceleration == max(v0**2 / d1 - g, k / m * r.z_max - g)


def test_vectorized_equals_scalar():
    rng = np.random.default_rng(7)
    args = [10 ** rng.uniform(-3, 1, 50) for _ in range(5)]
    vector = penetration(*args)
    for i in range(50):
        scalar = penetration(*(a[i] for a in args))
        assert scalar.z_max == pytest.approx(vector.z_max[i], rel=4e-16)  # extra Newton steps move an ulp
        assert scalar.t_stop == pytest.approx(vector.t_stop[i], rel=1e-13)  # summation order of panels differs
