"""Where a telemetry record shows contact and the stop, and the speed at contact.

Depth (z down, negative above the surface): contact where z crosses 0, speed from a free-fall fit of the samples
before it (known g). Velocity: contact where the record leaves the free-fall line v = v_c + g (t - t_c) by more than
five noise sigmas. Acceleration: contact where it leaves its free-fall value (g, or 0 for an accelerometer); the
speed must then be given. Without a pre-contact segment the first sample is taken as contact, and said so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid

from ...exceptions import HiddenSignal, InputError
from .telemetry import Record

#: A departure from free fall must exceed this many noise sigmas, on this many consecutive samples.
DEPARTURE_SIGMAS = 5.0
DEPARTURE_SAMPLES = 3


@dataclass(frozen=True)
class Contact:
    """Contact time [s], contact speed [m/s], the stop time [s], and how each was found."""

    time: float
    speed: float
    how: str
    stop_time: float
    stop_how: str
    stopped: bool = True  # False: the record ends before the stop, and stop_time is its last sample
    depth_offset: float = 0.0  # a depth record's value at contact: 0 when the record crosses the surface z = 0
    bias: float = 0.0  # an acceleration record's zero at stop_time, from its rest after the stop [m/s2]
    drift: float = 0.0  # and its slope over the record [m/s3]
    time_stderr: float = 0.0  # of the time and the speed, where they were fitted with d1 and k (0: held)
    speed_stderr: float = 0.0

    def zero(self, times) -> np.ndarray:
        """The sensor's zero (bias and drift) at ``times``, to subtract from an acceleration record."""
        return self.bias + self.drift * (np.asarray(times, float) - self.stop_time)

    def to_dict(self) -> dict:
        return {
            "time": {"value": self.time, "unit": "s", "stderr": self.time_stderr},
            "speed": {"value": self.speed, "unit": "m / s", "stderr": self.speed_stderr},
            "how": self.how,
            "stop_time": {"value": self.stop_time, "unit": "s"},
            "stop_how": self.stop_how,
            "stopped": self.stopped,
            "bias": {"value": self.bias, "unit": "m / s2"},
            "drift": {"value": self.drift, "unit": "m / s3"},
        }


def _head(n: int) -> int:
    """How many leading samples estimate the free-fall segment and its noise: 5 %, at least 8."""
    return min(max(8, n // 20), n)


def _noise_window(n: int) -> int:
    """How many samples a noise estimate takes at either end of a record: the first (or last) fifth, at least
    _head(n). From 8 samples the estimate scatters by a factor 2, and a 5-sigma threshold set by a low one found
    'contact' in the free fall; the median of second differences ignores the few jumps a fifth may hold."""
    return max(_head(n), n // 5)


def second_difference_noise(values) -> float:
    """Robust noise sigma of a sequence from its second differences (MAD)."""
    if values.size < 4:
        return 0.0
    second = np.diff(values, 2)
    return float(1.4826 * np.median(np.abs(second - np.median(second))) / np.sqrt(6.0))


def _first_departure(residual, sigma) -> int | None:
    """First index where |residual| exceeds the threshold for DEPARTURE_SAMPLES consecutive samples."""
    threshold = max(DEPARTURE_SIGMAS * sigma, 1e-12 * (np.max(np.abs(residual)) + 1e-300))
    outside = np.abs(residual) > threshold
    for i in range(outside.size - DEPARTURE_SAMPLES + 1):
        if outside[i : i + DEPARTURE_SAMPLES].all():
            return i
    return None


#: Fewest samples before contact from which the free-fall acceleration is measured (depth, velocity, acceleration).
FREE_FALL_SAMPLES = {"depth": 5, "velocity": 4, "acceleration": 3}


@dataclass(frozen=True)
class FreeFall:
    """The acceleration of the record's free fall before contact [m/s2], its standard error, and the samples."""

    acceleration: float
    stderr: float
    samples: int

    def to_dict(self) -> dict:
        return {"value": self.acceleration, "stderr": self.stderr, "unit": "m / s2", "samples": self.samples}


def free_fall(record: Record, contact_time: float, accelerometer: bool = False) -> FreeFall | None:
    """The acceleration of the record before ``contact_time``: from a parabola through the depths, a line through
    the velocities, or the mean of kinematic accelerations, with its standard error from the residuals. None when
    there are too few samples before contact, or for an accelerometer (it reads 0 in free fall at any gravity)."""
    before = record.time < contact_time
    n = int(before.sum())
    if accelerometer or n < FREE_FALL_SAMPLES[record.quantity]:
        return None
    dt, y = record.time[before] - contact_time, record.values[before]
    if record.quantity == "acceleration":
        return FreeFall(float(np.mean(y)), float(np.std(y, ddof=1) / np.sqrt(n)), n)
    degree = 2 if record.quantity == "depth" else 1  # the acceleration is z'' = 2 c2, or v' = c1
    span = float(np.max(np.abs(dt)))
    design = np.vander(dt / span, degree + 1)  # in units of the span: a well-conditioned fit
    coefficients, *_ = np.linalg.lstsq(design, y, rcond=None)
    residual = y - design @ coefficients
    variance = float(residual @ residual) / max(n - degree - 1, 1)
    covariance = variance * np.linalg.inv(design.T @ design)
    scale = math.factorial(degree) / span**degree
    return FreeFall(float(scale * coefficients[0]), float(scale * np.sqrt(covariance[0, 0])), n)


def _crossing(t, y, i):
    """Linear interpolation of the zero of y between samples i - 1 and i."""
    return float(t[i - 1] + (t[i] - t[i - 1]) * (0 - y[i - 1]) / (y[i] - y[i - 1]))


def _free_fall_start(t, v, g, noise=None) -> tuple[int, str]:
    """Index of the first sample after contact in a velocity-like record, by departure from v = v_c + g t."""
    head = _head(t.size)
    offset = np.median(v[:head] - g * t[:head])
    residual = v - (offset + g * t)
    sigma = second_difference_noise(v[: _noise_window(t.size)]) if noise is None else noise
    j = _first_departure(residual, sigma)
    if j is None or j == 0:
        return 0, "no free-fall segment: the first sample is taken as contact"
    return j, f"departure from free fall (> {DEPARTURE_SIGMAS:g} noise sigmas on {DEPARTURE_SAMPLES} samples)"


def detect_contact(
    record: Record,
    gravity: float,
    accelerometer: bool = False,
    impact_time: float | None = None,
    impact_speed: float | None = None,
    checked: bool = True,
    noise: float | None = None,
) -> Contact:
    """Find contact and stop in ``record`` (SI); ``impact_time`` / ``impact_speed`` override what is detected.
    ``checked=False`` (an acceleration record with clipped samples) takes the stop from the signal unchecked.
    ``noise`` [record unit], measured on the record's quiet segments (:mod:`.noise`), replaces the first estimate
    (from second differences at the record's ends) in the thresholds."""
    t, y = record.time, record.values
    g = gravity
    if record.quantity == "depth":
        if impact_time is not None:
            tc, how = impact_time, "given (impact time)"
        else:
            above = y < 0
            if not above[0]:
                tc, how = float(t[0]), "record starts at or below the surface: the first sample is taken as contact"
            elif not (~above).any():
                raise InputError(f"{record.source}: the record never shows contact (depth stays below 0)")
            else:
                i = int(np.flatnonzero(~above)[0])
                tc, how = _crossing(t, y, i), "depth crosses the surface (z = 0)"
        before = t < tc
        if impact_speed is not None:
            speed = impact_speed
        elif before.sum() >= 2:  # free fall: z = z_c + v_c (t - tc) + g/2 (t - tc)^2, least squares for z_c, v_c
            dt = t[before] - tc
            design = np.column_stack([np.ones_like(dt), dt])
            (z_c, speed), *_ = np.linalg.lstsq(design, y[before] - 0.5 * g * dt**2, rcond=None)
            if impact_time is None and speed > 0:
                # the fitted fall crosses z = 0 at tc - z_c/v_c (to first order): a contact time from every free-fall
                # sample, not from the two around the crossing (their noise moved it by sigma_z/v0)
                shift = -z_c / speed
                if abs(shift) < float(np.median(np.diff(t))):
                    tc += shift
                    speed += g * shift
                    how += "; contact time refined by the free-fall fit"
            how += f"; speed from a free-fall fit of {int(before.sum())} samples before contact"
        else:
            raise InputError(
                f"{record.source}: no samples before contact to measure the contact speed: give `impact_speed`"
            )
        # a record that crosses z = 0 is referenced to the surface; else its depth at contact is the reference
        offset = 0.0 if np.any(y < 0) and np.any(y >= 0) else float(np.interp(tc, t, y))
        i_max = int(np.argmax(y))
        if i_max >= y.size - DEPARTURE_SAMPLES and y.size > DEPARTURE_SAMPLES and _still_rising(y):
            cut = "the record ends before the stop (depth still rising)"
            return Contact(float(tc), float(speed), how, float(t[-1]), cut, False, offset)
        return Contact(float(tc), float(speed), how, float(t[i_max]), "maximum depth", True, offset)

    if record.quantity == "velocity":
        if impact_time is not None:
            tc, how = impact_time, "given (impact time)"
            speed = float(np.interp(tc, t, y)) if impact_speed is None else impact_speed
        else:
            j, how = _free_fall_start(t, y, g, noise)
            tc = float(t[max(j - 1, 0)]) if j else float(t[0])
            speed = float(y[max(j - 1, 0)]) if impact_speed is None else impact_speed
        after = np.flatnonzero((t > tc) & (y <= 0))
        if after.size == 0:
            left = f"the record ends before the stop (velocity still {y[-1]:.3g} m/s)"
            return Contact(float(tc), float(speed), how, float(t[-1]), left, False)
        i = int(after[0])
        return Contact(float(tc), float(speed), how, _crossing(t, y, i), "velocity crosses 0")

    if impact_speed is None:
        raise InputError(f"{record.source}: an acceleration record needs `impact_speed` (the speed at contact)")
    return _acceleration_contact(record, g, accelerometer, impact_time, impact_speed, checked, noise)


def _still_rising(y) -> bool:
    """True when the last DEPARTURE_SAMPLES depths rise by more than their noise."""
    tail = y[-(DEPARTURE_SAMPLES + 1) :]
    return bool(tail[-1] - tail[0] > DEPARTURE_SIGMAS * max(second_difference_noise(y[-_head(y.size) :]), 1e-300))


def speed_tolerance(first: float, last: float, step: float, sigma: float, samples: int) -> float:
    """The error [m/s] of a speed integrated by the trapezoid rule over an acceleration record: the contact and the
    stop fall anywhere inside their sampling intervals (up to one step of the deceleration at each jump, ``first``
    and ``last`` [m/s2]), and the noise ``sigma`` [m/s2] walks as its square root over ``samples`` steps (3 sigma)."""
    return (abs(first) + abs(last)) * step + 3.0 * sigma * step * math.sqrt(max(samples, 1))


def _rest_zero(ts, a, sigma) -> tuple[float, float] | None:
    """(bias, drift about the last sample) of a flat trailing segment of ``a``: a line through the last 5 % of the
    samples (at least 8) whose residuals are noise, its slope kept where it stands out of its error; None when the
    tail is not flat (the record may end in motion) or shows no offset beyond its standard error."""
    n = max(8, ts.size // 20)
    if ts.size < 2 * n:
        return None
    for _ in range(3):  # grow the segment back over the whole rest, as far as the samples stay on its line
        tail_t, tail = ts[-n:] - ts[-1], a[-n:]
        slope, intercept = np.polyfit(tail_t, tail, 1)
        residual = tail - (intercept + slope * tail_t)
        if np.std(residual) > 1.5 * max(sigma, second_difference_noise(tail), 1e-300):
            return None
        off = np.abs(a - (intercept + slope * (ts - ts[-1]))) > DEPARTURE_SIGMAS * max(float(np.std(residual)), 1e-300)
        outside = np.flatnonzero(off)
        n = max(n, ts.size - (int(outside[-1]) + 1 if outside.size else 0))
    spread = float(np.std(residual, ddof=2)) if n > 2 else 0.0
    slope_error = spread / math.sqrt(float(np.sum((tail_t - tail_t.mean()) ** 2)) or 1e-300)
    drift = float(slope) if abs(slope) > DEPARTURE_SIGMAS * slope_error else 0.0
    bias = float(intercept) if drift else float(np.mean(tail))
    if abs(bias) <= DEPARTURE_SIGMAS * spread / math.sqrt(n) and not drift:
        return None  # no zero offset the tail can show
    return bias, drift


#: Leading samples whose median is a biased sensor's free-fall level.
LEVEL_SAMPLES = 8


def _free_fall_level(kinematic, g, sigma) -> float:
    """The level the record holds in free fall, from which contact departs: g, or the median of the record's first
    samples where they are flat (within 2 noise sigmas) and off g by more than their standard error allows (a
    sensor's bias, which the rest after the stop corrects; departing from g would put contact on the first sample)."""
    head = kinematic[:LEVEL_SAMPLES]  # few: a record may hold only a short free fall before contact
    level = float(np.median(head))
    flat = float(np.std(head)) <= 2.0 * max(sigma, 1e-300)
    offset = abs(level - g) > DEPARTURE_SIGMAS * sigma / math.sqrt(head.size)
    return level if flat and offset else g


def _acceleration_contact(record: Record, g, accelerometer, impact_time, impact_speed, checked=True, noise=None) -> Contact:
    """Contact and stop of an acceleration record at sample resolution: the kinematic acceleration jumps off free
    fall (g) at contact and onto rest at the stop, each between two samples; the speed integrated from the contact
    speed must vanish at the stop within :func:`speed_tolerance`. The rest is tried at 0 first, then at the level of
    the record's flat tail (the sensor's bias, and its drift): the first that the integrated speed agrees with is the
    sensor's zero. Without ``checked`` (clipped samples masked) the stop is the signal's and the speed is not checked."""
    t = record.time
    kinematic = record.values + (g if accelerometer else 0.0)
    sigma = second_difference_noise(kinematic[: _noise_window(t.size)]) if noise is None else noise
    if impact_time is not None:
        tc, how = impact_time, "given (impact time)"
    else:
        j = _first_departure(kinematic - _free_fall_level(kinematic, g, sigma), sigma)
        if j is None:
            away = np.abs(kinematic - g)  # the departure held over DEPARTURE_SAMPLES samples, as detection needs
            held = np.min(np.lib.stride_tricks.sliding_window_view(away, DEPARTURE_SAMPLES), axis=1)
            largest = float(np.max(held)) if held.size else 0.0
            raise HiddenSignal(
                f"{record.source}: the record never shows contact: its acceleration never leaves free fall by more "
                f"than {DEPARTURE_SIGMAS:g} noise sigmas on {DEPARTURE_SAMPLES} samples (largest departure held "
                f"over {DEPARTURE_SAMPLES} samples {largest:.3g} m/s2, noise {sigma:.3g} m/s2)",
                largest,
                sigma,
            )
        if j == 0:
            tc, how = float(t[0]), "no free-fall segment: the first sample is taken as contact"
        else:
            tc = 0.5 * float(t[j - 1] + t[j])
            how = (
                f"the acceleration leaves free fall (> {DEPARTURE_SIGMAS:g} noise sigmas) between two samples: "
                "contact at their midpoint"
            )
    how += "; speed given (impact speed)"
    inside = t >= tc
    ts, raw = t[inside], kinematic[inside]
    if ts.size < 2:
        raise InputError(f"{record.source}: no samples after contact")
    found = _rest_zero(ts, raw, sigma)  # a significant zero offset of a flat tail is tried first
    zeros = [(0.0, 0.0)] if found is None else [found, (0.0, 0.0)]
    refused = None
    for bias, drift in zeros:
        a = raw - (bias + drift * (ts - ts[-1]))
        # the first sample is already (ts[0] - tc) into the penetration, at about its own deceleration
        v = impact_speed + a[0] * (ts[0] - tc) + cumulative_trapezoid(a, ts, initial=0.0)
        rest_sigma = second_difference_noise(a[-_noise_window(a.size) :]) if noise is None else noise
        off = np.abs(a) > DEPARTURE_SIGMAS * max(rest_sigma, sigma, 1e-300)
        # the last run of DEPARTURE_SAMPLES samples off rest ends at the stop (a lone noise sample is no motion)
        runs = np.flatnonzero(np.convolve(off, np.ones(DEPARTURE_SAMPLES, int), "valid") == DEPARTURE_SAMPLES)
        if not (runs.size > 0 and runs[-1] + DEPARTURE_SAMPLES - 1 < a.size - DEPARTURE_SAMPLES):  # no resting tail
            continue
        last = int(runs[-1]) + DEPARTURE_SAMPLES - 1
        stop = 0.5 * float(ts[last] + ts[last + 1])
        step = float(ts[last + 1] - ts[last])
        tolerance = speed_tolerance(a[0], a[last], step, max(rest_sigma, sigma), last + 1)
        crossing = np.flatnonzero(v[: last + 1] <= 0)
        left = float(v[last]) if not crossing.size else float(np.min(v[: last + 1]))
        zero_text = "" if bias == drift == 0.0 else f"; sensor zero from the rest: bias {bias:.3g} m/s2" + (
            f", drift {drift:.3g} m/s3" if drift else ""
        )
        zero_at_stop = bias + drift * (stop - ts[-1])  # the zero at stop_time, as Contact.zero expects
        if not checked:
            stop_how = "the acceleration returns to rest (the speed is not checked: clipped samples)" + zero_text
            return Contact(float(tc), float(impact_speed), how, stop, stop_how, True, bias=zero_at_stop, drift=drift)
        if abs(left) <= tolerance:
            stop_how = (
                f"the acceleration returns to rest between two samples (the integrated speed there, {left:.2g} m/s, "
                f"is within the {tolerance:.2g} m/s that sampling and noise allow){zero_text}"
            )
            return Contact(float(tc), float(impact_speed), how, stop, stop_how, True, bias=zero_at_stop, drift=drift)
        if left > tolerance:  # still moving where the deceleration sinks into the noise
            later = np.flatnonzero(v[last + 1 :] <= tolerance)
            if later.size:  # the tail below the noise stops it later: the fit places that stop (contact_fit)
                stop = float(ts[last + 1 + int(later[0])])
                stop_how = (
                    f"the deceleration sinks into the noise at t = {ts[last]:.6g} s with the integrated speed still "
                    f"{left:.2g} m/s, which falls within the {tolerance:.2g} m/s of rest that sampling and noise "
                    f"allow at t = {stop:.6g} s: the stop, placed by the fit{zero_text}"
                )
                zero_at_stop = bias + drift * (stop - ts[-1])
                return Contact(float(tc), float(impact_speed), how, stop, stop_how, True, bias=zero_at_stop, drift=drift)
        if bias == drift == 0.0:  # a rest at the true zero that the speed disagrees with: a wrong input
            refused = (ts[last], left, tolerance)
        # a flat tail that is not a rest at its own level either: the record may end in motion
    if refused is not None:
        at, left, tolerance = refused
        raise InputError(
            f"{record.source}: the acceleration returns to rest at t = {at:.6g} s, but the speed integrated "
            f"from the contact speed is still {left:.3g} m/s there, beyond the {tolerance:.2g} m/s that sampling and "
            "noise allow: check `impact_speed`, `accelerometer` and the record's units"
        )
    v = impact_speed + raw[0] * (ts[0] - tc) + cumulative_trapezoid(raw, ts, initial=0.0)
    crossing = np.flatnonzero(v <= 0)
    if crossing.size:
        i = int(crossing[0])
        stop = _crossing(ts, v, i) if i > 0 else float(ts[0])
        return Contact(float(tc), float(impact_speed), how, stop, "integrated velocity crosses 0")
    left = f"the record ends before the stop (integrated speed still {float(v[-1]):.3g} m/s)"
    return Contact(float(tc), float(impact_speed), how, float(ts[-1]), left, False)
