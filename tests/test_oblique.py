"""Contacts at an angle (issue 24, item 2): head-on on level ground changes nothing (to the last bit); the normal part
is the law at the normal speed and gravity; the friction rule on a sphere never creates energy and ends rolling; the
flight over a slope, the ricochet bound, the roll-out and escape along the surface; every refusal."""

import json
import math
import warnings
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.catalogue import load_catalog
from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.kernels.oblique import (
    SOLID_SPHERE_INERTIA,
    lift_number,
    normal_impulse,
    rolls_out,
    slope_flight,
    tangential_exit,
)
from touchdown.physics.constants import load_model
from touchdown.workflows.common.hops import choose_restitution
from touchdown.workflows.common.oblique import FLUIDIZED_FRICTION_FACTOR, HEAD_ON, Incidence, incidence_of
from touchdown.workflows.common.scene import SceneRequest, build_scene
from touchdown.workflows.predict import predict

#: The friction rule and the flight are closed forms: they hold to rounding.
EXACT_RTOL = 1e-12


@pytest.fixture(scope="module")
def mascot():
    return build_scene(load_catalog(), SceneRequest()), load_model()


def _quiet(*args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return predict(*args, **kwargs)


def test_head_on_on_level_ground_is_the_seed_law_to_the_last_bit(mascot):
    scene, model = mascot
    plain, head_on = _quiet(scene, model), _quiet(scene, model, incidence=Incidence(0.0, 0.0))
    assert head_on.contact is None and head_on.to_dict() == plain.to_dict()
    assert incidence_of() == HEAD_ON


def test_the_normal_part_is_the_law_at_the_normal_speed_and_gravity(mascot):
    scene, model = mascot
    theta, slope = math.radians(35.0), math.radians(12.0)
    oblique = _quiet(scene, model, incidence=Incidence(theta, slope))
    normal = _quiet(replace(scene, contact_speed=scene.contact_speed * math.cos(theta),
                            gravity=scene.gravity * math.cos(slope)), model)
    assert oblique.z_max == normal.z_max and oblique.t_stop == normal.t_stop
    assert oblique.contact.tangential_speeds[0] == pytest.approx(scene.contact_speed * math.sin(theta), rel=EXACT_RTOL)
    assert oblique.contact.contact_friction == pytest.approx(scene.friction / FLUIDIZED_FRICTION_FACTOR)


def test_a_slope_alone_is_met_by_a_vertical_descent():
    assert incidence_of(slope="10 deg") == Incidence(math.radians(10.0), math.radians(10.0))
    assert incidence_of("-20 deg", 5.0) == Incidence(math.radians(-20.0), math.radians(5.0))


@settings(max_examples=200, deadline=None)
@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(0, 10), st.floats(0, 2))
def test_friction_never_creates_energy_and_never_reverses_the_slip(v, w, impulse, friction):
    """Kinetic energy with spin, 1/2 v^2 + 1/5 (omega R)^2 per unit mass, does not grow; the slip v - omega R keeps
    its sign or stops; a rolling exit has no slip."""
    v_out, w_out, rolling = (float(x) for x in tangential_exit(v, w, impulse, friction))
    before = 0.5 * v**2 + 0.5 * SOLID_SPHERE_INERTIA * w**2
    after = 0.5 * v_out**2 + 0.5 * SOLID_SPHERE_INERTIA * w_out**2
    assert after <= before * (1 + EXACT_RTOL) + 1e-15
    slip, slip_out = v - w, v_out - w_out
    assert slip * slip_out >= -1e-12 and abs(slip_out) <= abs(slip) + 1e-12
    if rolling:
        assert v_out == pytest.approx(w_out, abs=1e-12)


def test_the_sphere_rolls_out_at_five_sevenths_or_slides_by_the_friction_impulse():
    v, w, rolling = tangential_exit(1.0, 0.0, 10.0, 0.5)
    assert bool(rolling) and float(v) == pytest.approx(5 / 7, rel=EXACT_RTOL)
    v, w, rolling = tangential_exit(1.0, 0.0, 0.1, 0.5)
    assert not bool(rolling) and float(v) == pytest.approx(0.95, rel=EXACT_RTOL) and float(w) == pytest.approx(0.125)
    assert float(normal_impulse(0.1, 0.03, 2.0, 0.5)) == pytest.approx(1.13, rel=EXACT_RTOL)


def test_the_ricochet_bound_roll_out_and_slope_flight():
    assert float(lift_number(0.0, 1e-4, 0.1)) == 0.0 and float(lift_number(0.1, 1e-4, np.inf)) == 0.0
    assert float(lift_number(0.1, 1.0, 0.01)) == pytest.approx(1.0, rel=EXACT_RTOL)
    assert not bool(rolls_out(0.0, 0.0, 1.0, 0.01)) and bool(rolls_out(1.0, 1.0, 1.0, 0.01))
    assert not bool(rolls_out(0.1, 0.0, 1.0, 0.01))  # 0.005 J/kg cannot climb 0.01 m at 1 m/s2
    distance, landing = slope_flight(0.2, 3.0, 0.1)
    assert float(distance) == pytest.approx(0.2 * 3 + 0.05 * 9, rel=EXACT_RTOL) and float(landing) == pytest.approx(0.5)


def test_hops_carry_the_tangential_speed_and_the_slope_accelerates_it(mascot):
    scene, model = mascot
    level = _quiet(scene, model, restitution=choose_restitution(0.33), incidence=Incidence(math.radians(30.0), 0.0))
    c, h = level.contact, level.hops
    assert c.hop_distances.size == h.contacts - 1
    np.testing.assert_allclose(c.hop_distances, c.tangential_exits[:-1] * h.hop_times, rtol=EXACT_RTOL)
    np.testing.assert_allclose(c.tangential_speeds[1:], c.tangential_exits[:-1], rtol=EXACT_RTOL)
    sloped = _quiet(scene, model, restitution=choose_restitution(0.33),
                    incidence=Incidence(math.radians(30.0), math.radians(10.0)))
    c, h = sloped.contact, sloped.hops
    np.testing.assert_allclose(c.tangential_speeds[1:],
                               c.tangential_exits[:-1] + c.downslope_gravity * h.hop_times[: h.contacts - 1],
                               rtol=EXACT_RTOL)
    assert c.distance > 0 and c.to_dict()["distance"]["value"] == pytest.approx(c.distance)


def test_mascot_at_30_degrees_may_ricochet_and_rolls_out(mascot):
    """At Ryugu's gravity any oblique contact's lift bound is far above the weight (docs/model.md): warned."""
    scene, model = mascot
    with pytest.warns(UserWarning, match="a ricochet is possible"):
        result = predict(scene, model, incidence=Incidence(math.radians(30.0), 0.0))
    assert result.contact.lift_numbers[0] > 100 and result.contact.rolls_out
    assert "rolls out of the crater of contact 1" in result.contact.ends
    assert "oblique contact" in result.report() and "along the surface" in result.report()


def test_an_exit_along_the_surface_above_the_escape_speed_escapes(mascot):
    scene, model = mascot
    result = _quiet(replace(scene, escape_speed=0.02), model, incidence=Incidence(math.radians(60.0), 0.0))
    assert result.contact.escapes_along and result.contact.ends.startswith("escapes at contact 1")


def test_grazing_contacts_and_slopes_steeper_than_repose_are_warned(mascot):
    scene, model = mascot
    with pytest.warns(UserWarning) as caught:
        predict(scene, model, incidence=Incidence(math.radians(70.0), math.radians(45.0)))
    text = " ".join(str(w.message) for w in caught)
    assert "a grazing contact" in text and "steeper than the regolith's friction angle" in text


@pytest.mark.parametrize("angle, slope", [(math.pi / 2, 0.0), (-math.pi / 2, 0.0), (math.nan, 0.0), (0.0, -0.1),
                                          (0.0, math.pi / 2), (1e300, 0.0), ("30", 0.0)])
def test_angles_out_of_range_are_refused_by_name(angle, slope):
    with pytest.raises(InputError, match="incidence_angle|slope"):
        Incidence(angle, slope)


def test_an_oblique_contact_without_the_regolith_friction_is_refused(mascot):
    scene, model = mascot
    given = replace(scene, friction=None, bulk_density=None, grain_strength=None, d1=0.05, k=0.04)
    with pytest.raises(InputError, match="needs the regolith's friction"):
        predict(given, model, incidence=Incidence(0.3, 0.0))


def test_an_oblique_contact_that_never_stops_is_refused_not_said_to_stop(mascot):
    """k = 0 (a scene built in Python with its friction and a given d1 and k): predict says the probe never stops, so
    the contact along the surface cannot say it "stops in its crater"."""
    scene, model = mascot
    given = replace(scene, d1=0.05, k=0.0)
    with pytest.raises(InputError, match="never stops"):
        _quiet(given, model, incidence=Incidence(0.3, 0.0))


def test_the_command_line_takes_the_angles_and_writes_them_to_json(capsys):
    assert main(["predict", "--incidence-angle", "30 deg", "--slope", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["oblique"]["incidence_angle"] == {"value": pytest.approx(30.0), "unit": "deg"}
    assert out["oblique"]["slope"]["value"] == pytest.approx(5.0)
    assert main(["predict", "--incidence-angle", "90 deg"]) != 0
    assert "--incidence-angle must be above -90 deg" in capsys.readouterr().err


def test_simulate_records_the_normal_part_of_an_oblique_contact(tmp_path):
    """The record of an oblique contact is its normal penetration: it stops at the normal law's z_max."""
    out = tmp_path / "oblique.csv"
    assert main(["simulate", "--incidence-angle", "40 deg", "--slope", "10", "--rate", "50 Hz", "--out", str(out)]) == 0
    depths = [float(line.split(",")[1]) for line in out.read_text().splitlines()[1:]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import touchdown

        z_max = touchdown.predict(incidence_angle="40 deg", slope="10 deg").z_max.to_value("m")
    assert max(depths) == pytest.approx(z_max, rel=1e-3)


def test_a_trade_takes_the_normal_part_as_predict_does(tmp_path):
    """Every row of an oblique trade is predict's normal part (z_max, t_stop, the first hop), the envelope too, and
    the notes say what the table leaves out."""
    import touchdown

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = touchdown.trade("mascot", "ryugu", "ryugu", speed="0.05, 0.1 m/s", incidence_angle="45 deg", slope=10,
                                 restitution=0.3, max_depth="15 cm")
        for row in result.table.itertuples(index=False):
            single = touchdown.predict(probe="mascot", speed=f"{row[4]} m/s", incidence_angle=45, slope=10,
                                       restitution=0.3)
            values = dict(zip(result.table.columns, row, strict=True))
            assert values["z_max [m]"] == pytest.approx(single.z_max.value, rel=EXACT_RTOL)
            assert values["t_stop [s]"] == pytest.approx(single.t_stop.value, rel=EXACT_RTOL)
            assert values["first_hop_time [s]"] == pytest.approx(single.hops.hop_times[0], rel=EXACT_RTOL)
        head_on = touchdown.trade("mascot", "ryugu", "ryugu", speed="0.05, 0.1 m/s", max_depth="15 cm")
    assert any("oblique contact (45 deg from the normal on a 10 deg slope)" in note for note in result.notes)
    # the normal part is slower: the oblique contact stays within the depth limit to a faster speed
    assert (result.envelope["max_contact_speed [m/s]"].iloc[0]
            == pytest.approx(head_on.envelope["max_contact_speed [m/s]"].iloc[0] / math.cos(math.radians(45)),
                             rel=0.02))
    study = tmp_path / "study.toml"
    study.write_text('probe = "mascot"\nspeed = "0.1 m/s"\nincidence_angle = "30 deg"\nslope = 5\n')
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from_file = touchdown.trade(file=study)
        direct = touchdown.predict(probe="mascot", speed="0.1 m/s", incidence_angle=30, slope=5)
    assert from_file.table["z_max [m]"].iloc[0] == pytest.approx(direct.z_max.value, rel=EXACT_RTOL)


@pytest.mark.parametrize("options, message", [
    ({"incidence_angle": "90 deg"}, "`incidence_angle` must be above -90 deg"),
    ({"slope": "-5 deg"}, "`slope` must be from 0 deg"),
    ({"incidence_angle": "30 deg", "fidelity": "auto"}, "runs head-on contacts only"),
])
def test_a_trade_refuses_bad_angles_and_an_oblique_tier_by_name(options, message):
    import touchdown

    with pytest.raises(InputError, match=message):
        touchdown.trade("mascot", "ryugu", "ryugu", speed="0.1 m/s", **options)


# --- Monte Carlo of the part along the surface (issue 24: the distance and escape with their uncertainty) ----------

def test_the_monte_carlo_follows_each_draw_along_the_surface(mascot):
    """Each draw's own sequence: reproducible with its seed, the distance's percentiles ordered, every share a
    probability, and the head-on contact has none of it."""
    scene, model = mascot
    bounce, oblique = choose_restitution("0.3 +- 0.05"), Incidence(math.radians(40.0), math.radians(15.0))
    first = _quiet(scene, model, samples=200, seed=3, restitution=bounce, incidence=oblique).contact.percentiles
    again = _quiet(scene, model, samples=200, seed=3, restitution=bounce, incidence=oblique).contact.percentiles
    assert first == again and first["draws"] == 200
    d = first["distance"]
    assert 0 < d["p5"] <= d["p50"] <= d["p95"] < math.inf
    assert all(0.0 <= first[f"{name}_probability"] <= 1.0 for name in ("ricochet", "roll_out", "escape"))
    assert _quiet(scene, model, samples=50, seed=3, restitution=bounce).contact is None


def test_without_a_rebound_no_draw_leaves_its_first_crater(mascot):
    scene, model = mascot
    along = _quiet(scene, model, samples=100, seed=1, incidence=Incidence(math.radians(30.0), 0.0)).contact.percentiles
    assert along["distance"] == {"p5": 0.0, "p50": 0.0, "p95": 0.0, "unit": "m"} and along["escape_probability"] == 0.0


def test_the_whole_speed_escapes_at_least_as_often_as_the_normal_exit(mascot):
    """The exit's whole speed is never below its normal part, so the escape probability along the surface bounds the
    rebound's (normal-only) one from above; the distance is of the draws that stay (NaN when none does)."""
    scene, model = mascot
    fast = replace(scene, contact_speed=0.5, escape_speed=0.3)
    result = _quiet(fast, model, samples=300, seed=2, restitution=choose_restitution("0.6 +- 0.2"),
                    incidence=Incidence(math.radians(50.0), 0.0))
    along, normal = result.contact.percentiles, result.rebound_percentiles["escape_probability"]
    assert along["escape_probability"] >= normal and along["escape_probability"] > 0
    stays = along["escape_probability"] < 1.0
    assert (along["distance"]["p50"] is not None) == stays  # JSON has no NaN


def test_the_monte_carlo_follows_at_most_its_limit_of_draws(mascot, monkeypatch):
    import touchdown.workflows.common.oblique as oblique_module

    scene, model = mascot
    monkeypatch.setattr(oblique_module, "SAMPLED_CONTACTS", 40)
    along = _quiet(scene, model, samples=100, seed=1, incidence=Incidence(math.radians(30.0), 0.0)).contact.percentiles
    assert along["draws"] == 40
    report = _quiet(scene, model, samples=100, seed=1, incidence=Incidence(math.radians(30.0), 0.0)).report()
    assert "along, 5-50-95 %" in report and "40 draws" in report
