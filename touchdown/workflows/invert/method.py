"""Which fit a record gets, and why (issue 20): the method follows the record.

Every record is first fitted whole, d1 and k with the contact (:mod:`.contact_fit`): the trajectory of the recorded
quantity against time, over the samples that exist. ``auto`` keeps that fit. The linear and v(z) methods, when chosen,
are refitted at the fitted contact and carry its error; they integrate or differentiate the record between samples,
so a record with masked (clipped) or missing samples (dropouts) is refused for them, naming the gap.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ...exceptions import InputError
from .contact import Contact
from .fitting import Fit
from .instrument import DROPOUT_FACTOR, Corrections
from .telemetry import Record

#: Why ``auto`` fits the trajectory, per recorded quantity.
AUTO_REASONS = {
    "depth": "a camera track: depth is fitted against time directly, so pixel noise is never differentiated",
    "velocity": "a velocity record: fitted against time directly, without differentiating it",
    "acceleration": "an acceleration record: fitted against time directly, so no speed is integrated from a contact "
    "placed between samples",
}


def _gaps(record: Record, corrections: Corrections | None) -> tuple[int, str]:
    """How many samples are masked or missing, and what they are."""
    if corrections is not None and (corrections.clipped or corrections.dropouts):
        return corrections.clipped + corrections.dropouts, (
            f"{corrections.clipped} clipped sample(s) masked and {corrections.dropouts} dropout(s)"
        )
    steps = np.diff(record.time)
    dropouts = int(np.count_nonzero(steps > DROPOUT_FACTOR * np.median(steps))) if steps.size else 0
    return dropouts, f"{dropouts} dropout(s)"


def choose_method(method: str, record: Record, contact: Contact, corrections: Corrections | None) -> tuple[str, str]:
    """(method, why) for ``record``: ``auto`` gives the trajectory fit with the contact fitted; linear and vz are
    refused for a record with gaps (an :class:`InputError` naming them)."""
    gaps, what = _gaps(record, corrections)
    if method == "auto":
        reason = f"with the contact fitted; {AUTO_REASONS[record.quantity]}"
        if gaps:
            reason += f"; {what}: fitted over the samples that exist"
        return "trajectory", reason
    if method != "trajectory" and gaps:
        raise InputError(
            f"{record.source}: method {method} integrates or differentiates the record between samples, through "
            f"{what}: use method trajectory (or auto), which fits the samples that exist"
        )
    return method, "chosen (method); the contact fitted with d1 and k by the trajectory fit, its error carried in"


def refit_at_contact(fitter, record: Record, contact: Contact, mass, gravity, accelerometer, terms) -> Fit:
    """Refit d1 and k with ``fitter`` (linear or vz) at the fitted ``contact``, and add to their covariance what the
    contact's time and speed errors carry (central differences of the refit, one standard error each way)."""
    fit = fitter(record, contact, mass, gravity, accelerometer, terms)
    covariance = np.array(fit.covariance, float)
    for field, error in (("time", contact.time_stderr), ("speed", contact.speed_stderr)):
        if not error > 0:
            continue
        shifted = [
            fitter(record, replace(contact, **{field: getattr(contact, field) + sign * error}), mass, gravity,
                   accelerometer, terms)
            for sign in (1.0, -1.0)
        ]
        gradient = 0.5 * np.array([shifted[0].d1 - shifted[1].d1, shifted[0].k - shifted[1].k])
        covariance = covariance + np.outer(gradient, gradient)
    se = np.sqrt(np.diag(covariance))
    finite = np.all(np.isfinite(covariance)) and se.min() > 0
    return replace(
        fit,
        d1_stderr=float(se[0]),
        k_stderr=float(se[1]),
        correlation=float(covariance[0, 1] / (se[0] * se[1])) if finite else 0.0,
        covariance=covariance,
        message=f"{fit.message}; at the contact of the trajectory fit, its error carried in",
    )
