"""Can this sensor tell the regolith's grain strength? The expected intervals of Y_g, d1 and k for a scene and a
sensor, and the sensor a target needs (issue 14, section 3: ``touchdown requirement``).

The sensor's part comes from :func:`~touchdown.workflows.invert.identifiability.expected_precision` (the precision
the inversion reaches, checked against seeded inversions); the model's part (C, alpha, R, the catalogue spreads of
friction, bulk density and gravity) from the strength's own Monte Carlo with k held exact. In the fracture regime
ln Y_g = const - ln(k/k_s)/alpha, so the sensor's 95 % half-width in ln Y_g is 1.96 sigma_ln_k / alpha, and the two
add in quadrature. In the rigid regime the strength barely acts on the motion (k = R k_s): no sensor resolves it.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, replace

import numpy as np

from ...exceptions import InputError
from ...physics.constants import ModelConstants
from ..common.reporting import Reported
from ..common.rows import evaluate_scenes
from ..common.scene import Scene
from .identifiability import PRE_CONTACT_FRAMES, Precision, Sensor, expected_precision
from .strength import StrengthEstimate, invert_strength

#: The 95 % two-sided quantile of a normal (the intervals are log-normal in Y_g, d1 and k).
Z95 = 1.959963984540054
#: Largest factor by which a required rate may exceed the given one, or a noise fall below it, before the answer
#: is that no practical sensor reaches the target (a 1e6 times faster or quieter sensor is not a design).
SEARCH_RANGE = 1e6


@dataclass(frozen=True, repr=False)
class Requirement(Reported):
    """The expected 95 % intervals (as factors: the interval is value / f to value x f) of Y_g, d1 and k, the part
    the model alone leaves, and the sensor needed for ``target``; ``verdict`` says which limits the precision."""

    scene: Scene  #: the scene the sensor would record
    sensor: Sensor  #: the sensor asked for
    precision: Precision  #: the expected precision of ln d1 and ln k from its records
    regime: str  #: the grains' regime (fracture or rigid): in the rigid one Y_g barely acts
    grain_strength: float | None  #: the scene's Y_g [Pa]
    factor: float  #: Y_g's 95 % factor with this sensor and the model's uncertainty (inf: unidentifiable)
    sensor_factor: float  #: Y_g's 95 % factor from the sensor alone
    model_factor: float  #: Y_g's 95 % factor from the model alone (k exact)
    d1_factor: float  #: d1's 95 % factor from the sensor
    k_factor: float  #: k's 95 % factor from the sensor
    target: float  #: the 95 % factor asked for
    rate_needed: float | None  #: [Hz] the rate that reaches the target at the given noise; None: no sensor does
    noise_allowed: float | None  #: the noise (in the sensor's unit) that reaches it at the given rate; None: none does
    verdict: str  #: the answer in a sentence
    strength_exponent: float = math.nan  #: alpha of the strength law (ln Y_g moves by -ln k / alpha)
    notes: tuple[str, ...] = ()  #: caveats

    def factor_at(self, rate_factor, noise_factor):
        """Y_g's 95 % factor with the sensor's rate and noise scaled by these factors (arrays broadcast)."""
        rate_factor, noise_factor = np.broadcast_arrays(np.asarray(rate_factor, float), np.asarray(noise_factor, float))
        sigma = np.sqrt(
            self.precision.noise_part * noise_factor**2 / rate_factor + self.precision.timing_part / rate_factor**2
        )
        return np.exp(np.hypot(np.log(self.model_factor), Z95 * sigma / self.strength_exponent))

    def to_dict(self) -> dict:
        unit = {"camera": "m", "accelerometer": "m / s2"}[self.sensor.kind]

        def finite(x):
            return None if x is None or not math.isfinite(x) else x

        return {
            "sensor": {
                "kind": self.sensor.kind,
                "rate": {"value": self.sensor.rate, "unit": "Hz"},
                "noise": {"value": self.sensor.noise, "unit": unit},
                "bias": self.sensor.bias,
                "duration": None if self.sensor.duration is None else {"value": self.sensor.duration, "unit": "s"},
            },
            "regime": self.regime,
            "grain_strength": None if self.grain_strength is None else {"value": self.grain_strength, "unit": "Pa"},
            "grain_strength_95_factor": finite(self.factor),
            "sensor_95_factor": finite(self.sensor_factor),
            "model_95_factor": finite(self.model_factor),
            "d1_95_factor": finite(self.d1_factor),
            "k_95_factor": finite(self.k_factor),
            "target_factor": self.target,
            "rate_needed": None if self.rate_needed is None else {"value": self.rate_needed, "unit": "Hz"},
            "noise_allowed": None if self.noise_allowed is None else {"value": self.noise_allowed, "unit": unit},
            "verdict": self.verdict,
            "notes": list(self.notes),
            "precision": self.precision.to_dict(),
        }

    def report(self) -> str:
        unit = {"camera": "m", "accelerometer": "m/s2"}[self.sensor.kind]
        s = self.sensor
        lines = [
            f"touchdown requirement: {s.kind} at {s.rate:.4g} Hz, noise {s.noise:.3g} {unit}"
            + (", with an unknown bias" if s.bias else ""),
            f"  regime             {self.regime}",
            f"  samples            {self.precision.samples} over the penetration",
            f"  d1, k (95 %)       within a factor {_shown(self.d1_factor)} and {_shown(self.k_factor)}",
        ]
        if self.regime == "fracture":
            lines.append(
                f"  grain strength     {self.grain_strength:.3g} Pa within a factor {_shown(self.factor)} at 95 % "
                f"(sensor alone {_shown(self.sensor_factor)}, model alone {_shown(self.model_factor)})"
            )
        lines.append(f"  target             Y_g within a factor {self.target:g} at 95 %")
        if self.rate_needed is not None:
            lines.append(f"  rate needed        {self.rate_needed:.3g} Hz at this noise")
        if self.noise_allowed is not None:
            lines.append(f"  noise allowed      {self.noise_allowed:.3g} {unit} at this rate")
        lines.append(f"  verdict            {self.verdict}")
        lines += [f"  note: {note}" for note in self.notes]
        return "\n".join(lines)


#: A 95 % factor beyond this is shown as unresolved (the record says nothing of the value).
UNRESOLVED_FACTOR = 1e6


def _shown(factor: float) -> str:
    """'1.65', or 'over 1e+06 (unresolved)' for a factor so large (or infinite) that its digits mean nothing."""
    return f"{factor:.3g}" if factor <= UNRESOLVED_FACTOR else f"over {UNRESOLVED_FACTOR:.0e} (unresolved)"


def _factor(sigma: float) -> float:
    """The 95 % factor exp(Z95 sigma) of a log-normal error; inf where it overflows (no resolution at all)."""
    return _exp(Z95 * sigma)


def _exp(x: float) -> float:
    """exp(x), inf above the largest float instead of an OverflowError."""
    return math.exp(x) if x < math.log(sys.float_info.max) else math.inf


def _rate_for(precision: Precision, sigma: float) -> float:
    """The rate factor at which sigma_ln_k falls to ``sigma`` at the same noise: the root in x of
    noise_part / x + timing_part / x^2 = sigma^2."""
    a, b, c = sigma**2, precision.noise_part, precision.timing_part
    return (b + math.sqrt(b * b + 4 * a * c)) / (2 * a)


def requirement(
    scene: Scene,
    model: ModelConstants,
    sensor: Sensor,
    target: float = 2.0,
    samples: int = 4000,
    seed: int | None = 0,
) -> Requirement:
    """The expected precision of an inversion of ``scene`` recorded by ``sensor``, and what reaching ``target`` (a
    95 % factor on Y_g, > 1) needs. The scene is predicted with ``model``; it must have a regolith (its grain strength
    is the value to resolve) and a stop."""
    if not (math.isfinite(target) and target > 1):
        raise InputError(f"`target` must be a factor above 1 (e.g. 2: Y_g within a factor 2), got {target}")
    if scene.grain_strength is None:
        raise InputError("a requirement needs the regolith's grain strength (the value to resolve): give `regolith`")
    # the free fall before contact as a duration (at the given rate's default frames), so that the rate and noise
    # needed, which scale the record at a fixed duration, describe a sensor that records the same free fall
    notes = []
    if sensor.pre_contact is None and sensor.kind == "camera":
        notes.append(
            f"the free fall before contact is {PRE_CONTACT_FRAMES} frames ({sensor.free_fall:.3g} s) by default; the "
            "rate and noise needed keep this free fall, while another `rate` given brings its own 10 frames, so the "
            "precision at different rates is not monotonic: give `pre_contact` to compare sensors"
        )
    sensor = replace(sensor, pre_contact=sensor.free_fall)
    terms = model.law.terms(scene.values())
    row = evaluate_scenes(model, scene.values(), energy=False, flags=False)
    t_stop = float(row["t_stop"])
    if not np.isfinite(t_stop):
        raise InputError("the scene never stops (k = 0): no record to resolve")
    m, d1, k, g, v0 = scene.mass, float(row["d1"]), float(row["k"]), scene.gravity, scene.contact_speed
    precision = expected_precision(m, d1, k, g, v0, t_stop, sensor, terms)
    plain = replace(scene, contact_speed=v0)
    model_only = invert_strength(plain, model, k, 1e-9 * k, samples=samples, seed=seed)
    regime = model_only.regime
    d1_factor, k_factor = _factor(precision.sigma_ln_d1), _factor(precision.sigma_ln_k)
    if regime != "fracture":
        verdict = (
            "no sensor can: the grains are in the rigid regime here (k = R k_s), where the strength barely acts on "
            "the motion; only a lower bound follows"
            if regime == "rigid"
            else f"no sensor can: {model_only.reason}"
        )
        return Requirement(
            plain,
            sensor,
            precision,
            regime,
            scene.grain_strength,
            math.inf,
            math.inf,
            math.inf,
            d1_factor,
            k_factor,
            target,
            None,
            None,
            verdict,
            notes=tuple(notes),
        )
    alpha = model.strength_exponent.value
    model_half = _half_width(model_only)
    sensor_half = Z95 * precision.sigma_ln_k / alpha
    total = _exp(math.hypot(model_half, sensor_half))
    goal = math.log(target)
    rate_needed = noise_allowed = None
    if model_half >= goal:
        verdict = (
            f"the model limits the precision: its uncertainty alone (C, alpha, R, the catalogue spreads) leaves a "
            f"factor {_exp(model_half):.3g}, above the target {target:g}; no sensor can reach it"
        )
    else:
        needed_sigma = math.sqrt(goal**2 - model_half**2) * alpha / Z95  # sigma_ln_k the target allows
        rate_factor = _rate_for(precision, needed_sigma)
        noise_factor = math.inf if precision.timing_part >= needed_sigma**2 else math.sqrt(
            (needed_sigma**2 - precision.timing_part) / precision.noise_part
        )
        if rate_factor <= SEARCH_RANGE:
            rate_needed = _rate_reaching(
                sensor.rate * rate_factor,
                lambda rate: expected_precision(m, d1, k, g, v0, t_stop, replace(sensor, rate=rate), terms),
                lambda found: found.sigma_ln_k <= needed_sigma,
                sensor.rate * SEARCH_RANGE,
            )
        if noise_factor >= 1 / SEARCH_RANGE and math.isfinite(noise_factor):
            noise_allowed = sensor.noise * noise_factor
        if total <= target:
            verdict = f"this sensor reaches the target (factor {total:.3g} <= {target:g})"
        elif rate_needed is None and noise_allowed is None:
            verdict = "no practical sensor reaches the target: it needs a rate or noise a million times better"
        else:
            verdict = f"this sensor falls short (factor {total:.3g} > {target:g}): see the rate needed or noise allowed"
    return Requirement(
        plain,
        sensor,
        precision,
        regime,
        scene.grain_strength,
        total,
        _exp(sensor_half),
        _exp(model_half),
        d1_factor,
        k_factor,
        target,
        rate_needed,
        noise_allowed,
        verdict,
        alpha,
        tuple(notes),
    )


#: Step of the search for a rate that reaches the target when the noise^2/rate scaling does not yet hold.
RATE_STEP = 1.05


def _rate_reaching(start: float, precision_at, reaches, ceiling: float) -> float | None:
    """The first rate from ``start`` up (by RATE_STEP) at which ``reaches(precision_at(rate))``: the rate the
    scaling noise^2/rate proposes, checked by the precision itself (with few samples the scaling is approximate,
    and below 3 samples of the penetration, or 2 frames of free fall, there is no fit at all). None below
    ``ceiling``."""
    rate = start
    while rate <= ceiling:
        try:
            if reaches(precision_at(rate)):
                return rate
        except InputError:  # too few samples at this rate: faster
            pass
        rate *= RATE_STEP
    return None


def _half_width(estimate: StrengthEstimate) -> float:
    """Half the width of a fracture estimate's 95 % interval in ln Y_g (inf when it is open-ended)."""
    if estimate.low95 is None or estimate.high95 is None or estimate.low95 <= 0:
        return math.inf
    return 0.5 * math.log(estimate.high95 / estimate.low95)
