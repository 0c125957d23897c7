"""
Predict a touchdown and its uncertainty
=======================================

How deep does MASCOT sink into Ryugu's regolith at its 0.11 m/s contact speed, how long does it take to stop, and
how sure is that? The Monte Carlo draws the catalogue's uncertainties (friction, bulk density, grain strength,
Ryugu's gravity range) and the model's constants.
"""

import warnings

import touchdown
from touchdown.plots import plot_prediction

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # the assumed catalogue values and the domain warnings are in result.warnings
    result = touchdown.predict(probe="mascot", samples=500, seed=1)
print(result.report())

# %%
# z(t), v(z) and the deceleration from contact to the stop:
figure = plot_prediction(result)

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("predict.png", dpi=120)
