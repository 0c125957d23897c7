"""The bulk-strength gravity model (issue 13): the kernel against the mpmath oracle over the representable box,
its limits and invariants, supported probes, and what an inversion reads from a record under each model."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.kernels import Bulk, penetration
from touchdown.kernels.energy import energy_budget
from touchdown.kernels.scaling import bulk_resistance
from touchdown.kernels.stopping import ROOT_RTOL, speed_at_depth
from touchdown.kernels.trajectory import trajectory
from touchdown.physics.validation import REPRESENTABLE
from touchdown.workflows.bench.oracle import bulk_reference

#: The issue's accuracy goals, those of the seed's kernel: z_max to 1e-12 and t_stop to 1e-10 against mpmath.
DEPTH_RTOL = 1e-12
TIME_RTOL = 1e-10
#: The lab sphere of the seed into a wet-like bed (d1, k of Table 2's order) and a lander at small-body gravity.
LAB = (1.126e-3, 0.02, 5.0, 9.8, 1.0)
LAB_DIAMETER = 0.0127
LANDER = (10.0, 0.1, 1e-3, 1e-4, 0.1)
LANDER_DIAMETER = 0.3

#: Scenes chosen for their phase structure: (mass, d1, k, g, v0, p_b, D).
SPECIAL = {
    "stops in phase 1": LAB[:5] + (1e6, LAB_DIAMETER),
    "passes D/2, shifted gravity > 0": LAB[:5] + (1.0, LAB_DIAMETER),
    "stops in phase 1 at small-body gravity": LANDER + (1.0, LANDER_DIAMETER),
    "passes D/2, supported (shifted gravity < 0)": LANDER + (0.1, LANDER_DIAMETER),
    "dropped from rest": (10.0, 0.1, 1e-3, 1e-4, 0.0, 1e-3, 0.3),
    "no inertial drag": (10.0, math.inf, 1e-3, 1e-4, 0.1, 1.0, 0.3),
    "no depth drag, stopped by p_b": (10.0, 0.1, 0.0, 1e-4, 0.1, 1.0, 0.3),
    "d1 << D (creeping to the stop)": (1.4e-4, 9.3e-7, 7.6e-6, 254.6, 163.3, 0.50, 210.1),
    "stop just past D/2": (10.0, 0.1, 1e-3, 1e-4, 0.1, 0.01, 0.3),
    # found by the audit: d1 = inf beyond D/2 under a negative shifted gravity, where the seed's harmonic closed form
    # (g + sqrt(g^2 + kappa v^2))/kappa cancels (2.5e-9 when it was used)
    "d1 = inf, supported beyond D/2": (3.323, math.inf, 5.656e-05, 0.05801, 0.1367, 3.539e8, 3.262e-4),
    "d1 = inf, supported, fast": (6.627e-3, math.inf, 9.259e-07, 7.213e-05, 96.38, 0.02425, 7.067),
}


def _errors(scene):
    mass, d1, k, g, v0, p_b, diameter = scene
    result = penetration(mass, d1, k, g, v0, bulk=Bulk(p_b, diameter))
    z_ref, t_ref = bulk_reference(*scene)
    if math.isinf(z_ref):
        return (0.0 if np.isinf(result.z_max) else 1.0), (0.0 if np.isinf(result.t_stop) else 1.0)
    return abs(float(result.z_max) / z_ref - 1), abs(float(result.t_stop) / t_ref - 1)


@pytest.mark.parametrize("name", SPECIAL)
def test_special_scenes_match_mpmath(name):
    depth_error, time_error = _errors(SPECIAL[name])
    assert depth_error < DEPTH_RTOL and time_error < TIME_RTOL, (name, depth_error, time_error)


def test_never_stops_when_nothing_holds_the_probe_beyond_the_equator():
    """k = 0 and a bulk force below the weight: the probe passes D/2 and sinks for ever (the oracle agrees)."""
    scene = (10.0, 0.1, 0.0, 1e-4, 0.1, 1e-6, 0.3)
    result = penetration(*scene[:5], bulk=Bulk(scene[5], scene[6]))
    assert not result.stops and np.isinf(result.z_max) and np.isinf(result.t_stop)
    assert math.isinf(bulk_reference(*scene)[0])


def _box(rng, n):
    """Log-uniform scenes over the representable box (5 % from rest, 5 % without inertial drag)."""

    def log_uniform(name, low=None):
        lo, hi, _ = REPRESENTABLE[name]
        return np.exp(rng.uniform(np.log(low or lo), np.log(hi), n))

    scenes = np.column_stack(
        [
            log_uniform("mass"),
            log_uniform("d1"),
            log_uniform("k", 1e-12),
            log_uniform("gravity"),
            log_uniform("contact_speed", 1e-6),
            log_uniform("bulk_strength", 1e-6),
            log_uniform("diameter"),
        ]
    )
    scenes[rng.random(n) < 0.05, 4] = 0.0
    scenes[rng.random(n) < 0.05, 1] = np.inf
    return scenes


@pytest.mark.slow
def test_random_scenes_over_the_representable_box_match_mpmath():
    """30 seeded scenes over the whole box (the audit of docs/performance.md ran 500: worst 1.3e-15 and 1.5e-13)."""
    worst = [0.0, 0.0]
    for scene in _box(np.random.default_rng(2026), 30):
        errors = _errors(tuple(float(x) for x in scene))
        worst = [max(w, e) for w, e in zip(worst, errors, strict=True)]
    assert worst[0] < DEPTH_RTOL and worst[1] < TIME_RTOL, worst


def test_zero_bulk_strength_is_the_seed_law_to_the_last_bit():
    rng = np.random.default_rng(5)
    mass, d1, k, g, v0 = (np.exp(rng.uniform(-5, 3, 200)) for _ in range(5))
    seed = penetration(mass, d1, k, g, v0)
    bulk = penetration(mass, d1, k, g, v0, bulk=Bulk(0.0, 0.1))
    for name in seed._fields:
        np.testing.assert_array_equal(getattr(seed, name), getattr(bulk, name))


def test_a_vanishing_bulk_strength_tends_to_the_seed_law():
    """Continuity at p_b -> 0+ (the bulk path, not the seed's, evaluates it): the relative change of z_max is
    linear in p_b, the same slope from 1e-9 to 1e-5 Pa to within the rounding of a 1e-12 change."""
    seed = float(penetration(*LAB).z_max)
    slopes = []
    for p_b in (1e-9, 1e-7, 1e-5):
        bulk = float(penetration(*LAB, bulk=Bulk(p_b, LAB_DIAMETER)).z_max)
        slopes.append((1 - bulk / seed) / p_b)
    assert slopes[0] > 0
    np.testing.assert_allclose(slopes, slopes[-1], rtol=1e-3)


@settings(max_examples=60, deadline=None)
@given(
    st.floats(0.0, 6.0),  # log10 p_b [Pa]
    st.floats(1.01, 100.0),  # the factor to a larger p_b
    st.floats(0.0, 3.0),  # contact speed [m/s]
)
def test_depth_and_time_fall_as_the_bulk_strength_rises(log_pressure, factor, speed):
    """More resistance stops the probe sooner and shallower: a physical invariant of the law."""
    p_b = 10.0**log_pressure
    weaker = penetration(*LAB[:4], speed, bulk=Bulk(p_b, LAB_DIAMETER))
    stronger = penetration(*LAB[:4], speed, bulk=Bulk(factor * p_b, LAB_DIAMETER))
    assert stronger.z_max <= weaker.z_max * (1 + 4 * ROOT_RTOL)
    assert stronger.t_stop <= weaker.t_stop * (1 + 1e-9)


def test_a_supported_probe_stops_where_the_resistance_exceeds_its_weight():
    """Beyond D/2 the law is the seed's under a negative shifted gravity: the probe decelerates from D/2 on, stops
    within the second phase, and at the stop the resistance exceeds the weight (no creep afterwards)."""
    mass, d1, k, g, v0 = LANDER
    p_b, diameter = 0.1, LANDER_DIAMETER
    shifted = g - k / mass * diameter / 2 - math.pi * p_b * diameter**2 / (4 * mass)
    assert shifted < 0
    result = penetration(*LANDER, bulk=Bulk(p_b, diameter))
    assert diameter / 2 < result.z_max < diameter
    resistance = k * result.z_max + float(bulk_resistance(p_b, diameter, result.z_max))
    assert resistance > mass * g
    assert float(result.peak_deceleration) >= resistance / mass - g - 1e-12


def test_trajectory_ends_on_the_kernel_stop_and_its_speed_is_the_closed_form():
    for scene in SPECIAL.values():
        mass, d1, k, g, v0, p_b, diameter = scene
        result = penetration(mass, d1, k, g, v0, bulk=Bulk(p_b, diameter))
        if not result.stops:
            continue
        path = trajectory(mass, d1, k, g, v0, 400, bulk=Bulk(p_b, diameter))
        assert path.time[-1] == pytest.approx(float(result.t_stop), rel=1e-9)
        assert path.depth[-1] == pytest.approx(float(result.z_max), rel=1e-12)
        assert np.all(np.diff(path.time) >= 0) and np.all(np.diff(path.depth) >= 0)
        closed_form = speed_at_depth(mass, d1, k, g, v0, path.depth, bulk=Bulk(p_b, diameter))
        assert np.max(np.abs(closed_form - path.velocity)) <= 1e-6 * max(v0, np.max(path.velocity))


def test_energy_balance_with_the_bulk_work():
    """The bulk work in closed form against a quadrature of F_b over the trajectory."""
    mass, d1, k, g, v0, p_b, diameter = SPECIAL["passes D/2, supported (shifted gravity < 0)"]
    result = penetration(mass, d1, k, g, v0, bulk=Bulk(p_b, diameter))
    budget = energy_budget(mass, d1, k, g, v0, result.z_max, bulk=Bulk(p_b, diameter))
    depth = np.linspace(0.0, float(result.z_max), 20001)
    force = bulk_resistance(p_b, diameter, depth)
    quadrature = float(np.sum(0.5 * (force[1:] + force[:-1]) * np.diff(depth)))
    assert float(budget.bulk_resistance) == pytest.approx(quadrature, rel=1e-7)
    shares = budget.shares()
    assert shares["inertial_drag"] + shares["depth_drag"] + shares["bulk_resistance"] == pytest.approx(1.0, rel=1e-12)


def test_catalogue_bulk_strengths_carry_status_and_source():
    catalog = load_catalog()
    for name, low, high in (("bennu", 0.0, 300.0), ("phobos", 300.0, 4200.0), ("comet_67p", 100.0, 1e4)):
        value = catalog.get("regolith", name).bulk_strength
        assert value is not None and value.status and value.source
        assert value.low.to_value("Pa") == pytest.approx(low) and value.high.to_value("Pa") == pytest.approx(high)
    assert catalog.get("regolith", "ryugu").bulk_strength is None


def test_model_cases_include_the_bulk_strength_where_the_regolith_has_one():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        philae = touchdown.predict(probe="philae")
        mascot = touchdown.predict(probe="mascot")
    assert set(philae.model_cases) == {"lithostatic", "n0", "bulk_strength", "froude"}
    assert set(mascot.model_cases) == {"lithostatic", "n0", "froude"}  # Ryugu's analogue has no bulk strength
    bulk = philae.model_cases["bulk_strength"]["z_max"]
    assert bulk < philae.model_cases["lithostatic"]["z_max"]


def test_an_inversion_under_the_lithostatic_law_reads_the_bulk_strength_as_grain_strength():
    """Issue 13, item 5: a record made with p_b = 1 kPa (67P's Agilkia estimate). The bulk-strength inversion, which
    subtracts the known p_b, recovers k and a grain strength whose interval holds the truth (12 Pa); the lithostatic
    inversion puts the bulk resistance into k (two orders of magnitude more) and reads a grain strength far below
    any the record could resolve: what k means depends on the model, as docs/validation.md says."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth = touchdown.predict(probe="philae", gravity_model="bulk-strength")
        record = touchdown.simulate(truth, rate="5 kHz", noise="10 um", pre_contact="10 ms", seed=1).record()
        bulk = touchdown.invert(record, probe="philae", body="comet_67p", gravity_model="bulk-strength", seed=1)
        lithostatic = touchdown.invert(record, probe="philae", body="comet_67p", seed=1)
    k_true = truth.k.value
    assert abs(bulk.fit.k - k_true) < 5 * bulk.fit.k_stderr + 0.05 * k_true
    assert bulk.strength.low68 < 12.0 < bulk.strength.high68
    assert lithostatic.fit.k > 50 * k_true
    assert lithostatic.strength.median < 1e-3
