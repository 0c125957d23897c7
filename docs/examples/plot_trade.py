"""
Make a trade table and its envelope
===================================

Which contact speeds keep MASCOT and Philae within 15 cm of penetration on their home bodies? The trade table has one
row per scene; the envelope gives the safe speeds as intervals, and the answer is its ``safe_contact_speed`` column.
"""

import warnings

import touchdown
from touchdown.plots.trade import plot_trade

with warnings.catch_warnings(record=True) as caught:  # kept to be shown, not silenced
    warnings.simplefilter("always")
    result = touchdown.trade("mascot,philae", "home", "home", speed="log:1 cm/s:1 m/s:9", max_depth="15 cm")
print(result.envelope[["probe", "body", "safe_contact_speed [m/s]", "limited_by"]].to_string(index=False))
for note in result.notes:  # what the answer rests on: the catalogue's assumed values
    print("note:", note)

# %%
# The answer: MASCOT is safe up to 0.111 m/s and Philae up to 0.195 m/s (dotted lines). z_max and the peak
# deceleration against the contact speed, with the 15 cm limit:
figure = plot_trade(result)
panels = {ax.get_title(): ax for ax in figure.axes if ax.get_title()}  # the z_max panel of each probe and body
for _, row in result.envelope.iterrows():
    ax, safe = panels[f"{row['probe']} on {row['body']}"], row["max_contact_speed [m/s]"]
    ax.axvline(safe, color="k", ls=":", lw=1)
    ax.annotate(f"safe up to {safe:.3g} m/s", (safe, 0.15), textcoords="offset points", xytext=(4, -12), fontsize=8)

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("trade.png", dpi=120)
