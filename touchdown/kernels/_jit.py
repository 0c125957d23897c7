"""The compile options every compiled kernel shares, in one place, and the fingerprints that key their caches.

numba keys a function's on-disk cache on the file that defines it only. A compiled function compiles the code of the
compiled functions it calls from other modules into its own cache, and would go on running the old code after an
edit of those modules (reproduced: an edit of _depth.py left _compiled.py's penetrations unchanged). So each module
whose compiled functions call another's names, in its ``CALLS``, the :func:`fingerprint` of every kernel module whose
code it compiles in (this one included, for the options). An edit of one of them changes its fingerprint, which must
then be written into each caller's ``CALLS`` (tests/test_kernel_cache.py fails and gives the new values), and that
edit of the caller's own file invalidates the caller's cache.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import numba

#: Cached on disk, the GIL released, and IEEE division (numpy's error model) rather than a zero-divisor check.
jit = numba.njit(cache=True, nogil=True, error_model="numpy")

_CALLS = re.compile(r"^CALLS = \{.*?^\}\n", re.S | re.M)


def vectorize(signatures: list[str]):
    """A cached numba ufunc decorator for ``signatures``."""
    return numba.vectorize(signatures, cache=True)


def fingerprint(name: str, folder: Path | None = None) -> str:
    """The first 16 hex digits of the SHA-256 of kernel module ``name`` (e.g. '_depth.py', in ``folder``, by default
    this package's), its CALLS left out (so that updating a module's CALLS does not change its own fingerprint)."""
    text = ((folder or Path(__file__).parent) / name).read_text()
    return hashlib.sha256(_CALLS.sub("", text).encode()).hexdigest()[:16]
