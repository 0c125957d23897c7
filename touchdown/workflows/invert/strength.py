"""Grain strength from a fitted depth-drag coefficient k: the inverse of k/k_s = max(R, C Pi'^-alpha).

Pi' = (k / (k_s C))^(-1/alpha) and Y_g = Pi' p_ref rho_p v0^2 in the fracture regime (k/k_s above the plateau R).
Uncertainty is propagated by a seeded Monte Carlo over k (normal, its standard error), the regolith's friction and
bulk density (its catalogue spreads), the body's gravity range, and C, alpha and R (their spreads). When k/k_s is not
above the plateau (rigid grains), the data only bound Y_g from below, at the crossover; when k is not resolved, the
estimate is "unidentifiable" and no number is given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...exceptions import InputError
from ...kernels import scaling
from ...physics.constants import ModelConstants
from ...physics.drag import rigid_depth_drag
from ..common.montecarlo import SHARED_CONSTANTS, draw, scene_draws
from ..common.resolve import Spread
from ..common.scene import Scene

#: k is unresolved when its standard error exceeds this share of it (the interval would span zero at 2 sigma).
UNRESOLVED_SHARE = 0.5
#: A strength interval is given only when fewer than this share of the draws fall in the rigid regime.
RIGID_DRAW_LIMIT = 0.025
#: From this share of rigid draws on, the record does not show fracture (k/k_s is within about one sigma of the
#: plateau R) and only a lower bound is given. A rigid record sits on the plateau itself, where about half of the
#: draws are rigid; deciding on the nominal k/k_s alone would flip with the last digit of the fit.
RIGID_EVIDENCE_SHARE = 0.16


@dataclass(frozen=True)
class StrengthEstimate:
    """Y_g [Pa]: median and 68/95 % intervals (fracture), a lower bound (rigid: one-sided 95 %, and in ``low68`` the
    one-sided 84 % bound), or a reason (unidentifiable)."""

    regime: str
    median: float | None = None
    low68: float | None = None
    high68: float | None = None
    low95: float | None = None
    high95: float | None = None
    lower_bound: float | None = None
    reason: str | None = None
    rigid_share: float = 0.0

    def to_dict(self) -> dict:
        if self.regime == "unidentifiable":
            return {"regime": self.regime, "reason": self.reason}
        if self.regime == "rigid":
            return {"regime": self.regime, "lower_bound": self.lower_bound, "lower_bound_84": self.low68, "unit": "Pa",
                    "reason": self.reason}
        return {
            "regime": self.regime,
            "median": self.median,
            "low68": self.low68,
            "high68": self.high68,
            "low95": self.low95,
            "high95": self.high95,
            "unit": "Pa",
            "rigid_share": self.rigid_share,
        }


def shared_draws(rng: np.random.Generator, scene: Scene, model: ModelConstants, samples: int):
    """Draws of what every record of ``scene`` shares: k_s [kg/s2] (from the regolith's friction and bulk density
    and the body's gravity, each within its spread, with the model's gravity scaling) and the model's C, alpha and
    R (within their sigmas). The gravity exponent is drawn last when it has a spread, and last of all the law's own
    scatter at a real bed (``depth_drag_scatter``, a factor e^delta on k_s with delta ~ N(0, sigma), sigma itself drawn
    within its error). Returns (k_s, C, alpha, R)."""
    shared = SHARED_CONSTANTS[:3]
    drawn = scene_draws(rng, scene.values(), scene.spreads, model, samples,
                        inputs=("friction", "bulk_density", "gravity"), constants=shared)
    friction, bulk_density, gravity = (drawn.pop(name) for name in ("friction", "bulk_density", "gravity"))
    coefficient, exponent, plateau = (drawn.pop(name) for name in shared)
    law = drawn  # a spread of the gravity scaling widens the strength (drawn last)
    rho_p = float(scaling.equivalent_density(scene.mass, scene.diameter))
    ks = rigid_depth_drag(model, friction, bulk_density, rho_p, scene.mass, gravity, scene.diameter,
                          scene.contact_speed, **law)
    scatter = model.depth_drag_scatter
    if scatter.value > 0:  # the law's own scatter at a real bed (docs/model.md): k/k_s off the law by e^delta
        width = np.abs(draw(rng, scatter.value, Spread(sigma=scatter.sigma), samples))
        ks = ks * np.exp(width * rng.standard_normal(samples))
    return ks, coefficient, exponent, plateau


def nominal_rigid_depth_drag(scene: Scene, model: ModelConstants) -> float:
    """k_s [kg/s2] of ``scene`` (its regolith, probe, gravity and speed) under the model's law, at the nominal
    values."""
    rho_p = scaling.equivalent_density(scene.mass, scene.diameter)
    return float(rigid_depth_drag(model, scene.friction, scene.bulk_density, rho_p, scene.mass, scene.gravity,
                                  scene.diameter, scene.contact_speed))


def invert_strength(
    scene: Scene, model: ModelConstants, k: float, k_stderr: float, samples: int = 4000, seed: int | None = None
) -> StrengthEstimate:
    """Grain strength implied by ``k`` [kg/s2] +- ``k_stderr`` for the probe, gravity, speed and regolith of ``scene``.

    The scene needs friction and bulk density (its regolith); its grain strength, if any, is ignored.
    """
    if scene.friction is None or scene.bulk_density is None:
        raise InputError("strength inversion needs the regolith's friction and bulk density")
    if not np.isfinite(k) or np.isnan(k_stderr) or k_stderr < 0:
        raise InputError(f"k must be finite and its standard error >= 0 (got {k} +- {k_stderr})")
    if k <= 0 or k_stderr > UNRESOLVED_SHARE * k:  # an infinite error (a direction the data do not constrain) too
        return StrengthEstimate(
            "unidentifiable",
            reason=f"the depth drag is not resolved by the data: k = {k:.3g} +- {k_stderr:.2g} kg/s2 "
            f"(needs a standard error below {UNRESOLVED_SHARE:.0%} of k)",
        )
    if scene.contact_speed == 0:
        return StrengthEstimate("unidentifiable", reason="no impact pressure at zero contact speed")
    rng = np.random.default_rng(seed)
    k_draws = draw(rng, k, Spread(sigma=k_stderr), samples)
    ks, coefficient, exponent, plateau = shared_draws(rng, scene, model, samples)
    rho_p = float(scaling.equivalent_density(scene.mass, scene.diameter))
    ratio = k_draws / ks
    pressure = model.reference_pressure.value * rho_p * scene.contact_speed**2
    crossover = (coefficient / plateau) ** (1 / exponent) * pressure  # Y_g where the law meets the plateau
    rigid = ratio <= plateau
    rigid_share = float(rigid.mean())
    nominal_ks = float(nominal_rigid_depth_drag(scene, model))
    with np.errstate(divide="ignore", over="ignore"):
        fractured = (ratio / coefficient) ** (-1 / exponent) * pressure
    if rigid_share >= RIGID_EVIDENCE_SHARE or k / nominal_ks <= model.rigid_ratio.value:
        # each draw's smallest Y_g: its crossover if rigid (Y_g >= crossover), its strength if not
        least = np.where(rigid, crossover, np.minimum(fractured, crossover))
        bound95, bound84 = np.percentile(least, [5, 16])
        return StrengthEstimate(
            "rigid",
            lower_bound=float(bound95),
            low68=float(bound84),  # the one-sided 84 % bound: with the 95 % one, how sharp the bound is
            rigid_share=rigid_share,
            reason=f"k/k_s = {k / nominal_ks:.3g} is not clearly above the rigid plateau R = "
            f"{model.rigid_ratio.value:g} ({rigid_share:.0%} of the draws are rigid): the record does not show "
            "fracture, so only a lower bound (5th percentile over the draws) follows",
        )
    strength = np.where(rigid, np.inf, fractured)
    levels = np.percentile(strength, [2.5, 16, 50, 84, 97.5])
    finite = [float(v) if np.isfinite(v) else None for v in levels]
    return StrengthEstimate(
        "fracture",
        median=finite[2],
        low68=finite[1],
        high68=finite[3],
        low95=finite[0],
        high95=finite[4] if rigid_share < RIGID_DRAW_LIMIT else None,
        rigid_share=rigid_share,
    )
