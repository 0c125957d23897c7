"""
Make a trade table and its envelope
===================================

Which contact speeds keep MASCOT and Philae within 15 cm of penetration on their home bodies? The trade table has one
row per scene; the envelope gives the safe speeds as intervals.
"""

import warnings

import touchdown
from touchdown.plots.trade import plot_trade

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    result = touchdown.trade("mascot,philae", "home", "home", speed="log:1 cm/s:1 m/s:9", max_depth="15 cm")
print(result.envelope[["probe", "body", "limited_by"]].to_string(index=False))

# %%
# z_max and the peak deceleration against the contact speed, with the limit:
figure = plot_trade(result, max_depth=0.15)
