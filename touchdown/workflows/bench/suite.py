"""Speed against accuracy of the forward methods, where each fails, and the inverse methods: `touchdown bench`.

Forward: the default kernel, the seed's Eq. 2 solved naively (scipy lambertw; brentq), and scipy solve_ivp (RK45,
DOP853, LSODA, Radau at several tolerances), timed in one run on the same seeded scenes (beta, gamma drawn
log-uniformly over the kernel's domain) and scored against the mpmath oracle. The stability map scores them on a grid
of (g d1/v0^2, k d1^2/(2 m v0^2)) against mpmath too, the kernel included. Inverse: the three
fitting methods on seeded synthetic camera tracks across noise levels and frame rates, at low gravity and on records
cut before the stop, scored on the grain strength.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ...kernels import stop_depth_dimensionless, stop_time_dimensionless
from ...physics.laws import LAB_GRAVITY
from . import methods

#: A result counts as failed beyond this relative error (or NaN, or no stop).
FAIL_RTOL = 1e-6


@dataclass(frozen=True)
class MethodScore:
    name: str
    seconds_per_scene: float
    max_error: float  # largest relative error over z_max, t_stop, peak deceleration
    median_error: float
    failed_share: float
    max_errors: tuple[float, float, float] = (np.nan, np.nan, np.nan)  # each of z_max, t_stop, peak deceleration


@dataclass(frozen=True)
class BenchResult:
    forward: list[MethodScore]
    baseline: str
    grid: dict = field(default_factory=dict)  # method -> boolean failure map; plus axes
    inverse: list[dict] = field(default_factory=list)
    quick: bool = False

    def markdown(self) -> str:
        base = next(m for m in self.forward if m.name == self.baseline).seconds_per_scene
        rows = [
            "| forward method | time per scene [us] | speed-up vs " + self.baseline + " | max rel. error | "
            "median rel. error | max error z_max | max error t_stop | max error peak | failed |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for m in sorted(self.forward, key=lambda m: m.seconds_per_scene):
            rows.append(
                f"| {m.name} | {1e6 * m.seconds_per_scene:.3g} | {base / m.seconds_per_scene:.3g}x | "
                f"{m.max_error:.1e} | {m.median_error:.1e} | "
                + " | ".join(f"{e:.1e}" for e in m.max_errors)
                + f" | {m.failed_share:.0%} |"
            )
        rows += [
            "",
            "| inverse method | condition | noise [um] | rate [kHz] | records | time per record [s] | "
            "median abs log10 error of Y_g | 95 % coverage | no estimate (rigid, unidentifiable, failed) | "
            "depth drag's share of the energy (median) |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in self.inverse:
            error = "no estimate" if np.isnan(r["log_error"]) else f"{r['log_error']:.2f}"
            rows.append(
                f"| {r['method']} | {r['condition']} | {1e6 * r['noise']:.0f} | {r['rate'] / 1e3:.0f} | {r['records']} | "
                f"{r['seconds']:.3f} | {error} | {r['coverage']:.0%} | {r['unidentifiable']} | "
                f"{r['depth_drag_share']:.2%} |"
            )
        return "\n".join(rows)


def _errors(x, tau, beta, gamma, x_ref, tau_ref, each: bool = False):
    """Relative errors of z_max, t_stop and the peak deceleration (rows, with ``each``), or their largest per scene;
    NaN and inf count as infinite."""
    peak = np.maximum(beta - gamma, x - gamma)
    peak_ref = np.maximum(beta - gamma, x_ref - gamma)
    with np.errstate(all="ignore"):
        errors = np.stack([np.abs(x / x_ref - 1), np.abs(tau / tau_ref - 1), np.abs(peak / peak_ref - 1)])
    errors = np.where(np.isfinite(errors), errors, np.inf)
    return errors if each else errors.max(axis=0)


def _candidates(quick: bool):
    out = [
        ("kernel", lambda b, g: (lambda x: (x, stop_time_dimensionless(b, g, x)))(stop_depth_dimensionless(b, g))),
        ("naive lambertw", methods.naive_lambert),
        ("naive brentq", methods.naive_brentq),
    ]
    tolerances = (1e-6, 1e-9) if quick else (1e-6, 1e-9, 1e-12)
    for solver in ("RK45", "DOP853", "LSODA", "Radau"):
        for rtol in tolerances:
            out.append(
                (
                    f"solve_ivp {solver} rtol {rtol:g}",
                    lambda b, g, s=solver, r=rtol: methods.ode(b, g, method=s, rtol=r),
                )
            )
    return out


def forward(scenes: int, seed: int, quick: bool) -> list[MethodScore]:
    from .oracle import stop_reference

    rng = np.random.default_rng(seed)
    beta = 10 ** rng.uniform(-12, 12, scenes)
    gamma = beta * 10 ** rng.uniform(-12, 3, scenes)
    reference = np.array([stop_reference(b, g) for b, g in zip(beta, gamma, strict=True)]).T
    scores = []
    for name, method in _candidates(quick):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            start = time.perf_counter()
            x, tau = method(beta, gamma)
            seconds = (time.perf_counter() - start) / scenes
            if name == "kernel":  # vectorized: timed on the same scenes repeated 10^4 times
                tiled_b, tiled_g = np.tile(beta, 10**4), np.tile(gamma, 10**4)
                start = time.perf_counter()
                method(tiled_b, tiled_g)
                seconds = (time.perf_counter() - start) / tiled_b.size
        each = _errors(np.asarray(x, float), np.asarray(tau, float), beta, gamma, *reference, each=True)
        error = each.max(axis=0)
        scores.append(
            MethodScore(
                name,
                seconds,
                float(np.max(error)),
                float(np.median(error)),
                float(np.mean(error > FAIL_RTOL)),
                tuple(float(v) for v in each.max(axis=1)),
            )
        )
    return scores


#: Methods drawn on the stability map (each solve_ivp method at one tolerance, so that the map shows where the method
#: family fails rather than how tight a tolerance is).
MAPPED = (
    "kernel",
    "naive lambertw",
    "naive brentq",
    "solve_ivp RK45 rtol 1e-09",
    "solve_ivp DOP853 rtol 1e-09",
    "solve_ivp LSODA rtol 1e-09",
    "solve_ivp Radau rtol 1e-09",
)


def stability(cells: tuple[int, int], quick: bool) -> dict:
    """Failure maps over (log10 g d1/v0^2, log10 k d1^2/(2 m v0^2)), every method scored against mpmath."""
    from .oracle import stop_reference

    gravity_axis = np.linspace(-12, 3, cells[0])  # log10 g d1 / v0^2
    depth_axis = np.linspace(-12, 12, cells[1])  # log10 k d1^2 / (2 m v0^2) = -log10 beta
    gg, dd = np.meshgrid(gravity_axis, depth_axis, indexing="ij")
    beta = 10.0 ** (-dd.ravel())
    gamma = beta * 10.0 ** gg.ravel()
    x_ref, tau_ref = np.array([stop_reference(b, g) for b, g in zip(beta, gamma, strict=True)]).T
    maps = {"axes": (gravity_axis, depth_axis)}
    candidates = dict(_candidates(quick=False))
    for name in MAPPED:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            x, tau = candidates[name](beta, gamma)
        error = _errors(np.asarray(x, float), np.asarray(tau, float), beta, gamma, x_ref, tau_ref)
        maps[name] = (error > FAIL_RTOL).reshape(gg.shape)
    return maps


def inverse(records: int, seed: int) -> list[dict]:
    import astropy.units as u

    from ...catalogue import load_catalog
    from ...physics import load_model
    from ..common.scene import build_scene
    from ..invert.fitting import METHODS
    from ..invert.inversion import invert
    from ..invert.simulate import simulate
    from ..invert.telemetry import Record
    from ..predict.prediction import predict

    catalog, model = load_catalog(), load_model()
    rng = np.random.default_rng(seed)
    rows = []
    targets = ("wet", "dry", "S650C02h", "S650C64h")
    conditions = [(noise, rate, "1 g") for noise in (1e-5, 3e-5, 1e-4) for rate in (3e3, 12e3)]
    conditions += [(3e-5, 12e3, "low gravity (1e-3 g)"), (3e-5, 12e3, "short record (60 % of t_stop)")]
    for noise, rate, condition in conditions:
        cases, shares = [], []
        for i in range(records):
            low_gravity = condition.startswith("low gravity")  # the gravity given, so no range of the lab's
            scene = build_scene(
                catalog,
                probe="okubo2022_sphere",
                regolith=targets[i % len(targets)],
                contact_speed=rng.uniform(0.8, 2.5) * u.m / u.s,
                gravity=LAB_GRAVITY * 1e-3 if low_gravity else None,
            )
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                truth = predict(scene, model)
            table = simulate(truth, "depth", rate=rate, noise=noise, pre_contact=3e-3, seed=i).table
            if condition.startswith("short"):
                table = table[table.iloc[:, 0] <= 0.6 * truth.t_stop.value]
            cases.append((scene, Record("bench", "depth", table.iloc[:, 0].to_numpy(), table.iloc[:, 1].to_numpy(), 0)))
            shares.append(truth.energy_shares["depth_drag"])
        for method in METHODS:
            errors, covered, unidentifiable, start = [], 0, 0, time.perf_counter()
            for i, (scene, record) in enumerate(cases):
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        s = invert(
                            record, replace(scene, grain_strength=None), model, method=method, seed=i, samples=1000
                        ).strength
                except Exception:  # a method that breaks on this record gives no estimate
                    unidentifiable += 1
                    continue
                if s.regime != "fracture" or s.median is None:  # no point estimate of Y_g
                    unidentifiable += 1
                    continue
                errors.append(abs(np.log10(s.median / scene.grain_strength)))
                covered += (s.low95 or 0.0) <= scene.grain_strength <= (s.high95 or np.inf)
            rows.append(
                {
                    "condition": condition,
                    "method": method,
                    "noise": noise,
                    "rate": rate,
                    "records": records,
                    "seconds": (time.perf_counter() - start) / records,
                    "log_error": float(np.median(errors)) if errors else float("nan"),
                    "coverage": covered / max(len(errors), 1),
                    "unidentifiable": unidentifiable,
                    "depth_drag_share": float(np.median(shares)),
                }
            )
    return rows


def run(quick: bool = False, seed: int = 0) -> BenchResult:
    """The whole benchmark; ``quick`` shrinks every sample so that it finishes within about a minute."""
    scenes, cells, records = (12, (6, 8), 3) if quick else (60, (16, 25), 12)
    return BenchResult(
        forward(scenes, seed, quick),
        "solve_ivp DOP853 rtol 1e-09",
        stability(cells, quick),
        inverse(records, seed),
        quick,
    )
