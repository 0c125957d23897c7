"""The seed's Figures 5, 7 and 8, redrawn from the shipped Table 2 and the model."""

from __future__ import annotations

import numpy as np

from ._figure import colormap, subplots

#: The figures of :func:`plot_reproduction`, by file name.
FIGURES = ("fig5_zmax.png", "fig7_d1_k.png", "fig8_scaling.png")


def _targets(table):
    return list(dict.fromkeys(table["target"]))


def plot_reproduction(reproduction) -> dict:
    """The seed's Figures 5, 7 and 8 as matplotlib Figures, by the file names of :data:`FIGURES`."""
    table = reproduction.table
    # tab10: the seven targets in colours apart (on viridis neighbouring materials could not be told apart)
    colours = {name: colormap("tab10")(i % 10) for i, name in enumerate(_targets(table))}
    figures = {}

    fig, ax = subplots(figsize=(6, 4.5))
    for name in _targets(table):
        rows = table[table["target"] == name]
        ax.plot(rows["contact_speed [m/s]"], 1e3 * rows["z_max [m]"], "o", color=colours[name], label=name)
        ax.plot(rows["contact_speed [m/s]"], 1e3 * rows["z_max from catalogue [m]"], "-", color=colours[name], lw=1)
    v = np.linspace(0.3, 2.6, 50)
    ax.plot(v, 5.0 * (v / 1.5) ** (2 / 3), "k--", label=r"$\propto v_0^{2/3}$")
    ax.axhline(2.0, color="grey", ls="--", lw=1, label="2 mm (grain size)")
    ax.set(
        xlabel="impact speed $v_0$ [m/s]",
        ylabel="$z_{max}$ [mm]",
        title="Fig. 5: measured (points), predicted from the catalogue (lines)",
    )
    ax.legend(fontsize=7, ncol=2)
    figures["fig5_zmax.png"] = fig

    fig, axes = subplots(1, 2, figsize=(10, 4))
    for name in _targets(table):
        rows = table[(table["target"] == name) & table["d1 [m]"].notna()]
        axes[0].plot(rows["contact_speed [m/s]"], 1e3 * rows["d1 [m]"], "o", color=colours[name], label=name)
        axes[0].axhline(1e3 * table.loc[table["target"] == name, "d1s [m]"].iloc[0], color=colours[name], ls="--", lw=1)
        axes[1].plot(rows["contact_speed [m/s]"], rows["k [kg/s2]"], "o", color=colours[name], label=name)
        axes[1].axhline(table.loc[table["target"] == name, "ks [kg/s2]"].iloc[0], color=colours[name], ls="--", lw=1)
    axes[0].set(xlabel="$v_0$ [m/s]", ylabel="$d_1$ [mm]", title="Fig. 7a: $d_1$ (dashed: $d_{1s}$)")
    axes[1].set(xlabel="$v_0$ [m/s]", ylabel="$k$ [kg/s$^2$]", title="Fig. 7b: $k$ (dashed: $k_s$)", yscale="log")
    axes[0].legend(fontsize=7)
    figures["fig7_d1_k.png"] = fig

    cal, model = reproduction.calibration.constants, reproduction.model
    fig, axes = subplots(1, 3, figsize=(14, 4))
    fitted = table[table["d1 [m]"].notna()]
    pi = np.logspace(-4, 3, 200)
    for name in _targets(fitted):
        rows = fitted[fitted["target"] == name]
        x = rows["pi_prime"]
        axes[0].plot(x, rows["d1 [m]"] / rows["d1s [m]"], "o", color=colours[name], label=name)
        for ax in axes[1:]:
            ax.plot(x, rows["k [kg/s2]"] / rows["ks [kg/s2]"], "o", color=colours[name], label=name)
    axes[0].axhline(model.d1_factor.value, color="k", ls="--", label=f"d1 factor {model.d1_factor.value:g}")
    axes[0].set(
        xscale="log",
        xlabel=r"$\Pi' = (Y_g/1\,\mathrm{kPa})/(\rho_p v_0^2/1\,\mathrm{Pa})$ [dimensionless]",
        ylabel="$d_1/d_{1s}$ [dimensionless]",
        title="Fig. 8a",
    )
    law = cal["strength_coefficient"] * pi ** (-cal["strength_exponent"])
    default = np.maximum(
        model.rigid_ratio.value, model.strength_coefficient.value * pi ** (-model.strength_exponent.value)
    )
    for ax, scale in ((axes[1], "linear"), (axes[2], "log")):
        ax.plot(
            pi, law, "k:", label=f"refit C = {cal['strength_coefficient']:.2f}, alpha = {cal['strength_exponent']:.3f}"
        )
        ax.plot(pi, default, "r-", lw=1, label="default model max(R, C Pi'^-alpha)")
        ax.set(xscale="log", yscale=scale, xlabel=r"$\Pi'$ [dimensionless]", ylabel="$k/k_s$ [dimensionless]")
    axes[1].set(title="Fig. 8b (linear)", ylim=(0, 25))
    axes[2].set(title="Fig. 8b (log-log)")
    axes[2].legend(fontsize=7)
    figures["fig8_scaling.png"] = fig
    return figures
