"""After the stop (issue 24): the restitution catalogue and option, the first exit, the hops to rest, escape, and
e_n = 0 giving exactly the seed's answers."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import touchdown
from touchdown.catalogue.evidence import read_reference
from touchdown.exceptions import InputError
from touchdown.kernels.ballistic import hop_height, hop_time, leaves_crater
from touchdown.physics import load_model
from touchdown.physics.rebound import NO_REBOUND, Restitution, parse_restitution
from touchdown.workflows.common.hops import choose_restitution, hop_sequence


def _predict(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return touchdown.predict(**kwargs)


def test_the_restitution_catalogue_holds_its_sources():
    table = read_reference("restitution")
    given = {str(c): float(e) for c, e in zip(table["case"], table["restitution"], strict=True) if np.isfinite(e)}
    assert given == {"philae_td1_agilkia": 0.33, "osiris_rex_tag": 0.0, "collide_dust": 0.05, "murdoch2017": 0.0,
                     "durda2011": 0.83}
    assert all(str(s).strip() for s in table["source"]) and all(str(s).strip() for s in table["status"])
    durda = choose_restitution("durda2011")
    assert (durda.value, durda.sigma) == (0.83, 0.06) and "Durda" in durda.source


def test_no_rebound_is_the_seed_law_exactly():
    plain = _predict(probe="philae", samples=200, seed=1)
    zero = _predict(probe="philae", samples=200, seed=1, restitution=0)
    assert zero.hops is None and zero.to_dict() == plain.to_dict() and zero.report() == plain.report()
    stays = _predict(probe="philae", restitution=choose_restitution("osiris_rex_tag"))
    assert stays.hops is None


def test_the_first_exit_and_the_hop_follow_the_formulas():
    result = _predict(probe="philae", restitution="0.33")
    hops, g, v0 = result.hops, result.scene.gravity, result.scene.contact_speed
    assert hops.first_exit_speed == pytest.approx(0.33 * v0, rel=1e-15)
    assert hops.hop_times[0] == pytest.approx(2 * 0.33 * v0 / g, rel=1e-15)
    assert hops.hop_heights[0] == pytest.approx((0.33 * v0) ** 2 / (2 * g), rel=1e-15)
    assert hops.depths[0] == result.z_max.value and hops.contact_times[0] == result.t_stop.value
    # each contact lands at the speed the last left with, and the last one cannot leave its crater
    assert np.allclose(hops.contact_speeds[1:], 0.33 * hops.contact_speeds[:-1], rtol=1e-15)
    assert not leaves_crater(0.33 * hops.contact_speeds[-1], g, hops.depths[-1])
    assert np.all(leaves_crater(hops.exit_speeds, g, hops.depths[:-1]))
    total = np.sum(hops.contact_times) + np.sum(hop_time(hops.exit_speeds, g))
    assert hops.settle_time == pytest.approx(total, rel=1e-15) and hops.escapes is False
    assert result.to_dict()["rebound"]["contacts"] == hops.contacts


def test_each_contact_is_the_law_at_its_own_speed():
    result = _predict(probe="mascot", restitution=0.8)
    second = _predict(probe="mascot", speed=f"{float(result.hops.contact_speeds[1])!r} m/s")
    assert result.hops.depths[1] == pytest.approx(second.z_max.value, rel=1e-14)
    assert result.hops.contact_times[1] == pytest.approx(second.t_stop.value, rel=1e-14)


def test_an_exit_beyond_the_escape_speed_escapes():
    # Ryugu's escape speed is about 0.37 m/s: a 1 m/s contact rebounding at 0.5 leaves it for good
    result = _predict(probe="mascot", speed="1 m/s", restitution=0.5)
    assert result.hops.escapes is True and result.hops.contacts == 1
    assert np.isinf(result.hops.settle_time) and "escapes" in result.hops.ends
    sampled = _predict(probe="mascot", speed="0.5 m/s", restitution="0.74 +- 0.1", samples=2000, seed=3)
    share = sampled.rebound_percentiles["escape_probability"]
    assert 0.3 < share < 0.7  # e_n v0 >= 0.37 m/s for e_n >= 0.74: about half the draws
    assert sampled.to_dict()["rebound"]["percentiles"]["escape_probability"] == share


def test_the_monte_carlo_of_a_fixed_restitution_is_its_sequence():
    fixed = _predict(probe="philae", restitution="0.33", samples=50, seed=4)
    p = fixed.rebound_percentiles
    assert p["escape_probability"] == 0.0 and p["first_exit_speed"]["p50"] == pytest.approx(0.33, rel=1e-12)
    spread = _predict(probe="philae", restitution="0.33 +- 0.1", samples=400, seed=4).rebound_percentiles
    assert spread["settle_time"]["p95"] > spread["settle_time"]["p5"]


def test_bad_restitutions_are_refused_with_the_cases_named():
    for bad in ("1", "1.5", "-0.1", "nan", "inf", "0.5 +- -1", "0.5 +- inf"):
        with pytest.raises(InputError, match="`restitution`"):
            choose_restitution(bad)
    with pytest.raises(InputError, match="cases with an e_n: collide_dust"):
        choose_restitution("brisset2018")  # in the catalogue, without a value in our copy
    with pytest.raises(InputError, match="not a number nor a case"):
        choose_restitution("bouncy")
    with pytest.raises(InputError, match="must be a number"):
        choose_restitution(True)
    with pytest.raises(InputError, match="gravity must be > 0"):  # refused with the scene
        _predict(gravity="0 m/s2", mass="1 kg", diameter="0.1 m", regolith="ryugu", speed="0.1 m/s", restitution=0.5)
    scene = replace(_predict(probe="mascot").scene, gravity=0.0)  # and by the sequence itself, given such a scene
    with pytest.raises(InputError, match="zero gravity"):
        hop_sequence(scene, load_model(), Restitution(0.5))
    assert parse_restitution("0.3 +/- 0.02") == Restitution(0.3, 0.02, "given") and parse_restitution("philae") is None
    assert choose_restitution(None) is NO_REBOUND


def test_the_ballistic_formulas():
    assert hop_time(1.0, 0.5) == 4.0 and hop_height(1.0, 0.5) == 1.0
    assert bool(leaves_crater(1.0, 0.5, 0.99)) and not bool(leaves_crater(1.0, 0.5, 1.0))


def test_the_real_cases_table_says_what_docs_validation_says():
    from touchdown.catalogue import load_catalog
    from touchdown.workflows.calibrate.rebound_cases import rebound_markdown, rebound_validation

    table = rebound_validation(load_catalog(), load_model())
    row = table.set_index(["case", "option"])
    assert row.loc[("MASCOT (Ryugu)", "philae_td1_agilkia"), "contacts"] == 3  # MASCOT: 663 s, 4 intermediate
    assert 600 < row.loc[("MASCOT (Ryugu)", "philae_td1_agilkia"), "settle_time"] < 800
    murdoch = table[table["case"].str.startswith("Murdoch")]
    assert (murdoch[murdoch["option"] != "durda2011"]["contacts"] == 1).all()  # no rebounds, as they saw
    assert (murdoch[murdoch["option"] == "durda2011"]["contacts"] > 1).any()  # rock on rock would rebound
    assert (table[table["option"] == "none"]["contacts"] == 1).all()
    text = rebound_markdown(table)
    assert text in (Path(__file__).parents[1] / "docs" / "validation.md").read_text()  # the docs show this version's


def test_trade_carries_the_rebound_as_predict_does(tmp_path):
    speeds = "0.05, 0.3, 1 m/s"
    table = touchdown.trade("mascot,philae", speed=speeds, restitution="0.33").table
    for _, row in table.iterrows():
        single = _predict(probe=row["probe"], speed=f"{row['contact_speed [m/s]']!r} m/s", restitution="0.33").hops
        assert row["contacts"] == single.contacts and row["escapes"] == bool(single.escapes)
        assert row["settle_time [s]"] == pytest.approx(single.settle_time, rel=1e-12)
        assert row["first_exit_speed [m/s]"] == pytest.approx(single.first_exit_speed, rel=1e-15)
        assert row["first_hop_time [s]"] == pytest.approx(single.hop_times[0], rel=1e-15)
    plain = touchdown.trade("mascot,philae", speed=speeds).table
    assert "settle_time [s]" not in plain and plain["z_max [m]"].equals(table["z_max [m]"])  # nothing else moves
    # the escape probability is the share of draws whose first exit reaches the escape speed (Ryugu: 0.37 m/s)
    drawn = touchdown.trade("mascot", "ryugu", speed="0.5 m/s", restitution="0.74 +- 0.1", samples=4000, seed=2)
    share = float(drawn.table["escape_probability"].iloc[0])
    assert 0.4 < share < 0.6
    # the draws' settling time: an escape's infinite time is kept (about half the draws escape), not turned to NaN
    row = drawn.table.iloc[0]
    assert row["settle_time_p5 [s]"] < row["settle_time_p50 [s]"] <= row["settle_time_p95 [s]"] == np.inf
    study = tmp_path / "study.toml"
    study.write_text('[trade]\nprobe = "mascot"\nspeed = "0.3 m/s"\nrestitution = "philae_td1_agilkia"\n')
    from_file = touchdown.trade(file=study).table
    assert int(from_file["contacts"].iloc[0]) == int(table[table["probe"] == "mascot"]["contacts"].iloc[1])
    with pytest.raises(InputError, match="must be >= 0 and < 1"):
        touchdown.trade("mascot", speed="0.3 m/s", restitution=1.0)


def test_trade_percentiles_of_the_hop_and_the_settling_time_hold_the_nominal_sequence():
    """With draws, trade gives the 5/50/95 % of the first hop and the settling time over each draw's own sequence
    (its regolith, gravity, constants and e_n); the nominal sequence lies inside, and the columns need a restitution."""
    result = touchdown.trade("mascot,philae", "home", "home", speed="0.05, 0.3 m/s", restitution="0.33 +- 0.1",
                             samples=200, seed=1)
    for _, row in result.table.iterrows():
        for name in ("first_hop_time", "settle_time"):
            low, mid, high = (row[f"{name}_p{level} [s]"] for level in (5, 50, 95))
            assert 0 < low <= mid <= high < np.inf
            assert low <= row[f"{name} [s]"] <= high
    assert "settle_time_p50 [s]" not in touchdown.trade("mascot", speed="0.05 m/s", samples=20).table


def test_the_envelope_limits_the_hop_and_the_escape():
    result = touchdown.trade("mascot", "ryugu", "ryugu", speed="0.1 m/s", restitution=0.33, max_hop_time="10 min",
                             no_escape=True)
    row = result.envelope.iloc[0]
    g, escape = 1.5e-4, 0.37  # Ryugu's nominal gravity and escape speed (catalogs/bodies.ecsv)
    assert row["max_contact_speed_by_hop_time [m/s]"] == pytest.approx(600.0 * g / (2 * 0.33), rel=1e-9)
    assert row["max_contact_speed_by_escape [m/s]"] == pytest.approx(escape / 0.33, rel=1e-9)
    assert row["limited_by"] == "hop_time"
    with pytest.raises(InputError, match="give `restitution`"):
        touchdown.trade("mascot", speed="0.1 m/s", no_escape=True)
    with pytest.raises(InputError, match="give `restitution`"):
        touchdown.trade("mascot", speed="0.1 m/s", max_hop_time="10 min", restitution=0)


def test_no_escape_refuses_a_body_without_an_escape_speed():
    from touchdown.catalogue import load_catalog
    from touchdown.workflows.trade import build_grid, load_study
    from touchdown.workflows.trade.envelope import design_envelope

    catalog = load_catalog()
    study = load_study(catalog, probe="mascot", speed="0.1 m/s", restitution="0.33", no_escape=True)
    grid = build_grid(catalog, study)
    unknown = replace(grid, groups=tuple(replace(g, escape_speed=float("inf")) for g in grid.groups))
    with pytest.raises(InputError, match="escape speed of ryugu is not in the catalogue"):
        design_envelope(unknown, load_model())


def test_the_prediction_figure_draws_the_sequence():
    from touchdown.plots import plot_prediction

    figure = plot_prediction(_predict(probe="philae", restitution="0.33"))
    sequence = figure.axes[3]
    assert len(figure.axes) == 4 and "5 contact(s): to rest" in sequence.get_title()
    assert max(np.max(np.asarray(line.get_ydata(), float)) for line in sequence.get_lines()) == pytest.approx(226.9, rel=1e-3)
    assert len(plot_prediction(_predict(probe="philae")).axes) == 3  # no rebound: the seed's three panels


def test_a_gravity_given_does_not_borrow_the_bodys_escape_speed():
    """--gravity with --body makes the scene another body: Ryugu's escape speed no longer applies, and the report
    says the escape is not checked rather than checking it against the wrong body."""
    result = _predict(probe="mascot", gravity="1e-3 m/s2", body="ryugu", restitution=0.5)
    assert result.hops.escapes is None and result.scene.escape_speed is None
    assert any("escape speed is not known" in w for w in result.warnings)


def test_the_json_of_a_monte_carlo_where_every_draw_escapes_is_strict_json():
    """A percentile no draw has (every draw escapes, so none settles) is null in JSON, never NaN, which a strict
    parser refuses; the oblique part's distance likewise."""
    import json as _json
    import warnings as _warnings

    import touchdown

    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")

    with _warnings.catch_warnings():
        _warnings.simplefilter("ignore")
        result = touchdown.predict(probe="mascot", speed="2 m/s", restitution="0.5", samples=40, seed=1,
                                   incidence_angle="60 deg")
    out = _json.loads(_json.dumps(result.to_dict()), parse_constant=refuse)
    assert out["rebound"]["percentiles"]["settle_time"] == {"p5": None, "p50": None, "p95": None}
    assert out["oblique"]["percentiles"]["distance"]["p50"] is None
