"""Fitting the drag law to a telemetry record: three methods, each giving d1 and k with standard errors.

1. ``linear``: a - g = -(1/d1) v^2 - (k/m) z is linear in 1/d1 and k/m once a, v and z are known at the same
   samples: from a depth record by a smoothing spline (scipy, smoothing chosen by generalized cross-validation) and
   its derivatives, from a velocity record by its spline, derivative and antiderivative, from an acceleration record by
   integration from the contact speed.
2. ``vz``: nonlinear least squares of the closed-form v(z) (the seed's Eq. 2) against the record's v(z) pairs.
3. ``trajectory``: nonlinear least squares of the recorded quantity against time, against the forward model.
Standard errors and the d1-k correlation come from the (linearized) covariance scaled by the residual variance.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.interpolate import make_smoothing_spline
from scipy.optimize import least_squares

from ...exceptions import ConvergenceError, InputError
from ...kernels import speed_at_depth
from ...kernels.scaling import acceleration
from ...kernels.trajectory import sample_motion
from .contact import Contact
from .telemetry import Record

METHODS = ("linear", "vz", "trajectory")
#: Fewest samples between contact and stop that a fit accepts.
MIN_SAMPLES = 8
#: At most this many samples feed the linear fit that starts the nonlinear ones.
START_SAMPLES = 400
#: Tolerances of the nonlinear fits (scipy least_squares xtol and ftol).
FIT_XTOL = 1e-10
FIT_FTOL = 1e-12
#: Largest change of log d1 or log k from their starting values that a fit may try (a factor of 1e16). A trial
#: beyond it gets REFUSED_RESIDUAL, which no step accepts, so that Levenberg-Marquardt steps along a flat valley
#: (k barely constrained by a short record) cannot underflow k to 0, a probe that never stops.
FIT_LOG_RANGE = float(np.log(1e16))
REFUSED_RESIDUAL = 1e100
#: Singular values of a fit's jacobian below this share of the largest mark a direction the data do not constrain.
RANK_RTOL = 1e-12


@dataclass(frozen=True)
class Fit:
    """A fit of d1 [m] and k [kg/s2] to a record, reported as lmfit reports one: the values with their standard
    errors, correlation and covariance, and what the optimizer did (success, message, evaluations), with the
    residuals (in the record's SI unit), degrees of freedom and chi-square (unweighted: the sum of squared residuals,
    in the record's unit squared; reduced, the residual variance)."""

    method: str
    d1: float
    d1_stderr: float
    k: float
    k_stderr: float
    correlation: float
    rms: float
    samples: int
    covariance: np.ndarray = field(default_factory=lambda: np.full((2, 2), np.nan), compare=False)  # of (d1, k), SI
    residuals: np.ndarray = field(default_factory=lambda: np.empty(0), compare=False)
    success: bool = True
    message: str = ""
    evaluations: int = 1
    noise: float = float("nan")  # the record's noise [record unit] the residuals were weighted by (NaN: unweighted)
    parameters: int = 2  # d1 and k, and the contact's time and speed where they were fitted with them
    widened: float = 1.0  # the factor the errors were widened by for a misfit (goodness.py)

    @property
    def degrees_of_freedom(self) -> int:
        """Samples fitted less the parameters."""
        return max(self.samples - self.parameters, 0)

    @property
    def normalized_chi_square(self) -> float:
        """chi-square of the residuals in units of the record's noise, per degree of freedom: about 1 for a law that
        describes the record (NaN for a fit that was not weighted by a noise)."""
        return self.chi_square / self.noise**2 / max(self.degrees_of_freedom, 1)

    @property
    def chi_square(self) -> float:
        """Sum of the squared residuals (unweighted) [record unit^2]."""
        return float(self.residuals @ self.residuals)

    @property
    def reduced_chi_square(self) -> float:
        """chi-square per degree of freedom: the residual variance [record unit^2]."""
        return self.chi_square / max(self.degrees_of_freedom, 1)

    def to_dict(self) -> dict:
        """JSON-ready: values with units and errors, the covariance (None where infinite), the optimizer's record."""

        def finite(x):
            return float(x) if np.isfinite(x) else None

        return {
            "method": self.method,
            "d1": {"value": self.d1, "unit": "m", "stderr": finite(self.d1_stderr)},
            "k": {"value": self.k, "unit": "kg / s2", "stderr": finite(self.k_stderr)},
            "correlation": self.correlation,
            "covariance": [[finite(x) for x in row] for row in np.asarray(self.covariance)],
            "covariance_units": [["m2", "kg m / s2"], ["kg m / s2", "kg2 / s4"]],
            "success": self.success,
            "message": self.message,
            "evaluations": self.evaluations,
            "samples": self.samples,
            "degrees_of_freedom": self.degrees_of_freedom,
            "rms": self.rms,
            "chi_square": self.chi_square,
            "reduced_chi_square": self.reduced_chi_square,
            "noise": None if not np.isfinite(self.noise) else self.noise,
            "normalized_chi_square": None if not np.isfinite(self.noise) else self.normalized_chi_square,
            "parameters": self.parameters,
        }

    def report(self) -> str:
        """A readable summary, as lmfit's fit_report."""
        return "\n".join(
            [
                f"fit ({self.method}): {'success' if self.success else 'FAILED'}; {self.message}".rstrip("; "),
                f"  evaluations {self.evaluations}, samples {self.samples}, degrees of freedom "
                f"{self.degrees_of_freedom}",
                f"  chi-square {self.chi_square:.4g}, reduced {self.reduced_chi_square:.4g} (record units^2), rms "
                f"{self.rms:.3g}",
                f"  d1 = {self.d1:.6g} +- {self.d1_stderr:.2g} m",
                f"  k  = {self.k:.6g} +- {self.k_stderr:.2g} kg/s2",
                f"  correlation(d1, k) = {self.correlation:+.3f}",
            ]
        )


def penetration_window(record: Record, contact: Contact) -> np.ndarray:
    """Boolean mask of the samples between contact and the stop."""
    window = (record.time >= contact.time) & (record.time <= contact.stop_time)
    if window.sum() < MIN_SAMPLES:
        raise InputError(
            f"{record.source}: {int(window.sum())} samples between contact and stop; the fit needs at "
            f"least {MIN_SAMPLES} (record faster, or give `impact_time`)"
        )
    return window


class _ScaledSpline:
    """A smoothing spline fitted on time scaled to [0, 1] and values scaled to unit size (GCV misjudges raw SI
    scales such as milliseconds and millimetres), evaluated and differentiated in SI."""

    def __init__(self, t, y):
        self.t0, self.span = float(t[0]), float(t[-1] - t[0])
        self.scale = float(np.max(np.abs(y))) or 1.0
        try:
            self.spline = make_smoothing_spline((t - self.t0) / self.span, y / self.scale)
        except (ValueError, np.linalg.LinAlgError) as exc:  # GCV can be ill-posed on long, nearly flat records
            raise InputError(f"the smoothing spline of the record failed ({exc}); use `method` trajectory") from None

    def __call__(self, t, derivative=0):
        s = (np.asarray(t, float) - self.t0) / self.span
        f = self.spline if derivative == 0 else self.spline.derivative(derivative)
        return f(s) * self.scale / self.span**derivative


def kinematics(record: Record, contact: Contact, gravity: float, accelerometer: bool):
    """(t, z, v, a) in SI between contact and stop, with z measured from the contact point."""
    window = penetration_window(record, contact)
    t = record.time[window]
    if record.quantity == "depth":
        spline = _ScaledSpline(t, record.values[window])
        z0 = float(spline(contact.time))
        return t, spline(t) - z0, spline(t, 1), spline(t, 2)
    if record.quantity == "velocity":
        spline = _ScaledSpline(t, record.values[window])
        v = spline(t)
        z = cumulative_trapezoid(v, t, initial=0.0) + 0.5 * (v[0] + contact.speed) * (t[0] - contact.time)
        return t, z, v, spline(t, 1)
    a = record.values[window] + (gravity if accelerometer else 0.0)
    lead = t[0] - contact.time  # contact falls between samples: the first is this far into the penetration
    v = contact.speed + a[0] * lead + cumulative_trapezoid(a, t, initial=0.0)
    z = cumulative_trapezoid(v, t, initial=0.0) + 0.5 * (contact.speed + v[0]) * lead
    return t, z, v, a


def covariance_of(jacobian, variance, scale):
    r"""Standard errors, d1-k correlation and covariance of the parameters of a least-squares fit whose jacobian is
    ``jacobian``, for residuals of ``variance``, each parameter times ``scale`` (the covariance on both sides).

    The covariance is :math:`\sigma^2 (J^T J)^{-1}` from the singular values of J: a direction the data do not
    constrain (a singular value below ``RANK_RTOL`` times the largest) has infinite variance, so that a parameter
    along it gets an infinite standard error (a pseudo-inverse would give it none).
    """
    _, singular, directions = np.linalg.svd(jacobian, full_matrices=False)
    cov = np.zeros((directions.shape[1],) * 2)
    for value, direction in zip(singular, directions, strict=True):
        outer = np.outer(direction, direction)
        if value > RANK_RTOL * singular.max():
            cov += outer / value**2
        else:
            cov += np.where(outer == 0.0, 0.0, np.inf)
    cov[np.isfinite(cov)] *= variance  # an unconstrained direction stays so, even for a noiseless record
    se = np.sqrt(np.diag(cov)) * scale
    finite = np.all(np.isfinite(cov[:2, :2])) and cov[0, 0] > 0 and cov[1, 1] > 0
    corr = float(cov[0, 1] / np.sqrt(cov[0, 0] * cov[1, 1])) if finite else 0.0
    with np.errstate(invalid="ignore"):  # inf * 0 where a direction is unconstrained and a scale vanishes
        return se, corr, cov * np.outer(scale, scale)


def _errors(jacobian, residual, scale, covariance: bool = False):
    """:func:`covariance_of` scaled by the residual variance (the noise estimated from the fit itself)."""
    dof = max(residual.size - 2, 1)
    se, corr, cov = covariance_of(jacobian, float(residual @ residual) / dof, scale)
    return (se, corr, cov) if covariance else (se, corr)


def _extra_deceleration(terms, mass, depth, velocity):
    """The deceleration [m/s2] of the law's known extra terms ``terms`` (the kernels' keywords, e.g. the bulk
    resistance F_b(z)/m) at ``depth`` and ``velocity``: the one equation of motion without gravity and the drag; 0
    without terms."""
    if not terms:
        return 0.0
    return -acceleration(mass, np.inf, 0.0, 0.0, depth, velocity, **terms)


def fit_linear(record, contact, mass, gravity, accelerometer, terms=None) -> Fit:
    """Method 1: linear least squares of g - a - F_b(z)/m = v^2/d1 + (k/m) z (F_b/m the deceleration of the law's
    known extra ``terms``, such as the bulk-strength model's p_b on the contact section; 0 without: the fit stays
    linear in 1/d1 and k/m)."""
    t, z, v, a = kinematics(record, contact, gravity, accelerometer)
    design = np.column_stack([v**2, z])
    target = gravity - a - _extra_deceleration(terms, mass, z, v)
    (inverse_d1, kappa), *_ = np.linalg.lstsq(design, target, rcond=None)
    residual = target - design @ (inverse_d1, kappa)
    d1 = 1.0 / inverse_d1
    # d1 = 1/p, k = m kappa: d(d1)/dp = -1/p^2, so the errors scale by 1/p^2 and m, and the correlation changes sign
    jacobian_of_change = np.array([-(d1**2), mass])
    (se_d1, se_k), corr, cov = _errors(design, residual, np.abs(jacobian_of_change), covariance=True)
    cov = cov * np.sign(np.outer(jacobian_of_change, jacobian_of_change))
    return Fit(
        "linear",
        d1,
        float(se_d1),
        mass * kappa,
        float(se_k),
        -corr,
        float(np.sqrt(np.mean(residual**2))),
        int(t.size),
        covariance=cov,
        residuals=residual,
        message="linear least squares (exact solution)",
    )


def start_values(record, contact, mass, gravity, accelerometer, terms=None):
    """Starting values of (log d1, log k) from the linear fit, with guards for an unphysical start."""
    step = max(1, int(np.ceil(penetration_window(record, contact).sum() / START_SAMPLES)))
    thinned = replace(record, time=record.time[::step], values=record.values[::step])  # the start needs no more
    try:
        first = fit_linear(thinned, contact, mass, gravity, accelerometer, terms)
        d1, k = first.d1, first.k
    except (InputError, np.linalg.LinAlgError):
        d1 = k = np.nan
    if not (np.isfinite(d1) and d1 > 0):
        d1 = max(contact.speed, 1e-6) * max(contact.stop_time - contact.time, 1e-9)
    if not (np.isfinite(k) and k > 0):
        depth = max(contact.speed * (contact.stop_time - contact.time), 1e-9)
        k = mass * (contact.speed**2 + 2 * gravity * depth) / depth**2
    return np.log([d1, k])


def fit_vz(record, contact, mass, gravity, accelerometer, terms=None) -> Fit:
    """Method 2: the closed-form v(z) of the seed's Eq. 2 (with ``terms``, of the law with its extra terms) against the
    record's v(z)."""
    _, z, v, _ = kinematics(record, contact, gravity, accelerometer)
    v0 = contact.speed

    def residual(p):
        d1, k = np.exp(p)
        return speed_at_depth(mass, d1, k, gravity, v0, z, **(terms or {})) - v

    return _nonlinear("vz", residual, start_values(record, contact, mass, gravity, accelerometer, terms), z.size)


def fit_trajectory(record, contact, mass, gravity, accelerometer, terms=None) -> Fit:
    """Method 3: the recorded quantity against time, against the forward model, from contact to the stop; a depth
    record to its end, since the model holds the rest after its stop and a window cut at the record's noisy maximum
    depth would select the noise it fits (seeded fits of a 1 g camera track: bias of ln k -0.006 -> -0.0007, spread
    0.025 -> 0.022). An acceleration record keeps to the stop: its rest gave the sensor's zero."""
    window = penetration_window(record, contact)
    if contact.stopped and record.quantity == "depth":
        window = record.time >= contact.time
    times, recorded = record.time[window], record.values[window]

    def residual(p):
        d1, k = np.exp(p)
        return model_quantity(record, contact, mass, gravity, accelerometer, d1, k, times, terms) - recorded

    start = start_values(record, contact, mass, gravity, accelerometer, terms)
    return _nonlinear("trajectory", residual, start, times.size)


def model_quantity(
    record: Record, contact: Contact, mass, gravity, accelerometer, d1, k, times, terms=None
) -> np.ndarray:
    """The record's quantity at ``times`` as the drag law with (d1, k) (and the law's extra terms ``terms``) predicts
    it (depth offset to the record's depth at contact; accelerometer readings as a - g)."""
    depth, velocity, acceleration = sample_motion(
        mass, d1, k, gravity, contact.speed, times - contact.time, **(terms or {})
    )
    if record.quantity == "depth":
        return depth + contact.depth_offset
    if record.quantity == "velocity":
        return velocity
    return acceleration - (gravity if accelerometer else 0.0)


def _nonlinear(method, residual, start, samples) -> Fit:
    refused = np.full(samples, REFUSED_RESIDUAL)

    def within_range(p):
        return refused if np.any(np.abs(p - start) > FIT_LOG_RANGE) else residual(p)

    result = least_squares(within_range, start, xtol=FIT_XTOL, ftol=FIT_FTOL, method="lm" if samples > 2 else "trf")
    if not result.success:
        raise ConvergenceError(f"{method} fit did not converge: {result.message}")
    d1, k = np.exp(result.x)
    # the fit is in (log d1, log k): the errors and covariance of (d1, k) follow by d(d1) = d1 d(log d1)
    (se_d1, se_k), corr, cov = _errors(result.jac, result.fun, np.array([d1, k]), covariance=True)
    return Fit(
        method,
        float(d1),
        float(se_d1),
        float(k),
        float(se_k),
        corr,
        float(np.sqrt(np.mean(result.fun**2))),
        samples,
        covariance=cov,
        residuals=np.asarray(result.fun),
        success=bool(result.success),
        message=str(result.message),
        evaluations=int(result.nfev),
    )


FITTERS = {"linear": fit_linear, "vz": fit_vz, "trajectory": fit_trajectory}


@dataclass(frozen=True)
class Bootstrap:
    """Standard errors and correlation of d1 and k from refits to resampled residuals."""

    d1_stderr: float
    k_stderr: float
    correlation: float
    resamples: int


def residual_bootstrap(
    record: Record,
    contact: Contact,
    fit: Fit,
    mass,
    gravity,
    accelerometer,
    resamples: int,
    seed: int | None = None,
    terms=None,
) -> Bootstrap:
    """Refit ``resamples`` records made of the fitted model plus residuals drawn with replacement (seeded).

    The residuals are those of the recorded quantity between contact and stop, so the same bootstrap serves every
    method; a refit that fails is skipped and counted out.
    """
    rng = np.random.default_rng(seed)
    window = penetration_window(record, contact)
    model = np.zeros_like(record.values)
    model[window] = model_quantity(
        record, contact, mass, gravity, accelerometer, fit.d1, fit.k, record.time[window], terms
    )
    residual = record.values[window] - model[window]
    fitter = FITTERS[fit.method]
    draws = []
    for _ in range(resamples):
        values = record.values.copy()
        values[window] = model[window] + rng.choice(residual, residual.size, replace=True)
        try:
            refit = fitter(replace(record, values=values), contact, mass, gravity, accelerometer, terms)
        except (InputError, ConvergenceError):
            continue
        draws.append((refit.d1, refit.k))
    if len(draws) < 3:
        raise ConvergenceError(f"residual bootstrap: only {len(draws)} of {resamples} refits succeeded")
    draws = np.array(draws)
    return Bootstrap(
        float(np.std(draws[:, 0], ddof=1)),
        float(np.std(draws[:, 1], ddof=1)),
        float(np.corrcoef(draws.T)[0, 1]),
        len(draws),
    )
