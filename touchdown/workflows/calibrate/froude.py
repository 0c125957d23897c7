"""The Froude-aware law's two constants fitted on touchdown's discrete-element gravity series (issue 23, item 1;
docs/model.md, The Froude-aware law).

The series gives, per scene, the d1 and k the seed's law needs to follow the probe (fitted to each impact point's
trace, catalogs/experiments/dem_gravity_series.ecsv). Divided by their mean over the scenes inside the seed's Froude
range (the law's level there is the seed's, set by its laboratory drops; the series gives only how it changes), they
are the factors Phi_d and Phi_k of :func:`~touchdown.physics.laws.froude_factors` at each scene's Froude number:

- ``a`` (``froude_d1_rise``) by least squares of 1/Phi_d = (1 + a sqrt(Fr_c/Fr)) / (1 + a) on the scenes beyond Fr_c;
- ``beta`` (``froude_k_exponent``) by least squares of ln Phi_k = -beta ln(Fr/Fr_c) on the same scenes.

The scenes inside the seed's range [SEED_FROUDE_MIN, Fr_c] set the series' reference level. The constants' spreads
are the larger of two: the fit's standard error from the scenes' scatter about the form (n - 1 degrees of freedom),
and a bootstrap over the impact points of every scene (the scatter between two points on one bed), seeded. Each
trace's own fit error is far smaller than either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ...exceptions import CatalogError, ConvergenceError, InputError
from ...physics.constant import Constant
from ...physics.laws import SEED_FROUDE_MAX, SEED_FROUDE_MIN, FroudeAware, froude_factors
from ..common.resolve import REGOLITH_VALUES, regolith_part

#: Bootstrap resamples of the impact points, and their seed.
BOOTSTRAP_SAMPLES = 2000
BOOTSTRAP_SEED = 20261218
#: Tolerances of the fit of a.
FIT_XTOL = 1e-12
#: A fitted d1 rise below this is at its bound 0 (the solver stops a hair inside it).
AT_BOUND = 1e-9
#: The largest d1 rise the fit may return (d1 a thousand times the seed's in microgravity is not a drag law).
MAX_D1_RISE = 1e3
#: Monte Carlo draws of each case's constants for its interval on a series scene, their seed, and the interval's
#: percentiles (the 5-95 % that predict reports).
CASE_DRAWS = 4000
CASE_SEED = 20261219
CASE_PERCENTILES = (5.0, 95.0)


@dataclass(frozen=True)
class FroudeFit:
    """The fitted constants (value and one-sigma spread: the larger of the fit's residual error and the point
    bootstrap), and per scene of the series: its Froude number and the factors Phi_d and Phi_k the series gives
    (mean over its points) and the fit gives."""

    d1_rise: Constant
    k_exponent: Constant
    scenes: tuple[dict, ...]
    reference_scenes: int

    def law(self) -> FroudeAware:
        """The Froude-aware law with these constants."""
        return FroudeAware(self.d1_rise, self.k_exponent)

    def report(self) -> str:
        lines = [f"Froude-aware law on {len(self.scenes)} scenes ({self.reference_scenes} inside the seed's range set "
                 "the level)",
                 f"  froude_d1_rise    a    = {self.d1_rise.value:.4g} +- {self.d1_rise.sigma:.2g}",
                 f"  froude_k_exponent beta = {self.k_exponent.value:.4g} +- {self.k_exponent.sigma:.2g}",
                 f"  {'Fr':>9} {'Phi_d series':>13} {'fit':>6} {'Phi_k series':>13} {'fit':>6}"]
        for scene in self.scenes:
            lines.append(f"  {scene['froude']:9.4g} {scene['phi_d']:13.3g} {scene['phi_d_fit']:6.3g} "
                         f"{scene['phi_k']:13.3g} {scene['phi_k_fit']:6.3g}")
        return "\n".join(lines)


def _scenes(table) -> list[dict]:
    """The series' scenes in order of Froude number: gravity, speed, Fr, regolith, probe mass and diameter, and per
    impact point z_max, t_stop, d1_law/d1 (``inverse_d1``) and k/k_law (``k``)."""
    grouped: dict[tuple[float, float], dict] = {}
    for row in table:
        key = (float(row["gravity"]), float(row["contact_speed"]))
        scene = grouped.setdefault(key, {
            "gravity": key[0], "contact_speed": key[1], "froude": float(row["froude"]), "regolith": str(row["regolith"]),
            "mass": float(row["probe_mass"]), "diameter": float(row["probe_diameter"]), "z_max": [], "t_stop": [],
            "inverse_d1": [], "k": []})
        scene["z_max"].append(float(row["z_max"]))
        scene["t_stop"].append(float(row["t_stop"]))
        scene["inverse_d1"].append(float(row["inverse_d1"]) * float(row["law_d1"]))
        scene["k"].append(float(row["k"]) / float(row["law_k"]))
    scenes = sorted(grouped.values(), key=lambda s: s["froude"])
    for scene in scenes:
        for name in ("z_max", "t_stop", "inverse_d1", "k"):
            scene[name] = np.array(scene[name])
    return scenes


def _fit(froude: np.ndarray, inverse_d1: np.ndarray, log_k: np.ndarray) -> tuple[float, float]:
    """(a, beta) from the normalized 1/Phi_d and ln Phi_k of the scenes beyond the knee."""
    return _fit_with_errors(froude, inverse_d1, log_k)[:2]


def _fit_with_errors(froude: np.ndarray, inverse_d1: np.ndarray, log_k: np.ndarray):
    """(a, beta, sigma_a, sigma_beta): the fits, and their standard errors from their residuals (n - 1 degrees of
    freedom each: the scatter of the scenes about the form, which the bootstrap over points does not see)."""
    ratio = np.sqrt(SEED_FROUDE_MAX / froude)

    def residual(x):
        return (1 + x[0] * ratio) / (1 + x[0]) - inverse_d1

    solution = least_squares(residual, [1.0], bounds=([0.0], [MAX_D1_RISE]), xtol=FIT_XTOL)
    if solution.status <= 0:
        raise ConvergenceError(f"the fit of the d1 rise did not converge: {solution.message}")
    a = float(solution.x[0]) if solution.x[0] > AT_BOUND else 0.0  # at its bound: d1 does not rise
    x = np.log(froude / SEED_FROUDE_MAX)
    beta = max(0.0, float(-(x @ log_k) / (x @ x)))
    dof = max(froude.size - 1, 1)
    slope = (ratio - 1) / (1 + a) ** 2  # d(1/Phi_d)/da
    sigma_a = float(np.sqrt(np.sum(solution.fun**2) / dof / max(slope @ slope, 1e-300)))
    sigma_beta = float(np.sqrt(np.sum((log_k + beta * x) ** 2) / dof / (x @ x)))
    return a, beta, sigma_a, sigma_beta


def _levels(scenes: list[dict], pick) -> list[tuple[float, float, float]]:
    """Each scene's Froude number, 1/Phi_d and ln Phi_k: its points' mean 1/d1 and mean ln k (``pick`` choosing the
    points), over the mean of those of the scenes inside the seed's range."""
    means = [(s["froude"], pick(s, "inverse_d1").mean(), np.log(pick(s, "k")).mean()) for s in scenes]
    inside = [(d, k) for fr, d, k in means if SEED_FROUDE_MIN <= fr <= SEED_FROUDE_MAX]
    reference_d1, reference_k = np.mean([d for d, _ in inside]), np.mean([k for _, k in inside])
    return [(fr, d / reference_d1, k - reference_k) for fr, d, k in means]


def _beyond(levels: list[tuple[float, float, float]]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The levels of the scenes beyond the knee, as three arrays (Fr, 1/Phi_d, ln Phi_k)."""
    chosen = np.array([level for level in levels if level[0] > SEED_FROUDE_MAX])
    return chosen[:, 0], chosen[:, 1], chosen[:, 2]


def fit_froude_law(table=None, *, samples: int = BOOTSTRAP_SAMPLES, seed: int = BOOTSTRAP_SEED) -> FroudeFit:
    """Fit the Froude-aware law's a and beta on the discrete-element series ``table`` (an astropy Table of the
    series' columns; default the shipped catalogs/experiments/dem_gravity_series.ecsv), with their spreads (``samples``
    bootstrap resamples, at least 1, seeded by ``seed``). :class:`CatalogError` when the series has no scene inside
    the seed's Froude range or none beyond it."""
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise InputError(f"`samples` must be a whole number >= 1, got {samples!r}")
    if table is None:
        from ...catalogue.evidence import read_reference

        table = read_reference("dem_series")
    scenes = _scenes(table)
    inside = sum(SEED_FROUDE_MIN <= s["froude"] <= SEED_FROUDE_MAX for s in scenes)
    beyond = sum(s["froude"] > SEED_FROUDE_MAX for s in scenes)
    if not inside or not beyond:
        raise CatalogError(f"the series needs scenes inside the seed's Froude range ({SEED_FROUDE_MIN}-"
                           f"{SEED_FROUDE_MAX}) and beyond it; it has {inside} and {beyond}")
    levels = _levels(scenes, lambda s, name: s[name])
    a, beta, sigma_a, sigma_beta = _fit_with_errors(*_beyond(levels))
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(samples):
        chosen = {id(s): rng.integers(0, s["k"].size, s["k"].size) for s in scenes}
        draws.append(_fit(*_beyond(_levels(scenes, lambda s, name, chosen=chosen: s[name][chosen[id(s)]]))))
    draws = np.array(draws)
    phi_d_fit, phi_k_fit = froude_factors(np.array([s["froude"] for s in scenes]), a, beta)
    rows = []
    for scene, (_, inverse, log_k), fd, fk in zip(scenes, levels, phi_d_fit, phi_k_fit, strict=True):
        rows.append({"froude": scene["froude"], "phi_d": 1 / inverse if inverse > 0 else math.inf,
                     "phi_k": float(np.exp(log_k)), "phi_d_fit": float(fd), "phi_k_fit": float(fk),
                     "points": int(scene["k"].size)})
    regoliths = ", ".join(dict.fromkeys(str(name) for name in table["regolith"])) if "regolith" in table.colnames \
        else "a regolith not named"
    where = table.meta.get("reference_file", "a table given to the fit")
    source = (f"fitted on touchdown's discrete-element gravity series of {regoliths} ({where}, {len(scenes)} scenes,"
              f" Fr {scenes[0]['froude']:.2g}-{scenes[-1]['froude']:.2g}); sigma: the larger of "
              f"the fit's standard error from the scenes' scatter about the form and a bootstrap over the impact "
              f"points ({samples} resamples)")
    return FroudeFit(Constant(a, max(sigma_a, float(draws[:, 0].std())), source),
                     Constant(beta, max(sigma_beta, float(draws[:, 1].std())), source), tuple(rows), inside)


def series_depths(catalog, model, table=None, samples: int = CASE_DRAWS, seed: int = CASE_SEED):
    """Each scene of the discrete-element series beside each model case's law. A pandas DataFrame, one row per scene:

    - the series' z_max (``dem_z_max`` the mean, ``dem_z_low``/``dem_z_high`` the smallest and largest of its
      points) and mean t_stop;
    - each case's nominal z_max (``z_max_<case>``), its ratio to the series' mean (``ratio_<case>``) and its t_stop's
      (``t_stop_ratio_<case>``), and its 5-95 % interval over the model's constants (``z_low_<case>``,
      ``z_high_<case>``: the seed's C, alpha, R and d1 factor and the law's own constants drawn with their sigma,
      ``samples`` draws seeded with ``seed``, the same for every case; the bed's friction and densities are the
      series' own and exact);
    - the nominal bracket (the cases' smallest to largest nominal z_max, ``bracket_low``/``bracket_high``) and
      whether it holds the series' mean (``bracket_holds_mean``) and every point (``bracket_holds``);
    - the interval bracket (the smallest 5 % to the largest 95 % of the cases, ``interval_low``/``interval_high``)
      and whether it holds the mean (``interval_holds_mean``) and every point (``interval_holds``).

    Cases whose law needs what the bed has not (a bulk strength) are left out."""
    import pandas as pd

    from ...physics.laws import MODEL_CASES, own_fields
    from ..common.montecarlo import check_draws

    check_draws(samples, seed)
    if samples < 2:
        raise InputError(f"samples = {samples}: an interval needs at least 2 draws")
    if table is None:
        from ...catalogue.evidence import read_reference

        table = read_reference("dem_series")
    rows = []
    for scene in _scenes(table):
        regolith = catalog.get("regolith", scene["regolith"])
        bed = tuple(regolith_part(regolith).values[n] for n in REGOLITH_VALUES)
        out = {key: scene[key] for key in ("gravity", "contact_speed", "froude")}
        out |= {"dem_z_max": scene["z_max"].mean(), "dem_z_low": scene["z_max"].min(),
                "dem_z_high": scene["z_max"].max(), "dem_t_stop": float(np.nanmean(scene["t_stop"])),
                "points": scene["z_max"].size}
        nominal, lows, highs = [], [], []
        for law in MODEL_CASES:
            if own_fields(law):  # the bed has no bulk strength: not a case of this scene
                continue
            case_model = model.with_law(law)
            z, t = _case_depth(case_model, scene, bed)
            out[f"z_max_{law.case}"], out[f"ratio_{law.case}"] = z, z / out["dem_z_max"]
            out[f"t_stop_ratio_{law.case}"] = t / out["dem_t_stop"]
            drawn = _case_depths(case_model, scene, bed, np.random.default_rng(seed), samples)
            out[f"z_low_{law.case}"], out[f"z_high_{law.case}"] = np.percentile(drawn, CASE_PERCENTILES)
            nominal.append(z)
            lows.append(out[f"z_low_{law.case}"])
            highs.append(out[f"z_high_{law.case}"])
        for name, low, high in (("bracket", min(nominal), max(nominal)), ("interval", min(lows), max(highs))):
            out[f"{name}_low"], out[f"{name}_high"] = low, high
            out[f"{name}_holds_mean"] = bool(low <= out["dem_z_max"] <= high)
            out[f"{name}_holds"] = bool(low <= out["dem_z_low"] and out["dem_z_high"] <= high)
        rows.append(out)
    return pd.DataFrame(rows)


def _case_depth(model, scene, bed, **constants):
    """z_max and t_stop of one series scene under one case's law (arrays of constants broadcast)."""
    from ...kernels import penetration
    from ...physics.drag import drag_parameters

    drag = drag_parameters(model, scene["mass"], scene["diameter"], scene["gravity"], scene["contact_speed"], *bed,
                           **constants)
    result = penetration(scene["mass"], drag.d1, drag.k, scene["gravity"], scene["contact_speed"],
                         stopping_time=not constants)
    return (float(result.z_max), float(result.t_stop)) if not constants else (np.asarray(result.z_max), None)


def _case_depths(model, scene, bed, rng, samples):
    """``samples`` z_max of one series scene with the model's constants drawn (as predict's Monte Carlo draws them:
    the shared constants first, the law's own last)."""
    from ..common.montecarlo import constant_draws, law_draws

    constants = constant_draws(rng, model, samples) | law_draws(rng, model.law, samples)
    return _case_depth(model, scene, bed, **constants)[0]


def froude_markdown(fit: FroudeFit, depths, own_fit: FroudeFit | None = None) -> str:
    """The fit and the series' depths under each model case as a markdown table (docs/validation.md). For a series
    the law was not fitted on (``depths`` of another regolith's), ``own_fit`` is the fit that series alone gives."""
    cases = [c.removeprefix("ratio_") for c in depths.columns if c.startswith("ratio_")]
    lines = [
        f"Froude-aware law: a = {fit.d1_rise.value:.3g} +- {fit.d1_rise.sigma:.2g}, beta = "
        f"{fit.k_exponent.value:.3g} +- {fit.k_exponent.sigma:.2g} (one sigma: the larger of the fit's residual error "
        "and a bootstrap over the impact points)",
        *([] if own_fit is None else [
            "",
            f"Fitted on this series alone: a = {own_fit.d1_rise.value:.3g} +- {own_fit.d1_rise.sigma:.2g}, beta = "
            f"{own_fit.k_exponent.value:.3g} +- {own_fit.k_exponent.sigma:.2g} (the law's cases below use the "
            "constants above, which this series did not enter)"]),
        "",
        "| g [m/s2] | v0 [m/s] | Fr | series z_max [mm] (points) | "
        + " | ".join(f"{c} / series (5-95 %)" for c in cases)
        + " | nominal bracket holds the mean | and every point | 5-95 % bracket holds the mean | and every point |",
        "|---" * (8 + len(cases)) + "|",
    ]
    for _, row in depths.iterrows():
        lines.append(
            f"| {row['gravity']:g} | {row['contact_speed']:g} | {row['froude']:.3g} | {1e3 * row['dem_z_max']:.3g} "
            f"({1e3 * row['dem_z_low']:.3g}-{1e3 * row['dem_z_high']:.3g}) | "
            + " | ".join(f"{row[f'ratio_{c}']:.2f} ({row[f'z_low_{c}'] / row['dem_z_max']:.2f}-"
                         f"{row[f'z_high_{c}'] / row['dem_z_max']:.2f})" for c in cases)
            + "".join(f" | {'yes' if row[name] else 'no'}"
                      for name in ("bracket_holds_mean", "bracket_holds", "interval_holds_mean", "interval_holds"))
            + " |")
    return "\n".join(lines)
