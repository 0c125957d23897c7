"""--fidelity (issue 23): the law where it is trusted; elsewhere the discrete-element run that would settle the scene,
costed (auto) or made (dem)."""

from __future__ import annotations

import json
import warnings

import pytest

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.physics import load_model
from touchdown.workflows.dem import fidelity as fidelity_module
from touchdown.workflows.dem.fidelity import choose_fidelity, law_reasons

LAB = dict(probe="okubo2022_sphere", body="earth_lab", regolith="glass_beads", speed="1.77 m/s")
LOW = dict(LAB, speed="0.5 m/s", gravity="0.1 m/s2")


def _predict(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return touchdown.predict(**kwargs)


def test_the_law_answers_where_it_is_trusted():
    result = _predict(**LAB, fidelity="auto")
    assert result.fidelity.answered_by == "law" and result.fidelity.reasons == ()
    assert "the law answers (inside its calibrated domain, robust)" in result.report()
    assert _predict(**LAB).fidelity is None  # law: nothing asked, nothing said


def test_auto_costs_the_run_that_would_settle_an_untrusted_scene():
    result = _predict(**LOW, fidelity="auto")
    f = result.fidelity
    assert f.answered_by == "law" and "the Froude number outside the calibrated range" in f.reasons  # Fr ~ 200
    assert any("gravity options" in r for r in f.reasons)  # at 0.1 m/s2 the options disagree
    assert f.grains > 1000 and f.estimated_seconds > 0 and f.result is None
    assert json.loads(json.dumps(result.to_dict()))["fidelity"]["dem_grains"] == f.grains
    mascot = _predict(probe="mascot", fidelity="auto").fidelity  # Ryugu's regolith has no grain size
    assert mascot.grains is None and "no grain size" in mascot.blocked
    assert "the Froude number outside the calibrated range" in law_reasons(_predict(probe="mascot"))


def test_dem_makes_the_run_and_reports_it(monkeypatch):
    made = {}

    class Run:  # stands for the engine's result (the engine itself is tests/test_dem.py's)
        z_max, t_stop, stopped, peak_deceleration, rebound_speed, grains = 0.01, 0.02, True, 30.0, 0.0, 1234

        def to_dict(self):
            return {"z_max": {"value": self.z_max, "unit": "m"}}

    def fake_dem(scene, catalog, model, **options):
        made["scene"] = scene
        return Run()

    monkeypatch.setattr(fidelity_module, "dem", fake_dem)
    prediction = _predict(**LOW)
    chosen = choose_fidelity(prediction, load_catalog(), load_model(), "dem")
    assert made["scene"] is prediction.scene and chosen.answered_by == "dem" and chosen.result.grains == 1234
    lab = choose_fidelity(_predict(**LAB), load_catalog(), load_model(), "dem")
    assert lab.answered_by == "law" and len(made) == 1  # trusted: no run
    with pytest.raises(InputError, match="no grain size"):  # dem cannot fall back silently
        choose_fidelity(_predict(probe="mascot"), load_catalog(), load_model(), "dem")


def test_a_bad_fidelity_is_refused(capsys):
    with pytest.raises(InputError, match="`fidelity` 'best' is not one of law, auto, dem"):
        _predict(probe="mascot", fidelity="best")
    assert main(["predict", "--fidelity", "best"]) == 2
    assert "is not one of law, auto, dem" in capsys.readouterr().err


def _trade(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return touchdown.trade(**kwargs)


def test_a_trade_lists_the_rows_the_law_is_not_trusted_on_with_their_runs_cost():
    """The seed's sphere into glass beads on the Moon and in the laboratory at 2 m/s: the lunar row (Fr ~ 190) is
    Froude-extrapolated and costed (the sphere is 6 grains across, so its own bed is small); the laboratory row
    (Fr ~ 32) is trusted."""
    result = _trade(probe="okubo2022_sphere", body="moon,earth_lab", regolith="glass_beads", speed="2 m/s",
                    fidelity="auto")
    table = result.fidelity
    assert list(table["body"]) == ["moon"] and "Froude number outside" in table["reasons"].iloc[0]
    assert table["dem_grains"].iloc[0] > 1000 and table["dem_estimated_seconds"].iloc[0] > 0
    assert "not trusted on 1 of 2 rows; 1 can be settled by a discrete-element run" in result.report()
    assert json.loads(json.dumps(result.to_dict(), default=str))["fidelity"][0]["body"] == "moon"
    # a regolith without a grain size: listed, with why no run can be set up
    blocked = _trade(probe="mascot", body="ryugu", regolith="ryugu", speed="0.1 m/s", fidelity="auto").fidelity
    assert blocked["dem_grains"].isna().all() and "no grain size" in blocked["dem_blocked"].iloc[0]
    assert _trade(probe="okubo2022_sphere", body="moon", regolith="glass_beads", speed="1 m/s").fidelity is None


def test_a_trade_refuses_a_fidelity_it_cannot_give(tmp_path, capsys):
    with pytest.raises(InputError, match="`fidelity` 'dem' is not one of law, auto"):
        touchdown.trade(probe="mascot", fidelity="dem")
    written = touchdown.trade(probe="mascot", fidelity="auto", out=tmp_path / "t.csv")  # kept in memory, then written
    assert written.fidelity is not None and (tmp_path / "t.csv").read_text().count("\n") >= written.rows
    assert main(["trade", "--probe", "mascot", "--fidelity", "dem"]) == 2
    assert "is not one of law, auto" in capsys.readouterr().err
    assert main(["trade", "--probe", "okubo2022_sphere", "--body", "moon", "--regolith", "glass_beads", "--speed",
                 "2 m/s", "--fidelity", "auto"]) == 0
    assert "fidelity auto: the law answers, but is not trusted on 1 of 1 rows" in capsys.readouterr().out


def test_an_oblique_contact_runs_at_its_angle_on_level_ground_and_is_blocked_on_a_slope(monkeypatch):
    """The tier strikes the level bed at the contact's angle (the scene asked, not its normal part); a slope it
    cannot run is said (auto) or refused (dem)."""
    made = {}

    def fake_dem(scene, catalog, model, **options):
        made.update(scene=scene, incidence=options["incidence"])
        return type("Run", (), {"grains": 1})()

    monkeypatch.setattr(fidelity_module, "dem", fake_dem)
    prediction = _predict(**LOW, incidence_angle="30 deg")
    chosen = choose_fidelity(prediction, load_catalog(), load_model(), "dem")
    assert chosen.answered_by == "dem" and made["incidence"].incidence_angle == pytest.approx(0.5235987755982988)
    assert made["scene"].contact_speed == pytest.approx(0.5) and prediction.scene.contact_speed < 0.5
    costed = _predict(**LOW, incidence_angle="30 deg", fidelity="auto").fidelity
    assert costed.grains > 1000 and not costed.blocked
    sloped = _predict(**LOW, slope="10 deg", fidelity="auto").fidelity
    assert sloped.grains is None and "level bed" in sloped.blocked
    with pytest.raises(InputError, match="level bed"):
        choose_fidelity(_predict(**LOW, slope="10 deg"), load_catalog(), load_model(), "dem")
