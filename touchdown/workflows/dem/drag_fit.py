"""The seed's drag law fitted to a discrete-element trace: the d1 and k that make the law's depth follow the probe's
(issue 22, item 2: the calibration set of the low-gravity law, issue 23).

The fit covers the motion and the rest after it: fitted only up to the stop, a law with k -> 0, coasting at its
terminal speed sqrt(g d1), follows the slowing probe as well as the right one; the samples at rest, where the law
must have stopped too, tell them apart.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import least_squares

from ...exceptions import ConvergenceError
from ...kernels.trajectory import sample_motion
from .result import DemResult

#: Tolerances of the least-squares fit (in log d1 and log k, and the cost).
FIT_XTOL = 1e-10
FIT_FTOL = 1e-12
FIT_MAX_EVALUATIONS = 400
#: The fit starts from the law's d1 and k, and keeps within this factor of them either way.
FIT_RANGE = 1e3


@dataclass(frozen=True)
class DragFit:
    """The law's inverse drag length 1/d1 [1/m] (0: no inertial drag, d1 = inf) and k [N/m] fitted to one trace,
    with their standard errors (from the fit's Jacobian and its residual rms, a lower bound where the residual is
    systematic), the rms depth residual [m], and the samples used (from contact to the trace's end)."""

    inverse_d1: float
    inverse_d1_err: float
    k: float
    k_err: float
    rms: float
    samples: int

    @property
    def d1(self) -> float:
        """d1 [m] (inf where the fit finds no inertial drag)."""
        return 1 / self.inverse_d1 if self.inverse_d1 > 0 else math.inf

    def to_dict(self) -> dict:
        return asdict(self) | {"d1": self.d1 if math.isfinite(self.d1) else None}


def fit_drag(result: DemResult, start_d1: float, start_k: float) -> DragFit:
    """Fit d1 and k of ``m z'' = m g - m z'^2/d1 - k z`` to the depth of ``result`` from contact to its end (the
    motion and the rest after it), the contact speed and gravity those of the run, starting from ``start_d1`` [m]
    and ``start_k`` [N/m] (the law's for the scene). :class:`ConvergenceError` when the fit does not converge."""
    s = result.setup
    if not (start_d1 > 0 and start_k > 0 and math.isfinite(start_d1) and math.isfinite(start_k)):
        raise ValueError(f"the fit needs a positive finite start, got d1 = {start_d1}, k = {start_k}")
    after = result.time >= 0
    times, depth = result.time[after], result.depth[after]
    if times.size < 5:
        raise ConvergenceError(f"the trace has {times.size} samples after contact: too few to fit d1 and k")
    # the inertial drag as start_d1 / d1 >= 0 (0: none, d1 = inf, which a slow drop cannot tell from a weak one)
    start = np.array([1.0, math.log(start_k)])
    lower, upper = np.array([0.0, start[1] - math.log(FIT_RANGE)]), np.array([FIT_RANGE, start[1] + math.log(FIT_RANGE)])

    def residual(x):
        d1 = start_d1 / x[0] if x[0] > 0 else math.inf
        return sample_motion(s.probe_mass, d1, math.exp(x[1]), s.gravity, s.contact_speed, times)[0] - depth

    solution = least_squares(residual, start, bounds=(lower, upper), xtol=FIT_XTOL, ftol=FIT_FTOL,
                             max_nfev=FIT_MAX_EVALUATIONS, x_scale=1.0)
    if solution.status <= 0:
        raise ConvergenceError(f"the drag fit did not converge: {solution.message}")
    rms = float(np.sqrt(np.mean(solution.fun**2)))
    try:
        covariance = np.linalg.inv(solution.jac.T @ solution.jac) * rms**2 * times.size / max(times.size - 2, 1)
        errors = np.sqrt(np.clip(np.diag(covariance), 0, None))
    except np.linalg.LinAlgError:
        errors = np.array([math.inf, math.inf])
    inverse, k = solution.x[0] / start_d1, math.exp(solution.x[1])
    return DragFit(float(inverse), float(errors[0] / start_d1), float(k), float(k * errors[1]), rms, int(times.size))
