"""One model constant with its spread and provenance (the type every model file's value is read into)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Constant:
    """One model constant: value, one-sigma spread, and where it comes from."""

    value: float
    sigma: float = 0.0
    source: str = ""
