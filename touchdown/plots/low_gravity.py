"""Figures of the low-gravity validation: each study's trends under each gravity option beside its finding, and each
real touchdown's predicted depth beside the observed one."""

from __future__ import annotations

import numpy as np

from ..workflows.calibrate.low_gravity import OPTIONS, TREND_TOLERANCE
from ._figure import subplots

LOW_GRAVITY_FIGURES = ("lowg_trends.png", "lowg_touchdowns.png")
_LABELS = {name: law.case_label for name, law in OPTIONS.items()}
_MARKERS = dict(zip(OPTIONS, "os^Dv<>", strict=False))
_COLOURS = dict(zip(OPTIONS, ("#1b6ca8", "#d95f02", "#1a9850", "#7570b3", "#e7298a", "#666666"), strict=False))


def plot_low_gravity(validation) -> dict:
    """The two figures of a :class:`~touchdown.workflows.calibrate.low_gravity.LowGravityValidation`, by file name."""
    return {LOW_GRAVITY_FIGURES[0]: _trends(validation.trends), LOW_GRAVITY_FIGURES[1]: _touchdowns(validation.touchdowns)}


def _trends(table):
    run = table[(table["option"] != "") & table["finding"].map(lambda f: not isinstance(f, str))]
    keys = list(dict.fromkeys(zip(run["study"], run["trend"], strict=True)))
    fig, ax = subplots(figsize=(7.5, 0.45 * len(keys) + 1.6))
    rows = np.arange(len(keys))
    for i, (study, trend) in enumerate(keys):
        found = run[(run["study"] == study) & (run["trend"] == trend)].iloc[0]["finding"]
        ax.fill_betweenx([i - 0.4, i + 0.4], found - TREND_TOLERANCE, found + TREND_TOLERANCE, color="0.85", lw=0)
        ax.plot([found, found], [i - 0.4, i + 0.4], color="k", lw=1.5)
    for j, option in enumerate(OPTIONS):
        mine = run[run["option"] == option]
        values = [mine[(mine["study"] == s) & (mine["trend"] == t)]["model"].iloc[0] for s, t in keys]
        ax.plot(values, rows + 0.2 * (j - 1), _MARKERS[option], color=_COLOURS[option], label=_LABELS[option], ms=6)
    ax.plot([], [], color="k", lw=1.5, label=f"study's finding (grey: +-{TREND_TOLERANCE:g})")
    ax.set_yticks(rows, [f"{s}: {t}" for s, t in keys], fontsize=8)
    ax.invert_yaxis()
    ax.set(xlabel="log-slope (exponent) of the trend [dimensionless]", title="Low-gravity trends: model options against the studies")
    ax.axvline(0, color="0.6", lw=0.8, ls=":")
    ax.legend(fontsize=7, loc="upper left")
    return fig


def _touchdowns(table):
    run = table[table["option"] != ""]
    events = list(dict.fromkeys(run["event"]))
    fig, ax = subplots(figsize=(7.5, 0.6 * len(events) + 1.6))
    for i, event in enumerate(events):
        mine = run[run["event"] == event]
        observed = mine["observed_penetration"].iloc[0]
        if np.isfinite(observed):
            ax.plot(observed, i, "*", color="k", ms=12, label="observed" if i == 0 else None)
        for j, option in enumerate(OPTIONS):
            row = mine[mine["option"] == option]
            if row.empty or not np.isfinite(row["z_max"].iloc[0] if "z_max" in row else np.nan):
                continue
            cut = np.isfinite(row["contact_cut"].iloc[0])  # a contact cut before the stop: its depth at the cut
            depth = row["depth_at_cut"].iloc[0] if cut else row["z_max"].iloc[0]
            y = i + 0.18 * (j - 1)
            span = row["z_max_at_p_b_range"].iloc[0]
            ranged = isinstance(span, tuple)  # a law with a range of p_b
            ax.plot(depth, y, _MARKERS[option], color=_COLOURS[option], ms=6,
                    label=_LABELS[option] if event == events[0] or ranged else None)
            if ranged and np.all(np.isfinite(span)):
                ax.plot(span, [y, y], "-", color=_COLOURS[option], lw=2)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles, strict=True))
    ax.legend(unique.values(), unique.keys(), fontsize=7, loc="lower right")
    ax.set_yticks(range(len(events)), events, fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set(xlabel="penetration depth [m]: z_max, or the depth at the cut where the contact was cut "
                  "(bar: z_max over the catalogue's bulk-strength range)",
           title="Real touchdowns: predicted depth under each option and observed")
    return fig
