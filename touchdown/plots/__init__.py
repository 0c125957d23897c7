"""Figures (matplotlib, imported only when a figure is drawn)."""

from .predict import plot_prediction

__all__ = ["plot_prediction"]
