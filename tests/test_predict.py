"""The predict workflow: default scene, regimes, warnings, Monte Carlo, JSON, trajectory."""

import json
import warnings

import astropy.units as u
import numpy as np
import pytest

import touchdown
from touchdown.exceptions import AssumedValueWarning, DomainWarning, InputError, QuantityFormatError
from touchdown.workflows import build_scene
from touchdown.workflows.predict import predict


def _predict(catalog, model, **kw):
    samples, seed = kw.pop("samples", 0), kw.pop("seed", 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DomainWarning)
        warnings.simplefilter("ignore", AssumedValueWarning)
        return predict(build_scene(catalog, **kw), model, samples=samples, seed=seed)


def test_default_scene_is_mascot_on_ryugu(catalog, model):
    p = _predict(catalog, model)
    assert p.scene.labels == {
        "probe": "mascot",
        "body": "ryugu",
        "contact_speed": "nominal speed of mascot",
        "regolith": "ryugu",
    }
    assert p.scene.contact_speed == 0.11
    assert 0 < p.z_max.to_value(u.m) < 1 and p.t_stop.to_value(u.s) > 0
    assert any("assumption" in w for w in p.warnings)


def test_json_has_the_documented_keys(catalog, model):
    out = json.loads(json.dumps(_predict(catalog, model, samples=64).to_dict()))
    for key in ("d1", "k", "k_over_ks", "pi_prime", "z_max", "t_stop", "peak_deceleration"):
        assert set(out[key]) == {"value", "unit"}
    assert out["z_max"]["unit"] == "m" and out["k"]["unit"] == "kg / s2"
    assert {"regime", "warnings", "inputs", "percentiles"} <= set(out)
    assert set(out["percentiles"]["z_max"]) == {"p5", "p50", "p95", "unit"}


def test_monte_carlo_is_seeded_and_ordered(catalog, model):
    a = _predict(catalog, model, samples=300, seed=4).percentiles
    b = _predict(catalog, model, samples=300, seed=4).percentiles
    assert a == b
    for name in ("z_max", "t_stop", "peak_deceleration"):
        assert a[name]["p5"] <= a[name]["p50"] <= a[name]["p95"]


def test_fracture_and_rigid_regimes(catalog, model):
    soft = _predict(catalog, model, probe="okubo2022_sphere", regolith="wet", contact_speed=2.0 * u.m / u.s)
    hard = _predict(catalog, model, probe="okubo2022_sphere", regolith="glass", contact_speed=1.0 * u.m / u.s)
    assert soft.strength_regime == "fracture" and soft.k_over_ks.value > 1
    assert hard.strength_regime == "rigid" and hard.k_over_ks.value == model.rigid_ratio.value


def test_flow_regime_from_froude(catalog, model):
    slow = _predict(catalog, model, probe="okubo2022_sphere", regolith="glass", contact_speed=0.1 * u.m / u.s)
    assert slow.flow_regime == "quasi-static" and slow.froude.value < 1.5


def test_energy_shares_add_up(catalog, model):
    p = _predict(catalog, model, probe="philae")
    assert p.energy_shares["inertial_drag"] + p.energy_shares["depth_drag"] == pytest.approx(1, rel=1e-9)


def test_warnings_for_leaving_the_domain(catalog, model):
    buried = _predict(
        catalog,
        model,
        probe="okubo2022_sphere",
        regolith="glass",
        contact_speed=2.0 * u.m / u.s,
        gravity=1e-4 * u.m / u.s**2,
    )
    assert any("exceeds the probe's contact size" in w for w in buried.warnings)
    shallow = _predict(catalog, model, probe="okubo2022_sphere", regolith="wet", contact_speed=0.3 * u.m / u.s)
    assert any("below the grain size" in w for w in shallow.warnings)
    no_stop = _predict(catalog, model, k=0 * u.kg / u.s**2)
    assert any("never stops" in w for w in no_stop.warnings) and not np.isfinite(no_stop.z_max.value)
    assert no_stop.to_dict()["z_max"]["value"] is None  # no silent inf in JSON
    with pytest.warns(DomainWarning, match="far outside the calibrated range"):
        with pytest.warns(AssumedValueWarning, match="contact_diameter is a placeholder"):
            predict(build_scene(catalog, probe="philae"), model)


def test_layer_thickness_warning(catalog, model):
    from dataclasses import replace

    scene = build_scene(catalog, probe="hayabusa2_horn", body="phobos", regolith="phobos", contact_speed=3 * u.m / u.s)
    assert scene.layer_thickness == 5.0  # the catalogue's mobile-layer estimate
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DomainWarning)
        deep = predict(replace(scene, layer_thickness=1.0), model)
        shallow = predict(scene, model)
    assert deep.z_max.to_value(u.m) > 1 and any("layer thickness 1 m" in w for w in deep.warnings)
    assert not any("layer thickness" in w for w in shallow.warnings)


def test_trajectory_ends_at_the_stop(catalog, model):
    p = _predict(catalog, model, probe="okubo2022_sphere", regolith="dry", contact_speed=1.2 * u.m / u.s)
    path = p.trajectory()
    assert path["time"][-1].to_value(u.s) == pytest.approx(p.t_stop.to_value(u.s), rel=1e-8)
    assert path["depth"][-1].to_value(u.m) == pytest.approx(p.z_max.to_value(u.m), rel=1e-12)
    assert np.all(np.diff(path["time"].value) > 0) and np.all(np.diff(path["depth"].value) >= 0)


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"mass": 0 * u.kg, "diameter": 1 * u.m}, "mass"),
        ({"mass": 1 * u.kg, "diameter": -1 * u.m}, "diameter"),
        ({"bulk_density": 0 * u.kg / u.m**3}, "bulk_density"),
        ({"friction": -0.5}, "friction"),
        ({"gravity": 0 * u.m / u.s**2}, "gravity"),
        ({"contact_speed": -1 * u.m / u.s}, "contact_speed"),
        ({"grain_strength": np.nan * u.Pa}, "grain_strength"),
        ({"mass": np.inf * u.kg, "diameter": 1 * u.m}, "mass"),
    ],
)
def test_unphysical_input_names_the_parameter(catalog, kw, name):
    with pytest.raises(InputError, match=name):
        build_scene(catalog, **kw)


def test_wrong_units_are_astropy_errors(catalog):
    with pytest.raises(u.UnitConversionError):
        build_scene(catalog, contact_speed=3 * u.kg)


def test_explicit_values_replace_assumptions(catalog, model):
    plain = _predict(catalog, model)
    given = _predict(catalog, model, friction=0.7)
    assert any("friction is an assumption" in w for w in plain.warnings)
    assert not any("friction is an assumption" in w for w in given.warnings)
    assert any("bulk_density is an assumption" in w for w in given.warnings)


def test_body_without_analogue_asks_for_a_regolith(catalog):
    with pytest.raises(InputError, match="body 'eros' has no regolith analogue"):
        build_scene(catalog, probe="near_shoemaker")


def test_the_froude_number_belongs_to_the_calibrated_domain(catalog, model):
    """Issues 13 and 23: the seed's drops span Fr = v0^2/(g D_p) of about 1 to 50; Philae at 1 m/s on 67P
    (Fr ~ 4000) is far outside (x10: above 502) and says so; MASCOT at 0.11 m/s on Ryugu (Fr ~ 250) is outside, not
    far, and says that; a lab drop inside the range says nothing of Fr."""
    assert model.domain["froude"] == [0.984, 50.2]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        philae = predict(build_scene(catalog, probe="philae"), model)
        mascot = predict(build_scene(catalog, probe="mascot"), model)
        lab = predict(build_scene(catalog, probe="okubo2022_sphere", body="earth_lab", regolith="wet",
                                  contact_speed=1.77), model)
    froude = [w for w in philae.warnings if "Froude number" in w]
    assert philae.froude.value > 502 and len(froude) == 1 and "far outside" in froude[0]
    froude = [w for w in mascot.warnings if "Froude number" in w]
    assert 50.2 < mascot.froude.value < 502 and len(froude) == 1
    assert "is outside the calibrated range 0.984-50.2" in froude[0] and "extrapolated" in froude[0]
    assert 0.984 < lab.froude.value < 50.2 and not any("Froude number" in w for w in lab.warnings)


#: The state at a time is interpolated through the closed-form trajectory's exact samples: measured within 1.1e-12
#: of z_max (depth) and v0 (speed) against DOP853 at rtol 1e-13; the tolerance leaves room for the ODE's own error.
STATE_RTOL = 1e-10


@pytest.mark.parametrize(
    "scene",
    [
        dict(probe="okubo2022_sphere", body="earth_lab", regolith="wet", speed="1.77 m/s"),
        dict(probe="mascot"),
        dict(probe="osiris_rex_tagsam"),
        dict(probe="philae", bulk_strength="1 kPa"),
    ],
    ids=["lab", "mascot", "tagsam", "philae-bulk"],
)
def test_state_at_a_time_matches_an_ode(scene):
    """predict --until: the depth and speed at a time after contact agree with an independent ODE integration of
    the same law (the bulk resistance included), from the first percent of the penetration to its last."""
    from scipy.integrate import solve_ivp

    from touchdown.kernels.scaling import acceleration

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = touchdown.predict(**scene)
    m, d1, k, g, v0 = result.kernel_inputs
    terms = result.kernel_terms

    def motion(_, y):
        return [y[1], acceleration(m, d1, k, g, y[0], y[1], **terms)]

    t_stop, z_max = float(result.t_stop.value), float(result.z_max.value)
    for share in (0.01, 0.1, 0.3, 0.5, 0.8, 0.95, 0.99):
        time = share * t_stop
        ode = solve_ivp(motion, (0.0, time), [0.0, v0], method="DOP853", rtol=1e-13, atol=1e-15 * v0)
        state = result.state_at(time)
        assert state.moving
        assert abs(state.depth.value - ode.y[0, -1]) < STATE_RTOL * z_max
        assert abs(state.speed.value - ode.y[1, -1]) < STATE_RTOL * v0
        expected = -acceleration(m, d1, k, g, ode.y[0, -1], ode.y[1, -1], **terms)
        assert state.deceleration.value == pytest.approx(expected, rel=1e-8, abs=1e-10 * abs(g) + 1e-14)


def test_until_after_the_stop_is_rest_and_the_api_takes_a_time():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tag = touchdown.predict(probe="osiris_rex_tagsam", until="6 s")
        late = touchdown.predict(probe="mascot", until="1 h")
    assert tag.until.moving and 0.0 < tag.until.depth < tag.z_max and tag.until.speed.value > 0
    assert tag.to_dict()["until"]["time"] == {"value": 6.0, "unit": "s"}
    assert not late.until.moving and late.until.depth == late.z_max and late.until.speed.value == 0.0
    assert "at t = 6 s" in tag.report() and "still moving" in tag.report()
    with pytest.raises(InputError, match="`until` must be a time since contact >= 0"):
        touchdown.predict(probe="mascot", until="-1 s")
    with pytest.raises(QuantityFormatError, match="is not a time"):
        touchdown.predict(probe="mascot", until="1 m")
