"""What :func:`~touchdown.workflows.invert.inversion.invert` returns: the fitted d1 and k, the grain strength they
imply, the contact found, the record's noise and goodness of fit, and the warnings, with its report."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..common.reporting import Reported
from ..common.scene import Scene
from .contact import Contact, FreeFall
from .fitting import Bootstrap, Fit
from .goodness import Goodness
from .identifiability import DepthDragSignal
from .noise import Noise
from .rebound import Rebound
from .strength import StrengthEstimate
from .telemetry import Record


@dataclass(frozen=True, repr=False)
class Inversion(Reported):
    """Fitted d1 and k, the grain strength they imply, the contact found, and warnings. ``fit`` and ``contact`` are
    None when the record's noise hides the contact (regime unidentifiable, with the signal and noise in the
    reason)."""

    fit: Fit | None  #: the fitted d1 and k with their covariance (None: the noise hides the contact)
    method_reason: str  #: which fit was used (closed form or ODE) and why
    contact: Contact | None  #: the contact and stop found in the record (None: not found)
    strength: StrengthEstimate  #: the grain strength Y_g [Pa] with its interval and regime
    d1_consistency: float | None  #: (mu rho_g) implied by the fitted d1 over the regolith's, with the model's d1 factor (1: consistent)
    record: Record  #: the record that was read
    warnings: tuple[str, ...]  #: what the reader must know before using the strength
    scene: Scene  #: the probe, gravity and regolith the record was inverted with
    accelerometer: bool = False  #: the record is accelerometer readings (a - g)
    bootstrap: Bootstrap | None = None  #: the strength's residual-bootstrap interval, when asked
    free_fall: FreeFall | None = None  #: the free fall before contact, where the record has one
    terms: dict = field(default_factory=dict)  #: the law's known extra terms (kernel keywords), subtracted in the fit
    model: str = ""  #: the model's label with its gravity option: what the strength means depends on it
    depth_drag: DepthDragSignal | None = None  #: how far the depth drag stands out of the record's noise
    noise: Noise | None = None  #: the record's noise, and where it was measured
    goodness: Goodness | None = None  #: whether the law describes the record (its residual against the noise)
    rebound: Rebound | None = None  #: a rebound after the stop, cut from the fit (its exit speed and e_n)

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
            "bulk_strength": None if "bulk" not in self.terms else {"value": self.terms["bulk"].strength, "unit": "Pa"},
            "fit": self.fit.to_dict(),
            "depth_drag_signal": None if self.depth_drag is None else self.depth_drag.to_dict(unit),
            "dropped_rows": self.record.dropped,
            "free_fall_acceleration": None if self.free_fall is None else self.free_fall.to_dict(),
            "noise": None if self.noise is None else self.noise.to_dict(unit),
            "goodness_of_fit": None if self.goodness is None else self.goodness.to_dict(),
            "rebound": None if self.rebound is None else self.rebound.to_dict(),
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

    def headline(self) -> str:
        """The report's first line with the grain strength found (its median and 95 % interval, or its bound)."""
        first, y = self.report().splitlines()[0].strip(), self.strength
        if y.median is not None and y.low95 is not None and y.high95 is not None:
            return f"{first}: Y_g {y.median:.3g} Pa (95 %: {y.low95:.3g}-{y.high95:.3g}), {y.regime}"
        if y.lower_bound is not None:
            return f"{first}: Y_g above {y.lower_bound:.3g} Pa (95 %), {y.regime}"
        return f"{first}: no strength ({y.regime})"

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
            + (f" (p_b = {self.terms['bulk'].strength:.4g} Pa subtracted before the fit)" if "bulk" in self.terms else ""),
            f"  d1                 {f.d1:.4g} +- {f.d1_stderr:.2g} m",
            f"  k                  {f.k:.4g} +- {f.k_stderr:.2g} kg/s2 (correlation {f.correlation:+.2f})",
            f"  fit rms            {f.rms:.3g} (record units, SI) over {f.samples} samples after contact",
        ]
        if self.noise is not None:
            lines.append(f"  noise              {self.noise.sigma:.3g} (record units, SI) from {self.noise.source}")
        if self.goodness is not None:
            lines.append(f"  goodness of fit    {self.goodness.describe()}")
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
            sharp = f" (84 %: >= {s.low68:.3g} Pa)" if s.low68 is not None else ""
            lines.append(f"  grain strength     >= {s.lower_bound:.3g} Pa at 95 %{sharp} [rigid: {s.reason}]")
        else:
            lines.append(f"  grain strength     unidentifiable: {s.reason}")
        if self.d1_consistency is not None:
            lines.append(f"  d1 consistency     mu rho_g implied by d1 / catalogue value = {self.d1_consistency:.3g}")
        if self.rebound is not None:
            lines.append(f"  rebound            {self.rebound.note()}")
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)
