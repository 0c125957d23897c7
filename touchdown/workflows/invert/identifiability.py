"""How well a sensor can resolve a scene's drag parameters: the Fisher information of (ln d1, ln k) and the
precision the inversion reaches with it (issue 14, section 2).

A sensor samples one quantity (a camera the depth, an accelerometer the acceleration) at ``rate`` with white noise
``noise``. The inversion fits (ln d1, ln k) together with the contact (issue 20), so the Fisher information is that
of all of them, F = J^T J / sigma^2, J the derivatives of the sampled quantity: central differences of the exact
trajectory (:func:`touchdown.kernels.trajectory.sample_motion`, exact to rounding) with a relative step of
DERIVATIVE_STEP, not differences of an ODE solve; F^-1 is the Cramer-Rao bound (:func:`expected_precision`), checked
against seeded inversions in tests/test_identifiability.py (within 30 %, at 1 g and at low gravity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...exceptions import InputError
from ...kernels.trajectory import sample_motion
from .fitting import model_quantity, penetration_window

#: Relative step of the central differences in ln d1 and ln k: the trajectory is exact to about 1e-15, so the
#: derivative's error is about 1e-15/h + h^2 (the third derivative is of order 1): 1e-5 leaves about 1e-10.
DERIVATIVE_STEP = 1e-5
SENSORS = {"camera": "depth", "accelerometer": "acceleration"}
#: The unit of each sensor's noise (and bias): a camera's in length, an accelerometer's in acceleration (SI).
NOISE_UNITS = {"camera": "m", "accelerometer": "m / s2"}
#: Frames of free fall a record holds before contact unless told (a camera's contact speed is fitted on them).
PRE_CONTACT_FRAMES = 10
#: Most samples a design may ask for (as simulate's MAX_SAMPLES).
MAX_SAMPLES = 10_000_000


@dataclass(frozen=True)
class Sensor:
    """A sensor: ``kind`` (camera: depth [m]; accelerometer: acceleration [m/s2]), sampling ``rate`` [Hz], white
    ``noise`` (one sigma, in its quantity's SI unit), whether it has an unknown constant ``bias``, and ``duration``
    [s] after contact (None: to the stop)."""

    kind: str  #: 'camera' (depth) or 'accelerometer'
    rate: float  #: [Hz] sampling rate
    noise: float  #: one-sigma white noise, in m (camera) or m/s2 (accelerometer)
    bias: bool = False  #: an unknown constant offset is fitted
    duration: float | None = None  #: [s] recorded after contact (None: to the stop and beyond)
    pre_contact: float | None = None  #: [s] free fall recorded before contact (a camera's contact comes from it); None: PRE_CONTACT_FRAMES frames

    def __post_init__(self):
        if self.kind not in SENSORS:
            raise InputError(f"`sensor` must be one of {', '.join(SENSORS)}, got '{self.kind}'")
        for name in ("rate", "noise"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"`{name}` must be positive and finite, got {value}")
        if self.duration is not None and not (math.isfinite(self.duration) and self.duration > 0):
            raise InputError(f"`duration` must be positive and finite, got {self.duration}")
        if self.pre_contact is not None and not (math.isfinite(self.pre_contact) and self.pre_contact >= 0):
            raise InputError(f"`pre_contact` must be >= 0 and finite, got {self.pre_contact}")

    @property
    def free_fall(self) -> float:
        """The free fall recorded before contact [s]."""
        return PRE_CONTACT_FRAMES / self.rate if self.pre_contact is None else self.pre_contact

    @property
    def quantity(self) -> str:
        return SENSORS[self.kind]


@dataclass(frozen=True)
class Precision:
    """The expected precision of an inversion: standard deviations of ln d1 and ln k, their correlation, the samples
    of the penetration, how much of the record each drag term makes (rms change when d1 or k is halved, in the
    record's SI unit), and the variance of ln k split into the part that scales as noise^2/rate (``noise_part``)
    and the part set by the sampling interval alone (``timing_part``, as 1/rate^2: an accelerometer's contact)."""

    sigma_ln_d1: float  #: standard deviation of ln d1
    sigma_ln_k: float  #: standard deviation of ln k
    correlation: float  #: correlation of ln d1 and ln k
    samples: int  #: samples of the penetration
    d1_signal: float  #: rms change of the record when d1 is halved (the record's SI unit)
    k_signal: float  #: rms change of the record when k is halved
    noise_part: float  #: variance of ln k that scales as noise^2/rate
    timing_part: float  #: variance of ln k set by the sampling interval alone (as 1/rate^2)

    def sigma_ln_k_at(self, rate_factor: float, noise_factor: float) -> float:
        """sigma of ln k with the rate and the noise scaled by these factors (white noise, even sampling)."""
        return math.sqrt(self.noise_part * noise_factor**2 / rate_factor + self.timing_part / rate_factor**2)

    def to_dict(self) -> dict:
        return {
            "sigma_ln_d1": self.sigma_ln_d1,
            "sigma_ln_k": self.sigma_ln_k,
            "correlation": self.correlation,
            "samples": self.samples,
            "d1_signal": self.d1_signal,
            "k_signal": self.k_signal,
        }


#: A camera's record runs this share of the stopping time past the stop unless a duration is given (as simulate's
#: records do): the trajectory fit of a depth record reads the rest after the stop too.
CAMERA_REST_SHARE = 0.1


def _covariance(jacobian: np.ndarray) -> np.ndarray:
    """(J^T J)^-1 from the singular values of J; a direction below 1e-12 of the largest singular value is
    unconstrained (infinite variance)."""
    _, singular, directions = np.linalg.svd(jacobian, full_matrices=False)
    covariance = np.zeros((jacobian.shape[1],) * 2)
    for value, direction in zip(singular, directions, strict=True):
        outer = np.outer(direction, direction)
        if value > 1e-12 * singular.max():
            covariance += outer / value**2
        else:
            covariance += np.where(outer == 0.0, 0.0, np.inf)
    return covariance


def expected_precision(mass, d1, k, gravity, contact_speed, t_stop, sensor: Sensor, terms=None) -> Precision:
    """The :class:`Precision` of an inversion of a scene (SI, the kernel's inputs and its stopping time) recorded by
    ``sensor``, as the inversion runs (issue 20): one fit of (ln d1, ln k) with the contact's time (and, for a camera,
    its speed; an accelerometer's is given) over the record from its free fall through the penetration to the rest
    after it, CAMERA_REST_SHARE of the stopping time past the stop unless a duration is given. Its Cramer-Rao bound
    is sigma^2 (J^T J)^-1, J the derivatives of the sampled quantity in those parameters (central differences of the
    exact trajectory; before contact it is the free fall, which places a camera's contact). The contact being a
    fitted parameter, all of the variance scales as noise^2/rate (``timing_part`` is 0).

    Raises :class:`InputError` when the sensor takes fewer than 3 samples of the penetration. An unknown sensor
    ``bias`` is one more fitted parameter."""
    camera = sensor.kind == "camera"
    end = t_stop * (1 + CAMERA_REST_SHARE) if sensor.duration is None else sensor.duration
    before = math.floor(sensor.free_fall * sensor.rate + 1e-9) if camera else 0
    count = math.floor(end * sensor.rate - 0.5) + 1
    if count + before > MAX_SAMPLES:  # before any array is made
        raise InputError(
            f"`rate` x the record's length gives {count + before:.3g} samples; at most {MAX_SAMPLES:.0e} (lower "
            "`rate`, `duration` or `pre_contact`)"
        )
    times = (np.arange(-before, count) + 0.5) / sensor.rate
    during = (times >= 0) & (times <= t_stop)
    if during.sum() < 3:
        raise InputError(
            f"the sensor takes {int(during.sum())} sample(s) of a {t_stop:.3g} s penetration: too few for any fit "
            f"(raise the rate to at least {2.5 / t_stop:.3g} Hz)"
        )
    if camera and before < 2:
        raise InputError(
            f"a camera's contact speed comes from its free fall: `pre_contact` = {sensor.free_fall:.3g} s holds "
            f"{before} frame(s) at {sensor.rate:.3g} Hz; give at least 2"
        )
    column = {"depth": 0, "acceleration": 2}[sensor.quantity]

    def recorded(d1_value, k_value, speed=contact_speed, shift=0.0):
        return sample_motion(mass, d1_value, k_value, gravity, speed, times - shift, **(terms or {}))[column]

    h = DERIVATIVE_STEP
    step = h / sensor.rate
    columns = [
        (recorded(d1 * math.exp(h), k) - recorded(d1 * math.exp(-h), k)) / (2 * h),
        (recorded(d1, k * math.exp(h)) - recorded(d1, k * math.exp(-h))) / (2 * h),
        (recorded(d1, k, shift=step) - recorded(d1, k, shift=-step)) / (2 * step),
    ]
    if camera:
        dv = h * max(contact_speed, 1e-12)
        columns.append((recorded(d1, k, contact_speed + dv) - recorded(d1, k, contact_speed - dv)) / (2 * dv))
    if sensor.bias:
        columns.append(np.ones(times.size))
    covariance = sensor.noise**2 * _covariance(np.column_stack(columns))
    sigma = np.sqrt(np.diag(covariance))
    finite = np.all(np.isfinite(covariance[:2, :2]))
    correlation = float(covariance[0, 1] / (sigma[0] * sigma[1])) if finite and sigma[0] * sigma[1] > 0 else 0.0
    base = recorded(d1, k)[during]
    d1_signal = float(np.sqrt(np.mean((base - recorded(0.5 * d1, k)[during]) ** 2)))
    k_signal = float(np.sqrt(np.mean((base - recorded(d1, 0.5 * k)[during]) ** 2)))
    return Precision(
        float(sigma[0]), float(sigma[1]), correlation, int(during.sum()), d1_signal, k_signal, float(sigma[1] ** 2), 0.0
    )


#: A depth drag whose halving moves the record by less than this many noise sigmas (over the penetration, in
#: quadrature: sqrt(N) rms / sigma) cannot give k to a factor 2, let alone the grain strength.
DEPTH_DRAG_SNR = 5.0


@dataclass(frozen=True)
class DepthDragSignal:
    """How far the depth drag stands out of a record's noise: the rms change of the recorded quantity over the
    penetration when k is halved (``signal``, SI unit of the record), the rms of the record about the fitted model
    (``noise``, same unit), and the signal-to-noise ratio of that change over the N samples, sqrt(N) signal / noise."""

    signal: float
    noise: float
    snr: float

    def describe(self) -> str:
        verdict = "resolves" if self.snr >= DEPTH_DRAG_SNR else "does not resolve"
        return (
            f"halving k moves the record by {self.signal:.3g} rms against {self.noise:.3g} of noise: SNR "
            f"{self.snr:.3g} (the record {verdict} k to a factor 2; needs {DEPTH_DRAG_SNR:g})"
        )

    def to_dict(self, unit: str) -> dict:
        return {
            "signal": {"value": self.signal, "unit": unit},
            "noise": {"value": self.noise, "unit": unit},
            "snr": self.snr,
            "needed": DEPTH_DRAG_SNR,
        }


def depth_drag_signal(record, contact, mass, gravity, accelerometer, fit, terms=None, noise=None) -> DepthDragSignal | None:
    """The :class:`DepthDragSignal` of a fit (None when k is not positive and finite), against the record's
    ``noise`` [record unit] (measured on its quiet segments; else the fit's residual over the penetration)."""
    if not (np.isfinite(fit.k) and fit.k > 0 and np.isfinite(fit.d1) and fit.d1 > 0):
        return None
    window = penetration_window(record, contact)
    times = record.time[window]
    full = model_quantity(record, contact, mass, gravity, accelerometer, fit.d1, fit.k, times, terms)
    half = model_quantity(record, contact, mass, gravity, accelerometer, fit.d1, 0.5 * fit.k, times, terms)
    signal = float(np.sqrt(np.mean((full - half) ** 2)))
    if noise is None:
        noise = float(np.sqrt(np.mean((record.values[window] - full) ** 2)))  # in the record's unit, whatever the method
    snr = float(np.sqrt(times.size) * signal / noise) if noise > 0 else float("inf")
    return DepthDragSignal(signal, noise, snr)
