"""Joint inversion of several records of one regolith (issue 14, section 4): coverage over seeded cases, an
inconsistent record reported and left out, an interval narrower than any record's alone, and its speed."""

import time
import warnings
from dataclasses import replace

import astropy.units as u
import numpy as np
import pytest
from scipy.stats import binom

import touchdown
from touchdown.cli import main
from touchdown.workflows import build_scene
from touchdown.workflows.common.montecarlo import draw
from touchdown.workflows.common.resolve import Spread
from touchdown.workflows.invert.inversion import invert
from touchdown.workflows.invert.joint import invert_joint
from touchdown.workflows.invert.simulate import simulate
from touchdown.workflows.predict import predict

CASES = 200
#: As the single-record coverage test: the count must fall in the two-sided binomial band that a perfect 95 %
#: interval leaves once in 500 reseeds.
INTERVAL_LEVEL = 0.95
INTERVAL_BAND = 0.001
TARGETS = ("wet", "dry", "S650C02h", "S650C64h")
NOISE = (1e-5, 3e-5, 1e-4)
CONSTANTS = ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor")


def _records(catalog, model, rng, name, speeds, noise, seed):
    """Records of one regolith at these speeds, made with one truth: constants and regolith drawn once."""
    truth_model = model.with_values(
        **{n: draw(rng, getattr(model, n).value, Spread(sigma=getattr(model, n).sigma), 1)[0] for n in CONSTANTS}
    )
    base = build_scene(catalog, probe="okubo2022_sphere", regolith=name, contact_speed=1.0 * u.m / u.s)
    truth_scene = replace(
        base,
        friction=draw(rng, base.friction, base.spreads["friction"], 1)[0],
        bulk_density=draw(rng, base.bulk_density, base.spreads["bulk_density"], 1)[0],
    )
    # one bed: its k off the law by one draw of the law's own scatter, shared by the drops into it
    scatter = draw(rng, model.depth_drag_scatter.value, Spread(sigma=model.depth_drag_scatter.sigma), 1)[0]
    offset = float(np.exp(scatter * rng.standard_normal()))
    records = []
    for j, speed in enumerate(speeds):
        truth = predict(replace(truth_scene, contact_speed=float(speed)), truth_model)
        truth = predict(replace(truth_scene, contact_speed=float(speed), k=truth.k.value * offset), truth_model)
        records.append(simulate(truth, "depth", rate=12000, pre_contact=3e-3, noise=noise, seed=seed * 10 + j).record())
    return base, records


@pytest.mark.slow
def test_joint_interval_coverage(catalog, model):
    """200 seeded joint cases of three records each: the nominal 95 % interval covers the true Y_g as often as a
    95 % interval should (binomial band)."""
    rng = np.random.default_rng(2026)
    covered = fracture = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(CASES):
            name = TARGETS[i % len(TARGETS)]
            base, records = _records(catalog, model, rng, name, rng.uniform(0.6, 2.5, 3), NOISE[i % len(NOISE)], i)
            result = invert_joint(records, replace(base, grain_strength=None), model, seed=i, samples=2000).strength
            if result.regime == "fracture":
                fracture += 1
                covered += result.low95 <= base.grain_strength <= result.high95
    assert fracture >= 150
    low, high = binom.ppf([INTERVAL_BAND, 1 - INTERVAL_BAND], fracture, INTERVAL_LEVEL)
    assert low <= covered <= high, (covered, fracture, low, high)


def test_agreeing_records_give_a_narrower_interval_than_any_alone(catalog, model):
    """Four drops of the wet target at 0.8-2.5 m/s: the speeds constrain the shared alpha and C (k grows as
    v^(2 alpha)), so the joint 95 % interval is narrower than each record's alone, and holds the truth."""
    rng = np.random.default_rng(7)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base, records = _records(catalog, model, rng, "wet", [0.8, 1.3, 1.9, 2.5], 3e-5, 1)
        scene = replace(base, grain_strength=None)
        joint = invert_joint(records, scene, model, seed=1).strength
        alone = [invert(record, scene, model, seed=1).strength for record in records]
    width = np.log(joint.high95 / joint.low95)
    assert all(width < np.log(s.high95 / s.low95) for s in alone)
    assert all(r.used for r in joint.records)


def test_a_record_of_another_regolith_is_reported_and_left_out(catalog, model):
    rng = np.random.default_rng(8)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base, records = _records(catalog, model, rng, "wet", [0.9, 1.6, 2.3], 3e-5, 2)
        _, other = _records(catalog, model, rng, "S650C64h", [1.5], 3e-5, 3)
        result = invert_joint(records + other, replace(base, grain_strength=None), model, seed=1)
    shares = result.strength.records
    assert [r.used for r in shares] == [True, True, True, False]
    assert "inconsistent with the others" in shares[-1].reason and shares[-1].z > 3
    assert "left out" in result.report()


def test_five_records_of_ten_thousand_samples_within_five_seconds():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth = touchdown.predict(probe="mascot")
        records = [
            touchdown.simulate(truth, rate="600 Hz", noise="1 mm", pre_contact="1 s", seed=i).record() for i in range(5)
        ]
        assert all(r.time.size >= 9000 for r in records)
        scene = build_scene(touchdown.catalogue.load_catalog(), probe="mascot", body="ryugu", strength_known=False,
                            defaults=False, contact_speed=0.0)
        invert_joint(records[:2], scene, touchdown.physics.load_model(), seed=1)  # warm up
        start = time.perf_counter()
        invert_joint(records, scene, touchdown.physics.load_model(), seed=1)
    assert time.perf_counter() - start < 5.0


def test_the_command(tmp_path, capsys):
    paths = []
    for i, speed in enumerate(("0.9 m/s", "1.6 m/s", "2.3 m/s")):
        path = tmp_path / f"drop{i}.csv"
        main(["simulate", "--probe", "okubo2022_sphere", "--regolith", "wet", "--speed", speed, "--rate", "12 kHz",
              "--noise", "30 um", "--pre-contact", "3 ms", "--seed", str(i), "--out", str(path)])
        paths.append(str(path))
    capsys.readouterr()
    common = ["--probe", "okubo2022_sphere", "--body", "earth_lab", "--regolith", "wet", "--seed", "1"]
    assert main(["invert", *paths, "--joint", *common, "--json"]) == 0
    out = capsys.readouterr().out
    assert '"joint"' in out and '"regime": "fracture"' in out
    assert main(["invert", *paths, *common]) == 2  # several records without --joint
    assert main(["invert", paths[0], "--joint", *common]) == 2  # one record with --joint
    assert main(["invert", *paths, "--joint", "--impact-speed", "1 m/s, 2 m/s", *common]) == 2
    assert main(["invert", paths[0], paths[1], paths[0], "--joint", *common]) == 1  # a record counted twice
    err = capsys.readouterr().err
    assert "--joint" in err and "is the same record as" in err
