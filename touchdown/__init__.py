"""touchdown: planetary touchdown mission support from the hierarchical granular drag model.

The Python API is the commands as functions, loaded on first use: ``touchdown.predict``, ``touchdown.invert``,
``touchdown.simulate``, ``touchdown.trade`` and ``touchdown.dem`` (see :mod:`touchdown.api`)::

    import touchdown
    result = touchdown.predict(probe="mascot", speed="0.2 m/s")
    print(result.report())

Layers, each importing only those below it:
``kernels`` (plain floats, SI) -> ``physics`` (units, formulary, model constants) -> ``catalogue``
-> ``workflows`` (predict, ...) -> ``plots`` -> ``cli``.
"""

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # a type checker sees the API's signatures; at run time it is imported on first use
    from .api import dem as dem
    from .api import invert as invert
    from .api import invert_joint as invert_joint
    from .api import predict as predict
    from .api import requirement as requirement
    from .api import simulate as simulate
    from .api import trade as trade

from ._version import __version__

_API = ("predict", "invert", "invert_joint", "requirement", "simulate", "trade", "dem")
__all__ = ["__version__", *_API]


def __dir__() -> list[str]:
    """The public names, so that completion (``touchdown.<Tab>``) offers the API without importing it."""
    return sorted(__all__)


def __getattr__(name: str):
    """The API functions, imported when first asked for (``import touchdown`` itself loads nothing)."""
    if name in _API:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'touchdown' has no attribute '{name}'")
