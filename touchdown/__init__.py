"""touchdown: planetary touchdown mission support from the hierarchical granular drag model.

Layers, each importing only those below it:
``kernels`` (plain floats, SI) -> ``physics`` (units, formulary, model constants) -> ``catalogue``
-> ``workflows`` (predict, ...) -> ``plots`` -> ``cli``.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("touchdown")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"
