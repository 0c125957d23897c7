"""Synthetic probe telemetry from the forward model: what a camera or an accelerometer would record.

Time runs from ``-pre_contact`` (free fall under gravity before contact) through the penetration to the stop, then a
rest segment as long as a tenth of the stopping time (the model has no rebound). Depth and velocity are positive
downward; depth is negative above the surface. An accelerometer reads the specific force a - g (zero in free fall,
-g at rest on the surface); otherwise the kinematic acceleration a is written.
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
    t_stop = float(prediction.t_stop.value)
    step = 1.0 / rate
    count = (pre_contact + t_stop * (1 + REST_SHARE)) * rate
    if count > MAX_SAMPLES:
        raise InputError(
            f"rate x duration = {rate:g} Hz x {pre_contact + t_stop * (1 + REST_SHARE):.3g} s gives {count:.3g} "
            f"samples (about {count * 40 / 2**30:.2g} GiB of CSV); at most {MAX_SAMPLES:.0e}: lower the rate or "
            "the pre-contact time"
        )
    first, last = -int(np.floor(pre_contact * rate + 1e-9)), int(np.ceil(t_stop * (1 + REST_SHARE) * rate))
    times = step * np.arange(first, last + 1)
    depth, velocity, acceleration = sample_motion(m, d1, k, g, v0, times, **prediction.kernel_terms)
    values = {"depth": depth, "velocity": velocity, "acceleration": acceleration}[quantity]
    if accelerometer:
        values = values - g
    rng = np.random.default_rng(seed)
    recorded = values + bias + (rng.normal(0.0, noise, values.size) if noise > 0 else 0.0)
    table = pd.DataFrame({"time [s]": times, f"{quantity} [{QUANTITIES[quantity]}]": recorded})
    return Telemetry(table, quantity, accelerometer, prediction)
