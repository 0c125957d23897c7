"""
Recalibrate from your own drops
===============================

The model's constants C, alpha, the rigid plateau R and the d1 factor are refitted from laboratory drops. Here the
seed's Table 2 is the data; a file of your own drops in the same columns takes its place (``touchdown calibrate``).
"""

import warnings

from touchdown.catalogue import load_catalog
from touchdown.physics import load_model
from touchdown.workflows.calibrate.calibration import calibrate
from touchdown.workflows.calibrate.experiments import load_experiments

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    result = calibrate(load_experiments(load_catalog()), load_model(), bootstrap=100, seed=1)
print(result.report())
