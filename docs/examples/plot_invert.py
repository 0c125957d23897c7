"""
Invert a record for the grain strength
======================================

A camera track (12 kHz, 30 um pixels) of the seed's sphere dropped into the wet target: the inversion finds the
contact, fits d1 and k, and reads off the grain strength with its uncertainty. The probe and the gravity are never
assumed.
"""

import warnings

import touchdown
from touchdown.plots.invert import plot_inversion

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    truth = touchdown.predict(probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")
record = touchdown.simulate(truth, rate="12 kHz", noise="30 um", pre_contact="3 ms", seed=1).record()
result = touchdown.invert(record, probe="okubo2022_sphere", body="earth_lab", regolith="wet", seed=1)
print(result.report())

# %%
# The record and the fit:
figure = plot_inversion(result)

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("invert.png", dpi=120)
