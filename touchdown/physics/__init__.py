"""Unit-aware physics: the formulary, model constants and input validation on top of :mod:`touchdown.kernels`."""

from .constants import Constant, ModelConstants, load_model
from .formulary import (
    depth_drag_ratio,
    depth_drag_rigid,
    equivalent_density,
    froude_number,
    inertial_length_rigid,
    strength_number,
)
from .laws import MODEL_CASES, BulkStrength, DragLaw, GravityExponent
from .validation import to_si

__all__ = [
    "MODEL_CASES",
    "BulkStrength",
    "Constant",
    "DragLaw",
    "GravityExponent",
    "ModelConstants",
    "load_model",
    "depth_drag_ratio",
    "depth_drag_rigid",
    "equivalent_density",
    "froude_number",
    "inertial_length_rigid",
    "strength_number",
    "to_si",
]
