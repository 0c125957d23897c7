"""The body's spin during a hop (issue 24; docs/model.md, The body's spin during a hop): the first-order Coriolis
drift and Eotvos share against the flight integrated in the turning frame, and how predict reports them."""

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.kernels.ballistic import coriolis_drift, eotvos_share
from touchdown.workflows.common.hops import SPIN_TURN_LIMIT
from touchdown.workflows.common.scene import build_scene

#: solve_ivp's tolerances for the oracle flight, far below the first-order terms' own error.
ORACLE_RTOL, ORACLE_ATOL = 1e-11, 1e-14


def _flight(w, u, g, spin):
    """The hop in the frame turning with the surface at the equator (x east, z up; Omega along y, north): a = g
    (uniform, the centrifugal part in it) - 2 Omega x v. Returns its time of flight and where it lands."""

    def rates(t, s):
        x, z, vx, vz = s
        return [vx, vz, -2 * spin * vz, -g + 2 * spin * vx]  # -2 Omega x v with Omega = (0, Omega, 0)

    def lands(t, s):
        return s[1]

    lands.terminal, lands.direction = True, -1
    out = solve_ivp(rates, (0, 10 * w / g), [0, 0, u, w], events=lands, rtol=ORACLE_RTOL, atol=ORACLE_ATOL,
                    first_step=1e-6 * w / g)
    return float(out.t_events[0][0]), float(out.y_events[0][0][0])


@pytest.mark.parametrize("turn", [0.01, 0.05, 0.1])
def test_the_drift_of_a_vertical_hop_is_the_turning_frames_to_first_order(turn):
    g = 1.45e-4
    spin = 2.29e-4
    w = turn * g / (2 * spin)  # Omega t_hop = turn
    time, landing = _flight(w, 0.0, g, spin)
    drift = float(coriolis_drift(w, g, spin))
    assert -landing == pytest.approx(drift, rel=2 * turn**2 + 1e-6)  # west, to the next order's size
    assert time == pytest.approx(2 * w / g, rel=2 * turn**2 + 1e-6)


@pytest.mark.parametrize("east", [1.0, -1.0])
def test_the_eotvos_share_bounds_the_flight_of_a_hop_along_the_surface(east):
    g, spin, w = 1.45e-4, 2.29e-4, 0.02
    u = east * 0.05
    share = float(eotvos_share(u, g, spin))
    time, _ = _flight(w, u, g, spin)
    expected = 2 * w / (g * (1 - east * share))  # eastward: lighter, a longer flight
    assert time == pytest.approx(expected, rel=0.02)
    assert 2 * w / (g * (1 + share)) * 0.99 < time < 2 * w / (g * (1 - share)) * 1.01


def test_the_scene_takes_the_spin_from_the_bodys_period():
    scene = build_scene(load_catalog(), probe="mascot")
    assert scene.spin == pytest.approx(2 * math.pi / (7.63262 * 3600), rel=1e-12)
    assert build_scene(load_catalog(), probe="mascot", gravity="1e-4 m/s2").spin is None  # another body


def _quiet(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return touchdown.predict(**kwargs)


def test_predict_reports_the_drift_as_a_bound_and_says_when_it_is_none():
    mascot = _quiet(probe="mascot", restitution="0.3")
    assert 0 < mascot.hops.spin_turn < SPIN_TURN_LIMIT
    assert mascot.hops.spin_drift == pytest.approx(
        float(np.sum(coriolis_drift(mascot.hops.exit_speeds, mascot.scene.gravity, mascot.scene.spin))))
    assert "a bound" in mascot.report() and mascot.to_dict()["rebound"]["spin_drift"]["unit"] == "m"
    with pytest.warns(UserWarning, match="no longer bounds it"):
        philae = touchdown.predict(probe="philae", restitution="philae_td1_agilkia")
    assert philae.hops.spin_turn > SPIN_TURN_LIMIT and "not a bound" in philae.report()
    assert _quiet(probe="mascot", gravity="1.5e-4 m/s2", restitution="0.3").hops.spin_drift is None
    assert _quiet(probe="mascot").hops is None  # no rebound: nothing changes


def test_an_oblique_sequence_reports_its_eotvos_share():
    result = _quiet(probe="mascot", restitution="0.3", incidence_angle="40 deg")
    along = result.contact
    exits = along.tangential_exits[: along.hop_distances.size]
    assert along.eotvos_share == pytest.approx(float(np.max(eotvos_share(exits, along.normal_gravity,
                                                                          result.scene.spin))))
    assert "Eotvos" in result.report() and result.to_dict()["oblique"]["eotvos_share"] == along.eotvos_share


def test_a_hop_fast_enough_along_the_surface_for_the_bound_to_fail_is_said():
    """At 2 Omega u / g_n >= 1 the Coriolis force's vertical part is as large as gravity: no bound is claimed."""
    import math as _math
    from dataclasses import replace

    from touchdown.physics.constants import load_model
    from touchdown.workflows.common.hops import choose_restitution
    from touchdown.workflows.common.oblique import Incidence
    from touchdown.workflows.predict import predict

    scene = replace(build_scene(load_catalog(), probe="mascot", contact_speed="1 m/s"), escape_speed=None)
    with pytest.warns(UserWarning, match="as large as gravity"):
        result = predict(scene, load_model(), restitution=choose_restitution("0.3"),
                         incidence=Incidence(_math.radians(70.0), 0.0))
    assert result.contact.eotvos_share >= 1.0
