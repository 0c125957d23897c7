"""The state of the compiled numerical kernels."""

from __future__ import annotations


def kernels_compiled() -> bool:
    """Whether the compiled numerical kernels are cached on disk for this Python; compiles nothing.

    Returns
    -------
    bool
        True when they are cached; otherwise the first prediction compiles them (about 15 s, once per Python).

    Examples
    --------
    >>> import touchdown
    >>> isinstance(touchdown.kernels_compiled(), bool)
    True
    """
    from ..kernels import compiled

    return compiled()
