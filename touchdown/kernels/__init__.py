"""Numerical kernels on plain floats and numpy arrays in SI. Nothing here imports astropy."""

from .scaling import Bulk
from .stopping import (
    Penetration,
    compiled,
    penetration,
    speed_at_depth,
    stop_depth_dimensionless,
    stop_time_dimensionless,
)

__all__ = [
    "Bulk",
    "Penetration",
    "compiled",
    "penetration",
    "speed_at_depth",
    "stop_depth_dimensionless",
    "stop_time_dimensionless",
]
