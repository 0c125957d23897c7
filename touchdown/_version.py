"""The installed distribution's version (importable from every layer without importing the API).

The distribution is ``touchdown-regolith`` (the name ``touchdown`` on the package index is an unrelated project); the
package it installs is ``touchdown`` and so is its command."""

from importlib.metadata import PackageNotFoundError, version

#: The name under which pip knows the project (``pip install touchdown-regolith``).
DISTRIBUTION = "touchdown-regolith"

try:
    __version__ = version(DISTRIBUTION)
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"
