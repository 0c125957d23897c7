r"""Whether the drag law describes a record: its residual over the penetration against the record's own noise.

With the residuals :math:`r_i` of the fit over the :math:`n` samples of the penetration, :math:`p` fitted parameters
and the noise :math:`\sigma` measured on the record's quiet segments with :math:`\nu_\sigma` degrees of freedom, the
normalized chi-square

.. math:: \chi^2_\nu = \frac{1}{n - p} \sum_i \left(\frac{r_i}{\sigma}\right)^2

of a law that describes the record is a ratio of two independent variance estimates of the same noise, so it follows
Fisher's F distribution with :math:`(n - p, \nu_\sigma)` degrees of freedom. The fit is a misfit when
:math:`\chi^2_\nu` exceeds the F distribution's upper quantile at ``MISFIT_PROBABILITY`` (a correct fit exceeds it
once in a thousand). A misfit's standard errors are widened by :math:`\sqrt{\chi^2_\nu}` (Birge's ratio, as the
Particle Data Group scales discrepant measurements), and the report says that the law does not describe the record.
Where the record has no quiet segment the noise is the residual itself, and the fit cannot be judged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.stats import f as fisher

from .fitting import Fit
from .noise import Noise

#: A fit the law describes exceeds the threshold with this probability.
MISFIT_PROBABILITY = 1e-3


@dataclass(frozen=True)
class Goodness:
    """The normalized chi-square of a fit over the penetration, the threshold a correct fit stays below, and the
    factor its errors were widened by (1: not widened). ``judged`` is False when the noise is the fit's residual."""

    normalized_chi_square: float
    threshold: float
    degrees_of_freedom: int
    judged: bool

    @property
    def misfit(self) -> bool:
        return self.judged and self.normalized_chi_square > self.threshold

    @property
    def rms_over_noise(self) -> float:
        return math.sqrt(self.normalized_chi_square)

    @property
    def widening(self) -> float:
        return self.rms_over_noise if self.misfit else 1.0

    def describe(self) -> str:
        if not self.judged:
            return "not judged: the noise is the fit's own residual (the record has no free fall nor rest)"
        verdict = "the law does not describe the record" if self.misfit else "consistent with the noise"
        return (
            f"chi-square / dof = {self.normalized_chi_square:.3g} over {self.degrees_of_freedom} degrees of freedom "
            f"(rms {self.rms_over_noise:.3g} x the noise; a correct fit stays below {self.threshold:.3g} but once in "
            f"{1 / MISFIT_PROBABILITY:.0f}): {verdict}"
        )

    def warning(self) -> str:
        return (
            f"the fit's residual is {self.rms_over_noise:.3g} x the record's noise (chi-square / dof "
            f"{self.normalized_chi_square:.3g}, above the {self.threshold:.3g} a fit the law describes stays below): "
            f"the law does not describe this record, so the errors of d1 and k are widened {self.widening:.3g}x; "
            "check the contact, the sensor (clipping, filtering) and whether the bed is the law's"
        )

    def to_dict(self) -> dict:
        return {
            "normalized_chi_square": self.normalized_chi_square,
            "threshold": self.threshold,
            "degrees_of_freedom": self.degrees_of_freedom,
            "judged": self.judged,
            "misfit": self.misfit,
            "widening": self.widening,
        }


def judge_fit(fit: Fit, noise: Noise) -> Goodness:
    """The :class:`Goodness` of ``fit`` against the record's ``noise``."""
    dof = fit.degrees_of_freedom
    chi = fit.chi_square / noise.sigma**2 / max(dof, 1)
    if not noise.from_record or dof == 0:
        return Goodness(chi, math.inf, dof, False)
    return Goodness(chi, float(fisher.isf(MISFIT_PROBABILITY, dof, noise.degrees_of_freedom)), dof, True)
