"""Telemetry inversion: a recorded touchdown -> d1, k -> grain strength, with the uncertainty the data allow."""

from __future__ import annotations

from dataclasses import dataclass, replace

import astropy.units as u
import numpy as np

from ...exceptions import AmbiguousReading, HiddenSignal, InputError
from ...kernels import scaling
from ...physics.constants import ModelConstants
from ...physics.validation import check_representable, to_si
from ..common.scene import Scene
from .checks import check_free_fall, check_options, record_warnings
from .contact import Contact, detect_contact, free_fall, second_difference_noise
from .contact_fit import ContactConstraint, fit_with_contact
from .fitting import FITTERS, Fit, residual_bootstrap
from .goodness import Goodness, judge_fit
from .identifiability import depth_drag_signal
from .instrument import correct, specific_force
from .method import choose_method, refit_at_contact
from .noise import Noise, quiet_noise, residual_noise
from .rebound import Rebound, cut_at_stop, find_rebound
from .result import Inversion
from .strength import StrengthEstimate, invert_strength
from .telemetry import Record


def invert(
    record: Record,
    scene: Scene,
    model: ModelConstants,
    method: str = "auto",
    accelerometer: bool | None = None,
    impact_time: float | None = None,
    impact_speed: float | None = None,
    samples: int = 4000,
    seed: int | None = None,
    bootstrap: int = 0,
    impact_time_error: float = 0.0,
    impact_speed_error: float = 0.0,
) -> Inversion:
    """Fit ``record`` for d1 and k, with the contact's time and speed, and invert k for the grain strength.

    The scene supplies the probe (mass, diameter), gravity and the regolith's friction and bulk density (with their
    spreads); its contact speed is replaced by the one fitted to the record. ``impact_time`` and ``impact_speed``
    constrain the contact: held exactly, or within ``impact_time_error`` [s] and ``impact_speed_error`` [m/s] (one
    sigma) when those are positive. The fit is weighted by the record's noise, measured on its free fall and rest;
    a misfit beyond what noise explains widens the errors and says so. With ``bootstrap`` > 0 the standard errors are
    also estimated by a residual bootstrap, and the larger of the two standard errors of k enters the strength.
    """
    check_options(record, method, samples, seed, bootstrap, accelerometer, impact_time_error, impact_speed_error,
                   impact_time, impact_speed)
    try:
        reading = _read(record, scene, accelerometer, impact_time, impact_speed)
    except AmbiguousReading as ambiguous:  # small-body gravity: try both readings, proceed where they agree
        options = dict(method=method, impact_time=impact_time, impact_speed=impact_speed, samples=samples,
                       seed=seed, bootstrap=bootstrap, impact_time_error=impact_time_error,
                       impact_speed_error=impact_speed_error)
        return _either_reading(ambiguous, record, scene, model, options)
    try:
        located = _locate(reading, scene, impact_time, impact_speed)
    except HiddenSignal as hidden:
        if impact_speed is None and impact_time is None:
            raise
        # a readable record, the contact given in part: what it shows is that the noise hides the motion
        reason = f"{hidden} (the contact speed or time was given)"
        return Inversion(None, "", None, StrengthEstimate("unidentifiable", reason=reason), None, reading.record,
                         reading.notes, scene, bool(reading.accelerometer), model=model.label)
    fitted = _fit(located, scene, model, method, ContactConstraint(impact_time, impact_time_error, impact_speed,
                                                                   impact_speed_error))
    return _infer(fitted, scene, model, samples, seed, bootstrap)


@dataclass(frozen=True)
class _Reading:
    """Stage 1 of an inversion, the record read: its values as the fit takes them (an acceleration record masked where
    clipped), whether they are accelerometer readings, whether the contact may be checked against the first samples,
    the corrections made, the contact time to look from, and the notes so far."""

    record: Record
    accelerometer: bool
    checked: bool
    corrections: object
    impact_time: float | None
    notes: tuple[str, ...]


@dataclass(frozen=True)
class _Located:
    """Stage 2, the contact and stop found: the record cut at the stop if it rebounds (``whole`` is the record as
    read), the contact, the noise measured on the quiet segments, and the rebound."""

    reading: _Reading
    record: Record
    whole: Record
    contact: Contact
    noise: Noise | None
    rebound: Rebound | None


@dataclass(frozen=True)
class _Fitted:
    """Stage 3, the law fitted: the method and why, the fit (widened where it misfits), the contact it found, the
    noise, its goodness, the law's extra terms, the rebound read again from the fitted contact, and the warnings."""

    located: _Located
    record: Record
    method_reason: str
    fit: Fit
    contact: Contact
    noise: Noise
    goodness: Goodness
    terms: dict
    rebound: Rebound | None
    warnings: list


def _read(record: Record, scene: Scene, accelerometer: bool | None, impact_time: float | None,
          impact_speed: float | None) -> _Reading:
    """Stage 1: an acceleration record as specific force or kinematic acceleration, its clipped samples masked; the
    contact's time and speed as given, checked against the record. :class:`AmbiguousReading` when the record cannot
    tell its reading."""
    notes = list(record.notes)
    if record.quantity == "acceleration":
        if impact_speed is None:
            raise InputError(f"{record.source}: an acceleration record needs `impact_speed` (the speed at contact)")
        accelerometer, note = specific_force(record, scene.gravity, accelerometer)
        notes += [note] if note else []
        masked, corrections = correct(record)
        notes += list(corrections.notes)
        checked = corrections.clipped == 0
        if not checked and impact_time is None:  # the contact from the whole record: the first samples may be clipped
            found = detect_contact(record, scene.gravity, accelerometer, None, impact_speed, False).time
        else:
            found = impact_time
        reading = _Reading(masked, accelerometer, checked, corrections, found, tuple(notes))
    else:
        reading = _Reading(record, False, True, None, impact_time, tuple(notes))
    record = reading.record
    if impact_time is not None and not record.time[0] <= impact_time <= record.time[-1]:
        raise InputError(
            f"impact_time = {impact_time:g} s is not within the record ({record.time[0]:g} to {record.time[-1]:g} s)"
        )
    if impact_speed is not None:
        to_si("impact_speed", impact_speed, u.m / u.s)  # > 0: the probe moves at contact
        check_representable("contact_speed", impact_speed)
    return reading


def _locate(reading: _Reading, scene: Scene, impact_time: float | None, impact_speed: float | None) -> _Located:
    """Stage 2: the contact and stop, the noise, a rebound after the stop (the record then cut at the stop: the law
    ends at rest), the free fall checked, and a sensor's zero taken off. :class:`HiddenSignal` when the noise hides
    the motion."""
    record, accelerometer = reading.record, reading.accelerometer
    contact, noise = _contact_and_noise(record, scene.gravity, accelerometer, reading.impact_time, impact_speed,
                                        reading.checked)
    rebound = find_rebound(record, contact, noise.sigma if noise is not None else _first_noise(record), scene.gravity)
    whole = record
    if rebound is not None:  # the law ends at rest: fit the penetration only, and read the rebound
        record = cut_at_stop(record, rebound)
        contact, noise = _contact_and_noise(record, scene.gravity, accelerometer, reading.impact_time, impact_speed,
                                            reading.checked)
    check_free_fall(free_fall(record, contact.time, accelerometer), scene, record)
    if contact.bias or contact.drift:  # the sensor's zero, found at the rest after the stop
        record = replace(record, values=record.values - contact.zero(record.time))
    return _Located(reading, record, whole, contact, noise, rebound)


def _fit(located: _Located, scene: Scene, model: ModelConstants, method: str,
         constraint: ContactConstraint) -> _Fitted:
    """Stage 3: the method chosen, the law and the contact fitted, weighted by the noise, judged against it (a misfit
    widens the errors and says so), and refitted at the contact by the chosen method."""
    record, accelerometer, noise = located.record, located.reading.accelerometer, located.noise
    method, reason = choose_method(method, record, located.contact, located.reading.corrections)
    terms = model.law.terms(scene.values())
    weight = noise.sigma if noise is not None else _first_noise(record)
    fit, contact = fit_with_contact(record, located.contact, scene.mass, scene.gravity, accelerometer, weight,
                                    constraint, terms)
    rebound = located.rebound
    if rebound is not None:  # read again from the contact the fit found (its time sets a velocity record's depth)
        again = find_rebound(located.whole, contact, noise.sigma if noise is not None else weight, scene.gravity)
        rebound = replace(again or rebound, contact_speed=contact.speed)
    if noise is None:  # no quiet segment: the noise is the fit's residual, and the fit cannot be judged against it
        noise = residual_noise(fit.residuals, fit.parameters)
        fit = replace(_rescaled(fit, noise.sigma / weight, noise.sigma), widened=fit.widened)  # a rescale, not a widening
    goodness = judge_fit(fit, noise)  # of the whole fit, whichever method then gives d1 and k
    if method != "trajectory":
        fit = refit_at_contact(FITTERS[method], record, contact, scene.mass, scene.gravity, accelerometer, terms)
    warnings = list(located.reading.notes)
    if goodness.misfit:
        fit = _rescaled(fit, goodness.widening, fit.noise)  # never the narrow interval of a fit that is not good
        warnings.append(goodness.warning())
    return _Fitted(located, record, reason, fit, contact, noise, goodness, terms, rebound, warnings)


def _infer(fitted: _Fitted, scene: Scene, model: ModelConstants, samples: int, seed: int | None,
           bootstrap: int) -> Inversion:
    """Stage 4: the record's warnings, the standard errors (the residual bootstrap's where larger), the grain strength
    from k, the depth drag's signal, and d1's consistency with the regolith."""
    record, contact, fit, terms = fitted.record, fitted.contact, fitted.fit, fitted.terms
    accelerometer = fitted.located.reading.accelerometer
    warnings = fitted.warnings
    fall = free_fall(record, contact.time, accelerometer)
    warnings += record_warnings(record, contact, fall, scene)
    scene = replace(scene, contact_speed=contact.speed)
    resampled = None
    k_stderr = fit.k_stderr
    if bootstrap > 0:
        resampled = residual_bootstrap(
            record, contact, fit, scene.mass, scene.gravity, accelerometer, bootstrap, seed, terms
        )
        k_stderr = max(k_stderr, resampled.k_stderr)
    strength = invert_strength(scene, model, fit.k, k_stderr, samples=samples, seed=seed)
    signal = depth_drag_signal(record, contact, scene.mass, scene.gravity, accelerometer, fit, terms,
                               fitted.noise.sigma)
    if strength.regime == "unidentifiable" and signal is not None:
        strength = replace(strength, reason=f"{strength.reason}; {signal.describe()}")
    consistency = _d1_consistency(fit, scene, model, warnings)
    if not np.isfinite(fit.k) or fit.k <= 0:
        warnings.append("the fitted k is not positive: the depth drag is not resolved")
    return Inversion(fit, fitted.method_reason, contact, strength, consistency, record, tuple(warnings), scene,
                     accelerometer, resampled, fall, terms, model.label, signal, fitted.noise, fitted.goodness,
                     fitted.rebound)


def _first_noise(record: Record) -> float:
    """A first noise estimate to weight a fit by, where the record has no quiet segment (replaced by the residual's)."""
    sigma = second_difference_noise(record.values)
    return sigma if sigma > 0 else max(float(np.std(record.values)), 1e-300) * 1e-3


def _contact_and_noise(record, gravity, accelerometer, impact_time, impact_speed, checked):
    """The contact and stop, and the noise measured on the quiet segments they bound; detected again with that
    noise when it differs from the first estimate (from the record's ends) by more than NOISE_RTOL."""
    contact = detect_contact(record, gravity, accelerometer, impact_time, impact_speed, checked)
    noise = quiet_noise(record.time, record.values, record.quantity, contact.time,
                        contact.stop_time if contact.stopped else None)
    if noise is not None and record.quantity != "depth":
        again = detect_contact(record, gravity, accelerometer, impact_time, impact_speed, checked, noise.sigma)
        if (again.time, again.stop_time) != (contact.time, contact.stop_time):
            contact = again
            noise = quiet_noise(record.time, record.values, record.quantity, contact.time,
                                contact.stop_time if contact.stopped else None) or noise
    return contact, noise



def _rescaled(fit: Fit, factor: float, noise: float) -> Fit:
    """``fit`` with its standard errors (and covariance) times ``factor``, weighted by ``noise``."""
    return replace(fit, d1_stderr=fit.d1_stderr * factor, k_stderr=fit.k_stderr * factor,
                   covariance=fit.covariance * factor**2, noise=noise, widened=fit.widened * factor)


def _d1_consistency(fit: Fit, scene: Scene, model: ModelConstants, warnings: list) -> float | None:
    """(mu rho_g) implied by d1 over the regolith's, with a warning beyond twice the model's d1-factor spread."""
    if not (fit.d1 > 0 and scene.friction is not None):
        return None
    # d1 = f d1s with d1s proportional to 1/(mu rho_g): d1s at mu = rho_g = 1 over d1 is the implied product
    rho_p = float(scaling.equivalent_density(scene.mass, scene.diameter))
    implied = model.d1_factor.value * float(scaling.inertial_length_rigid(1.0, 1.0, rho_p, scene.diameter)) / fit.d1
    consistency = float(implied / (scene.friction * scene.bulk_density))
    spread = model.d1_factor.sigma / model.d1_factor.value
    if not (1 - 2 * spread) < consistency < (1 + 2 * spread) / max(1 - 2 * spread, 0.1):
        warnings.append(
            f"d1 implies mu rho_g = {consistency:.2g} x the regolith's: beyond twice the d1-factor "
            "spread; the regolith's friction or density may be off"
        )
    return consistency


def _either_reading(ambiguous: AmbiguousReading, record, scene, model, options) -> Inversion:
    """An acceleration record whose levels cannot tell accelerometer readings from kinematic acceleration (at
    small-body gravity they differ by g, below the noise): inverted both ways. Where the strengths agree (each
    reading's median inside the other's 68 % interval, or both rigid with bounds within a factor 2) the
    accelerometer reading is kept, with a note of how far the other moves the result; else the error stands."""
    readings = {}
    for reading in (True, False):
        try:
            readings[reading] = invert(record, scene, model, accelerometer=reading, **options)
        except InputError:
            raise ambiguous from None
    kept, other = readings[True].strength, readings[False].strength
    if kept.regime != other.regime or kept.regime == "unidentifiable":
        raise ambiguous
    if kept.regime == "fracture":
        inside = all(
            s.low68 <= o.median <= (s.high68 if s.high68 is not None else np.inf)
            for s, o in ((kept, other), (other, kept))
        )
        moved = other.median / kept.median
    else:
        moved = other.lower_bound / kept.lower_bound
        inside = 0.5 <= moved <= 2.0
    if not inside:
        raise ambiguous
    note = (
        f"{ambiguous}: inverted both ways, the readings agree within the interval; accelerometer readings (a - g) "
        f"were assumed, and kinematic acceleration would move the grain strength {moved:.3g}x"
    )
    result = readings[True]
    return replace(result, warnings=(note, *result.warnings))
