"""Mission workflows on top of the catalogue and physics layers."""

from .predict import Prediction, predict
from .scene import Scene, build_scene

__all__ = ["Prediction", "predict", "Scene", "build_scene"]
