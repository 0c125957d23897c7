"""Grain strength from k: recovers the forward model's input, bounds rigid grains, refuses unresolved k."""

import warnings

import astropy.units as u
import pytest

from touchdown.workflows import build_scene
from touchdown.workflows.invert.strength import invert_strength
from touchdown.workflows.predict import predict


def _truth(catalog, model, regolith, speed):
    scene = build_scene(catalog, probe="okubo2022_sphere", regolith=regolith, contact_speed=speed * u.m / u.s)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return scene, predict(scene, model)


def test_fracture_regime_recovers_the_input_strength(catalog, model):
    scene, truth = _truth(catalog, model, "dry", 1.75)
    assert truth.strength_regime == "fracture"
    k = truth.k.value
    estimate = invert_strength(scene, model, k, 0.02 * k, samples=4000, seed=3)
    assert estimate.regime == "fracture"
    assert estimate.low68 < scene.grain_strength < estimate.high68  # exact k: the truth sits near the median
    assert estimate.low95 < estimate.low68 < estimate.median < estimate.high68 < estimate.high95


def test_seeded(catalog, model):
    scene, truth = _truth(catalog, model, "wet", 2.0)
    a = invert_strength(scene, model, truth.k.value, 0.05 * truth.k.value, seed=9)
    b = invert_strength(scene, model, truth.k.value, 0.05 * truth.k.value, seed=9)
    assert a == b


def test_rigid_regime_gives_only_a_lower_bound(catalog, model):
    scene, truth = _truth(catalog, model, "glass", 1.0)
    estimate = invert_strength(scene, model, truth.k.value, 0.02 * truth.k.value, seed=1)
    assert estimate.regime == "rigid" and estimate.median is None
    assert 0 < estimate.lower_bound < scene.grain_strength
    assert set(estimate.to_dict()) == {"regime", "lower_bound", "lower_bound_84", "unit", "reason"}


@pytest.mark.parametrize("k, err", [(1.0, 0.8), (0.0, 0.1), (-1.0, 0.1)])
def test_unresolved_k_is_unidentifiable_with_no_number(catalog, model, k, err):
    scene, _ = _truth(catalog, model, "dry", 1.0)
    estimate = invert_strength(scene, model, k, err)
    assert estimate.regime == "unidentifiable" and "not resolved" in estimate.reason
    assert set(estimate.to_dict()) == {"regime", "reason"}


def test_a_record_on_the_plateau_is_rigid_whatever_its_last_digit(catalog, model):
    """A rigid record's k is R k_s exactly: the decision must not turn on rounding (it once flipped with 1 ulp)."""
    scene, truth = _truth(catalog, model, "glass", 1.0)
    k = truth.k.value
    for fitted in (k * (1 - 1e-15), k, k * (1 + 1e-15), k * 1.01):
        estimate = invert_strength(scene, model, fitted, 1e-6 * k, seed=2)
        assert estimate.regime == "rigid" and estimate.median is None, fitted / k
        assert 0.4 < estimate.rigid_share < 0.6
