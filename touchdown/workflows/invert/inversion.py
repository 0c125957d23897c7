"""Telemetry inversion: a recorded touchdown -> d1, k -> grain strength, with the uncertainty the data allow."""

from __future__ import annotations

from dataclasses import dataclass, replace

import astropy.units as u
import numpy as np

from ...exceptions import HiddenSignal, InputError
from ...kernels import scaling
from ...physics.constants import ModelConstants
from ...physics.validation import check_representable, to_si
from ..common.montecarlo import check_draws
from ..common.scene import Scene
from .contact import Contact, FreeFall, detect_contact, free_fall
from .fitting import FITTERS, METHODS, Bootstrap, Fit, residual_bootstrap
from .identifiability import DepthDragSignal, depth_drag_signal
from .instrument import correct, specific_force
from .strength import StrengthEstimate, invert_strength
from .telemetry import Record

#: The free fall before contact disagrees with the given gravity beyond this many standard errors, and this share.
FREE_FALL_SIGMAS = 4.0
#: Fewest residual-bootstrap refits that estimate a standard error.
MIN_BOOTSTRAP = 20
FREE_FALL_RTOL = 0.02

#: Why ``--method auto`` picks what it picks.
AUTO = {
    "depth": (
        "trajectory",
        "a camera track: depth is fitted against time directly, so pixel noise is never differentiated",
    ),
    "velocity": ("trajectory", "a velocity record: fitted against time directly, without differentiating it"),
    "acceleration": (
        "linear",
        "an acceleration record: a is measured, v and z follow by integration from the "
        "contact speed, and the equation of motion is linear in 1/d1 and k/m",
    ),
}


@dataclass(frozen=True)
class Inversion:
    """Fitted d1 and k, the grain strength they imply, the contact found, and warnings. ``fit`` and ``contact`` are
    None when the record's noise hides the contact (regime unidentifiable, with the signal and noise in the
    reason)."""

    fit: Fit | None
    method_reason: str
    contact: Contact | None
    strength: StrengthEstimate
    d1_consistency: float | None  # (mu rho_g) implied by d1 over the regolith's, with the model's d1 factor
    record: Record
    warnings: tuple[str, ...]
    scene: Scene
    accelerometer: bool = False
    bootstrap: Bootstrap | None = None
    free_fall: FreeFall | None = None
    bulk: tuple[float, float] | None = None  # (p_b [Pa], D [m]) of the bulk-strength model, subtracted in the fit
    model: str = ""  # the model's label, with its gravity option: what the strength means depends on it
    depth_drag: DepthDragSignal | None = None  # how far the depth drag stands out of the record's noise

    def to_dict(self) -> dict:
        unit = {"depth": "m", "velocity": "m / s", "acceleration": "m / s2"}[self.record.quantity]
        if self.fit is None:
            return {
                "regime": self.strength.regime,
                "grain_strength": {"reason": self.strength.reason},
                "d1": None,
                "k": None,
                "model": self.model,
                "warnings": list(self.warnings),
            }
        out = {
            "d1": {"value": self.fit.d1, "unit": "m", "stderr": self.fit.d1_stderr},
            "k": {"value": self.fit.k, "unit": "kg / s2", "stderr": self.fit.k_stderr},
            "d1_k_correlation": self.fit.correlation,
            "regime": self.strength.regime,
            "grain_strength": self.strength.to_dict(),
            "method": self.fit.method,
            "method_reason": self.method_reason,
            "fit_rms": {"value": self.fit.rms, "unit": unit},
            "samples": self.fit.samples,
            "contact": self.contact.to_dict(),
            "d1_consistency": self.d1_consistency,
            "model": self.model,
            "bulk_strength": None if self.bulk is None else {"value": self.bulk[0], "unit": "Pa"},
            "fit": self.fit.to_dict(),
            "depth_drag_signal": None if self.depth_drag is None else self.depth_drag.to_dict(unit),
            "dropped_rows": self.record.dropped,
            "free_fall_acceleration": None if self.free_fall is None else self.free_fall.to_dict(),
            "warnings": list(self.warnings),
        }
        out["grain_strength"].pop("regime", None)
        if self.bootstrap is not None:
            b = self.bootstrap
            out["bootstrap"] = {
                "d1_stderr": b.d1_stderr,
                "k_stderr": b.k_stderr,
                "correlation": b.correlation,
                "resamples": b.resamples,
            }
        return out

    def report(self) -> str:
        f, s = self.fit, self.strength
        if f is None:
            return "\n".join(
                [
                    f"touchdown inversion of {self.record.source} ({self.record.quantity}, {self.record.time.size} samples)",
                    f"  model              {self.model}",
                    f"  grain strength     unidentifiable: {s.reason}",
                    *(f"  warning: {w}" for w in self.warnings),
                ]
            )
        lines = [
            f"touchdown inversion of {self.record.source} ({self.record.quantity}, {self.record.time.size} samples)",
            f"  contact            t = {self.contact.time:.6g} s, v0 = {self.contact.speed:.4g} m/s ({self.contact.how})",
            f"  stop               t = {self.contact.stop_time:.6g} s ({self.contact.stop_how})",
            f"  method             {f.method}: {self.method_reason}",
            f"  model              {self.model}"
            + (f" (p_b = {self.bulk[0]:.4g} Pa subtracted before the fit)" if self.bulk is not None else ""),
            f"  d1                 {f.d1:.4g} +- {f.d1_stderr:.2g} m",
            f"  k                  {f.k:.4g} +- {f.k_stderr:.2g} kg/s2 (correlation {f.correlation:+.2f})",
            f"  fit rms            {f.rms:.3g} (record units, SI) over {f.samples} samples",
        ]
        if self.depth_drag is not None:
            lines.append(f"  depth drag         {self.depth_drag.describe()}")
        if self.bootstrap is not None:
            b = self.bootstrap
            lines.append(
                f"  residual bootstrap d1 +- {b.d1_stderr:.2g} m, k +- {b.k_stderr:.2g} kg/s2, correlation "
                f"{b.correlation:+.2f} ({b.resamples} refits)"
            )
        if s.regime == "fracture":

            def bound(value):
                return "unbounded" if value is None else f"{value:.3g}"

            lines.append(
                f"  grain strength     {s.median:.3g} Pa (68 %: {s.low68:.3g}-{bound(s.high68)}; 95 %: "
                f"{s.low95:.3g}-{bound(s.high95)}) [fracture]"
            )
        elif s.regime == "rigid":
            lines.append(f"  grain strength     >= {s.lower_bound:.3g} Pa [rigid: {s.reason}]")
        else:
            lines.append(f"  grain strength     unidentifiable: {s.reason}")
        if self.d1_consistency is not None:
            lines.append(f"  d1 consistency     mu rho_g implied by d1 / catalogue value = {self.d1_consistency:.3g}")
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)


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
) -> Inversion:
    """Fit ``record`` for d1 and k with ``method`` and invert k for the grain strength of the scene's regolith.

    The scene supplies the probe (mass, diameter), gravity and the regolith's friction and bulk density (with their
    spreads); its contact speed is replaced by the one found in the record (or ``impact_speed``). With
    ``bootstrap`` > 0 the standard errors are also estimated by a residual bootstrap, and the larger of the two
    standard errors of k enters the strength.
    """
    if method != "auto" and method not in METHODS:
        raise InputError(f"method must be auto or one of {', '.join(METHODS)}, got '{method}'")
    check_draws(samples)
    if 0 < bootstrap < MIN_BOOTSTRAP:
        raise InputError(
            f"bootstrap = {bootstrap} refits cannot estimate a standard error: give at least {MIN_BOOTSTRAP}, or 0"
        )
    if accelerometer and record.quantity != "acceleration":
        raise InputError("`accelerometer` applies to acceleration records only")
    notes = list(record.notes)
    checked = True
    if record.quantity == "acceleration":
        if impact_speed is None:
            raise InputError(f"{record.source}: an acceleration record needs `impact_speed` (the speed at contact)")
        accelerometer, note = specific_force(record, scene.gravity, accelerometer)
        notes += [note] if note else []
        masked, corrections = correct(record)
        notes += list(corrections.notes)
        checked = corrections.clipped == 0
        if not checked and impact_time is None:  # the contact from the whole record: the first samples may be clipped
            impact_time = detect_contact(record, scene.gravity, accelerometer, None, impact_speed, False).time
        record = masked
    else:
        accelerometer = False
    if impact_time is not None and not record.time[0] <= impact_time <= record.time[-1]:
        raise InputError(
            f"impact_time = {impact_time:g} s is not within the record ({record.time[0]:g} to {record.time[-1]:g} s)"
        )
    if impact_speed is not None:
        to_si("impact_speed", impact_speed, u.m / u.s)  # > 0: the probe moves at contact
        check_representable("contact_speed", impact_speed)
    try:
        contact = detect_contact(record, scene.gravity, accelerometer, impact_time, impact_speed, checked)
    except HiddenSignal as hidden:
        if impact_speed is None and impact_time is None:
            raise
        # a readable record, the contact given in part: what it shows is that the noise hides the motion
        reason = f"{hidden} (the contact speed or time was given)"
        return Inversion(None, "", None, StrengthEstimate("unidentifiable", reason=reason), None, record,
                         tuple(notes), scene, bool(accelerometer), model=model.label)
    if contact.bias or contact.drift:  # the sensor's zero, found at the rest after the stop
        record = replace(record, values=record.values - contact.zero(record.time))
    if method == "auto":
        method, reason = AUTO[record.quantity]
    else:
        reason = "chosen (method)"
    bulk = None
    if model.bulk_resistance:
        if scene.bulk_strength is None:
            raise InputError(
                "the bulk-strength gravity model needs the regolith's `bulk_strength` (p_b): the catalogue has none "
                "for this regolith; give it"
            )
        bulk = (scene.bulk_strength, scene.diameter)
    fit = FITTERS[method](record, contact, scene.mass, scene.gravity, accelerometer, bulk)
    warnings = notes
    fall = free_fall(record, contact.time, accelerometer)
    if fall is not None and abs(fall.acceleration - scene.gravity) > max(
        FREE_FALL_SIGMAS * fall.stderr, FREE_FALL_RTOL * scene.gravity
    ):
        warnings.append(
            f"the record falls at {fall.acceleration:.4g} +- {fall.stderr:.2g} m/s2 before contact, but the gravity "
            f"given is {scene.gravity:.4g} m/s2: check the body or gravity (and whether the record is an accelerometer's); the strength "
            "scales with the gravity assumed"
        )
    if not contact.stopped:
        warnings.append(
            f"{contact.stop_how}, {contact.stop_time - contact.time:.3g} s after contact: the fit uses the penetration "
            "the record shows, so d1 and k are less certain than from a whole record (their errors say by how much)"
        )
    if record.dropped:
        warnings.append(f"{record.dropped} row(s) with NaN or infinite values were dropped")
    if not record.regular:
        warnings.append("irregular sampling: the fits use the sample times as given")
    scene = replace(scene, contact_speed=contact.speed)
    resampled = None
    k_stderr = fit.k_stderr
    if bootstrap > 0:
        resampled = residual_bootstrap(
            record, contact, fit, scene.mass, scene.gravity, accelerometer, bootstrap, seed, bulk
        )
        k_stderr = max(k_stderr, resampled.k_stderr)
    strength = invert_strength(scene, model, fit.k, k_stderr, samples=samples, seed=seed)
    signal = depth_drag_signal(record, contact, scene.mass, scene.gravity, accelerometer, fit, bulk)
    if strength.regime == "unidentifiable" and signal is not None:
        strength = replace(strength, reason=f"{strength.reason}; {signal.describe()}")
    consistency = None
    if fit.d1 > 0 and scene.friction is not None:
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
    if not np.isfinite(fit.k) or fit.k <= 0:
        warnings.append("the fitted k is not positive: the depth drag is not resolved")
    return Inversion(
        fit,
        reason,
        contact,
        strength,
        consistency,
        record,
        tuple(warnings),
        scene,
        accelerometer,
        resampled,
        fall,
        bulk,
        model.label,
        signal,
    )

