r"""The drag law's own scatter against real beds: how far a laboratory drop's k falls from the law's k, beyond the
drop's measurement error (issue 20, docs/model.md "The law's scatter").

For the fitted rows :math:`i` of a drop table (the seed's Table 2), with the law's :math:`k_i` from the grain table
and the model's constants, the residuals :math:`r_i = \ln(k_{\mathrm{measured},i}/k_i)` scatter by

.. math:: s^2 = \frac{1}{N - 3} \sum_i r_i^2

(three constants, C, alpha and R, were fitted on such rows). Each row is the mean of five runs, whose own scatter
(the printed error :math:`\epsilon_i`, a standard deviation over the runs) a single record sees in full but a mean
only as :math:`\epsilon_i^2/5`. The scatter of one record's :math:`\ln k` about the law is therefore

.. math:: \sigma_{\ln k}^2 = s^2 + \left(1 - \frac{1}{n_\mathrm{runs}}\right) \overline{(\epsilon_i / k_i)^2},

with the standard error :math:`\sigma_{\ln k} / \sqrt{2 (N - 3)}` of a standard deviation from :math:`N - 3` degrees
of freedom. The residuals are not all random: a material's rows trend with speed (the rigid rows fall as v0 rises, as
the seed notes), and this scatter is the law's error at a bed it was not told apart from, not a noise that averages
out over drops into one bed.
"""

from __future__ import annotations

import math

import numpy as np

from ...exceptions import InputError
from ...physics.constants import ModelConstants
from .experiments import Experiments

#: Constants fitted on such rows (C, alpha, R), and the runs each row of the seed's Table 2 averages.
FITTED_CONSTANTS = 3
RUNS_PER_ROW = 5


def depth_drag_scatter(data: Experiments, model: ModelConstants, runs: int = RUNS_PER_ROW) -> tuple[float, float, int]:
    """(sigma of ln k about the law for one record, its standard error, the rows used) from the fitted rows of
    ``data`` under ``model``'s constants (see the module docstring)."""
    fitted = data.fitted
    rows = int(fitted.sum())
    if rows <= FITTED_CONSTANTS + 1:
        raise InputError(f"{data.source}: {rows} fitted rows cannot give the law's scatter (needs {FITTED_CONSTANTS + 2})")
    law = data.drag_parameters(model).k[fitted]
    residual = np.log(data.k[fitted] / law)
    dof = rows - FITTED_CONSTANTS
    runs_share = (1.0 - 1.0 / runs) * float(np.mean((data.k_err[fitted] / data.k[fitted]) ** 2))
    sigma = math.sqrt(float(residual @ residual) / dof + runs_share)
    return sigma, sigma / math.sqrt(2.0 * dof), rows
