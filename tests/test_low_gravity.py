"""The seed's law at low gravity: k proportional to g makes the penetration exactly Froude-scaled (issue 13).

With z = D_p zeta and t = (D_p/g)^(1/2) tau the drag law reads zeta'' = 1 - (D_p/d1) zeta'^2 - (k D_p/(m g)) zeta:
d1 does not depend on g, k/(m g) does not either at a fixed Pi', and zeta'(0) = Fr^(1/2). So z_max/D_p and
t_stop (g/D_p)^(1/2) depend on the Froude number Fr = v0^2/(g D_p) (and Pi') only: scaling g by lambda, v0 by
lambda^(1/2) and Y_g by lambda (Pi' fixed) must leave them unchanged, to rounding.
"""

from pathlib import Path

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


def test_the_exponent_option_leaves_the_seed_law_at_n_one_and_frees_k_from_g_at_n_zero(model):
    """k_s(g) = k_s(g_lab) (g/g_lab)^n: n = 1 is the seed's law to the last bit; n = 0 gives the same k at any g."""
    scene = dict(mass=10.0, diameter=0.325, contact_speed=0.11, friction=0.7, bulk_density=700.0, grain_strength=2.4e5)
    gravity = np.array([1e-5, 1.5e-4, 0.2, 1.0, 9.8])
    seed = drag_parameters(model, gravity=gravity, **scene)
    same = drag_parameters(model.with_gravity_exponent(1.0), gravity=gravity, **scene)
    np.testing.assert_array_equal(same.k, seed.k)
    free = drag_parameters(model.with_gravity_exponent(0.0), gravity=gravity, **scene)
    np.testing.assert_allclose(free.k, free.k[-1], rtol=1e-14)  # independent of g ...
    assert free.k[-1] == seed.k[-1]  # ... and equal to the seed's at the laboratory's 9.8 m/s2
    np.testing.assert_array_equal(free.d1, seed.d1)  # d1 never depended on g
    half = drag_parameters(model.with_gravity_exponent(0.5), gravity=gravity, **scene)
    np.testing.assert_allclose(half.k, seed.k[-1] * np.sqrt(gravity / 9.8), rtol=1e-13)


def test_at_murdochs_setup_n_zero_moves_toward_the_observed_trends(model):
    """Murdoch et al. (2017): depth proportional to the speed, duration independent of it, at 0.2-1 m/s2. At 0.2 m/s2
    the seed's law gives a log-slope of z_max in v0 of about 0.2 and of t_stop of about -0.23 (0.02-0.4 m/s); with
    k independent of g (n = 0) they become about 0.8 and -0.09 (docs/model.md), while the sink 2 m g/k keeps the
    depth from being exactly proportional. The figures are the model's, checked here to move the right way."""
    mass, diameter, speed = 2700 * np.pi / 6 * 0.1**3, 0.1, np.array([0.02, 0.05, 0.1, 0.2, 0.4])

    def slopes(constants, gravity):
        drag = drag_parameters(constants, mass, diameter, gravity, speed, 0.6, 1550.0, 1e9)
        result = penetration(mass, drag.d1, drag.k, gravity, speed)
        return [np.polyfit(np.log(speed), np.log(q), 1)[0] for q in (result.z_max, result.t_stop)]

    seed_depth, seed_time = slopes(model, 0.2)
    free_depth, free_time = slopes(model.with_gravity_exponent(0.0), 0.2)
    assert seed_depth < 0.3 and free_depth > 0.75
    assert seed_time < -0.2 and abs(free_time) < 0.1


def test_the_gravity_exponent_in_a_model_file_and_its_spread(tmp_path, catalog):
    import warnings

    from touchdown.exceptions import InputError
    from touchdown.physics import load_model
    from touchdown.workflows import build_scene
    from touchdown.workflows.predict import predict

    shipped = Path(load_model().path).read_text()
    path = tmp_path / "n.toml"
    path.write_text(shipped + '\n[constants.gravity_exponent]\nvalue = 0.5\nsigma = 0.3\nsource = "a question"\n')
    model = load_model(path)
    assert model.gravity_model == "exponent" and model.label.endswith("k ~ g^0.5 (+- 0.3)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        spread = predict(build_scene(catalog), model, samples=400, seed=1).percentiles["k"]
        fixed = predict(build_scene(catalog), model.with_gravity_exponent(0.5), samples=400, seed=1).percentiles["k"]
    assert spread["p95"] / spread["p5"] > 3 * fixed["p95"] / fixed["p5"]  # n's spread widens k at 1.5e-4 m/s2
    path.write_text(shipped + "\n[constants.gravity_exponent]\nvalue = 1.5\n")
    with pytest.raises(InputError, match="between 0 and 1"):
        load_model(path)


def test_model_cases_say_when_the_answer_depends_on_the_gravity_scaling(catalog, model):
    """Issue 13, item 3: predict evaluates a scene under k ~ g and k independent of g. At 1 g they coincide (robust);
    MASCOT at Ryugu's 1.5e-4 m/s2 is model-limited (a warning names the evidence); trade has the same columns."""
    import warnings

    from touchdown.workflows import build_scene
    from touchdown.workflows.predict import predict
    from touchdown.workflows.trade import build_grid, load_study, run_trade

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lab = predict(build_scene(catalog, probe="okubo2022_sphere", regolith="wet", contact_speed="1 m/s"), model)
        mascot = predict(build_scene(catalog, probe="mascot"), model)
        free = predict(build_scene(catalog, probe="mascot"), model.with_gravity_exponent(0.0))
    assert lab.model_robustness == "robust"
    assert mascot.model_robustness == "limited" and any("model-limited" in w and "Murdoch" in w for w in mascot.warnings)
    cases = mascot.model_cases
    assert cases["lithostatic"]["z_max"] == mascot.z_max and cases["n0"]["z_max"] == free.z_max
    assert set(mascot.to_dict()["model_cases"]) == {"lithostatic", "n0", "froude"}
    table = run_trade(build_grid(catalog, load_study(catalog, probe="mascot", speed="0.11")), model).table
    assert table["z_max_n0 [m]"].iloc[0] == pytest.approx(free.z_max.value, rel=1e-12)
    assert list(table["model_robustness"]) == ["limited"] and table["model_spread"].iloc[0] > 2


def test_the_inverted_strength_carries_the_gravity_exponent_and_its_spread(catalog, model):
    """The strength inversion converts k to k/k_s with the model's k_s(g): the same k means another Y_g under n = 0,
    and a spread of n widens the interval."""
    from touchdown.workflows import build_scene
    from touchdown.workflows.invert.strength import invert_strength

    scene = build_scene(catalog, probe="mascot", strength_known=False)
    k = 0.5  # kg/s2: above the rigid plateau at Ryugu's gravity with k ~ g
    seed = invert_strength(scene, model, k, 0.01 * k, seed=1)
    spread = invert_strength(scene, model.with_gravity_exponent(1.0, 0.1), k, 0.01 * k, seed=1)
    assert seed.regime == spread.regime == "fracture"
    assert spread.high95 / spread.low95 > 1.5 * seed.high95 / seed.low95


@pytest.fixture(scope="module")
def low_gravity():
    from touchdown.catalogue import load_catalog
    from touchdown.physics import load_model
    from touchdown.workflows.calibrate.low_gravity import low_gravity_validation

    return low_gravity_validation(load_catalog(), load_model())


def _trend(validation, study, trend, option):
    table = validation.trends
    return table[(table.study == study) & (table.trend == trend) & (table.option == option)].iloc[0]


def test_froude_collapse_studies_hold_exactly_under_the_lithostatic_law(low_gravity):
    """Sunday et al. 2022 (collapse on Fr) and Altshuler et al. 2014 (sink from rest independent of g): the lithostatic
    law gives their exponents to rounding; k independent of g does not."""
    assert _trend(low_gravity, "sunday2022", "z_max vs g", "lithostatic")["model"] == pytest.approx(0.0, abs=1e-9)
    assert _trend(low_gravity, "sunday2022", "t_stop vs g", "lithostatic")["model"] == pytest.approx(-0.5, abs=1e-9)
    assert _trend(low_gravity, "altshuler2014", "z_max vs g", "lithostatic")["model"] == pytest.approx(0.0, abs=1e-9)
    assert _trend(low_gravity, "altshuler2014", "z_max vs g", "n0")["model"] > 0.5
    assert _trend(low_gravity, "sunday2022", "z_max vs g", "n0")["verdict"].startswith("fails")


def test_murdoch_trends_under_each_option(low_gravity):
    """At Murdoch et al.'s setup, n = 0 meets their two duration trends and the lithostatic law neither; neither
    option makes the depth proportional to the speed (the sink under gravity and the inertial drag bend it)."""
    durations = [("t_stop vs v0", "n0"), ("t_stop vs g", "n0")]
    assert all(_trend(low_gravity, "murdoch2017", t, o)["verdict"] == "agrees" for t, o in durations)
    assert all(_trend(low_gravity, "murdoch2017", t, "lithostatic")["verdict"] != "agrees" for t, _ in durations)
    for option in ("lithostatic", "n0"):
        assert _trend(low_gravity, "murdoch2017", "z_max vs v0", option)["model"] < 1 - 0.15


def test_only_the_bulk_option_feels_cohesion(low_gravity):
    """Ballouz et al. 2021: 50 Pa of cohesion resists TAGSAM. Only the bulk-strength option has a term for it."""
    for option in ("lithostatic", "n0"):
        assert _trend(low_gravity, "ballouz2021", "z_max with 50 Pa cohesion / without", option)["model"] == 1.0
    assert _trend(low_gravity, "ballouz2021", "z_max with 50 Pa cohesion / without", "bulk_strength")["model"] < 0.5


def test_osiris_rex_depth_lies_within_the_bulk_strength_bounds(low_gravity):
    """TAG at Bennu went 0.24-0.5 m deep (0.48 m catalogued): the lithostatic law goes more than ten times deeper,
    k independent of g more than ten times shallower, and the catalogue's p_b range of 0-300 Pa brackets it."""
    table = low_gravity.touchdowns
    rows = {row.option: row for row in table[table.event == "osiris_rex_tag_bennu"].itertuples()}
    observed = rows["lithostatic"].observed_penetration
    assert rows["lithostatic"].z_max > 10 * observed and rows["n0"].z_max < observed / 10
    shallow, deep = rows["bulk_strength"].z_max_at_p_b_range
    assert shallow < observed < deep
