"""Job: predict one scene (drag parameters, penetration, regimes, energy, warnings, Monte Carlo) or a batch file."""

from .batch import BatchResult, predict_scenarios, read_scenarios
from .prediction import Prediction, predict

__all__ = ["BatchResult", "Prediction", "predict", "predict_scenarios", "read_scenarios"]
