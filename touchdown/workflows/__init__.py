"""Mission workflows on top of the catalogue and physics layers."""

from .predict import Prediction, predict
from .scene import Scene, build_scene

__all__ = ["Prediction", "predict", "Scene", "build_scene"]

from .batch import BatchResult, predict_scenarios, read_scenarios  # noqa: E402

__all__ += ["BatchResult", "predict_scenarios", "read_scenarios"]
