"""
Reproduce the seed paper
========================

Okubo & Katsuragi (2022), Fig. 5: the maximum penetration depth of every drop of Table 2 against the impact speed,
measured and predicted from the grain table.
"""

import warnings

from touchdown.catalogue import load_catalog
from touchdown.physics import load_model
from touchdown.plots.reproduce import plot_reproduction
from touchdown.workflows.calibrate.reproduce import reproduce

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    result = reproduce(load_catalog(), load_model(), bootstrap=50, seed=0)
print(result.summary())
figure = plot_reproduction(result)["fig5_zmax.png"]

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("reproduce_fig5.png", dpi=120)
