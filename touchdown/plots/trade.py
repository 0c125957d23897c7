"""Figures of a trade study: z_max and peak deceleration against the swept speed (or height), or a heatmap."""

from __future__ import annotations

import numpy as np

from ..physics.quantities import STANDARD_GRAVITY
from ._figure import colormap, subplots

#: Most (body, probe) panels drawn side by side; a larger study is drawn for its first ones, and the title says so.
MAX_PANELS = 6
#: Heatmaps with more regolith columns than this are not annotated with their values (they would overlap).
MAX_ANNOTATED_COLUMNS = 8
_STYLES = {"nominal": "-", "min": ":", "max": "--"}


def plot_trade(result, max_depth: float | None = None, max_deceleration: float | None = None):
    """The matplotlib Figure of a :class:`~touchdown.workflows.trade.result.TradeResult`.

    Several swept values: one column of panels per body and probe, z_max (top) and peak deceleration in g0 (bottom)
    against the swept quantity, one line per regolith (line style: gravity case), the 5-95 % band with Monte Carlo,
    and the limits (the study's unless given) as dashed lines. One swept value: heatmaps of z_max and peak
    deceleration, probe by regolith.
    """
    max_depth = result.max_depth if max_depth is None else max_depth
    max_deceleration = result.max_deceleration if max_deceleration is None else max_deceleration
    table = result.table
    swept = next(c for c in table.columns if c.startswith(result.variable + " ["))
    if table[swept].nunique() > 1:
        return _lines(result, swept, max_depth, max_deceleration)
    return _heatmaps(result)


def _lines(result, swept, max_depth, max_deceleration):
    table = result.table
    pairs = list(dict.fromkeys(zip(table["body"], table["probe"], strict=True)))
    shown = pairs[:MAX_PANELS]
    fig, axes = subplots(2, len(shown), figsize=(4.2 * len(shown), 7), squeeze=False)
    regoliths = list(dict.fromkeys(table["regolith"]))
    # tab10: ten colours apart from each other (tab20 pairs near-identical shades, whose bands cannot be told apart)
    colors = {name: colormap("tab10")(i % 10) for i, name in enumerate(regoliths)}
    g0 = STANDARD_GRAVITY
    for column, (body, probe) in enumerate(shown):
        part = table[(table["body"] == body) & (table["probe"] == probe)]
        for (regolith, case), rows in part.groupby(["regolith", "gravity_case"], observed=True, sort=False):
            x = rows[swept].to_numpy()
            style = dict(color=colors[regolith], linestyle=_STYLES.get(case, "-"))
            label = f"{regolith}" + (f" ({case} g)" if part["gravity_case"].nunique() > 1 else "")
            for row, (name, scale) in enumerate((("z_max", 1.0), ("peak_deceleration", 1.0 / g0))):
                ax = axes[row, column]
                unit = "m" if name == "z_max" else "m/s2"
                ax.plot(x, rows[f"{name} [{unit}]"].to_numpy() * scale, label=label, **style)
                low, high = f"{name}_p5 [{unit}]", f"{name}_p95 [{unit}]"
                if low in rows:
                    ax.fill_between(x, rows[low] * scale, rows[high] * scale, color=colors[regolith], alpha=0.15)
        axes[0, column].set(title=f"{probe} on {body}", ylabel="z_max [m]")
        axes[1, column].set(xlabel=swept, ylabel="peak deceleration [g0]")
        if max_depth is not None:
            label = f"depth limit {max_depth:g} m"
            axes[0, column].axhline(max_depth, color="k", linestyle="--", linewidth=0.8, label=label)
        if max_deceleration is not None:
            label = f"deceleration limit {max_deceleration / g0:.3g} g0"
            axes[1, column].axhline(max_deceleration / g0, color="k", linestyle="--", linewidth=0.8, label=label)
        for ax in axes[:, column]:
            positive = part[swept].to_numpy() > 0
            ax.set_xscale("log" if positive.all() else "linear")
            ax.set_yscale("log")
            _major_labels_only(ax)
            ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    if max_deceleration is not None:
        axes[1, 0].legend(fontsize=8)
    title = "touchdown trade" + (
        f": first {MAX_PANELS} of {len(pairs)} body/probe pairs" if len(pairs) > len(shown) else ""
    )
    if result.samples:
        title += f"; bands: 5-95 % of {result.samples} Monte Carlo draws"
    fig.suptitle(title, fontsize=10)
    return fig


def _major_labels_only(ax) -> None:
    """Label a log axis at its decades only: minor labels on a short log axis overlap."""
    from matplotlib.ticker import NullFormatter

    for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
        if scale == "log":
            axis.set_minor_formatter(NullFormatter())


def _heatmaps(result):
    """Heatmaps by probe and regolith, a row per body (first gravity case), z_max and peak deceleration."""
    table = result.table[result.table["gravity_case"] == result.table["gravity_case"].iloc[0]]
    bodies = list(dict.fromkeys(table["body"]))[:MAX_PANELS]
    height = 1.5 + 0.45 * table["probe"].nunique()
    fig, axes = subplots(len(bodies), 2, figsize=(12, height * len(bodies)), squeeze=False)
    quantities = (("z_max [m]", "z_max [m]", 1.0), ("peak_deceleration [m/s2]", "peak deceleration [g0]", 1 / STANDARD_GRAVITY))
    for row, body in enumerate(bodies):
        part = table[table["body"] == body]
        for ax, (name, label, scale) in zip(axes[row], quantities, strict=True):
            grid = part.pivot_table(index="probe", columns="regolith", values=name, observed=True, sort=False) * scale
            values = grid.to_numpy(float)
            image = ax.imshow(np.log10(values), aspect="auto", cmap="viridis")
            ax.set_xticks(range(grid.shape[1]), grid.columns, rotation=45, ha="right")
            ax.set_yticks(range(grid.shape[0]), grid.index)
            if grid.shape[1] <= MAX_ANNOTATED_COLUMNS:
                for (i, j), value in np.ndenumerate(values):
                    if np.isfinite(value):
                        ax.text(j, i, f"{value:.3g}", ha="center", va="center", fontsize=7, color="w")
            fig.colorbar(image, ax=ax, label=f"log10 {label}")
            ax.set_title(f"{label} on {body}")
    swept = next(c for c in table.columns if c.startswith(result.variable + " ["))
    value = float(table[swept].iloc[0])
    fig.suptitle(f"touchdown trade at {result.variable.replace('_', ' ')} {value:.4g} {swept.split('[')[1][:-1]}", fontsize=10)
    return fig
