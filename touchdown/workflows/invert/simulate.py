"""Synthetic probe telemetry from the forward model: what a camera or an accelerometer would record.

Time runs from ``-pre_contact`` (free fall under gravity before contact) through the penetration to the stop, then a
rest segment as long as a tenth of the stopping time. With a rebound (a prediction made with a restitution, whose
``hops`` leave the first crater) the record holds the whole sequence: each contact's penetration with its own d1
and k, the rise out of its crater, the flight, the next contact, and the rest after the last (an escape is recorded
for two of its contact's stopping times after it leaves). The rise from rest at z_max to the exit speed v_out at the
surface is drawn at a uniform acceleration v_out^2 / (2 z_max), the simplest motion with those ends: the rebound
model (docs/model.md, After the stop) gives the exit, not the path to it, and its settle time leaves the rises out.
Depth and velocity are positive downward; depth is negative above the surface. An accelerometer reads the specific
force a - g (zero in free fall, -g at rest on the surface); otherwise the kinematic acceleration a is written.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ...exceptions import InputError
from ...kernels.trajectory import sample_motion
from ...physics.validation import check_count
from .telemetry import Record

QUANTITIES = {"depth": "m", "velocity": "m/s", "acceleration": "m/s2"}
#: Rest recorded after the stop, as a share of the stopping time.
REST_SHARE = 0.1
#: Most samples one record may hold (about 400 MB of CSV): a guard against a rate or a free fall that is too long.
MAX_SAMPLES = 10_000_000


@dataclass(frozen=True)
class Telemetry:
    """A synthetic record and the truth it was made from."""

    table: pd.DataFrame
    quantity: str
    accelerometer: bool
    truth: object  # the Prediction it was made from; contact is at t = 0 by construction

    def record(self, source: str = "simulated") -> Record:
        """The telemetry as the :class:`~touchdown.workflows.invert.telemetry.Record` that invert takes."""
        return Record(source, self.quantity, self.table.iloc[:, 0].to_numpy(), self.table.iloc[:, 1].to_numpy(), 0)


def simulate(
    prediction,
    quantity: str = "depth",
    rate: float = 1000.0,
    noise: float = 0.0,
    bias: float = 0.0,
    pre_contact: float = 0.0,
    accelerometer: bool = False,
    seed: int | None = None,
) -> Telemetry:
    """Sample ``quantity`` at ``rate`` [Hz] with Gaussian ``noise`` (one sigma) and constant ``bias`` (SI units).

    ``prediction`` is a :class:`~touchdown.workflows.predict.Prediction` (its ``kernel_inputs`` and ``t_stop``)."""
    if not hasattr(prediction, "kernel_inputs"):
        raise InputError(f"simulate records a Prediction (from predict), got {prediction!r}")
    if seed is not None:
        check_count("seed", seed)
    if quantity not in QUANTITIES:
        raise InputError(f"quantity must be one of {', '.join(QUANTITIES)}, got '{quantity}'")
    if accelerometer and quantity != "acceleration":
        raise InputError("`accelerometer` applies to `quantity` acceleration only")
    if not rate > 0 or not np.isfinite(rate):
        raise InputError(f"rate must be > 0 Hz, got {rate:g}")
    if not (np.isfinite(noise) and np.isfinite(bias) and np.isfinite(pre_contact)):
        raise InputError("noise, bias and pre_contact must be finite")
    if noise < 0 or pre_contact < 0:
        raise InputError("noise and pre_contact must be >= 0")
    if not np.isfinite(prediction.t_stop.value):
        raise InputError("the scene never stops (k = 0): no finite record to simulate")
    m, d1, k, g, v0 = prediction.kernel_inputs
    hops = getattr(prediction, "hops", None)
    sequence = hops is not None and (hops.contacts > 1 or bool(hops.escapes))
    duration = _sequence_duration(hops) if sequence else float(prediction.t_stop.value) * (1 + REST_SHARE)
    step = 1.0 / rate
    count = (pre_contact + duration) * rate
    if count > MAX_SAMPLES:
        raise InputError(
            f"rate x duration = {rate:g} Hz x {pre_contact + duration:.3g} s gives {count:.3g} "
            f"samples (about {count * 40 / 2**30:.2g} GiB of CSV); at most {MAX_SAMPLES:.0e}: lower the rate or "
            "the pre-contact time"
        )
    first, last = -int(np.floor(pre_contact * rate + 1e-9)), int(np.ceil(duration * rate))
    times = step * np.arange(first, last + 1)
    if sequence:
        depth, velocity, acceleration = _sequence_motion(m, g, hops, prediction.kernel_terms, times)
    else:
        depth, velocity, acceleration = sample_motion(m, d1, k, g, v0, times, **prediction.kernel_terms)
    values = {"depth": depth, "velocity": velocity, "acceleration": acceleration}[quantity]
    if accelerometer:
        values = values - g
    rng = np.random.default_rng(seed)
    recorded = values + bias + (rng.normal(0.0, noise, values.size) if noise > 0 else 0.0)
    table = pd.DataFrame({"time [s]": times, f"{quantity} [{QUANTITIES[quantity]}]": recorded})
    return Telemetry(table, quantity, accelerometer, prediction)


def _rise(depth: float, exit_speed: float) -> float:
    """The time [s] of the rise from rest at ``depth`` [m] to ``exit_speed`` [m/s] at the surface, at a uniform
    acceleration: 2 z / v_out."""
    return 2.0 * depth / exit_speed


def _sequence_duration(hops) -> float:
    """The record's length after contact: every contact, rise and flight, then the rest after the last contact (or
    two of its stopping times of an escape's flight)."""
    exits = hops.exit_speeds
    rises = sum(_rise(z, v) for z, v in zip(hops.depths, exits, strict=False))
    flights = hops.hop_times[np.isfinite(hops.hop_times)].sum()
    last = float(hops.contact_times[-1])
    return float(hops.contact_times.sum() + rises + flights + (2.0 if hops.escapes else REST_SHARE) * last)


def _sequence_motion(mass: float, gravity: float, hops, terms: dict, times: np.ndarray):
    """Depth, velocity and kinematic acceleration at ``times`` of the whole rebound sequence of ``hops`` (each
    contact with its own d1 and k, the kernel's extra ``terms`` at every one)."""
    depth, velocity, acceleration = (np.zeros_like(times) for _ in range(3))
    start = 0.0
    for i in range(hops.contacts):
        stop = float(hops.contact_times[i])
        leaves = i < hops.exit_speeds.size
        end = start + stop if leaves else np.inf
        inside = (times >= start if i else np.ones(times.size, bool)) & (times <= end)
        motion = sample_motion(mass, hops.d1[i], hops.k[i], gravity, hops.contact_speeds[i], times[inside] - start,
                               **terms)
        depth[inside], velocity[inside], acceleration[inside] = motion
        if not leaves:
            break
        z, v_out = float(hops.depths[i]), float(hops.exit_speeds[i])
        lift = v_out**2 / (2.0 * z)
        rise = _rise(z, v_out)
        rising = (times > end) & (times <= end + rise)
        tau = times[rising] - end
        depth[rising], velocity[rising], acceleration[rising] = z - 0.5 * lift * tau**2, -lift * tau, -lift
        flight = float(hops.hop_times[i])
        flying = (times > end + rise) & (times <= end + rise + flight)
        tau = times[flying] - end - rise
        depth[flying], velocity[flying], acceleration[flying] = -(v_out * tau - 0.5 * gravity * tau**2), \
            -v_out + gravity * tau, gravity
        start = end + rise + flight
    return depth, velocity, acceleration
