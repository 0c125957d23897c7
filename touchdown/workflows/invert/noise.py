"""The noise of a record, measured where the record is quiet: the free fall before contact and the rest after the
stop, as found in the record itself (issue 20). No fixed share of the record is assumed to be quiet: a record that ends
ten samples after the stop has no rest in its last fifth, and the noise read there is the deceleration.

In each quiet segment the motion is known up to a low-order polynomial in time: free fall is a parabola in depth, a
line in velocity and a constant in acceleration; rest is a constant in each. The noise variance is the pooled residual
variance of those fits, with its degrees of freedom, so that a goodness of fit can be judged against it (an F test).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import f as fisher

#: Fewest samples in a quiet segment that contribute to the noise (with the fitted polynomial's terms, below).
MIN_QUIET_SAMPLES = 8
#: Polynomial degree of the motion inside a free-fall segment, per recorded quantity (depth: a parabola).
FREE_FALL_DEGREE = {"depth": 2, "velocity": 1, "acceleration": 0}
#: The two segments' variances differ beyond chance (F test at this probability): the larger is not quiet.
NOT_QUIET_PROBABILITY = 1e-3
#: Samples next to contact and the stop that belong to neither segment (the contact or the stop may lie between them).
MARGIN_SAMPLES = 1
#: A segment whose rms about its polynomial is below this share of the record's largest magnitude holds no noise,
#: only the rounding of its printed values (a simulated or discrete-element record printed to 9 or more digits, a
#: sensor holding a constant; a 24-bit converter's step is 6e-8 of its range); it cannot measure one.
NOISE_FREE_RTOL = 1e-9


@dataclass(frozen=True)
class Noise:
    """One-sigma noise of a record [record unit, SI], the degrees of freedom it was measured with, and where.

    ``degrees_of_freedom`` is 0 when the noise is the fit's own residual (the record has no quiet segment): then the
    goodness of fit cannot be judged, and the report says so."""

    sigma: float
    degrees_of_freedom: int
    source: str
    free_fall_samples: int = 0
    rest_samples: int = 0

    @property
    def from_record(self) -> bool:
        """True when measured on quiet segments of the record (not taken from the fit's residual)."""
        return self.degrees_of_freedom > 0

    def to_dict(self, unit: str) -> dict:
        return {
            "value": self.sigma,
            "unit": unit,
            "source": self.source,
            "degrees_of_freedom": self.degrees_of_freedom,
            "free_fall_samples": self.free_fall_samples,
            "rest_samples": self.rest_samples,
        }


def _segment(times: np.ndarray, values: np.ndarray, degree: int) -> tuple[float, int]:
    """(sum of squared residuals, degrees of freedom) of a polynomial of ``degree`` in time through the segment."""
    if values.size < max(MIN_QUIET_SAMPLES, degree + 2):
        return 0.0, 0
    centred = times - times.mean()
    span = float(np.ptp(centred)) or 1.0
    design = np.vander(centred / span, degree + 1)
    coefficients, *_ = np.linalg.lstsq(design, values, rcond=None)
    residual = values - design @ coefficients
    return float(residual @ residual), int(values.size - degree - 1)


def quiet_noise(time: np.ndarray, values: np.ndarray, quantity: str, contact_time: float, stop_time: float | None) -> Noise | None:
    """The record's noise from its free fall before ``contact_time`` and its rest after ``stop_time`` (None: the
    record ends before the stop); None when neither segment holds MIN_QUIET_SAMPLES samples."""
    index = np.arange(time.size)
    before = index < np.searchsorted(time, contact_time, side="left") - MARGIN_SAMPLES
    squares, dof = _segment(time[before], values[before], FREE_FALL_DEGREE[quantity])
    fall = int(before.sum()) if dof else 0
    rest, rest_squares, rest_dof = 0, 0.0, 0
    if stop_time is not None:
        after = index > np.searchsorted(time, stop_time, side="right") + MARGIN_SAMPLES - 1
        rest_squares, rest_dof = _segment(time[after], values[after], 0)
        rest = int(after.sum()) if rest_dof else 0
    moving = ""
    rounding = (NOISE_FREE_RTOL * float(np.max(np.abs(values)))) ** 2 if values.size else 0.0
    if dof and squares <= rounding * dof:  # a segment without noise cannot measure it
        fall, squares, dof = 0, 0.0, 0
    if rest_dof and rest_squares <= rounding * rest_dof:
        rest, rest_squares, rest_dof = 0, 0.0, 0
    if dof and rest_dof:  # a segment whose variance stands out of the other's is not quiet (a rebound, a settling)
        fall_variance, rest_variance = squares / dof, rest_squares / rest_dof
        if rest_variance > fisher.isf(NOT_QUIET_PROBABILITY, rest_dof, dof) * fall_variance:
            moving, rest, rest_squares, rest_dof = "; the rest after the stop moves, so it is left out", 0, 0.0, 0
        elif fall_variance > fisher.isf(NOT_QUIET_PROBABILITY, dof, rest_dof) * rest_variance:
            moving, fall, squares, dof = "; the free fall before contact is not quiet, so it is left out", 0, 0.0, 0
    squares, dof = squares + rest_squares, dof + rest_dof
    if dof == 0 or squares == 0.0:  # no quiet segment, or one without noise: the fit's residual gives it instead
        return None
    parts = [f"{n} samples of {what}" for n, what in ((fall, "free fall before contact"), (rest, "rest after the stop")) if n]
    return Noise(float(np.sqrt(squares / dof)), dof, " and ".join(parts) + moving, fall, rest)


def residual_noise(residual: np.ndarray, parameters: int) -> Noise:
    """The noise taken from a fit's own residual, when the record has no quiet segment."""
    dof = max(residual.size - parameters, 1)
    sigma = float(np.sqrt(residual @ residual / dof))
    return Noise(sigma, 0, "the fit's residual (the record has no free fall nor rest that holds noise to measure it on)")
