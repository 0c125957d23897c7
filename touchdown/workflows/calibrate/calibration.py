"""Recalibrate the model constants from laboratory drops in the format of catalogs/experiments/okubo2022_table2.ecsv.

The fracture law k/k_s = C Pi'^-alpha is fitted as a straight line in log-log space with errors in both variables
(effective variance: each row weighted by 1/(s_y^2 + alpha^2 s_x^2), with s_x from the errors of Y_g and v0 and s_y
from the error of k), on the rows in the fracture regime (Pi' < ``fracture_below``, 1 by default). The rigid plateau R
is the geometric mean of k/k_s over the rows beyond the crossover (C/R)^(1/alpha), found self-consistently; the d1
factor is the geometric mean of d1/d1s. Intervals come from a seeded bootstrap over rows; a leave-one-material-out
cross-validation scores the depths predicted from the grain table alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from ...exceptions import ConvergenceError, InputError
from ...kernels import penetration
from ...kernels.scaling import equivalent_density, froude_number
from ...physics.constants import ModelConstants
from ..common.reporting import Reported
from .experiments import Experiments
from .scatter import depth_drag_scatter

#: Most iterations of the self-consistent plateau row selection.
PLATEAU_MAX_ITER = 100
NAMES = ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor")


#: Fewest bootstrap resamples that give a 95 % interval (the 2.5 % tail then holds at least half a draw).
MIN_BOOTSTRAP = 20


def _rigid_parameters(data: Experiments, model: ModelConstants):
    rigid = data.drag_parameters(model)
    d1s, ks, pi_prime = rigid.d1s, rigid.ks, rigid.pi_prime
    return d1s, ks, pi_prime


def _fit_fracture(x, y, sx, sy):
    """Line y = a + b x with errors in both variables (effective variance); returns (a, b, covariance)."""
    slope0, intercept0 = np.polyfit(x, y, 1)

    def residuals(p):
        return (y - p[0] - p[1] * x) / np.sqrt(sy**2 + (p[1] * sx) ** 2 + 1e-300)

    fit = least_squares(residuals, (intercept0, slope0), xtol=1e-12, ftol=1e-12)
    if not fit.success:
        raise ConvergenceError(f"fracture-law fit did not converge: {fit.message}")
    dof = max(x.size - 2, 1)
    chi2 = float(np.sum(fit.fun**2)) / dof
    cov = np.linalg.pinv(fit.jac.T @ fit.jac) * max(chi2, 1.0)
    return fit.x[0], fit.x[1], cov


def _plateau_rows(pi_prime, ratio, coefficient, exponent):
    """Rows beyond the crossover (C/R)^(1/alpha), with R their own geometric-mean k/k_s: a discrete fixed point.

    Starting from R = 1, the row set is updated until it repeats; if it cycles, the union of the cycle is taken.
    """
    seen: list[tuple] = []
    plateau = 1.0
    for _ in range(PLATEAU_MAX_ITER):
        rows = pi_prime > (coefficient / plateau) ** (1 / exponent)
        key = tuple(np.flatnonzero(rows))
        if key in seen:
            cycle = seen[seen.index(key) :]
            union = np.zeros_like(rows)
            for member in cycle:
                union[list(member)] = True
            return union
        seen.append(key)
        plateau = float(10 ** np.mean(np.log10(ratio[rows]))) if rows.any() else 1.0
    raise ConvergenceError(f"rigid plateau rows did not settle in {PLATEAU_MAX_ITER} iterations")


def fit_constants(data: Experiments, model: ModelConstants, fracture_below: float = 1.0) -> dict[str, float]:
    """Point estimates of C, alpha, R and the d1 factor from ``data`` (see the module docstring)."""
    d1s, ks, pi_prime = _rigid_parameters(data, model)
    fitted = data.fitted
    fracture = fitted & (pi_prime < fracture_below)
    if fracture.sum() < 3:
        raise InputError(f"{data.source}: fewer than 3 fitted rows with Pi' < {fracture_below:g}: cannot fit C, alpha")
    x = np.log10(pi_prime[fracture])
    y = np.log10(data.k[fracture] / ks[fracture])
    sx = np.sqrt(
        (data.grain_strength_err[fracture] / data.grain_strength[fracture]) ** 2
        + (2 * data.contact_speed_err[fracture] / data.contact_speed[fracture]) ** 2
    ) / math.log(10)
    sy = data.k_err[fracture] / data.k[fracture] / math.log(10)
    a, b, cov = _fit_fracture(x, y, sx, sy)
    coefficient, exponent = 10**a, -b
    ratio = data.k[fitted] / ks[fitted]
    rigid = _plateau_rows(pi_prime[fitted], ratio, coefficient, exponent)
    plateau = float(10 ** np.mean(np.log10(ratio[rigid]))) if rigid.any() else 1.0
    d1_ratio = data.d1[fitted] / d1s[fitted]
    return {
        "strength_coefficient": coefficient,
        "strength_exponent": exponent,
        "rigid_ratio": plateau,
        "d1_factor": float(10 ** np.mean(np.log10(d1_ratio))),
        "_sigma_coefficient": coefficient * math.log(10) * math.sqrt(cov[0, 0]),
        "_sigma_exponent": math.sqrt(cov[1, 1]),
        "_sigma_rigid_ratio": float(np.std(ratio[rigid], ddof=1)) if rigid.sum() > 1 else float("nan"),
        "_sigma_d1_factor": float(np.std(d1_ratio, ddof=1)),
        "_fracture_rows": int(fracture.sum()),
        "_rigid_rows": int(rigid.sum()),
    }


def depth_rms(data: Experiments, model: ModelConstants, constants: dict[str, float]) -> float:
    """rms of log10(predicted/measured) z_max over the fitted rows, predicted from the grain table alone."""
    rows = data.subset(data.fitted)
    drag = rows.drag_parameters(model, **{n: constants[n] for n in NAMES})
    d1, k = drag.d1, drag.k
    z = penetration(rows.mass, d1, k, rows.gravity, rows.contact_speed).z_max
    return float(np.sqrt(np.mean(np.log10(z / rows.z_max) ** 2)))


@dataclass(frozen=True, repr=False)
class Calibration(Reported):
    """Refitted constants with their one-sigma errors and bootstrap 95 % intervals, and how well they predict."""

    source: str  #: the drop table fitted
    constants: dict[str, float]  #: the refitted constants by name (strength_coefficient C, strength_exponent alpha, rigid_ratio R, d1_factor)
    sigmas: dict[str, float]  #: their bootstrap standard deviations
    intervals: dict[str, tuple[float, float]]  #: their bootstrap 2.5-97.5 % intervals
    fracture_rows: int  #: drops fitted to the fracture branch
    rigid_rows: int  #: drops fitted to the rigid plateau
    fracture_below: float  #: the Pi' below which a drop is in the fracture branch
    in_sample_rms: float  #: rms of log10 k over the drops, at the refit constants
    cross_validated_rms: float  #: the same, each material left out of its own fit
    bootstrap: int  #: bootstrap resamples
    seed: int | None  #: seed of the resampling
    reference_pressure: float  #: [Pa] p_ref of the strength law (kept from the model)
    domain: dict = field(default_factory=dict)  #: the calibrated domain of the refit (its ranges of Pi', density ratio, speed)
    warnings: tuple[str, ...] = field(default=())  #: what the fit could not settle
    scatter: tuple[float, float] = (0.0, 0.0)  #: the law's scatter of ln k at the refit constants, and its error

    def to_dict(self) -> dict:
        return {
            "source": self.source,
            "constants": dict(self.constants),
            "sigmas": dict(self.sigmas),
            "intervals95": {k: list(v) for k, v in self.intervals.items()},
            "fracture_rows": self.fracture_rows,
            "rigid_rows": self.rigid_rows,
            "fracture_selection": f"Pi' < {self.fracture_below:g}",
            "z_max_rms_log10": self.in_sample_rms,
            "z_max_rms_log10_leave_one_material_out": self.cross_validated_rms,
            "bootstrap": self.bootstrap,
            "seed": self.seed,
            "depth_drag_scatter": {"value": self.scatter[0], "sigma": self.scatter[1]},
            "warnings": list(self.warnings),
        }

    def report(self) -> str:
        lines = [
            f"touchdown calibration from {Path(self.source).name}",  # the file; its path is in to_dict()
            f"  fracture law fitted on {self.fracture_rows} rows with Pi' < {self.fracture_below:g} "
            f"(errors in both variables); rigid plateau from {self.rigid_rows} rows beyond the crossover",
        ]
        for name in NAMES:
            lo, hi = self.intervals[name]
            lines.append(
                f"  {name:22s}{self.constants[name]:.4g} +- {self.sigmas[name]:.2g}   "
                f"(bootstrap 95 %: {lo:.4g} to {hi:.4g})"
            )
        lines.append(
            f"  {'depth_drag_scatter':22s}{self.scatter[0]:.3g} +- {self.scatter[1]:.2g}   (sigma of ln k of one "
            "record about the refit law)"
        )
        lines.append(
            f"  z_max from the grain table: rms log10 error {self.in_sample_rms:.3f} in sample, "
            f"{self.cross_validated_rms:.3f} leaving each material out"
        )
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)

    def to_toml(self) -> str:
        """A model-constants file that predict accepts with --model."""
        provenance = f"touchdown calibrate on {Path(self.source).name}"
        rows = []
        rows.append(
            f'[model]\nname = "calibrated"\ndescription = "Refit of the hierarchical drag constants by {provenance}"\n'
        )
        for name in NAMES:
            lo, hi = self.intervals[name]
            rows.append(
                f"[constants.{name}]\nvalue = {self.constants[name]!r}\nsigma = {self.sigmas[name]!r}\n"
                f'source = "{provenance}; bootstrap 95 % interval {lo:.4g}-{hi:.4g} ({self.bootstrap} draws, seed {self.seed})"\n'
            )
        rows.append(
            f"[constants.depth_drag_scatter]\nvalue = {self.scatter[0]!r}\nsigma = {self.scatter[1]!r}\n"
            f'source = "{provenance}; sigma of ln k of one record about the refit law (docs/model.md)"\n'
        )
        rows.append(
            f'[constants.reference_pressure]\nvalue = {self.reference_pressure!r}\nunit = "Pa"\n'
            "source = \"Pi' = (Y_g / p_ref) / (rho_p v0^2 / 1 Pa), as the seed paper's fit requires\"\n"
        )
        rows.append(
            "[domain]  # ranges of the calibration drops\n"
            + "".join(f"{key} = {value!r}\n" for key, value in self.domain.items())
        )
        return "\n".join(rows)


def calibrate(
    data: Experiments, model: ModelConstants, bootstrap: int = 1000, seed: int | None = 0, fracture_below: float = 1.0
) -> Calibration:
    """Fit the constants on ``data``, bootstrap them over rows, and cross-validate by material.

    ``bootstrap`` is 0 (no intervals) or at least ``MIN_BOOTSTRAP``; ``fracture_below`` a positive finite Pi'."""
    if not (np.isfinite(fracture_below) and fracture_below > 0):
        raise InputError(f"fracture_below must be a positive finite Pi', got {fracture_below:g}")
    if 0 < bootstrap < MIN_BOOTSTRAP:
        raise InputError(
            f"bootstrap = {bootstrap} resamples cannot give a 95 % interval: give at least {MIN_BOOTSTRAP}, or 0 for none"
        )
    point = fit_constants(data, model, fracture_below)
    rng = np.random.default_rng(seed)
    fitted = np.flatnonzero(data.fitted)
    draws = []
    for _ in range(bootstrap):
        sample = data.subset(rng.choice(fitted, fitted.size, replace=True))
        try:
            refit = fit_constants(sample, model, fracture_below)
        except InputError:  # a resample with too few fracture rows: skip it
            continue
        draws.append([refit[n] for n in NAMES])
    draws = np.array(draws) if draws else np.full((1, len(NAMES)), np.nan)
    intervals = {
        n: (float(np.percentile(draws[:, i], 2.5)), float(np.percentile(draws[:, i], 97.5)))
        for i, n in enumerate(NAMES)
    }
    errors = []
    for material in np.unique(data.target):
        train = data.subset(data.target != material)
        test = data.subset(data.target == material)
        if not test.fitted.any():
            continue
        constants = fit_constants(train, model, fracture_below)
        errors.append(depth_rms(test, model, constants) ** 2 * test.fitted.sum())
    cv = float(math.sqrt(sum(errors) / data.fitted.sum()))
    sigmas = {
        "strength_coefficient": float(point["_sigma_coefficient"]),
        "strength_exponent": float(point["_sigma_exponent"]),
        "rigid_ratio": float(point["_sigma_rigid_ratio"]),
        "d1_factor": float(point["_sigma_d1_factor"]),
    }
    _, _, pi_prime = _rigid_parameters(data, model)
    rho_p = float(equivalent_density(data.mass, data.diameter))
    froude = froude_number(data.contact_speed, data.gravity, data.diameter)
    domain = {
        "strength_number": [float(np.min(pi_prime)), float(np.max(pi_prime))],
        "density_ratio": [float(np.min(rho_p / data.bulk_density)), float(np.max(rho_p / data.bulk_density))],
        "contact_speed": [float(np.min(data.contact_speed)), float(np.max(data.contact_speed))],
        "froude": [float(np.min(froude)), float(np.max(froude))],
        "outside_factor": float(model.domain.get("outside_factor", 10.0)),
    }
    warnings = []
    if len(draws) < 0.9 * bootstrap:
        warnings.append(f"only {len(draws)} of {bootstrap} bootstrap resamples could be fitted")
    return Calibration(
        source=data.source,
        constants={n: float(point[n]) for n in NAMES},
        sigmas=sigmas,
        intervals=intervals,
        fracture_rows=point["_fracture_rows"],
        rigid_rows=point["_rigid_rows"],
        fracture_below=fracture_below,
        in_sample_rms=depth_rms(data, model, point),
        cross_validated_rms=cv,
        bootstrap=bootstrap,
        seed=seed,
        reference_pressure=model.reference_pressure.value,
        domain=domain,
        warnings=tuple(warnings),
        scatter=depth_drag_scatter(data, model.with_values(**{n: float(point[n]) for n in NAMES}))[:2],
    )
