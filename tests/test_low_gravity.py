"""The seed's law at low gravity: k proportional to g makes the penetration exactly Froude-scaled (issue 13).

With z = D_p zeta and t = (D_p/g)^(1/2) tau the drag law reads zeta'' = 1 - (D_p/d1) zeta'^2 - (k D_p/(m g)) zeta:
d1 does not depend on g, k/(m g) does not either at a fixed Pi', and zeta'(0) = Fr^(1/2). So z_max/D_p and
t_stop (g/D_p)^(1/2) depend on the Froude number Fr = v0^2/(g D_p) (and Pi') only: scaling g by lambda, v0 by
lambda^(1/2) and Y_g by lambda (Pi' fixed) must leave them unchanged, to rounding.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.catalogue.evidence import read_reference
from touchdown.kernels import penetration
from touchdown.physics.drag import drag_parameters

#: The kernel is exact to ~1e-15 (z_max) and ~1e-15 (t_stop) against mpmath; the scaled inputs round once more.
FROUDE_RTOL = 1e-12


def log_uniform(low, high):
    return st.floats(np.log10(low), np.log10(high)).map(lambda e: 10.0**e)


def _dimensionless(model, mass, diameter, gravity, speed, friction, density, strength):
    drag = drag_parameters(model, mass, diameter, gravity, speed, friction, density, strength)
    result = penetration(mass, drag.d1, drag.k, gravity, speed)
    return result.z_max / diameter, result.t_stop * np.sqrt(gravity / diameter), drag.pi_prime


@settings(max_examples=200, derandomize=True, deadline=None)
@given(
    mass=log_uniform(1e-3, 1e3),
    diameter=log_uniform(1e-2, 2.0),
    gravity=log_uniform(1e-5, 10.0),
    froude=log_uniform(1e-2, 1e4),
    friction=st.floats(0.3, 1.2),
    density=st.floats(300.0, 2500.0),
    strength=log_uniform(1e2, 1e9),
    factor=log_uniform(1e-5, 1e2),
)
def test_the_law_is_froude_scaled(model, mass, diameter, gravity, froude, friction, density, strength, factor):
    speed = np.sqrt(froude * gravity * diameter)
    depth, time, pi_prime = _dimensionless(model, mass, diameter, gravity, speed, friction, density, strength)
    scaled = _dimensionless(
        model, mass, diameter, factor * gravity, np.sqrt(factor) * speed, friction, density, factor * strength
    )
    assert scaled[2] == pytest.approx(pi_prime, rel=FROUDE_RTOL)
    assert scaled[0] == pytest.approx(depth, rel=FROUDE_RTOL)
    assert scaled[1] == pytest.approx(time, rel=FROUDE_RTOL)


def test_at_a_fixed_speed_the_depth_depends_on_gravity(model):
    """What Murdoch et al. (2017) did not find: at a fixed contact speed the law's depth changes with g (it grows as
    g falls, toward the inertial limit), while they report depths independent of g. The catalogue keeps their
    finding beside the law's prediction; this is the law's side of it, for their 10 cm aluminium sphere in sand."""
    mass, diameter = 2700 * np.pi / 6 * 0.1**3, 0.1
    gravity = np.array([0.2, 0.5, 1.0])
    drag = drag_parameters(model, mass, diameter, gravity, 0.2, 0.6, 1550.0, 1e9)  # rigid quartz grains
    depth = penetration(mass, drag.d1, drag.k, gravity, 0.2).z_max
    assert np.all(np.diff(depth) < 0) and depth[0] / depth[-1] > 1.2
    murdoch = next(row for row in read_reference("evidence") if row["study"] == "murdoch2017")
    assert "independent of the effective gravity" in murdoch["finding"]
