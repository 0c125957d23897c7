"""How well a sensor can resolve a scene's drag parameters: the Fisher information of (ln d1, ln k) and the
Cramer-Rao bound, from the exact kernel's trajectory (issue 14, section 2).

A sensor samples one quantity (a camera the depth, an accelerometer the acceleration) at ``rate`` with white noise
``noise`` from contact to the stop, or for ``duration``. The Fisher information of the parameters p = (ln d1, ln k)
is F = J^T J / sigma^2, with J the derivatives of the sampled quantity: central differences of the exact trajectory
(:func:`touchdown.kernels.trajectory.sample_motion`, exact to rounding) with a relative step of DERIVATIVE_STEP, not
differences of an ODE solve. A sensor bias is an unknown constant (a nuisance parameter with its own column of J).
The Cramer-Rao bound cov = F^-1 is the smallest covariance an unbiased estimator reaches; the trajectory fit, a least
squares on white noise, reaches it for large records (tests/test_identifiability.py checks it against seeded
inversions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...exceptions import InputError
from ...kernels.trajectory import sample_motion

#: Relative step of the central differences in ln d1 and ln k: the trajectory is exact to about 1e-15, so the
#: derivative's error is about 1e-15/h + h^2 (the third derivative is of order 1): 1e-5 leaves about 1e-10.
DERIVATIVE_STEP = 1e-5
SENSORS = {"camera": "depth", "accelerometer": "acceleration"}
#: Most samples a design may ask for (as simulate's MAX_SAMPLES).
MAX_SAMPLES = 10_000_000


@dataclass(frozen=True)
class Sensor:
    """A sensor: ``kind`` (camera: depth [m]; accelerometer: acceleration [m/s2]), sampling ``rate`` [Hz], white
    ``noise`` (one sigma, in its quantity's SI unit), whether it has an unknown constant ``bias``, and ``duration``
    [s] after contact (None: to the stop)."""

    kind: str
    rate: float
    noise: float
    bias: bool = False
    duration: float | None = None
    pre_contact: float = 0.003  # free fall recorded before contact [s], from which a camera's contact is measured

    def __post_init__(self):
        if self.kind not in SENSORS:
            raise InputError(f"`sensor` must be one of {', '.join(SENSORS)}, got '{self.kind}'")
        for name in ("rate", "noise"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"`{name}` must be positive and finite, got {value}")
        if self.duration is not None and not (math.isfinite(self.duration) and self.duration > 0):
            raise InputError(f"`duration` must be positive and finite, got {self.duration}")

    @property
    def quantity(self) -> str:
        return SENSORS[self.kind]


@dataclass(frozen=True)
class Bound:
    """The Cramer-Rao bound of (ln d1, ln k): standard deviations, correlation, the samples it rests on, and how
    much of the recorded signal each drag term makes (rms change of the record when d1 or k is halved)."""

    sigma_ln_d1: float
    sigma_ln_k: float
    correlation: float
    samples: int
    d1_signal: float
    k_signal: float

    def to_dict(self) -> dict:
        return {
            "sigma_ln_d1": self.sigma_ln_d1,
            "sigma_ln_k": self.sigma_ln_k,
            "correlation": self.correlation,
            "samples": self.samples,
            "d1_signal": self.d1_signal,
            "k_signal": self.k_signal,
        }


def sample_times(t_stop: float, sensor: Sensor, before: bool = False) -> np.ndarray:
    """The sensor's sample times from contact [s], half a step off it (an unaligned clock), to the stop or for the
    sensor's duration; ``before`` adds the free fall of ``pre_contact``."""
    end = t_stop if sensor.duration is None else min(sensor.duration, t_stop)
    count = math.floor(end * sensor.rate - 0.5) + 1
    first = -math.floor(sensor.pre_contact * sensor.rate) if before else 0
    if count - first > MAX_SAMPLES:
        raise InputError(f"rate x duration gives {count - first:.3g} samples; at most {MAX_SAMPLES:.0e}")
    return (np.arange(first, max(count, 0)) + 0.5) / sensor.rate


def cramer_rao(mass, d1, k, gravity, contact_speed, t_stop, sensor: Sensor, bulk=()) -> Bound:
    """The :class:`Bound` of a scene (SI, the kernel's inputs and its stopping time) for ``sensor``.

    Raises :class:`InputError` when the sensor takes fewer than 3 samples of the penetration. Directions the record
    does not constrain (a singular value of J below 1e-12 of the largest) have an infinite bound."""
    camera = sensor.kind == "camera"
    times = sample_times(t_stop, sensor, before=camera)  # a camera's contact comes from its free fall
    during = times > 0
    if during.sum() < 3:
        raise InputError(
            f"the sensor takes {int(during.sum())} sample(s) of a {t_stop:.3g} s penetration: too few for any fit "
            f"(raise the rate above {3 / t_stop:.3g} Hz)"
        )
    column = {"depth": 0, "acceleration": 2}[sensor.quantity]

    def recorded(d1_value, k_value, speed=contact_speed, shift=0.0):
        return sample_motion(mass, d1_value, k_value, gravity, speed, times - shift, *bulk)[column]

    h = DERIVATIVE_STEP
    derivative_d1 = (recorded(d1 * math.exp(h), k) - recorded(d1 * math.exp(-h), k)) / (2 * h)
    derivative_k = (recorded(d1, k * math.exp(h)) - recorded(d1, k * math.exp(-h))) / (2 * h)
    columns = [derivative_d1, derivative_k]
    step = h / sensor.rate
    by_time = (recorded(d1, k, shift=step) - recorded(d1, k, shift=-step)) / (2 * step)
    if camera:  # the contact time and speed are measured from the same record (its free fall): nuisance parameters
        dv = h * max(contact_speed, 1e-12)
        by_speed = (recorded(d1, k, contact_speed + dv) - recorded(d1, k, contact_speed - dv)) / (2 * dv)
        columns += [by_time, by_speed]
    if sensor.bias:  # an unknown zero of the sensor (a camera's surface level, an accelerometer's offset)
        columns.append(np.ones(times.size))
    jacobian = np.column_stack(columns)
    _, singular, directions = np.linalg.svd(jacobian, full_matrices=False)
    covariance = np.zeros((jacobian.shape[1],) * 2)
    for value, direction in zip(singular, directions, strict=True):
        outer = np.outer(direction, direction)
        if value > 1e-12 * singular.max():
            covariance += outer / value**2
        else:
            covariance += np.where(outer == 0.0, 0.0, np.inf)
    covariance *= sensor.noise**2
    if not camera:  # an accelerometer's contact: the middle of the interval of the jump, off by up to half a step
        fit_only = np.linalg.pinv(jacobian)[:2]  # (J^T J)^-1 J^T: how the fit moves with the record
        shift = fit_only @ by_time  # d(ln d1, ln k)/d(contact time)
        covariance[:2, :2] += np.outer(shift, shift) / (12.0 * sensor.rate**2)
    sigma = np.sqrt(np.diag(covariance))
    finite = np.all(np.isfinite(covariance[:2, :2]))
    correlation = float(covariance[0, 1] / (sigma[0] * sigma[1])) if finite and sigma[0] * sigma[1] > 0 else 0.0
    base = recorded(d1, k)[during]
    d1_signal = float(np.sqrt(np.mean((base - recorded(0.5 * d1, k)[during]) ** 2)))
    k_signal = float(np.sqrt(np.mean((base - recorded(d1, 0.5 * k)[during]) ** 2)))
    return Bound(float(sigma[0]), float(sigma[1]), correlation, int(during.sum()), d1_signal, k_signal)
