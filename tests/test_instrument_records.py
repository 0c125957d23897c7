"""Records as instruments write them (issue 14, section 1): the stop between two samples, a record cut before the
stop, accelerometer bias and drift, saturation, dropouts, three axes, specific force against kinematic acceleration,
and noise that hides the depth drag. Each is a record shaped like the instrument's, built from the exact trajectory."""

import warnings

import numpy as np
import pytest

import touchdown
from touchdown.kernels.trajectory import sample_motion
from touchdown.workflows.invert.contact import detect_contact
from touchdown.workflows.invert.telemetry import Record

#: The issue's drop: the seed's sphere into the wet target at 2.5 m/s stops 4.2 ms after contact.
SPEED = 2.5
RATE = 20e3
NOISE = 0.5  # m/s2, the issue's accelerometer
#: The contact placed at the middle of its sampling interval is off by up to half a step: at 20 kHz over a 4.2 ms
#: penetration that moves k by up to 3 % (measured: 2.6 % at a grid offset of 0.2 step).
SAMPLING_RTOL = 0.03


@pytest.fixture(scope="module")
def drop():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return touchdown.predict(probe="okubo2022_sphere", regolith="wet", speed=f"{SPEED} m/s")


def _acceleration_record(drop, phase, seed=1, rate=RATE, noise=NOISE, after=200):
    m, d1, k, g, v0 = drop.kernel_inputs
    t = (np.arange(-40, after) + phase) / rate
    _, _, a = sample_motion(m, d1, k, g, v0, t)
    return t, a + np.random.default_rng(seed).normal(0.0, noise, t.size)


def _invert(record, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return touchdown.invert(
            record, probe="okubo2022_sphere", body="earth_lab", regolith="wet", impact_speed=f"{SPEED} m/s", seed=1,
            **options,
        )


def test_issue_14_case_time_of_4_ms_drop_was_known(drop):
    assert drop.t_stop.to_value("ms") == pytest.approx(4.2, abs=0.05)


@pytest.mark.parametrize("phase", [0.0, 0.2, 0.5, 0.8])
def test_the_stop_between_two_samples_is_found_from_the_signal(drop, phase):
    """20 kHz, 0.5 m/s2 of noise, the clock not aligned with contact: it was refused ('the integrated velocity stays
    > 0') at offsets 0.2-0.8 of a step. Contact and stop come from the jumps of the signal itself now."""
    t, a = _acceleration_record(drop, phase)
    result = _invert(Record("lab drop", "acceleration", t, a, 0))
    assert result.fit.k == pytest.approx(drop.k.value, rel=SAMPLING_RTOL)
    assert result.contact.stopped
    assert result.contact.stop_time == pytest.approx(drop.t_stop.value, abs=1.5 / RATE)


def test_a_record_that_returns_to_rest_far_from_zero_speed_is_an_error(drop):
    """The signal rests, but the integrated speed there is 1 m/s: the given impact speed is wrong; say so."""
    t, a = _acceleration_record(drop, 0.5)
    with pytest.raises(touchdown.exceptions.InputError, match="beyond the .* that sampling and noise allow"):
        detect_contact(Record("lab drop", "acceleration", t, a, 0), 9.8, impact_speed=SPEED + 1.0)


@pytest.mark.parametrize("quantity", ["acceleration", "velocity", "depth"])
def test_a_record_cut_before_the_stop_is_fitted_and_says_so(drop, quantity):
    """Telemetry cut at 60 % of the penetration: the fit uses what is there, warns, and its errors widen."""
    m, d1, k, g, v0 = drop.kernel_inputs
    t = (np.arange(-40, 300) + 0.5) / RATE
    noise = {"acceleration": NOISE, "velocity": 2e-3, "depth": 3e-6}[quantity]
    values = dict(zip(("depth", "velocity", "acceleration"), sample_motion(m, d1, k, g, v0, t), strict=True))[quantity]
    values = values + np.random.default_rng(2).normal(0.0, noise, t.size)
    whole = _invert(Record("whole", quantity, t, values, 0))
    cut = t <= 0.6 * drop.t_stop.value
    part = _invert(Record("cut", quantity, t[cut], values[cut], 0))
    assert whole.contact.stopped and not part.contact.stopped
    assert any("before the stop" in w for w in part.warnings)
    assert part.fit.k_stderr > whole.fit.k_stderr
    assert abs(part.fit.k - k) < 4 * part.fit.k_stderr + 0.05 * k
