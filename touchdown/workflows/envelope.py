"""Design envelope of a trade study: the largest contact speed (or drop height) within depth and deceleration limits."""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ..exceptions import ConvergenceError
from ..physics.constants import ModelConstants
from .study import CONSTANTS, DRAWN, Grid, contact_speed, group_draws, outcome

#: Upper end of the envelope search in contact speed [m/s] (40 times the seed experiments' fastest drop).
ENVELOPE_SPEED_CAP = 100.0
#: Relative tolerance of the envelope root (the limit's speed or height).
ENVELOPE_RTOL = 1e-10
#: Most Brent iterations allowed.
ENVELOPE_MAX_ITERATIONS = 200
_UNITS = {"contact_speed": "m/s", "drop_height": "m"}


def design_envelope(grid: Grid, model: ModelConstants) -> pd.DataFrame:
    """Per group, the largest contact speed (or drop height) whose z_max and peak deceleration stay within the
    study's limits at its percentile (the nominal values without Monte Carlo), solved by Brent's method.

    Both quantities grow with the speed (and the height) for every draw, so their percentiles do too and the limit
    is one root; a limit already exceeded at rest gives 0, one never reached below ``ENVELOPE_SPEED_CAP`` gives inf.
    """
    study = grid.study
    limits = {"depth": study.max_depth, "deceleration": study.max_deceleration}
    limits = {name: value for name, value in limits.items() if value is not None}
    records = []
    for i, group in enumerate(grid.groups):
        draws = group_draws(grid, model, i)
        if draws is None:
            sample = {name: np.array([getattr(group, name)]) for name in DRAWN}
            constants = None
        else:
            sample = {name: draws[name][0] for name in DRAWN}
            constants = {name: draws[name][0] for name in CONSTANTS}
        level = study.percentile if draws is not None else 50.0  # the median of one value is the value

        def metrics(value, sample=sample, constants=constants, group=group, level=level):
            speed = contact_speed(study.variable, value, sample["gravity"], study.separation_speed)
            *_, result = outcome(
                model,
                group.mass,
                group.diameter,
                sample["gravity"],
                speed,
                sample["friction"],
                sample["bulk_density"],
                sample["grain_strength"],
                constants,
            )
            return {
                "depth": np.percentile(result.z_max, level),
                "deceleration": np.percentile(result.peak_deceleration, level),
            }

        cap = ENVELOPE_SPEED_CAP
        if study.variable == "drop_height":
            cap = ENVELOPE_SPEED_CAP**2 / (2.0 * group.gravity)
        best, binding, status = np.inf, "none", f"limits not reached below {cap:.4g} {_UNITS[study.variable]}"
        at_zero, at_cap = metrics(0.0), metrics(cap)
        for name, limit in limits.items():
            if at_zero[name] > limit:
                best, binding, status = (
                    0.0,
                    name,
                    f"{name} limit exceeded even at zero {study.variable.replace('_', ' ')}",
                )
                break
            if at_cap[name] <= limit:
                continue
            root, info = brentq(
                lambda q, name=name, limit=limit: metrics(q)[name] - limit,
                0.0,
                cap,
                xtol=1e-14 * cap,
                rtol=ENVELOPE_RTOL,
                maxiter=ENVELOPE_MAX_ITERATIONS,
                full_output=True,
                disp=False,
            )
            if not info.converged:
                raise ConvergenceError(
                    f"envelope of {group.probe} on {group.body} ({group.regolith}) did not "
                    f"converge to rtol={ENVELOPE_RTOL:g} in {ENVELOPE_MAX_ITERATIONS} iterations"
                )
            if root < best:
                best, binding, status = root, name, "solved"
        at = metrics(best) if np.isfinite(best) else {"depth": np.nan, "deceleration": np.nan}
        records.append(
            {
                "body": group.body,
                "gravity_case": group.gravity_case,
                "probe": group.probe,
                "regolith": group.regolith,
                f"max_{study.variable} [{_UNITS[study.variable]}]": best,
                "limited_by": binding,
                "z_max_at_limit [m]": at["depth"],
                "peak_deceleration_at_limit [m/s2]": at["deceleration"],
                "basis": f"p{level:g} of {study.samples} draws" if draws is not None else "nominal",
                "status": status,
            }
        )
    return pd.DataFrame.from_records(records)
