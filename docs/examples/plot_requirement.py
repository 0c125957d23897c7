"""
Choose a sensor
===============

Before launch: can an accelerometer on Philae tell the grain strength of 67P's surface, and what rate or noise would
it need? The answer also says when the model, not the sensor, limits the precision.
"""

import warnings

from touchdown.catalogue import load_catalog
from touchdown.physics import load_model
from touchdown.plots.requirement import plot_requirement
from touchdown.workflows.common.scene import build_scene
from touchdown.workflows.invert.identifiability import Sensor
from touchdown.workflows.invert.requirement import requirement

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    scene = build_scene(load_catalog(), probe="philae")
    result = requirement(scene, load_model(), Sensor("accelerometer", rate=1e3, noise=0.01), target=20)
print(result.report())

# %%
# The expected 95 % factor on Y_g over rate and noise:
figure = plot_requirement(result)

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("requirement.png", dpi=120)
