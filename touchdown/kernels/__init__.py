"""Numerical kernels on plain floats and numpy arrays in SI. Nothing here imports astropy."""

from .stopping import Penetration, penetration, speed_at_depth, stop_depth_dimensionless, stop_time_dimensionless

__all__ = ["Penetration", "penetration", "speed_at_depth", "stop_depth_dimensionless", "stop_time_dimensionless"]
