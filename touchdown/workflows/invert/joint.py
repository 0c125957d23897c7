"""One grain strength from several records of one regolith (issue 14, section 4): the contacts of a bouncing
lander, or repeated laboratory drops at different speeds.

Each record is fitted alone for its d1 and k. In the fracture regime each k gives a grain strength,

    ln Y_g,i = ln(p_ref rho_p v_i^2) - ln(k_i / (C k_s,i)) / alpha,

where C, alpha (the model) and k_s,i (through mu, rho_g and g: the regolith and the body) are shared by every
record. Their uncertainties are therefore drawn once per Monte Carlo draw for all records, and only each record's
measurement error of ln k_i, sigma_i / alpha in ln Y_g, is independent. Per draw the records are combined by inverse
variance, and the posterior of ln Y_g is the mixture over draws. The records' agreement depends on alpha alone (C,
mu, rho_g and g shift every record's ln Y_g alike), so alpha is drawn from its posterior, its prior times the
likelihood of the agreement exp(-chi^2/2) on a grid: records at several speeds constrain alpha, as k grows as
v^(2 alpha).

A record whose ln Y_g is more than INCONSISTENT_SIGMAS from the others' combination is inconsistent with one
regolith: it is reported and left out, not averaged in. Its distance counts its own error and theirs in quadrature,
under the shared constants with which the records agree best, so that a trend with speed that a shared alpha
absorbs is no inconsistency. A record in the rigid regime, which bounds the strength only from below, is left out
too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...exceptions import InputError
from ...kernels import scaling
from ...physics.constants import ModelConstants
from ..common.montecarlo import check_draws
from ..common.reporting import Reported
from ..common.scene import Scene
from .inversion import invert
from .result import Inversion
from .strength import UNRESOLVED_SHARE, StrengthEstimate, nominal_rigid_depth_drag, shared_draws

#: A record this many combined sigmas from the others is inconsistent with one regolith.
INCONSISTENT_SIGMAS = 3.0
#: The grid of alpha's posterior: this many points over this many prior sigmas either side.
ALPHA_GRID = 4001
ALPHA_SIGMAS = 8.0


@dataclass(frozen=True)
class RecordShare:
    """One record's part in a joint estimate: its contact speed [m/s], k [kg/s2] and standard error, its own Y_g
    [Pa] at the nominal constants, how far it lies from the others (z, in combined sigmas), and whether it was used
    (else why not)."""

    contact_speed: float
    k: float
    k_stderr: float
    grain_strength: float | None
    z: float | None
    used: bool
    reason: str = ""

    def to_dict(self) -> dict:
        return {
            "contact_speed": {"value": self.contact_speed, "unit": "m / s"},
            "k": {"value": self.k, "unit": "kg / s2", "stderr": self.k_stderr},
            "grain_strength": None if self.grain_strength is None else {"value": self.grain_strength, "unit": "Pa"},
            "z": self.z,
            "used": self.used,
            "reason": self.reason,
        }


@dataclass(frozen=True)
class JointStrength(StrengthEstimate):
    """The grain strength of the records together, as one record's is given (:class:`StrengthEstimate`: median and
    68/95 % intervals [Pa] in the fracture regime, or the reason there is none), and each record's share
    (``records``)."""

    records: tuple[RecordShare, ...] = ()

    def to_dict(self) -> dict:
        return {
            "regime": self.regime,
            "median": self.median,
            "low68": self.low68,
            "high68": self.high68,
            "low95": self.low95,
            "high95": self.high95,
            "unit": "Pa",
            "reason": self.reason or "",
            "records": [r.to_dict() for r in self.records],
        }


def joint_strength(
    scene: Scene,
    model: ModelConstants,
    contact_speeds,
    ks,
    k_stderrs,
    samples: int = 4000,
    seed: int | None = None,
) -> JointStrength:
    """The grain strength shared by records of ``scene``'s probe, body and regolith with these contact speeds [m/s]
    and fitted k +- k_stderr [kg/s2] (see the module docstring)."""
    check_draws(samples, seed)
    speeds, ks, errors = (np.asarray(a, float) for a in (contact_speeds, ks, k_stderrs))
    if not (speeds.size == ks.size == errors.size) or speeds.size < 2:
        raise InputError("a joint strength needs at least two records, each with a contact speed, k and its error")
    if scene.friction is None or scene.bulk_density is None:
        raise InputError("a joint strength needs the regolith's friction and bulk density")
    rng = np.random.default_rng(seed)
    ks_draws, coefficient, exponent, plateau = shared_draws(rng, scene, model, samples)
    rho_p = float(scaling.equivalent_density(scene.mass, scene.diameter))
    nominal_ks = nominal_rigid_depth_drag(scene, model)
    pressure = model.reference_pressure.value * rho_p * speeds**2
    r0 = model.rigid_ratio.value
    resolved = (ks > 0) & np.isfinite(ks) & (errors <= UNRESOLVED_SHARE * ks)
    fractured = resolved & (ks / nominal_ks > r0)
    safe_k = np.where(resolved, ks, 1.0)
    # each record's ln Y_g in each draw of the shared constants, and its measurement variance there
    ratio = safe_k[None, :] / ks_draws[:, None]
    ln_y = np.log(pressure)[None, :] - np.log(ratio / coefficient[:, None]) / exponent[:, None]
    var = (errors / safe_k)[None, :] ** 2 / exponent[:, None] ** 2
    c0, a0 = model.strength_coefficient.value, model.strength_exponent.value
    nominal_ln_y = np.log(pressure) - np.log(safe_k / (c0 * nominal_ks)) / a0
    used = fractured.copy()
    z = np.full(speeds.size, np.nan)
    for _ in range(speeds.size):  # leave out the worst inconsistent record, then look again
        if used.sum() < 2:
            break
        # judge at the shared constants under which the records in use agree best (a trend with speed that a
        # shared alpha absorbs is no inconsistency)
        w = 1 / var[:, used]
        mean = np.sum(w * ln_y[:, used], axis=1) / w.sum(axis=1)
        best = int(np.argmin(np.sum(w * (ln_y[:, used] - mean[:, None]) ** 2, axis=1)))
        for i in np.flatnonzero(fractured):
            others = used & (np.arange(speeds.size) != i)
            if not others.any():
                continue
            wo = 1 / var[best, others]
            centre, spread = np.sum(wo * ln_y[best, others]) / wo.sum(), 1 / wo.sum()
            z[i] = (ln_y[best, i] - centre) / math.sqrt(var[best, i] + spread)
        candidates = np.flatnonzero(used & (np.abs(np.nan_to_num(z)) > INCONSISTENT_SIGMAS))
        if candidates.size == 0:
            break
        used[candidates[np.argmax(np.abs(z[candidates]))]] = False

    def share(i):
        if not resolved[i]:
            reason = f"k = {ks[i]:.3g} +- {errors[i]:.2g} kg/s2 is not resolved"
        elif not fractured[i]:
            reason = f"rigid regime (k/k_s = {ks[i] / nominal_ks:.3g}): a lower bound only"
        elif not used[i]:
            reason = f"inconsistent with the others: {z[i]:+.2g} sigma from their combination"
        else:
            reason = ""
        strength = float(math.exp(nominal_ln_y[i])) if fractured[i] else None
        return RecordShare(float(speeds[i]), float(ks[i]), float(errors[i]), strength,
                           None if not np.isfinite(z[i]) else float(z[i]), bool(used[i]), reason)

    records = tuple(share(i) for i in range(speeds.size))
    if used.sum() == 0:
        return JointStrength("unidentifiable", records=records,
                             reason="no record gives a grain strength (none is resolved in the fracture regime)")
    chosen = np.flatnonzero(used)
    ratio = ratio[:, chosen]
    # The records' agreement depends on alpha alone: C, mu, rho_g and g shift every record's ln Y_g alike. So alpha
    # is drawn from its posterior (prior x likelihood of the agreement, exp(-chi^2/2), on a grid), the others from
    # their priors: records at several speeds constrain alpha (k grows as v^(2 alpha))
    a0, a_sigma = model.strength_exponent.value, model.strength_exponent.sigma
    # ln Y_g,i(alpha) = ln p_i - ln(k_i / (C k_s)) / alpha: the common ln(C k_s) / alpha leaves chi^2 unchanged
    ln_p, ln_ratio = np.log(pressure[chosen]), np.log(ks[chosen] / nominal_ks)
    measured = errors[chosen] / ks[chosen]
    if a_sigma > 0 and chosen.size > 1:
        grid = a0 + a_sigma * np.linspace(-ALPHA_SIGMAS, ALPHA_SIGMAS, ALPHA_GRID)
        grid = grid[grid > 0]
        y = ln_p[None, :] - ln_ratio[None, :] / grid[:, None]
        w = grid[:, None] ** 2 / measured[None, :] ** 2
        centre = np.sum(w * y, axis=1) / w.sum(axis=1)
        chi2 = np.sum(w * (y - centre[:, None]) ** 2, axis=1)
        # the records' likelihood of alpha, ln Y_g integrated out under a flat prior: exp(-chi^2/2) / sqrt(sum w)
        likelihood = -0.5 * (chi2 - chi2.min()) - 0.5 * np.log(w.sum(axis=1))
        log_density = -0.5 * ((grid - a0) / a_sigma) ** 2 + likelihood
        density = np.exp(log_density - log_density.max())
        cumulative = np.cumsum(density)
        exponent = np.interp(rng.uniform(0, cumulative[-1], samples), cumulative, grid)
    # per draw: each used record's ln Y_g under the shared constants, combined by inverse variance
    ln_y = np.log(pressure[chosen])[None, :] - np.log(ratio / coefficient[:, None]) / exponent[:, None]
    weights = exponent[:, None] ** 2 / measured[None, :] ** 2
    mean = np.sum(weights * ln_y, axis=1) / weights.sum(axis=1)
    spread = np.sqrt(1 / weights.sum(axis=1))
    posterior = mean + spread * rng.standard_normal(samples)
    rigid = np.mean(ratio <= plateau[:, None], axis=1) >= 0.5  # draws where most records read rigid
    if rigid.mean() >= 0.5:
        return JointStrength("rigid", records=records,
                             reason="in most draws of the model the records read as rigid grains: a lower bound only")
    posterior = posterior[~rigid]  # those give no fracture strength
    levels = np.exp(np.percentile(posterior, [2.5, 16, 50, 84, 97.5]))
    return JointStrength("fracture", median=float(levels[2]), low68=float(levels[1]), high68=float(levels[3]),
                         low95=float(levels[0]), high95=float(levels[4]), records=records)


@dataclass(frozen=True, repr=False)
class JointInversion(Reported):
    """Several records of one regolith: each record's own inversion, and the grain strength they give together."""

    inversions: tuple[Inversion, ...]  #: each record's own inversion
    strength: JointStrength  #: the combined grain strength with its interval and the scatter between records

    def to_dict(self) -> dict:
        return {"joint": self.strength.to_dict(), "records": [inversion.to_dict() for inversion in self.inversions]}

    def report(self) -> str:
        s = self.strength
        lines = [f"touchdown joint inversion of {len(self.inversions)} records of one regolith"]
        for inversion, share in zip(self.inversions, s.records, strict=True):
            alone = "-" if share.grain_strength is None else f"{share.grain_strength:.3g} Pa"
            status = "used" if share.used else f"left out: {share.reason}"
            lines.append(
                f"  {inversion.record.source}: v0 {share.contact_speed:.4g} m/s, k {share.k:.4g} +- "
                f"{share.k_stderr:.2g} kg/s2, Y_g alone {alone} ({status})"
            )
        if s.regime == "fracture":
            lines.append(
                f"  grain strength     {s.median:.3g} Pa (68 %: {s.low68:.3g}-{s.high68:.3g}; 95 %: "
                f"{s.low95:.3g}-{s.high95:.3g}) [fracture, {sum(r.used for r in s.records)} records]"
            )
        else:
            lines.append(f"  grain strength     {s.regime}: {s.reason}")
        return "\n".join(lines)


def invert_joint(
    records,
    scene: Scene,
    model: ModelConstants,
    impact_speeds=None,
    samples: int = 4000,
    seed: int | None = None,
    **options,
) -> JointInversion:
    """Invert each of ``records`` (sharing ``scene``'s probe, body and regolith; ``impact_speeds`` one per record, or
    None to detect them) with :func:`invert` and ``options``, and combine them into one grain strength
    (:func:`~touchdown.workflows.invert.joint.joint_strength`)."""
    records = list(records)
    for i, first in enumerate(records):  # one record counted twice would narrow the interval it does not narrow
        for second in records[i + 1 :]:
            if np.array_equal(first.time, second.time) and np.array_equal(first.values, second.values):
                raise InputError(f"{second.source} is the same record as {first.source}: give each record once")
    speeds = list(impact_speeds) if impact_speeds is not None else [None] * len(records)
    if len(speeds) != len(records):
        raise InputError(f"give one impact speed per record ({len(records)}), or one for all; got {len(speeds)}")
    inversions = tuple(
        invert(record, scene, model, impact_speed=speed, samples=samples, seed=seed, **options)
        for record, speed in zip(records, speeds, strict=True)
    )
    fitted = [inversion for inversion in inversions if inversion.fit is not None]
    if len(fitted) < len(inversions):
        hidden = [inversion.record.source for inversion in inversions if inversion.fit is None]
        raise InputError(f"no fit of {', '.join(hidden)}: its noise hides the contact; leave it out of the joint fit")
    k_errors = [max(i.fit.k_stderr, i.bootstrap.k_stderr if i.bootstrap else 0.0) for i in fitted]
    strength = joint_strength(
        scene,
        model,
        [i.contact.speed for i in fitted],
        [i.fit.k for i in fitted],
        k_errors,
        samples=samples,
        seed=seed,
    )
    return JointInversion(inversions, strength)
