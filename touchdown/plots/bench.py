"""Charts of `touchdown bench`: the speed-accuracy front, the stability map, and the inverse methods."""

from __future__ import annotations

import numpy as np

from ._figure import subplots

#: The charts of :func:`plot_bench`, by file name.
FIGURES = ("bench_pareto.png", "bench_stability.png", "bench_inverse.png")


def plot_bench(result) -> dict:
    """The charts of a bench run (speed-accuracy front, stability map, inverse methods) as matplotlib Figures, by
    the file names of :data:`FIGURES`."""
    figures = {}

    fig, ax = subplots(figsize=(7, 5))
    for m in result.forward:
        error = m.max_error if np.isfinite(m.max_error) else 1.0
        ax.loglog(m.seconds_per_scene, max(error, 1e-17), "o" if np.isfinite(m.max_error) else "x")
        ax.annotate(
            m.name, (m.seconds_per_scene, max(error, 1e-17)), fontsize=6, xytext=(3, 3), textcoords="offset points"
        )
    ax.axhline(1e-6, color="grey", ls="--", lw=1)
    ax.set(
        xlabel="time per scene [s]",
        ylabel="max relative error (z_max, t_stop, peak); x: failed",
        title="Forward methods: speed against accuracy",
    )
    figures["bench_pareto.png"] = fig

    names = [k for k in result.grid if k != "axes"]
    gravity_axis, depth_axis = result.grid["axes"]
    columns = min(4, len(names))
    rows = -(-len(names) // columns)
    fig, axes = subplots(rows, columns, figsize=(4.2 * columns, 3.6 * rows), squeeze=False)
    for ax in axes.ravel()[len(names) :]:
        ax.set_axis_off()
    for ax, name in zip(axes.ravel(), names, strict=False):
        ax.imshow(
            result.grid[name].T,
            origin="lower",
            aspect="auto",
            cmap="Reds",
            vmin=0,
            vmax=1,
            extent=(gravity_axis[0], gravity_axis[-1], depth_axis[0], depth_axis[-1]),
        )
        share = float(np.mean(result.grid[name]))
        ax.set(xlabel="log10 g d1 / v0^2", ylabel="log10 k d1^2 / (2 m v0^2)")
        ax.set_title(f"{name}: {share:.0%} failed (red)", fontsize=9)
    figures["bench_stability.png"] = fig

    fig, ax = subplots(figsize=(7, 5))
    markers = {"linear": "s", "vz": "^", "trajectory": "o"}
    for row in result.inverse:
        ax.loglog(row["seconds"], max(row["log_error"], 1e-4), markers[row["method"]], alpha=0.7, label=row["method"])
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles, strict=True))  # one legend entry per method
    ax.legend(unique.values(), unique.keys())
    ax.set(
        xlabel="time per record [s]",
        ylabel="median |log10(Y_g estimate / truth)|",
        title="Inverse methods across noise and frame rate",
    )
    figures["bench_inverse.png"] = fig
    return figures
