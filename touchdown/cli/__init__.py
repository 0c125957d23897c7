"""Command-line interface (typer)."""

from .app import app, main, run

__all__ = ["app", "main", "run"]
