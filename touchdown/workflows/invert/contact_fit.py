"""The whole problem (issue 20): d1 and k fitted together with the contact, its time between two samples and its
speed where it is not given, against the record from its free fall through the penetration to the rest after the stop,
each residual weighted by the record's noise.

Why: at mission scenes the inertial drag at contact is often a thousand times the depth drag, so a contact placed half
a sample early (0.5 ms at 1 kHz) moves the contact speed by 0.7 % and k by 80 %, while the fit with the contact held
reports 1 %. Fitted with d1 and k, the contact's uncertainty enters theirs through the joint covariance. What the
record offers to place the contact is used as data: the free fall before it (it follows g), and, for an acceleration
record, the rest after the stop (the model comes to rest when the integrated speed vanishes: the closure).

An acceleration record jumps at contact (from g to g - v0^2/d1), so the model is smooth in the contact time only
between two samples: the time is fitted inside one sampling interval with the samples on either side fixed, and the
neighbouring interval is tried when the fit ends on its edge. Depth and velocity are continuous at contact and need
no such care.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq, least_squares

from ...exceptions import ConvergenceError, InputError
from ...kernels import penetration
from ...kernels.trajectory import sample_motion
from .contact import FREE_FALL_SAMPLES, Contact
from .fitting import FIT_FTOL, FIT_LOG_RANGE, FIT_XTOL, Fit, covariance_of, penetration_window, start_values
from .telemetry import Record

#: How far (in sampling intervals) a depth or velocity record's contact time may move from where it was detected.
TIME_RANGE_SAMPLES = 5.0
#: How far (as a share) a free contact speed may move from its detected value.
SPEED_RANGE = 0.5
#: At most this many samples of free fall before contact, and of rest after the stop, enter the fit (each at least
#: as many as the penetration has): beyond that they add cost, not information on the contact.
QUIET_SAMPLES_MIN = 50
#: Most neighbouring sampling intervals an acceleration record's contact is moved through when its fit ends on an edge.
INTERVAL_MOVES = 2
#: The starting grid around the linear fit's (d1, k): a linear fit through masked samples can be a factor 2 off, and a
#: start that far from the minimum can end in a valley with k -> 0. Factors of d1 and of k either way, and points.
START_GRID_D1 = 4.0
START_GRID_K = 16.0
START_GRID_POINTS = 9
#: Marks a fitted contact that ended on the edge of its range (the inversion warns).
EDGE_NOTE = "not a minimum"
#: Points of the scan of the contact time across its interval that starts the fit.
TIME_SCAN_POINTS = 11
#: A fitted time this close to an interval's edge (in sampling intervals) is on the edge.
EDGE_TOLERANCE = 1e-3
#: Refits with the samples at rest reassigned to the fit's own stop, while the cost falls (the stop the record shows
#: is placed by its samples' departure from rest, which a deceleration sinking into the noise makes early).
STOP_MOVES = 4
#: A sample held on the moving side of the modelled stop is evaluated this relative time before it (and one held at
#: rest this much after), so that it stays on its side whatever the kernels' rounding of the stopping time.
STOP_HOLD_RTOL = 1e-9


@dataclass(frozen=True)
class ContactConstraint:
    """What is known of the contact before the fit: a time [s] and a speed [m/s] each with its one-sigma (0: held
    exactly), or None (fitted from the record)."""

    time: float | None = None
    time_sigma: float = 0.0
    speed: float | None = None
    speed_sigma: float = 0.0

    @property
    def time_held(self) -> bool:
        return self.time is not None and self.time_sigma == 0

    @property
    def speed_held(self) -> bool:
        return self.speed is not None and self.speed_sigma == 0


def _window(record: Record, contact: Contact) -> np.ndarray:
    """Indices of the samples the fit uses: some free fall before contact, the penetration, some rest after it."""
    penetration = penetration_window(record, contact)
    count = max(int(penetration.sum()), QUIET_SAMPLES_MIN)
    first, last = int(np.flatnonzero(penetration)[0]), int(np.flatnonzero(penetration)[-1])
    return np.arange(max(first - count, 0), min(last + count + 1, record.time.size))


def _model(record, mass, gravity, accelerometer, terms, d1, k, contact_time, speed, times, offset, first_inside,
           first_rest=None):
    """The record's quantity at ``times`` for a contact at ``contact_time`` with ``speed``. For an acceleration
    record, which jumps at the contact and at the stop, the samples from index ``first_inside`` on are in the
    penetration and the ones before in free fall, and those from ``first_rest`` on (None: none) at rest after the
    stop: each sample keeps its side of either jump while the parameters move, so the fit's cost is continuous in
    them (a sample crossing the stop would change it by the whole jump, and a local fit stalls on such steps)."""
    since = times - contact_time
    if record.quantity == "acceleration":
        since[:first_inside] = np.minimum(since[:first_inside], -1e-300)
        since[first_inside:] = np.maximum(since[first_inside:], 0.0)
        if first_rest is not None:
            stop = float(penetration(mass, d1, k, gravity, speed, **(terms or {})).t_stop)
            if np.isfinite(stop):
                moving = slice(first_inside, max(first_rest, first_inside))
                since[moving] = np.minimum(since[moving], stop * (1 - STOP_HOLD_RTOL))
                since[first_rest:] = np.maximum(since[first_rest:], stop * (1 + STOP_HOLD_RTOL))
    depth, velocity, acceleration = sample_motion(mass, d1, k, gravity, speed, since, **(terms or {}))
    if record.quantity == "depth":
        return depth + offset
    if record.quantity == "velocity":
        return velocity
    return acceleration - (gravity if accelerometer else 0.0)


def fit_with_contact(
    record: Record,
    contact: Contact,
    mass: float,
    gravity: float,
    accelerometer: bool,
    noise: float,
    constraint: ContactConstraint,
    terms=None,
) -> tuple[Fit, Contact]:
    """Fit d1, k and the contact's time and speed (those not held by ``constraint``) to ``record``, each residual
    weighted by ``noise`` [record unit]. Returns the fit (d1 and k with their errors marginal over the contact's, its
    chi-square over the samples after contact) and the contact with its fitted time and speed and their standard errors.

    The time is held where the record has no free fall before contact (nothing places it) or, for a depth record,
    where the record does not cross the surface (its zero is not the surface)."""
    if not (np.isfinite(noise) and noise > 0):
        raise InputError(f"{record.source}: the record's noise is {noise:g}: a weighted fit needs it positive")
    times_all = record.time
    step = float(np.median(np.diff(times_all)))
    before = int(np.count_nonzero(times_all < contact.time))
    notes = []
    fit_time = not constraint.time_held
    if fit_time and before < FREE_FALL_SAMPLES[record.quantity]:
        fit_time = False
        notes.append("contact time held: the record has no free fall before contact to place it against")
    if fit_time and record.quantity == "depth" and contact.depth_offset != 0.0:
        fit_time = False
        notes.append("contact time held: the depth record does not cross the surface")
    fit_speed = not constraint.speed_held
    window = _window(record, contact)
    times, values = times_all[window], record.values[window]
    first_inside = int(np.searchsorted(times, contact.time, side="left"))
    first_rest = _first_rest(record, contact, times)
    start = _grid_start(record, contact, mass, gravity, accelerometer, terms, times, values, first_inside, first_rest)

    def solve(first, rest):
        return _solve(record, contact, mass, gravity, accelerometer, terms, noise, constraint, times, values, step,
                      start, fit_time, fit_speed, first, rest) + (first, rest)

    best = solve(first_inside, first_rest)  # (chi-square, solution, jacobian, edge, first_inside, first_rest)
    moves = INTERVAL_MOVES if record.quantity == "acceleration" and fit_time else 0
    for _ in range(moves):  # the fit ends on an edge of its interval: try the neighbouring one while it does better
        neighbour = best[4] + best[3]
        if best[3] == 0 or not 0 < neighbour < times.size:
            break
        low, high = _time_bounds(record, times, contact.time, neighbour, step)
        if not low < high:  # beyond the reach
            break
        candidate = solve(neighbour, best[5])
        if candidate[0] >= best[0]:
            break
        best = candidate
    for _ in range(STOP_MOVES if contact.stopped and first_rest is not None else 0):
        rest = _rest_after_modelled_stop(best, contact, mass, gravity, terms, times, fit_time, fit_speed, step)
        if rest == best[5]:  # the modelled stop falls between the last moving sample and the first at rest
            break
        candidate = solve(best[4], rest)
        if candidate[0] >= best[0]:
            break
        best = candidate
    _, solution, jacobian, _, first_inside, first_rest = best
    return _result(record, contact, mass, gravity, accelerometer, terms, noise, constraint, times, values, solution,
                   jacobian, fit_time, fit_speed, first_inside, first_rest, notes)


def _first_rest(record, contact, times) -> int | None:
    """For an acceleration record, the index of the first sample at rest after the stop the record shows (its
    length when it shows none: the model is then held moving to its end); None for depth and velocity, which are
    continuous at the stop."""
    if record.quantity != "acceleration":
        return None
    return int(np.searchsorted(times, contact.stop_time, side="left")) if contact.stopped else int(times.size)


def _rest_after_modelled_stop(best, contact, mass, gravity, terms, times, fit_time, fit_speed, step) -> int:
    """The index of the first sample after the stop of the fit ``best`` (kept inside the penetration's samples and
    the record): where the samples held at rest begin if the fit's own stop is right."""
    _, solution, _, _, first_inside, _ = best
    d1, k, contact_time, speed = _unpack(solution, contact, fit_time, fit_speed, step)
    stop = contact_time + float(penetration(mass, d1, k, gravity, speed, **(terms or {})).t_stop)
    if not np.isfinite(stop):
        return best[5]
    return int(np.clip(np.searchsorted(times, stop, side="left"), first_inside + 1, times.size - 1))


def _grid_start(record, contact, mass, gravity, accelerometer, terms, times, values, first_inside,
                first_rest) -> np.ndarray:
    """(log d1, log k) to start from: the best point of a grid about the linear fit's start, the contact held."""
    linear = start_values(record, contact, mass, gravity, accelerometer, terms)
    d1_steps = np.linspace(-np.log(START_GRID_D1), np.log(START_GRID_D1), START_GRID_POINTS)
    k_steps = np.linspace(-np.log(START_GRID_K), np.log(START_GRID_K), START_GRID_POINTS)
    candidates = [linear + (dx, dy) for dx in d1_steps for dy in k_steps]
    if contact.stopped:  # the stop the record shows: for each d1, the k whose stopping time it is
        duration = contact.stop_time - contact.time
        for dx in d1_steps:
            matched = _stop_matched_k(mass, float(np.exp(linear[0] + dx)), gravity, contact.speed, duration, linear[1])
            if matched is not None:
                candidates.append(np.array([linear[0] + dx, matched]))
    best, start = np.inf, linear
    for candidate in candidates:
        d1, k = np.exp(candidate)
        predicted = _model(record, mass, gravity, accelerometer, terms, d1, k, contact.time, contact.speed, times,
                           contact.depth_offset, first_inside, first_rest)
        misfit = float(np.sum((predicted - values) ** 2))
        if misfit < best:
            best, start = misfit, candidate
    return start


def _stop_matched_k(mass, d1, gravity, speed, duration, log_k) -> float | None:
    """log k at which the seed's law stops after ``duration`` [s] (None where no k within START_GRID_K^4 of
    exp(``log_k``) does): near it the fit's cost is smooth, while far from it the modelled stop misses the record's."""
    def excess(x):
        return float(penetration(mass, d1, float(np.exp(x)), gravity, speed).t_stop) - duration

    span = 4 * np.log(START_GRID_K)
    low, high = log_k - span, log_k + span
    try:
        if excess(low) * excess(high) > 0:
            return None
        return float(brentq(excess, low, high, xtol=1e-6))
    except (ValueError, ArithmeticError):
        return None


def _unpack(q, contact, fit_time, fit_speed, step):
    d1, k = np.exp(q[:2])
    i = 2
    contact_time = contact.time
    if fit_time:
        contact_time = contact.time + q[i] * step
        i += 1
    speed = contact.speed * (1.0 + q[i]) if fit_speed else contact.speed
    return d1, k, contact_time, speed


def _time_bounds(record, times, contact_time, first_inside, step) -> tuple[float, float]:
    """Bounds of the contact time, in sampling intervals from ``contact_time``: for an acceleration record, between
    the last free-fall sample and the first in the penetration (``first_inside``), and across a gap (masked
    samples) within the intervals the moves may reach; for depth and velocity, TIME_RANGE_SAMPLES either way."""
    if record.quantity != "acceleration":
        return -TIME_RANGE_SAMPLES, TIME_RANGE_SAMPLES
    last_out, first_in = times[max(first_inside - 1, 0)], times[min(first_inside, times.size - 1)]
    reach = (INTERVAL_MOVES + 1) * step
    return (max(last_out, contact_time - reach) - contact_time) / step, (
        min(first_in, contact_time + reach) - contact_time
    ) / step


def _solve(record, contact, mass, gravity, accelerometer, terms, noise, constraint, times, values, step, start,
           fit_time, fit_speed, first_inside, first_rest):
    """One bounded fit; returns (chi-square, solution, jacobian, edge: -1/0/+1 where the time ended on an edge)."""
    low, high = list(start - FIT_LOG_RANGE), list(start + FIT_LOG_RANGE)
    q0 = list(start)
    if fit_time:
        lo, hi = _time_bounds(record, times, contact.time, first_inside, step)
        low.append(lo)
        high.append(hi)
        q0.append(float(np.clip(0.0, lo + 1e-6 * (hi - lo), hi - 1e-6 * (hi - lo))))
    if fit_speed:
        low.append(-SPEED_RANGE)
        high.append(SPEED_RANGE)
        q0.append(0.0)

    if fit_time:  # the start's time: the best of a scan across its interval (the cost is steep in it)
        d1, k = np.exp(start)
        scan = np.linspace(low[2], high[2], TIME_SCAN_POINTS)
        costs = [
            np.sum((_model(record, mass, gravity, accelerometer, terms, d1, k, contact.time + tau * step,
                           contact.speed, times, contact.depth_offset, first_inside, first_rest) - values) ** 2)
            for tau in scan
        ]
        q0[2] = float(np.clip(scan[int(np.argmin(costs))], low[2] + 1e-6 * (high[2] - low[2]),
                              high[2] - 1e-6 * (high[2] - low[2])))

    def residual(q):
        d1, k, contact_time, speed = _unpack(q, contact, fit_time, fit_speed, step)
        predicted = _model(record, mass, gravity, accelerometer, terms, d1, k, contact_time, speed, times,
                           contact.depth_offset, first_inside, first_rest)
        out = [(predicted - values) / noise]
        if fit_time and constraint.time is not None:
            out.append([(contact_time - constraint.time) / constraint.time_sigma])
        if fit_speed and constraint.speed is not None:
            out.append([(speed - constraint.speed) / constraint.speed_sigma])
        return np.concatenate(out)

    result = least_squares(residual, q0, bounds=(low, high), method="trf", xtol=FIT_XTOL,
                           ftol=FIT_FTOL, max_nfev=2000)
    if result.status <= 0:
        raise ConvergenceError(f"{record.source}: the fit of d1, k and the contact did not converge: {result.message}")
    edge = 0
    if fit_time and record.quantity == "acceleration":
        tau = result.x[2]
        if tau - low[2] < EDGE_TOLERANCE and first_inside > 1:
            edge = -1
        elif high[2] - tau < EDGE_TOLERANCE and first_inside < times.size - 1:
            edge = +1
    return float(result.fun @ result.fun), result.x, result.jac, edge


def _result(record, contact, mass, gravity, accelerometer, terms, noise, constraint, times, values, q, jacobian,
            fit_time, fit_speed, first_inside, first_rest, notes) -> tuple[Fit, Contact]:
    d1, k, contact_time, speed = _unpack(q, contact, fit_time, fit_speed, step := float(np.median(np.diff(times))))
    scale = [d1, k] + ([step] if fit_time else []) + ([contact.speed] if fit_speed else [])
    se, _, cov = covariance_of(jacobian, 1.0, np.array(scale))
    predicted = _model(record, mass, gravity, accelerometer, terms, d1, k, contact_time, speed, times,
                       contact.depth_offset, first_inside, first_rest)
    raw = values - predicted
    fitted = replace(contact, time=float(contact_time), speed=float(speed))
    if first_rest is not None and contact.stopped:  # an acceleration record: the stop is the fit's own
        stop = contact_time + float(penetration(mass, d1, k, gravity, speed, **(terms or {})).t_stop)
        if np.isfinite(stop):
            fitted = replace(fitted, stop_time=float(stop), stop_how=f"{contact.stop_how}; fitted: {stop:.6g} s")
    inside = times >= fitted.time  # the penetration and the rest after it: the law predicts both
    correlation = float(cov[0, 1] / np.sqrt(cov[0, 0] * cov[1, 1])) if np.all(np.isfinite(cov[:2, :2])) else 0.0
    time_se = float(se[2]) if fit_time else float(constraint.time_sigma if constraint.time is not None else 0.0)
    speed_se = float(se[-1]) if fit_speed else 0.0
    if fit_speed and abs(q[-1]) >= SPEED_RANGE * (1 - 1e-6):  # not a minimum: the errors do not describe it
        notes.append(f"{EDGE_NOTE}: the contact speed ended on the edge of its range (+-{SPEED_RANGE:.0%} of the "
                     "detected speed); give `impact_speed`")
    parts = []
    if fit_time:
        parts.append(f"time {contact_time:.6g} +- {time_se:.2g} s")
    if fit_speed:
        parts.append(f"speed {speed:.4g} +- {speed_se:.2g} m/s")
    how = contact.how + ("; fitted with d1 and k: " + ", ".join(parts) if parts else "") + "".join(f"; {n}" for n in notes)
    fitted = replace(fitted, how=how, time_stderr=time_se, speed_stderr=speed_se)
    fit = Fit(
        "trajectory",
        float(d1),
        float(se[0]),
        float(k),
        float(se[1]),
        correlation,
        float(np.sqrt(np.mean(raw[inside] ** 2))) if inside.any() else float(np.sqrt(np.mean(raw**2))),
        int(inside.sum()),
        covariance=cov[:2, :2],
        residuals=raw[inside],
        message=f"d1, k{', contact time' if fit_time else ''}{', contact speed' if fit_speed else ''} fitted over "
        f"{times.size} samples, weighted by the noise",
        evaluations=1,
        noise=float(noise),
        parameters=2 + int(fit_time) + int(fit_speed),
    )
    return fit, fitted
