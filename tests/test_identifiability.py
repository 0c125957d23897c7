"""The expected precision of an inversion (issue 14, sections 2 and 3): against the spread of seeded inversions, its
derivatives, its scaling with rate and noise, and `touchdown requirement`."""

import math
import time
import warnings

import numpy as np
import pytest

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.cli import main
from touchdown.kernels.trajectory import sample_motion
from touchdown.physics import load_model
from touchdown.workflows.common.scene import build_scene
from touchdown.workflows.invert import identifiability
from touchdown.workflows.invert.identifiability import Sensor, expected_precision
from touchdown.workflows.invert.requirement import requirement
from touchdown.workflows.invert.telemetry import Record

#: The issue's goal: the predicted precision within 30 % of the Monte Carlo spread of inversions. With 60 seeded
#: records the spread itself is known to about 1/sqrt(2 x 59) = 9 %, well inside it.
PRECISION_RTOL = 0.3
RECORDS = 60

CASES = {
    "1 g camera": (dict(probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s"), Sensor("camera", 12e3, 3e-5, pre_contact=0.003), {"body": "earth_lab"}),
    "1 g accelerometer": (dict(probe="okubo2022_sphere", regolith="wet", speed="2.5 m/s"), Sensor("accelerometer", 20e3, 0.5), {"body": "earth_lab"}),
    "1e-3 g camera": (dict(probe="okubo2022_sphere", regolith="wet", speed="1.5 m/s", gravity="0.0098 m/s2"), Sensor("camera", 12e3, 3e-5, pre_contact=0.003), {"gravity": "0.0098 m/s2"}),
}


def _predicted_and_seeded(name):
    scene, sensor, where = CASES[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth = touchdown.predict(**scene)
    m, d1, k, g, v0 = truth.kernel_inputs
    predicted = expected_precision(m, d1, k, g, v0, truth.t_stop.value, sensor)
    column = 0 if sensor.kind == "camera" else 2
    fitted = []
    for seed in range(RECORDS):
        rng = np.random.default_rng(seed)
        first = -round(0.003 * sensor.rate)
        times = (np.arange(first, int(truth.t_stop.value * sensor.rate * 1.1)) + rng.uniform()) / sensor.rate
        values = sample_motion(m, d1, k, g, v0, times)[column] + rng.normal(0.0, sensor.noise, times.size)
        options = dict(probe="okubo2022_sphere", regolith="wet", seed=1, method="trajectory", samples=200, **where)
        if sensor.kind == "accelerometer":
            options |= dict(impact_speed=f"{v0} m/s", accelerometer=False)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            fit = touchdown.invert(Record("seeded", sensor.quantity, times, values, 0), **options).fit
        fitted.append((np.log(fit.d1), np.log(fit.k)))
    spread = np.std(np.array(fitted), axis=0, ddof=1)
    return predicted, spread


@pytest.mark.slow
@pytest.mark.parametrize("name", CASES)
def test_the_predicted_precision_matches_seeded_inversions(name):
    """60 seeded records per scene (random clock phase, white noise), inverted by the trajectory fit. Measured:
    ln k 0.98, 0.96, 0.80 of the prediction; ln d1 0.97, 0.97, 0.83."""
    predicted, (d1_spread, k_spread) = _predicted_and_seeded(name)
    assert k_spread == pytest.approx(predicted.sigma_ln_k, rel=PRECISION_RTOL)
    assert d1_spread == pytest.approx(predicted.sigma_ln_d1, rel=PRECISION_RTOL)


@pytest.fixture(scope="module")
def lab():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth = touchdown.predict(probe="okubo2022_sphere", regolith="wet", speed="2.5 m/s")
    return truth


def test_the_derivatives_do_not_depend_on_their_step(lab, monkeypatch):
    """Central differences of the exact trajectory: a step 10x larger moves the precision by less than 1e-4."""
    m, d1, k, g, v0 = lab.kernel_inputs
    sensor = Sensor("accelerometer", 20e3, 0.5)
    base = expected_precision(m, d1, k, g, v0, lab.t_stop.value, sensor)
    monkeypatch.setattr(identifiability, "DERIVATIVE_STEP", 1e-4)
    coarse = expected_precision(m, d1, k, g, v0, lab.t_stop.value, sensor)
    assert coarse.sigma_ln_k == pytest.approx(base.sigma_ln_k, rel=1e-4)
    assert coarse.sigma_ln_d1 == pytest.approx(base.sigma_ln_d1, rel=1e-4)


@pytest.mark.parametrize("kind, noise", [("camera", 3e-5), ("accelerometer", 0.5)])
def test_the_precision_scales_with_rate_and_noise_as_its_parts_say(lab, kind, noise):
    """sigma^2 = noise part (noise^2 / rate) + timing part (1 / rate^2): the scaling the requirement solves, against a
    direct evaluation at 4x the rate and half the noise (within the discreteness of the samples, 5 %)."""
    m, d1, k, g, v0 = lab.kernel_inputs
    sensor = Sensor(kind, 20e3, noise, pre_contact=0.003)
    base = expected_precision(m, d1, k, g, v0, lab.t_stop.value, sensor)
    faster = expected_precision(m, d1, k, g, v0, lab.t_stop.value, Sensor(kind, 80e3, noise / 2, pre_contact=0.003))
    assert base.sigma_ln_k_at(4.0, 0.5) == pytest.approx(faster.sigma_ln_k, rel=0.05)


@pytest.fixture(scope="module")
def catalog_and_model():
    return load_catalog(), load_model()


#: A target factor on Y_g above the model's own floor for the wet target (about 45).
TARGET = 100.0


def test_the_requirement_reaches_its_target_at_the_rate_it_names(catalog_and_model):
    """A coarse camera falls short; at the rate it says is needed (same noise), the factor is the target. The target
    is above the model's own floor (a factor about 45 with the law's scatter at a real bed, issue 20). The closed
    form misses by 5 % at that floor (105 for 100: its noise-rate scaling is not exact once the model part dominates);
    issue 26 asks for the named rate to be fed back until it succeeds, open."""
    catalog, model = catalog_and_model
    scene = build_scene(catalog, probe="okubo2022_sphere", regolith="wet", contact_speed="1.77 m/s")
    coarse = requirement(scene, model, Sensor("camera", 2e3, 1e-3), target=TARGET)
    assert coarse.factor > TARGET and coarse.rate_needed is not None and "falls short" in coarse.verdict
    free_fall = coarse.sensor.pre_contact  # the same free fall, as a duration
    enough = requirement(scene, model, Sensor("camera", coarse.rate_needed, 1e-3, pre_contact=free_fall), target=TARGET)
    assert enough.factor == pytest.approx(TARGET, rel=0.06)
    quiet = requirement(scene, model, Sensor("camera", 2e3, coarse.noise_allowed, pre_contact=free_fall), target=TARGET)
    assert quiet.factor == pytest.approx(TARGET, rel=0.06)


def test_when_the_model_or_the_regime_limits_no_sensor_can(catalog_and_model):
    """The wet target's catalogue spreads and C, alpha, R leave a factor about 4 on Y_g: a target of 2 is beyond
    any sensor. Glass beads are rigid at 1 m/s: the strength barely acts on the motion."""
    catalog, model = catalog_and_model
    wet = build_scene(catalog, probe="okubo2022_sphere", regolith="wet", contact_speed="1.77 m/s")
    limited = requirement(wet, model, Sensor("camera", 12e3, 3e-5), target=2.0)
    assert limited.model_factor > 2 and "model limits" in limited.verdict and limited.rate_needed is None
    assert limited.sensor_factor < 2  # the camera itself would do
    beads = build_scene(catalog, probe="okubo2022_sphere", regolith="glass_beads", contact_speed="1 m/s")
    rigid = requirement(beads, model, Sensor("camera", 12e3, 3e-5))
    assert rigid.regime == "rigid" and "no sensor can" in rigid.verdict and math.isinf(rigid.factor)


def test_one_scene_answers_within_a_second(catalog_and_model):
    catalog, model = catalog_and_model
    scene = build_scene(catalog, probe="okubo2022_sphere", regolith="wet", contact_speed="1.77 m/s")
    requirement(scene, model, Sensor("camera", 12e3, 3e-5))  # warm the compiled kernels
    start = time.perf_counter()
    requirement(scene, model, Sensor("camera", 12e3, 3e-5))
    assert time.perf_counter() - start < 1.0


def test_the_command(tmp_path, capsys):
    figure = tmp_path / "precision.png"
    code = main(["requirement", "--probe", "philae", "--sensor", "accelerometer", "--rate", "1 kHz", "--noise",
                 "0.01 m/s2", "--target", "1000", "--json", "--plot", str(figure)])
    out = capsys.readouterr().out
    assert code == 0 and '"verdict": "this sensor reaches the target' in out and figure.stat().st_size > 1000
    assert main(["requirement", "--probe", "philae", "--sensor", "sonar", "--noise", "1 mm"]) == 2
    assert main(["requirement", "--probe", "philae"]) == 2  # no noise
    assert main(["requirement", "--probe", "philae", "--noise", "-1 mm"]) == 1
    assert main(["requirement", "--probe", "philae", "--noise", "1 mm", "--target", "1"]) == 1
    # sample counts beyond what a design may hold are refused before any array is made
    assert main(["requirement", "--probe", "philae", "--noise", "1 mm", "--rate", "1e12 Hz"]) == 1
    assert main(["requirement", "--probe", "philae", "--noise", "1 mm", "--pre-contact", "1e300 s"]) == 1
    err = capsys.readouterr().err
    assert "--noise" in err and "--target" in err and "at most 1e+07" in err
    # no impact pressure at rest: the reason is the strength's, not the rigid regime's
    assert main(["requirement", "--probe", "okubo2022_sphere", "--regolith", "wet", "--speed", "0 m/s", "--noise", "30 um"]) == 0
    assert "no impact pressure at zero contact speed" in capsys.readouterr().out
