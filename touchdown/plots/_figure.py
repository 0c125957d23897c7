"""Figures built without pyplot: no backend is switched and no global figure state is kept, so a notebook's
backend is left alone and a figure is freed when it is no longer referenced. The caller saves or shows it."""

from __future__ import annotations


def subplots(rows: int = 1, columns: int = 1, *, figsize: tuple[float, float], squeeze: bool = True):
    """A new matplotlib Figure (constrained layout) and its grid of axes, as ``pyplot.subplots`` gives them."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=figsize, layout="constrained")
    return figure, figure.subplots(rows, columns, squeeze=squeeze)


def colormap(name: str):
    """A registered matplotlib colormap by name."""
    import matplotlib

    return matplotlib.colormaps[name]
