"""The installed distribution's version (importable from every layer without importing the API)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("touchdown")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"
