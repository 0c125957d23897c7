"""Reproduce the seed's Table 2 comparisons: every row's z_max from its printed d1 and k and from the grain table."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ...catalogue import Catalog
from ...kernels import penetration
from ...physics.constants import ModelConstants
from ...physics.drag import strength_regime
from .calibration import Calibration, calibrate
from .experiments import load_experiments


@dataclass(frozen=True)
class Reproduction:
    """Per-row comparison table (SI) and the refit of the fracture law on the same data."""

    table: pd.DataFrame
    calibration: Calibration
    model: ModelConstants

    def summary(self) -> dict[str, float]:
        fitted = self.table["d1 [m]"].notna()
        printed = self.table.loc[fitted, "z_max from d1, k [m]"] / self.table.loc[fitted, "z_max [m]"]
        catalogue = np.log10(self.table["z_max from catalogue [m]"] / self.table["z_max [m]"])
        return {
            "printed_median_ratio": float(np.median(printed)),
            "printed_min_ratio": float(printed.min()),
            "printed_max_ratio": float(printed.max()),
            "catalogue_rms_log10_fitted_rows": float(np.sqrt(np.mean(catalogue[fitted] ** 2))),
            "catalogue_rms_log10_all_rows": float(np.sqrt(np.mean(catalogue**2))),
            "cross_validated_rms_log10": self.calibration.cross_validated_rms,
        }

    def markdown(self) -> str:
        """The comparison as a Markdown table (mm), one row per drop."""
        lines = [
            "| target | v0 [m/s] | z_max measured [mm] | from printed d1, k [mm] | from catalogue [mm] | Pi' | regime |",
            "|---|---|---|---|---|---|---|",
        ]
        for _, row in self.table.iterrows():
            printed = row["z_max from d1, k [m]"]
            printed_text = "not fitted" if np.isnan(printed) else f"{1e3 * printed:.2f}"
            lines.append(
                f"| {row['target']} | {row['contact_speed [m/s]']:.2f} | {1e3 * row['z_max [m]']:.2f} | "
                f"{printed_text} | {1e3 * row['z_max from catalogue [m]']:.2f} | {row['pi_prime']:.3g} | "
                f"{row['regime']} |"
            )
        return "\n".join(lines)


def reproduce(catalog: Catalog, model: ModelConstants, bootstrap: int = 1000, seed: int = 0) -> Reproduction:
    """Compare every row of the seed's Table 2 with the model; refit the constants on it."""
    data = load_experiments(catalog)
    drag = data.drag_parameters(model)
    d1, k, pi_prime = drag.d1, drag.k, drag.pi_prime
    from_catalogue = penetration(data.mass, d1, k, data.gravity, data.contact_speed).z_max
    fitted = data.fitted
    from_printed = np.full(data.z_max.size, np.nan)
    from_printed[fitted] = penetration(
        data.mass, data.d1[fitted], data.k[fitted], data.gravity, data.contact_speed[fitted]
    ).z_max
    table = pd.DataFrame(
        {
            "target": data.target,
            "contact_speed [m/s]": data.contact_speed,
            "z_max [m]": data.z_max,
            "d1 [m]": data.d1,
            "k [kg/s2]": data.k,
            "d1s [m]": drag.d1s,
            "ks [kg/s2]": drag.ks,
            "pi_prime": pi_prime,
            "z_max from d1, k [m]": from_printed,
            "z_max from catalogue [m]": from_catalogue,
            "d1 from catalogue [m]": d1,
            "k from catalogue [kg/s2]": k,
            "regime": strength_regime(model, pi_prime),
        }
    )
    return Reproduction(table, calibrate(data, model, bootstrap=bootstrap, seed=seed), model)
