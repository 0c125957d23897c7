"""Honest uncertainty: over 200 seeded synthetic camera tracks, the nominal 95 % interval covers the true Y_g in
a share of the fracture-regime cases consistent with 95 % (binomial band), rigid cases bound it from below, and no unidentifiable case gives a number.

The synthetic truths draw the model constants, the regolith's friction and bulk density and the law's own scatter
at a real bed (k off the law by e^delta) from the spreads the inversion assumes (otherwise intervals that carry those uncertainties would over-cover data made without them).
"""

import warnings
from dataclasses import replace

import astropy.units as u
import numpy as np
import pytest
from scipy.stats import binom

from touchdown.workflows import build_scene
from touchdown.workflows.common.montecarlo import draw
from touchdown.workflows.common.scene import Spread
from touchdown.workflows.invert.inversion import invert
from touchdown.workflows.invert.simulate import simulate
from touchdown.workflows.invert.telemetry import Record
from touchdown.workflows.predict import predict

RECORDS = 200
#: Nominal coverage of the 95 % interval, and the two-sided binomial band its count must fall in: a perfect interval
#: leaves it in one reseed out of 500 (a fixed 92-98 % band failed one in twelve).
INTERVAL_LEVEL = 0.95
INTERVAL_BAND = 0.001
#: Nominal coverage of the rigid lower bound, and the binomial quantile its count must reach.
BOUND_LEVEL = 0.95
BINOMIAL_QUANTILE = 0.025
TARGETS = ("wet", "dry", "S650C02h", "S650C64h", "S750C01h", "S850C01h", "glass_beads")
NOISE = (1e-5, 3e-5, 1e-4, 3e-4)  # m: sub-pixel to ten of the seed's 30 um pixels


@pytest.mark.slow
def test_interval_coverage(catalog, model):
    rng = np.random.default_rng(2024)
    covered = fracture = bounded = rigid = unidentifiable = 0
    constants = ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(RECORDS):
            name = TARGETS[i % len(TARGETS)]
            scene = build_scene(
                catalog, probe="okubo2022_sphere", regolith=name, contact_speed=rng.uniform(0.6, 2.5) * u.m / u.s
            )
            truth_model = model.with_values(
                **{
                    n: draw(rng, getattr(model, n).value, Spread(sigma=getattr(model, n).sigma), 1)[0]
                    for n in constants
                }
            )
            truth_scene = replace(
                scene,
                friction=draw(rng, scene.friction, scene.spreads["friction"], 1)[0],
                bulk_density=draw(rng, scene.bulk_density, scene.spreads["bulk_density"], 1)[0],
            )
            truth = predict(truth_scene, truth_model)
            # a real bed: k off the law by the law's own scatter (the model's depth_drag_scatter)
            scatter = draw(rng, model.depth_drag_scatter.value, Spread(sigma=model.depth_drag_scatter.sigma), 1)[0]
            truth = predict(replace(truth_scene, k=truth.k.value * np.exp(scatter * rng.standard_normal())), truth_model)
            table = simulate(truth, "depth", rate=12000, pre_contact=3e-3, noise=NOISE[i % len(NOISE)], seed=i).table
            record = Record("synthetic", "depth", table.iloc[:, 0].to_numpy(), table.iloc[:, 1].to_numpy(), 0)
            result = invert(record, replace(scene, grain_strength=None), model, seed=i, samples=2000).strength
            if result.regime == "fracture":
                fracture += 1
                high = np.inf if result.high95 is None else result.high95
                covered += result.low95 <= scene.grain_strength <= high
            elif result.regime == "rigid":
                rigid += 1
                bounded += result.lower_bound <= scene.grain_strength
                assert result.median is None
            else:
                unidentifiable += 1
                assert result.median is None and result.lower_bound is None and result.reason
    assert fracture >= 100 and rigid >= 20
    low, high = binom.ppf([INTERVAL_BAND, 1 - INTERVAL_BAND], fracture, INTERVAL_LEVEL)
    assert low <= covered <= high, (covered, fracture, low, high)
    # the rigid bound is a one-sided 95 % bound (5th percentile): with only ~45 rigid records, its coverage is tested
    # against the 2.5 % quantile of Binomial(rigid, 0.95) rather than a fixed share (42 of 46 is p = 0.19, fine)
    assert bounded >= binom.ppf(BINOMIAL_QUANTILE, rigid, BOUND_LEVEL), (bounded, rigid)
