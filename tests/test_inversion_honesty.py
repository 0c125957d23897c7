"""An inversion that is never confidently wrong (issue 20): the issue's four failures, each a record shaped like the
instrument's, and the parts that mend them (the contact fitted, the noise from the quiet segments, the goodness of fit,
the method that follows the record, the law's own scatter, the reading at small-body gravity). Each of the first four
failed on the main of 2026-12-18 (the numbers in the issue are those it gave)."""

import warnings

import numpy as np
import pytest

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.exceptions import InputError
from touchdown.kernels.trajectory import sample_motion
from touchdown.physics import load_model
from touchdown.workflows.calibrate.experiments import load_experiments
from touchdown.workflows.calibrate.scatter import depth_drag_scatter
from touchdown.workflows.invert.noise import quiet_noise
from touchdown.workflows.invert.telemetry import Record

#: The noise measured on a quiet segment of n samples scatters by about 1/sqrt(2n): within this share for the
#: 40-50 samples these records have (3 sigma of 1/sqrt(2 x 40) is 34 %).
NOISE_RTOL = 0.35


def _quiet(function, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return function(*args, **kwargs)


def _covers(strength, truth) -> bool:
    if strength.regime == "fracture":
        return strength.low95 <= truth <= (np.inf if strength.high95 is None else strength.high95)
    return strength.regime == "rigid" and strength.lower_bound <= truth


def test_a_contact_on_a_sample_is_fitted_not_placed_half_a_sample_early():
    """The issue's first case: a 1 kHz accelerometer on a 100 kg, 1 m lander meeting weak comet regolith (1 kPa) at
    1 m/s, the contact on a sample. It put the contact 0.5 ms early: k 1.8x the truth with a 1 % error, the 95 %
    interval 13-666 Pa, the rms 113x the noise. The contact is fitted with d1 and k now."""
    scene = dict(mass="100 kg", diameter="1 m", body="comet_67p", regolith="comet_67p")
    truth = _quiet(touchdown.predict, grain_strength="1 kPa", speed="1 m/s", **scene)
    m, d1, k, g, v0 = truth.kernel_inputs
    t = np.arange(-50, int(truth.t_stop.value * 1000) + 300) / 1000.0
    a = sample_motion(m, d1, k, g, v0, t)[2] + np.random.default_rng(1).normal(0.0, 1e-4, t.size)
    result = _quiet(touchdown.invert, Record("lander", "acceleration", t, a, 0), impact_speed="1 m/s",
                    accelerometer=False, seed=1, **scene)
    assert result.fit.k == pytest.approx(k, rel=5 * result.fit.k_stderr / k)
    assert abs(result.contact.time) < 0.05e-3  # within a twentieth of a sample of the truth (t = 0)
    assert not result.goodness.misfit and result.goodness.rms_over_noise < 1.2
    assert _covers(result.strength, 1e3)


def test_a_clipped_accelerometer_is_fitted_over_the_samples_that_exist():
    """The issue's second case: 20 kHz, 33 of 140 samples clipped at the sensor's range. The linear method integrated
    through the masked samples (d1 2x, k 0.52x, 137 kPa against a true 18 kPa, no warning). The record now goes to the
    trajectory fit over the unclipped samples; linear is refused through the gap."""
    truth = _quiet(touchdown.predict, probe="okubo2022_sphere", regolith="dry", speed="2.5 m/s")
    m, d1, k, g, v0 = truth.kernel_inputs
    t = (np.arange(-20, 120) + 0.3) / 20e3
    a = sample_motion(m, d1, k, g, v0, t)[2] + np.random.default_rng(1).normal(0.0, 0.5, t.size)
    limit = -np.sort(-np.abs(a))[32]
    record = Record("clipped", "acceleration", t, np.clip(a, -limit, limit), 0)
    options = dict(probe="okubo2022_sphere", body="earth_lab", regolith="dry", impact_speed="2.5 m/s", seed=1)
    result = _quiet(touchdown.invert, record, **options)
    assert result.fit.method == "trajectory" and "clipped" in result.method_reason
    assert result.fit.k == pytest.approx(k, rel=0.05)
    assert _covers(result.strength, 1.8e4)  # Table 1: dry grains, 18 kPa
    with pytest.raises(InputError, match="method linear integrates .* through 33 clipped"):
        _quiet(touchdown.invert, record, method="linear", **options)


def test_the_noise_comes_from_the_free_fall_and_rest_not_a_fixed_fifth():
    """The issue's third case: a record that ends 10 samples after the stop has no rest in its last fifth; the noise
    read there was the deceleration (40x). It is measured on the free fall and the rest as found."""
    truth = _quiet(touchdown.predict, probe="okubo2022_sphere", regolith="wet", speed="2.5 m/s")
    m, d1, k, g, v0 = truth.kernel_inputs
    t = (np.arange(-40, int(truth.t_stop.value * 20e3) + 10) + 0.5) / 20e3
    a = sample_motion(m, d1, k, g, v0, t)[2] + np.random.default_rng(3).normal(0.0, 0.5, t.size)
    result = _quiet(touchdown.invert, Record("short rest", "acceleration", t, a, 0), probe="okubo2022_sphere",
                    body="earth_lab", regolith="wet", impact_speed="2.5 m/s", seed=1)
    assert result.noise.sigma == pytest.approx(0.5, rel=NOISE_RTOL)
    assert result.noise.free_fall_samples >= 30 and 0 < result.noise.rest_samples <= 10
    assert result.depth_drag.noise == result.noise.sigma
    assert _covers(result.strength, 5.5e3)


@pytest.mark.parametrize("factor", [2.0, 3.0])
def test_a_real_bed_off_the_law_is_not_read_as_confident_fracture(factor):
    """The issue's fourth case: beds of unbreakable glass beads whose k sits off the law by a factor 2-3 (the seed's
    Table 2 scatters by 0.55 in ln k) read 'fracture, 3 MPa (95 %: 1.2-6.8 MPa)' against the true 150 MPa. With the
    law's own scatter in the strength, the interval covers the truth."""
    truth = _quiet(touchdown.predict, probe="okubo2022_sphere", regolith="glass_beads", speed="1.3 m/s")
    m, d1, k, g, v0 = truth.kernel_inputs
    t = np.arange(-36, 200) / 12e3
    z = sample_motion(m, d1, factor * k, g, v0, t)[0] + np.random.default_rng(4).normal(0.0, 3e-5, t.size)
    result = _quiet(touchdown.invert, Record("bed", "depth", t, z, 0), probe="okubo2022_sphere", body="earth_lab",
                    regolith="glass_beads", seed=1)
    assert _covers(result.strength, 1.5e8)


def test_the_shipped_scatter_is_what_table_2_gives():
    """depth_drag_scatter in the model file is the law's scatter from the shipped Table 2, to its printed digits."""
    model = load_model()
    sigma, error, rows = depth_drag_scatter(load_experiments(load_catalog()), model)
    assert rows == 36
    assert model.depth_drag_scatter.value == pytest.approx(sigma, abs=5e-4)
    assert model.depth_drag_scatter.sigma == pytest.approx(error, abs=5e-4)


def test_a_record_the_law_does_not_describe_is_a_misfit_with_wider_errors():
    """A layered bed: the depth wobbles by 5 % of z_max during the penetration, which no d1 and k give: the residual
    stands far out of the noise, the report says the law does not describe the record, and the errors widen by the
    rms ratio. (A rebound after the stop is read as one: tests/test_rebound_record.py.)"""
    truth = _quiet(touchdown.predict, probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")
    m, d1, k, g, v0 = truth.kernel_inputs
    t = np.arange(-36, 200) / 12e3
    z = sample_motion(m, d1, k, g, v0, t)[0]
    inside = (t > 0) & (t < truth.t_stop.value)
    z[inside] += 0.05 * truth.z_max.value * np.sin(4 * np.pi * t[inside] / truth.t_stop.value)
    z = z + np.random.default_rng(5).normal(0.0, 1e-5, t.size)
    result = _quiet(touchdown.invert, Record("rebound", "depth", t, z, 0), probe="okubo2022_sphere", body="earth_lab",
                    regolith="wet", seed=1)
    assert result.goodness.misfit and result.fit.widened == pytest.approx(result.goodness.rms_over_noise)
    assert any("the law does not describe this record" in w for w in result.warnings)


def test_without_a_quiet_segment_the_noise_is_the_residual_and_not_judged():
    """A depth record from contact to the stop, no free fall and no rest: the noise is the fit's residual and the
    goodness of fit is reported as not judged."""
    truth = _quiet(touchdown.predict, probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")
    m, d1, k, g, v0 = truth.kernel_inputs
    t = np.linspace(0.0, truth.t_stop.value, 60)
    z = sample_motion(m, d1, k, g, v0, t)[0] + np.random.default_rng(6).normal(0.0, 2e-5, t.size)
    result = _quiet(touchdown.invert, Record("bare", "depth", t, z, 0), probe="okubo2022_sphere", body="earth_lab",
                    regolith="wet", impact_speed="1.77 m/s", seed=1)
    assert not result.noise.from_record and not result.goodness.judged
    assert "residual" in result.noise.source


def test_quiet_noise_counts_its_segments():
    t = np.arange(100) * 1e-3
    values = np.where(t < 0.03, 0.0, np.where(t > 0.07, 0.0, 50.0)) + np.random.default_rng(7).normal(0, 1.0, t.size)
    noise = quiet_noise(t, values, "acceleration", 0.03, 0.07)
    assert noise.free_fall_samples == 29 and noise.rest_samples == 28
    assert noise.sigma == pytest.approx(1.0, rel=NOISE_RTOL)
    assert quiet_noise(t[:5], values[:5], "acceleration", 0.002, None) is None


def _small_body_accelerometer(seed=1):
    """A 1 kHz accelerometer (specific force, a - g) on the 100 kg lander meeting 67P's regolith at 1 m/s, with 10
    samples of free fall and 30 of rest: g = 2.4e-4 m/s2 does not stand out of the levels' errors (5e-4 m/s2 of
    noise), so the levels cannot tell the reading."""
    scene = dict(mass="100 kg", diameter="1 m", body="comet_67p", regolith="comet_67p")
    truth = _quiet(touchdown.predict, grain_strength="1 kPa", speed="1 m/s", **scene)
    m, d1, k, g, v0 = truth.kernel_inputs
    t = (np.arange(-10, int(truth.t_stop.value * 1000) + 30) + 0.4) / 1000.0
    a = sample_motion(m, d1, k, g, v0, t)[2] - g + np.random.default_rng(seed).normal(0.0, 5e-4, t.size)
    return Record("lander", "acceleration", t, a, 0), scene


def test_a_reading_that_moves_nothing_proceeds_and_says_how_far_the_other_would():
    """At small-body gravity accelerometer readings and kinematic acceleration differ by g, here 2e-5 of the peak:
    inverted both ways, the strengths agree, so the inversion proceeds with the accelerometer reading and says how
    far the other moves the result (it was an error naming the option)."""
    record, scene = _small_body_accelerometer()
    result = _quiet(touchdown.invert, record, impact_speed="1 m/s", seed=1, **scene)
    assert result.accelerometer and _covers(result.strength, 1e3)
    assert any("kinematic acceleration would move the grain strength" in w for w in result.warnings)


def test_a_noiseless_quiet_segment_gives_no_noise_instead_of_a_division_by_zero():
    """A rest without noise (a noiseless simulation, a sensor that holds a constant) cannot give the noise: the other
    segment does, and two noiseless segments leave it to the fit's residual."""
    t = np.arange(100) * 1e-3
    values = np.where(t < 0.03, 0.0, np.where(t > 0.07, 0.0, 50.0))
    assert quiet_noise(t, values, "acceleration", 0.03, 0.07) is None
    values[:25] += np.random.default_rng(8).normal(0, 1.0, 25)
    noise = quiet_noise(t, values, "acceleration", 0.03, 0.07)
    assert noise.rest_samples == 0 and noise.free_fall_samples == 29 and noise.sigma > 0


def test_a_contact_speed_on_the_edge_of_its_range_is_warned(monkeypatch):
    """A fitted contact speed that ends on the edge of its allowed range is no minimum: the inversion says so. The
    range is narrowed here to 1e-5 of the detected speed so that the record's noise pushes the fit onto its edge."""
    import touchdown.workflows.invert.contact_fit as contact_fit

    monkeypatch.setattr(contact_fit, "SPEED_RANGE", 1e-5)
    truth = _quiet(touchdown.predict, probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")
    m, d1, k, g, v0 = truth.kernel_inputs
    t = np.arange(-36, 200) / 12e3
    z = sample_motion(m, d1, 1.5 * k, g, v0 * 1.01, t)[0] + np.random.default_rng(9).normal(0.0, 3e-5, t.size)
    result = _quiet(touchdown.invert, Record("edge", "depth", t, z, 0), probe="okubo2022_sphere", body="earth_lab",
                    regolith="wet", seed=1)
    assert any("not a minimum" in w and "not to be trusted" in w for w in result.warnings)
