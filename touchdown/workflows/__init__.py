"""Mission workflows on top of the catalogue and physics layers, one subpackage per job: predict, invert, trade,
calibrate and bench, with what several of them share in common (the scene, Monte Carlo draws, output files)."""

from .common.scene import Scene, build_scene

__all__ = ["Scene", "build_scene"]
