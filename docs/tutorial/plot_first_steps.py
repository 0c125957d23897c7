"""
First steps: a prediction, an inversion and a trade table
=========================================================

This page takes you from an installed touchdown to the three answers it gives: how a probe penetrates a surface,
what a recorded touchdown says of the regolith's grain strength, and which contact speeds are safe. It uses the
Python API; every function here is also a command (``touchdown predict``, ``touchdown invert``,
``touchdown trade``: docs/usage).

Install from a clone (Python 3.11 or later)::

    pip install -e .
    touchdown --version

The catalogues of bodies, probes and regolith analogues come with the package:
``touchdown catalog list probes`` lists the probes, ``touchdown catalog show mascot`` one of them with the source
and status of every value.
"""

# %%
# 1. A first prediction
# ---------------------
#
# MASCOT, the 10 kg lander of Hayabusa2, at its 0.11 m/s contact speed on Ryugu's regolith (the catalogue's
# analogue). Nothing else needs to be given: the probe's home body and its regolith are the defaults.
import warnings

import touchdown
from touchdown.plots import plot_prediction

with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    result = touchdown.predict(probe="mascot")
print(result.report())

# %%
# How to read it: ``z_max`` is the deepest penetration, ``t_stop`` the time from contact to the stop and the peak
# deceleration the hardest moment. At Ryugu's gravity the answer depends on how the granular drag scales with
# gravity, which the laboratory drops behind the law cannot settle: the *model cases* lines give the answer under
# each gravity option, and a spread beyond a factor 2 is reported as **model-limited**. Read those lines before
# quoting a number. The warnings say where the scene leaves the law's calibrated domain:
for warning in caught:
    print("warning:", warning.message)

# %%
# Every number is an astropy Quantity, and the whole result has a JSON form:
print(result.z_max.to("cm"), result.t_stop, result.peak_deceleration.to("m/s2"))
print(sorted(result.to_dict())[:8])

# %%
# The trajectory from contact to the stop (depth against time, speed against depth, deceleration):
figure = plot_prediction(result)

# %%
# 2. A first inversion of a simulated record
# -------------------------------------------
#
# A recorded touchdown (a camera's depth track or an accelerometer) holds the regolith's grain strength. Here the
# record is simulated: the seed's 12.7 mm sphere dropped at 1.77 m/s into its wet target, seen by a 12 kHz camera
# with 30 um pixels. We know the truth, so we can check the inversion against it.
with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # the laboratory scene is inside the law's domain; nothing to say here
    truth = touchdown.predict(probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")
record = touchdown.simulate(truth, rate="12 kHz", noise="30 um", pre_contact="3 ms", seed=1).record()
print(record.time[:3], record.values[:3])

# %%
# The inversion finds the contact, fits the law's d1 and k, and reads off the grain strength with its interval. The
# probe and the gravity must be given: an assumed probe would give a confident, wrong strength.
inversion = touchdown.invert(record, probe="okubo2022_sphere", body="earth_lab", regolith="wet", seed=1)
print(inversion.report())

# %%
# The interval is meant to hold the truth. The catalogue's grain strength of the wet target, which made the record:
strength = inversion.strength
print(f"catalogue: {truth.scene.grain_strength:.3g} Pa; inverted: median {strength.median:.3g} Pa, 95 % interval "
      f"{strength.low95:.3g} to {strength.high95:.3g} Pa (regime {strength.regime})")

# %%
# 3. A first trade table
# ----------------------
#
# Which contact speeds keep MASCOT within 15 cm of penetration and 2 g0 of deceleration on Ryugu? The trade
# evaluates every speed, and the design envelope finds the largest safe one.
with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # the trade's notes and flags are in its report
    trade = touchdown.trade("mascot", "ryugu", "ryugu", speed="log:1 cm/s:1 m/s:9", max_depth="15 cm",
                            max_deceleration="2 g0")
print(trade.report())

# %%
# The answer, the largest contact speed within both limits, and which limit ends it:
envelope = trade.envelope
print(envelope[["probe", "max_contact_speed [m/s]", "limited_by"]].to_string(index=False))

# %%
# Where next: the gallery answers more questions (the gravity options, a sensor's requirement, the recalibration),
# docs/usage lists every option of every command, and docs/model and docs/validation say what the model is and
# where it holds.

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("first_prediction.png", dpi=120)
