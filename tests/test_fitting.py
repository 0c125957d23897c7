"""Contact detection and the three fitting methods on synthetic records from the forward model."""

import warnings

import astropy.units as u
import numpy as np
import pytest

from touchdown.exceptions import InputError
from touchdown.workflows import build_scene
from touchdown.workflows.invert.contact import detect_contact
from touchdown.workflows.invert.fitting import FITTERS, fit_trajectory
from touchdown.workflows.invert.simulate import simulate
from touchdown.workflows.invert.telemetry import Record
from touchdown.workflows.predict import predict

#: A noiseless depth record fitted by the trajectory method: limited only by the Hermite interpolation of the truth.
EXACT = 1e-6
#: Noiseless records through smoothing or integration of 12 kHz samples: a few per cent.
RECONSTRUCTED = 0.06


@pytest.fixture(scope="module")
def truth(catalog, model):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return predict(
            build_scene(catalog, probe="okubo2022_sphere", regolith="dry", contact_speed=1.22 * u.m / u.s), model
        )


def _record(truth, quantity, accelerometer=False, noise=0.0, rate=12000, pre=3e-3):
    table = simulate(
        truth, quantity, rate=rate, pre_contact=pre, accelerometer=accelerometer, noise=noise, seed=1
    ).table
    return Record("synthetic", quantity, table.iloc[:, 0].to_numpy(), table.iloc[:, 1].to_numpy(), 0)


def test_camera_track_contact_and_speed(truth):
    contact = detect_contact(_record(truth, "depth"), truth.scene.gravity)
    assert abs(contact.time) < 1e-12 and contact.speed == pytest.approx(1.22, rel=1e-9)
    assert "crosses the surface" in contact.how
    assert contact.stop_time == pytest.approx(truth.t_stop.value, abs=1 / 12000)


def test_trajectory_fit_of_a_noiseless_camera_track_is_exact(truth):
    record = _record(truth, "depth")
    fit = fit_trajectory(
        record, detect_contact(record, truth.scene.gravity), truth.scene.mass, truth.scene.gravity, False
    )
    assert fit.d1 == pytest.approx(truth.d1.value, rel=EXACT)
    assert fit.k == pytest.approx(truth.k.value, rel=EXACT)


RECORDS = [("depth", False), ("velocity", False), ("acceleration", True)]


def _fit(truth, quantity, accelerometer, method):
    record = _record(truth, quantity, accelerometer)
    speed = 1.22 if quantity == "acceleration" else None
    contact = detect_contact(record, truth.scene.gravity, accelerometer=accelerometer, impact_speed=speed)
    return FITTERS[method](record, contact, truth.scene.mass, truth.scene.gravity, accelerometer)


@pytest.mark.parametrize("quantity, accelerometer", RECORDS)
@pytest.mark.parametrize("method", sorted(FITTERS))
def test_every_method_recovers_k(truth, quantity, accelerometer, method):
    fit = _fit(truth, quantity, accelerometer, method)
    assert fit.k == pytest.approx(truth.k.value, rel=RECONSTRUCTED)
    assert fit.d1_stderr >= 0 and fit.k_stderr >= 0 and -1 <= fit.correlation <= 1


#: Every method on every record; the linear fit of a camera track differentiates the depth twice and loses d1.
D1_CASES = [
    pytest.param(
        method,
        quantity,
        accelerometer,
        marks=pytest.mark.xfail(strict=True, reason="linear fit of depth: d1 lost to the double differentiation")
        if (method, quantity) == ("linear", "depth")
        else (),
    )
    for method in sorted(FITTERS)
    for quantity, accelerometer in RECORDS
]


@pytest.mark.parametrize("method, quantity, accelerometer", D1_CASES)
def test_every_method_recovers_d1(truth, method, quantity, accelerometer):
    fit = _fit(truth, quantity, accelerometer, method)
    assert fit.d1 == pytest.approx(truth.d1.value, rel=RECONSTRUCTED)


def test_noisy_camera_track_trajectory_fit_within_errors(truth):
    record = _record(truth, "depth", noise=3e-5)  # the seed's 30 um pixels
    fit = fit_trajectory(
        record, detect_contact(record, truth.scene.gravity), truth.scene.mass, truth.scene.gravity, False
    )
    assert abs(fit.k - truth.k.value) < 3 * fit.k_stderr
    assert abs(fit.d1 - truth.d1.value) < 3 * fit.d1_stderr
    assert fit.rms == pytest.approx(3e-5, rel=0.3)


def test_bad_records(truth):
    g = truth.scene.gravity
    t = np.linspace(0, 1e-3, 20)
    with pytest.raises(InputError, match="never shows contact"):
        detect_contact(Record("r", "depth", t, -1 - t, 0), g)
    cut = detect_contact(Record("r", "velocity", t, 1 + 0 * t, 0), g, impact_time=0.0)  # issue 14: a cut record
    assert not cut.stopped and cut.stop_time == t[-1] and "ends before the stop" in cut.stop_how
    with pytest.raises(InputError, match="needs `impact_speed`"):
        detect_contact(Record("r", "acceleration", t, 0 * t, 0), g)
    short = _record(truth, "depth", rate=600, pre=0.01)
    contact = detect_contact(short, g)
    with pytest.raises(InputError, match="the fit needs at least"):
        fit_trajectory(short, contact, truth.scene.mass, g, False)


def test_irregular_sampling_is_handled(truth):
    """Jittered sample times (a camera with dropped frames): the fits use the times as given."""
    record = _record(truth, "depth", rate=24000)
    rng = np.random.default_rng(3)
    keep = np.sort(rng.choice(record.time.size, record.time.size // 2, replace=False))
    irregular = Record("jittered", "depth", record.time[keep], record.values[keep], 0)
    assert not irregular.regular
    contact = detect_contact(irregular, truth.scene.gravity)
    fit = fit_trajectory(irregular, contact, truth.scene.mass, truth.scene.gravity, False)
    assert fit.k == pytest.approx(truth.k.value, rel=5e-3)  # contact interpolated between uneven samples


def test_an_unconstrained_parameter_has_an_infinite_error_not_none():
    """A jacobian column of zeros (k with no effect on the record) must give k an infinite standard error; the
    pseudo-inverse once gave it none, and fits collapsed to k ~ 1e-12 were reported as tightly known."""
    from touchdown.workflows.invert.fitting import _errors

    jacobian = np.column_stack([np.linspace(1.0, 2.0, 50), np.zeros(50)])
    residual = np.random.default_rng(0).normal(0.0, 1e-3, 50)
    (se_log_d1, se_log_k), correlation = _errors(jacobian, residual, np.ones(2))
    assert np.isfinite(se_log_d1) and se_log_d1 > 0
    assert se_log_k == np.inf
    assert correlation == 0.0
    (_, se_log_k), _ = _errors(jacobian, np.zeros(50), np.ones(2))  # a noiseless record constrains k no better
    assert se_log_k == np.inf


def test_nonlinear_fit_stays_within_its_log_range():
    """Levenberg-Marquardt along a flat valley: no trial may leave FIT_LOG_RANGE of the start (k underflowed to 0,
    a probe that never stops, was once tried)."""
    from touchdown.workflows.invert.fitting import FIT_LOG_RANGE, _nonlinear

    start = np.array([0.0, 0.0])
    tried = []

    def residual(p):
        tried.append(np.max(np.abs(p - start)))
        return np.array([p[0] - 1.0, np.exp(0.01 * p[1]), 0.0])  # p[1] -> -inf lowers the cost without end

    fit = _nonlinear("test", residual, start, 3)
    assert max(tried) <= FIT_LOG_RANGE
    assert np.log(fit.k) >= -FIT_LOG_RANGE


@pytest.mark.parametrize("method", sorted(FITTERS))
def test_a_fit_reports_what_the_optimizer_did(truth, method):
    """Like lmfit's result: success, message, evaluations, degrees of freedom, chi-square and a covariance whose
    diagonal gives the standard errors and whose off-diagonal gives the correlation."""
    record = _record(truth, "depth", noise=3e-5)
    fit = FITTERS[method](record, detect_contact(record, truth.scene.gravity), truth.scene.mass, truth.scene.gravity,
                          False)
    assert fit.success and fit.message and fit.evaluations >= 1
    assert fit.degrees_of_freedom == fit.samples - 2 == fit.residuals.size - 2
    assert fit.chi_square == pytest.approx(fit.rms**2 * fit.samples, rel=1e-12)
    assert fit.reduced_chi_square == pytest.approx(fit.chi_square / (fit.samples - 2), rel=1e-12)
    np.testing.assert_allclose(np.sqrt(np.diag(fit.covariance)), [fit.d1_stderr, fit.k_stderr], rtol=1e-12)
    assert fit.covariance[0, 1] / (fit.d1_stderr * fit.k_stderr) == pytest.approx(fit.correlation, abs=1e-12)
    data = fit.to_dict()
    assert data["d1"]["unit"] == "m" and data["degrees_of_freedom"] == fit.samples - 2
    assert "reduced" in fit.report() and method in fit.report()
