"""What an inversion checks before and after it reads a record: its options, a free fall that contradicts the
gravity given (an error), and what the record and its contact say about the fit (warnings)."""

from __future__ import annotations

import numpy as np

from ...exceptions import InputError
from ...physics.validation import check_count
from ..common.montecarlo import check_draws
from ..common.scene import Scene
from .contact import Contact, FreeFall
from .contact_fit import EDGE_NOTE
from .fitting import METHODS
from .telemetry import Record

#: The free fall before contact disagrees with the given gravity beyond this many standard errors, and this share
#: (a warning).
FREE_FALL_SIGMAS = 4.0
FREE_FALL_RTOL = 0.02
#: ... and contradicts it beyond this factor either way (an error: a record in the wrong units, ms for s or mm for m,
#: or the wrong body, is off by 10^3 to 10^6; no real free fall is off by 3 from the gravity of its body).
FREE_FALL_CONTRADICTION = 3.0
#: Fewest residual-bootstrap refits that estimate a standard error.
MIN_BOOTSTRAP = 20


def check_options(record, method, samples, seed, bootstrap, accelerometer, impact_time_error, impact_speed_error,
                  impact_time=None, impact_speed=None) -> None:
    """:class:`InputError` naming the option when an inversion's options are not usable, before any work."""
    if not isinstance(record, Record):
        raise InputError(f"the record must be a telemetry Record (read_telemetry reads a file), got {type(record).__name__}")
    if method != "auto" and method not in METHODS:
        raise InputError(f"method must be auto or one of {', '.join(METHODS)}, got '{method}'")
    check_draws(samples, seed)
    check_count("bootstrap", bootstrap)
    if 0 < bootstrap < MIN_BOOTSTRAP:
        raise InputError(
            f"bootstrap = {bootstrap} refits cannot estimate a standard error: give at least {MIN_BOOTSTRAP}, or 0"
        )
    if accelerometer and record.quantity != "acceleration":
        raise InputError("`accelerometer` applies to acceleration records only")
    for name, value in (("impact_time_error", impact_time_error), ("impact_speed_error", impact_speed_error)):
        if not (np.isfinite(value) and value >= 0):
            raise InputError(f"`{name}` must be finite and >= 0 (0: the value is held exactly), got {value:g}")
    for name, error, value in (("impact_time", impact_time_error, impact_time), ("impact_speed", impact_speed_error,
                                                                                 impact_speed)):
        if error > 0 and value is None:
            raise InputError(f"`{name}_error` applies with `{name}` only: give the value it is the error of")


def check_free_fall(fall: FreeFall | None, scene: Scene, record: Record) -> None:
    """:class:`InputError` when the free fall the record shows before contact contradicts the gravity given (beyond
    FREE_FALL_SIGMAS standard errors and a factor FREE_FALL_CONTRADICTION): a strength would be off by the same
    factor to a power, and the record's units or the body are the likely cause."""
    if fall is None or fall.acceleration <= 0:
        ratio = -1.0 if fall is not None else None
    else:
        ratio = fall.acceleration / scene.gravity
    if ratio is None or abs(fall.acceleration - scene.gravity) <= FREE_FALL_SIGMAS * fall.stderr:
        return
    if ratio > 0 and 1 / FREE_FALL_CONTRADICTION <= ratio <= FREE_FALL_CONTRADICTION:
        return
    shown = f"{ratio:.3g} times" if ratio > 0 else "not towards the surface, against"
    body = scene.labels.get("body")
    raise InputError(
        f"{record.source}: the record falls at {fall.acceleration:.4g} +- {fall.stderr:.2g} m/s2 before contact, "
        f"{shown} the gravity given ({scene.gravity:.4g} m/s2{f' of {body}' if body else ''}): check the record's "
        "units (time in [ms] or [s], depth in [mm] or [m]) and the `body` or `gravity`; no strength is inferred from "
        "a record that contradicts its own gravity"
    )


def record_warnings(record: Record, contact: Contact, fall: FreeFall | None, scene: Scene) -> list[str]:
    """The warnings the record and its contact give about the fit: a free fall off the gravity given (beyond
    FREE_FALL_SIGMAS standard errors and FREE_FALL_RTOL), a contact fitted at the edge of its range, a record that
    ends before the stop, dropped rows, irregular sampling."""
    out = []
    if fall is not None and abs(fall.acceleration - scene.gravity) > max(
        FREE_FALL_SIGMAS * fall.stderr, FREE_FALL_RTOL * scene.gravity
    ):
        out.append(
            f"the record falls at {fall.acceleration:.4g} +- {fall.stderr:.2g} m/s2 before contact, but the gravity "
            f"given is {scene.gravity:.4g} m/s2: check the body or gravity (and whether the record is an accelerometer's); the strength "
            "scales with the gravity assumed"
        )
    if EDGE_NOTE in contact.how:
        out.append(f"the fit of the contact is {EDGE_NOTE} ({contact.how.split(EDGE_NOTE)[1].lstrip(': ')}): "
                   "d1, k and the strength are not to be trusted")
    if not contact.stopped:
        out.append(
            f"{contact.stop_how}, {contact.stop_time - contact.time:.3g} s after contact: the fit uses the penetration "
            "the record shows, so d1 and k are less certain than from a whole record (their errors say by how much)"
        )
    if record.dropped:
        out.append(f"{record.dropped} row(s) with NaN or infinite values were dropped")
    if not record.regular:
        out.append("irregular sampling: the fits use the sample times as given")
    return out
