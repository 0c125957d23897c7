"""Where the shipped catalogues live: inside the installed package, or at the top of a source checkout."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def catalog_dir() -> Path:
    """Directory holding regolith.ecsv, bodies.ecsv, probes.ecsv, experiments/ and models/.

    A wheel ships the repository's top-level ``catalogs/`` as ``touchdown/catalogs``; a source checkout (editable
    install or ``PYTHONPATH``) uses the top-level folder itself.
    """
    packaged = Path(str(resources.files("touchdown"))) / "catalogs"
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parent.parent / "catalogs"
