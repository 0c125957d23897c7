"""Figure of a sensor requirement: the expected 95 % factor on the grain strength over rate and noise."""

from __future__ import annotations

import numpy as np

from ..exceptions import InputError
from ._figure import subplots


def plot_requirement(requirement):
    """Contours of Y_g's expected 95 % factor over the sampling rate and the noise (100x either way of the sensor's),
    the sensor marked, the target's contour drawn, and the model's own floor said in the title."""
    if requirement.regime != "fracture":
        raise InputError(f"nothing to chart: {requirement.verdict}")
    sensor = requirement.sensor
    rates = sensor.rate * np.geomspace(1e-2, 1e2, 120)
    noises = sensor.noise * np.geomspace(1e-2, 1e2, 120)
    rate_grid, noise_grid = np.meshgrid(rates / sensor.rate, noises / sensor.noise)
    factor = requirement.factor_at(rate_grid, noise_grid)
    unit = {"camera": "m", "accelerometer": "m/s2"}[sensor.kind]
    fig, ax = subplots(figsize=(6.5, 4.8))
    levels = [1.5, 2, 3, 5, 10, 30, 100, 1000]
    filled = ax.contourf(rates, noises, np.log10(factor), levels=np.log10([1.0, *levels, 1e12]), cmap="viridis_r", extend="max")
    lines = ax.contour(rates, noises, factor, levels=levels, colors="white", linewidths=0.6)
    ax.clabel(lines, fmt=lambda v: f"x{v:g}", fontsize=7)
    if requirement.target > requirement.model_factor:
        ax.contour(rates, noises, factor, levels=[requirement.target], colors="red", linewidths=1.8)
        ax.plot([], [], color="red", label=f"target: x{requirement.target:g}")
    ax.plot(sensor.rate, sensor.noise, "*", color="red", ms=12, label=f"this {sensor.kind}: x{requirement.factor:.3g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    colorbar = fig.colorbar(filled, ax=ax)
    colorbar.set_label("log10 of the 95 % factor on Y_g [dimensionless]")
    ax.set(
        xlabel="sampling rate [Hz]",
        ylabel=f"noise (one sigma) [{unit}]",
        title=f"Y_g = {requirement.grain_strength:.3g} Pa: expected 95 % factor (model alone: x{requirement.model_factor:.3g})",
    )
    ax.legend(fontsize=8, loc="upper left")
    return fig
