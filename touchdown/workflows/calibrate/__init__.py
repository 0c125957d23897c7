"""Job: refit the model constants from laboratory drops, and reproduce the seed paper's figures and table."""

from .calibration import Calibration, calibrate
from .experiments import load_experiments
from .reproduce import Reproduction, reproduce

__all__ = ["Calibration", "Reproduction", "calibrate", "load_experiments", "reproduce"]
