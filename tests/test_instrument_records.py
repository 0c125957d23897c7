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


def _rest_record(drop, phase=0.5, after=400, seed=3):
    """The issue's drop with free fall before contact and 15 ms of rest after the stop."""
    return _acceleration_record(drop, phase, seed=seed, after=after)


def test_a_constant_bias_is_found_from_the_rest_after_the_stop(drop):
    """A sensor zero of 2 m/s2: found from the rest (to its standard error, 0.5/sqrt(22) m/s2), subtracted, said."""
    t, a = _rest_record(drop)
    result = _invert(Record("biased", "acceleration", t, a + 2.0, 0))
    assert result.contact.bias == pytest.approx(2.0, abs=5 * NOISE / np.sqrt(22))
    assert "sensor zero from the rest" in result.contact.stop_how
    assert result.fit.k == pytest.approx(drop.k.value, rel=SAMPLING_RTOL)


def test_a_drift_is_found_when_the_rest_is_long_enough_to_show_it(drop):
    """100 m/s3 of drift over a 200 ms record: the last 10 ms of rest fix the slope to about 12 m/s3 (a 1 ms tail
    could not: 340 m/s3), and carried back to the penetration it leaves k within the sampling error."""
    t, a = _rest_record(drop, after=4000)
    zero = 2.0 + 100.0 * (t - t[0])
    result = _invert(Record("drifting", "acceleration", t, a + zero, 0))
    assert result.contact.drift == pytest.approx(100.0, abs=40.0)
    assert result.contact.bias == pytest.approx(2.0 + 100.0 * (result.contact.stop_time - t[0]), abs=3.0)
    assert result.fit.k == pytest.approx(drop.k.value, rel=SAMPLING_RTOL)


def test_clipped_samples_are_masked_and_counted(drop):
    """A sensor whose range ends at 60 % of the peak deceleration: the clipped samples are masked and said."""
    t, a = _rest_record(drop)
    floor = 0.6 * float(a.min())
    clipped = np.maximum(a, floor)
    count = int(np.count_nonzero(clipped == floor))
    result = _invert(Record("clipped", "acceleration", t, clipped, 0), method="trajectory")
    assert any(f"{count} sample(s) clipped" in w for w in result.warnings)
    assert result.fit.k == pytest.approx(drop.k.value, rel=0.1)


def test_dropouts_are_counted_and_the_fit_uses_the_times_given(drop):
    t, a = _rest_record(drop)
    keep = np.ones(t.size, bool)
    keep[[60, 61, 62, 90, 120, 121]] = False  # three gaps in the penetration
    result = _invert(Record("gaps", "acceleration", t[keep], a[keep], 0))
    assert any("3 dropout(s)" in w for w in result.warnings)
    assert result.fit.k == pytest.approx(drop.k.value, rel=0.05)


def test_a_three_axis_record_is_projected_on_the_motion(drop, tmp_path):
    """ax, ay, az of a sensor tilted 22 deg from the vertical, 0.5 m/s2 of noise on each axis."""
    from touchdown.workflows.invert.telemetry import read_telemetry

    t, a = _rest_record(drop)
    down = np.array([0.3, -0.2, 0.0])
    down[2] = np.sqrt(1 - down @ down)
    rng = np.random.default_rng(4)
    axes = a[:, None] * down[None, :] + rng.normal(0.0, NOISE, (t.size, 3))
    path = tmp_path / "three_axes.csv"
    rows = "\n".join(f"{ti},{x},{y},{z}" for ti, (x, y, z) in zip(t * 1e3, axes, strict=True))
    path.write_text("time [ms],ax [m/s2],ay [m/s2],az [m/s2]\n" + rows + "\n")
    record = read_telemetry(path)
    angle = float(record.notes[0].split("(")[1].split(" deg")[0])
    assert angle == pytest.approx(np.degrees(np.arccos(down[2])), abs=2.5)  # from 22 noisy free-fall samples
    result = _invert(record)
    assert result.fit.k == pytest.approx(drop.k.value, rel=SAMPLING_RTOL)
    assert record.notes[0] in result.warnings


def test_specific_force_is_told_from_free_fall_and_rest(drop):
    """At 1 g the levels tell accelerometer readings (0 in free fall, -g at rest) from kinematic acceleration; the
    inversion says which it took. At small-body gravity they cannot, and the option is required."""
    t, a = _rest_record(drop)
    g = drop.scene.gravity
    reading = _invert(Record("accelerometer", "acceleration", t, a - g, 0))
    kinematic = _invert(Record("kinematic", "acceleration", t, a, 0))
    assert any("accelerometer readings (a - g), told from" in w for w in reading.warnings)
    assert any("kinematic acceleration, told from" in w for w in kinematic.warnings)
    assert reading.fit.k == pytest.approx(kinematic.fit.k, rel=1e-6)
    from touchdown.workflows.invert.instrument import specific_force

    low = Record("low gravity", "acceleration", t, a * 0 + np.random.default_rng(5).normal(0, NOISE, t.size), 0)
    with pytest.raises(touchdown.exceptions.InputError, match="cannot tell accelerometer readings"):
        specific_force(low, 1e-4, None)
    assert specific_force(low, 1e-4, True) == (True, "")


def test_noise_that_hides_the_contact_gives_unidentifiable_with_the_numbers(drop, tmp_path, capsys):
    """The issue's last bullet: with the contact speed given, a record whose noise hides the deceleration is
    'unidentifiable' with its signal and noise, not 'the record never shows contact'. The contact finder itself
    raises HiddenSignal with the numbers; the inversion turns it into the result."""
    from touchdown.cli import main

    t, a = _acceleration_record(drop, 0.5, noise=5000.0)
    result = _invert(Record("noisy", "acceleration", t, a, 0), accelerometer=False)
    assert result.strength.regime == "unidentifiable" and result.fit is None
    assert "largest departure" in result.strength.reason and "noise" in result.strength.reason
    with pytest.raises(touchdown.exceptions.HiddenSignal, match="never shows contact") as raised:
        detect_contact(Record("noisy", "acceleration", t, a, 0), 9.8, impact_speed=SPEED)
    assert raised.value.noise > 1000 and raised.value.signal < 5 * raised.value.noise
    path = tmp_path / "noisy.csv"
    path.write_text("time [s],acceleration [m/s2]\n" + "\n".join(f"{x},{y}" for x, y in zip(t, a, strict=True)))
    code = main(["invert", str(path), "--probe", "okubo2022_sphere", "--body", "earth_lab", "--regolith", "wet",
                 "--impact-speed", "2.5 m/s", "--kinematic", "--json"])
    out = capsys.readouterr().out
    assert code == 0 and '"regime": "unidentifiable"' in out and '"k": null' in out


def test_noise_that_hides_the_depth_drag_says_by_how_much(drop):
    """A 2 kHz camera with 1 mm of noise sees the contact but not the depth drag: the reason gives the signal of
    halving k against the noise (SNR about 1, where 5 is needed); a 30 um camera at 12 kHz resolves it."""
    coarse = touchdown.simulate(drop, rate="2 kHz", noise="1 mm", pre_contact="3 ms", seed=2).record()
    fine = touchdown.simulate(drop, rate="12 kHz", noise="30 um", pre_contact="3 ms", seed=2).record()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hidden = touchdown.invert(coarse, probe="okubo2022_sphere", body="earth_lab", regolith="wet", seed=1)
        seen = touchdown.invert(fine, probe="okubo2022_sphere", body="earth_lab", regolith="wet", seed=1)
    assert hidden.strength.regime == "unidentifiable" and hidden.depth_drag.snr < 5
    assert "halving k moves the record by" in hidden.strength.reason and "SNR" in hidden.strength.reason
    assert seen.strength.regime == "fracture" and seen.depth_drag.snr > 20
    assert seen.to_dict()["depth_drag_signal"]["snr"] == pytest.approx(seen.depth_drag.snr)


def test_the_contact_is_not_found_in_the_free_fall_of_noisy_records(drop):
    """Regression: the contact's noise estimate came from 8 samples, scattered by a factor 2, and a low estimate put
    'contact' inside the free fall (4 of 60 seeded records, then refused by the stop check). Over 200 seeds none."""
    m, d1, k, g, v0 = drop.kernel_inputs
    times = (np.arange(-60, int(drop.t_stop.value * RATE * 1.3)) + 0.5) / RATE
    clean = sample_motion(m, d1, k, g, v0, times)[2]
    for seed in range(200):
        a = clean + np.random.default_rng(seed).normal(0.0, NOISE, times.size)
        contact = detect_contact(Record("seeded", "acceleration", times, a, 0), g, False, None, v0)
        assert abs(contact.time) <= 0.5 / RATE and contact.stopped
    velocity = sample_motion(m, d1, k, g, v0, times)[1]  # the velocity branch shares the noise window
    for seed in range(200):
        v = velocity + np.random.default_rng(seed).normal(0.0, 2e-3, times.size)
        contact = detect_contact(Record("seeded", "velocity", times, v, 0), g)
        assert abs(contact.time) <= 1.0 / RATE
