"""Design envelope of a trade study: the contact speeds (or drop heights) whose z_max and peak deceleration stay
within the study's limits.

Neither quantity need grow with the speed: in the fracture regime k grows with the speed through Pi'
(k/k_s = C Pi'^-alpha, Pi' proportional to 1/v0^2), so a faster contact can stop shallower, and a limit can be
crossed several times. A single bracketed root is then not the envelope. Instead, per group (body, gravity case,
probe, regolith) and per limit, the quantity is evaluated on a scan of the swept variable, zero and then
logarithmic from a floor to the cap with a relative step no larger than the study's ``envelope_resolution``, and each
change between within and beyond the limit is refined by Brent's method. An excursion beyond a limit wider than the
step contains a scan point, so it cannot be missed; one narrower than the step can be, and the output says how fine
the scan was. The safe set of all limits together is the intersection of the safe sets of each.

The headline is the largest value below which every value is safe: the end of the first safe interval when it starts
at zero, 0 when a limit is exceeded at rest, inf when no limit is reached below the cap.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ...exceptions import ConvergenceError, InputError
from ...kernels.ballistic import hop_time, leaves_crater
from ...physics.constants import ModelConstants
from ..common.resolve import REGOLITH_VALUES
from ..common.rows import evaluate_scenes
from .study import DRAWN, Grid, contact_speed, drawn_constants, group_draws

#: Upper end of the envelope search in contact speed [m/s] (40 times the seed experiments' fastest drop).
ENVELOPE_SPEED_CAP = 100.0
#: Lowest non-zero contact speed of the scan [m/s]; below it only zero is evaluated (a probe at rest).
ENVELOPE_SPEED_FLOOR = 1e-6
#: Relative tolerance of each refined crossing (the limit's speed or height).
ENVELOPE_RTOL = 1e-10
#: Most Brent iterations allowed per crossing.
ENVELOPE_MAX_ITERATIONS = 200
#: Scene evaluations (scan points x Monte Carlo draws) per block of the scan: bounds its memory.
EVALUATIONS_PER_BLOCK = 200_000
_UNITS = {"contact_speed": "m/s", "drop_height": "m"}
_QUANTITY = {"depth": "z_max", "deceleration": "peak_deceleration"}


def scan_points(cap: float, floor: float, resolution: float) -> np.ndarray:
    """Zero, then values from ``floor`` to ``cap`` spaced evenly in log with a relative step <= ``resolution``."""
    count = int(np.ceil(np.log(cap / floor) / np.log1p(resolution))) + 1
    return np.concatenate([[0.0], np.geomspace(floor, cap, count)])


def scan_size(grid: Grid) -> int:
    """Scene evaluations of the envelope scan of ``grid`` (without the Brent refinements), 0 without limits."""
    study = grid.study
    if not study.limits:
        return 0
    count = np.log(ENVELOPE_SPEED_CAP / ENVELOPE_SPEED_FLOOR) / np.log1p(study.envelope_resolution)
    if study.variable == "drop_height":
        count *= 2  # the heights span the square of the speeds' range
    return int((count + 2) * max(1, study.samples) * len(grid.groups))


def _safe_intervals(within: np.ndarray, points: np.ndarray, crossing) -> list[tuple[float, float]]:
    """Intervals of the scan where ``within`` holds, their ends refined by ``crossing(low, high)`` between the scan
    points on either side of each change."""
    intervals, start = [], 0.0 if within[0] else None
    for i in np.flatnonzero(within[1:] != within[:-1]):
        edge = crossing(points[i], points[i + 1])
        if within[i]:
            intervals.append((start, edge))
            start = None
        else:
            start = edge
    if start is not None:
        intervals.append((start, float(points[-1])))
    return intervals


def _intersection(first: list[tuple[float, float]], second: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The intersection of two sorted lists of disjoint closed intervals."""
    out, i, j = [], 0, 0
    while i < len(first) and j < len(second):
        low, high = max(first[i][0], second[j][0]), min(first[i][1], second[j][1])
        if low <= high:
            out.append((low, high))
        if first[i][1] < second[j][1]:
            i += 1
        else:
            j += 1
    return out


def _headline(intervals: list[tuple[float, float]], cap: float) -> float:
    """The largest value below which every value is safe: 0, the end of the first interval, or inf at the cap."""
    if not intervals or intervals[0][0] > 0.0:
        return 0.0
    return np.inf if intervals[0][1] >= cap else intervals[0][1]


def format_intervals(intervals: list[tuple[float, float]], cap: float) -> str:
    """'0 to 0.01612; 0.01781 to 100 (cap)', or 'none'."""
    if not intervals:
        return "none"
    return "; ".join(f"{low:.6g} to {high:.6g}" + (" (cap)" if high >= cap else "") for low, high in intervals)


def _metrics(study, model: ModelConstants, group, sample, constants, level):
    """The function of the swept values (array) giving the percentile ``level`` of z_max and peak deceleration."""

    rebound = None
    if study.restitution.rebounds:
        rebound = sample.get("restitution", np.full(sample["gravity"].shape, study.restitution.value))

    def metrics(values) -> dict[str, np.ndarray]:
        values = np.atleast_1d(np.asarray(values, float))
        out = {name: np.empty(values.size) for name in (*_QUANTITY, *(("hop_time", "escape") if rebound is not None else ()))}
        block = max(1, EVALUATIONS_PER_BLOCK // sample["gravity"].size)
        for start in range(0, values.size, block):
            part = slice(start, start + block)
            speed = contact_speed(study.variable, values[part, None], sample["gravity"], study.separation_speed)
            speed, gravity = study.incidence.normal(speed, sample["gravity"])  # the law's part of an oblique contact
            scene = {"mass": group.mass, "diameter": group.diameter, "gravity": gravity, "contact_speed": speed,
                     "bulk_strength": group.bulk_strength} | {name: sample[name] for name in REGOLITH_VALUES}
            result = evaluate_scenes(model, scene, constants=constants, stopping_time=False, energy=False, flags=False)
            for name, quantity in _QUANTITY.items():
                out[name][part] = np.percentile(result[quantity], level, axis=1)
            if rebound is not None:  # the first hop, and the first exit over the escape speed (docs/model.md)
                leaving, g = rebound * speed, gravity
                away = leaving >= group.escape_speed
                # an escape flies for ever: the largest float, which percentiles interpolate (inf - inf is NaN)
                hop = np.where(away, np.finfo(float).max,
                               np.where(leaves_crater(leaving, g, result["z_max"]), hop_time(leaving, g), 0.0))
                out["hop_time"][part] = np.percentile(hop, level, axis=1)
                out["escape"][part] = np.percentile(leaving / group.escape_speed, level, axis=1)
        return out

    return metrics


def _refine(function, low: float, high: float, group) -> float:
    root, info = brentq(
        function,
        low,
        high,
        xtol=1e-14 * high,
        rtol=ENVELOPE_RTOL,
        maxiter=ENVELOPE_MAX_ITERATIONS,
        full_output=True,
        disp=False,
    )
    if not info.converged:
        raise ConvergenceError(
            f"envelope of {group.probe} on {group.body} ({group.regolith}) did not converge to "
            f"rtol={ENVELOPE_RTOL:g} in {ENVELOPE_MAX_ITERATIONS} iterations"
        )
    return float(root)


def design_envelope(grid: Grid, model: ModelConstants) -> pd.DataFrame:
    """Per group, the safe contact speeds (or drop heights) up to the cap as intervals, and the headline: the
    largest value below which every value keeps z_max and the peak deceleration within the study's limits, at its
    percentile (the nominal values without Monte Carlo). See the module docstring for the method.

    Columns: the group's names; ``max_<variable>`` (the headline) and ``limited_by``; z_max and peak deceleration at
    the headline; ``max_<variable>_by_<limit>`` per limit; ``safe_<variable>`` (the intervals); ``scan_step`` (the
    relative step of the scan: excursions narrower than it may be missed); ``basis`` and ``status``.
    """
    study = grid.study
    unknown = sorted({g.body for g in grid.groups if not np.isfinite(g.escape_speed)})
    if study.no_escape and unknown:
        raise InputError(f"`no_escape`: the escape speed of {', '.join(unknown)} is not in the catalogue, so an "
                         "escape cannot be checked; choose other bodies or give them one in a --catalog file")
    records = []
    for i, group in enumerate(grid.groups):
        draws = group_draws(grid, model, i)
        if draws is None:
            sample = {name: np.array([getattr(group, name)]) for name in DRAWN}
            constants = None
        else:
            sample = {name: draws[name][0] for name in DRAWN + (("restitution",) if "restitution" in draws else ())}
            constants = {name: values[0] for name, values in drawn_constants(draws).items()}
        level = study.percentile if draws is not None else 50.0  # the median of one value is the value
        basis = f"p{level:g} of {study.samples} draws" if draws is not None else "nominal"
        records.append(_group_envelope(study, group, _metrics(study, model, group, sample, constants, level), basis))
    return pd.DataFrame.from_records(records)


def _group_envelope(study, group, metrics, basis: str) -> dict:
    """The envelope record of one group, with ``metrics`` its percentile curves (see :func:`_metrics`)."""
    limits = study.limits
    unit = _UNITS[study.variable]
    cap, floor = ENVELOPE_SPEED_CAP, ENVELOPE_SPEED_FLOOR
    if study.variable == "drop_height":
        cap, floor = cap**2 / (2.0 * group.gravity), floor**2 / (2.0 * group.gravity)
    points = scan_points(cap, floor, study.envelope_resolution)
    scanned = metrics(points)
    per_limit = {}
    for name, limit in limits.items():

        def crossing(low, high, name=name, limit=limit):
            return _refine(lambda value: float(metrics(value)[name][0]) - limit, low, high, group)

        per_limit[name] = _safe_intervals(scanned[name] <= limit, points, crossing)
    safe = None
    for intervals in per_limit.values():
        safe = intervals if safe is None else _intersection(safe, intervals)
    headlines = {name: _headline(intervals, cap) for name, intervals in per_limit.items()}
    best = _headline(safe, cap)
    binding = "none" if np.isinf(best) else min(headlines, key=headlines.get)
    at = metrics(best) if np.isfinite(best) else {name: [np.nan] for name in _QUANTITY}
    record = {
        "body": group.body,
        "gravity_case": group.gravity_case,
        "probe": group.probe,
        "regolith": group.regolith,
        f"max_{study.variable} [{unit}]": best,
        "limited_by": binding,
        "z_max_at_limit [m]": float(at["depth"][0]),
        "peak_deceleration_at_limit [m/s2]": float(at["deceleration"][0]),
    }
    record.update({f"max_{study.variable}_by_{name} [{unit}]": value for name, value in headlines.items()})
    record[f"safe_{study.variable} [{unit}]"] = format_intervals(safe, cap)
    record["scan_step"] = float(points[2] / points[1] - 1.0)
    record["basis"] = basis
    record["status"] = _status(study.variable, safe, best, binding, cap, unit)
    return record


def _status(variable: str, safe, best: float, binding: str, cap: float, unit: str) -> str:
    what = variable.replace("_", " ")
    if best == 0.0:
        text = f"{binding} limit exceeded even at zero {what}"
    elif np.isinf(best):
        return f"limits not reached below {cap:.4g} {unit}"
    else:
        text = "solved"
    above = [interval for interval in safe if interval[0] > 0.0] if best == 0.0 else safe[1:]
    if above:
        text += (
            f"; not monotonic: within the limits again in {len(above)} interval(s) above it, from "
            f"{above[0][0]:.4g} {unit} (see safe_{variable})"
        )
    return text
