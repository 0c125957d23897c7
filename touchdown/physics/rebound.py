"""The rebound after a contact: the normal coefficient of restitution as a model choice (docs/model.md, After the
stop). A value with its spread and source; e_n = 0, the default, is the seed's law (every contact ends at rest)."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ..exceptions import InputError


@dataclass(frozen=True)
class Restitution:
    r"""The normal coefficient of restitution :math:`e_n = |v_{out}|/|v_{in}|` of a contact, measured at the surface,
    with its one-sigma spread and where it comes from. 0 <= e_n < 1 (e_n >= 1 would never settle)."""

    value: float = 0.0
    sigma: float = 0.0
    source: str = "none: every contact ends at rest (the seed's law)"

    def __post_init__(self):
        if not (0.0 <= self.value < 1.0):  # NaN too
            raise InputError(
                f"`restitution` e_n = {self.value} must be >= 0 and < 1 (1 would bounce for ever; 0 is no rebound)"
            )
        if not (0.0 <= self.sigma < math.inf):
            raise InputError(f"`restitution` spread must be finite and >= 0, got {self.sigma}")

    @property
    def rebounds(self) -> bool:
        """Whether a contact can rebound at all (a value or a spread above 0)."""
        return self.value > 0.0 or self.sigma > 0.0

    def describe(self) -> str:
        """One line, e.g. 'e_n = 0.33 (philae_td1_agilkia: Roll & Witte 2016 ...)'."""
        spread = f" +- {self.sigma:.2g}" if self.sigma else ""
        return f"e_n = {self.value:.3g}{spread} ({self.source})"


#: No rebound: the seed's law.
NO_REBOUND = Restitution()
#: Monte Carlo draws of e_n are held below this (e_n = 1 would never settle).
MAX_DRAWN_RESTITUTION = 0.999

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|nan|inf"


def parse_restitution(text: str) -> Restitution | None:
    """A restitution written as a number ('0.33') or a number with a one-sigma spread ('0.33 +- 0.05'); None when
    ``text`` is neither (it may name a catalogue case). :class:`InputError` for a number outside 0 <= e_n < 1."""
    match = re.fullmatch(rf"\s*({_NUMBER})\s*(?:(?:\+-|\+/-|±)\s*({_NUMBER}))?\s*", str(text), flags=re.IGNORECASE)
    if match is None:
        return None
    value, sigma = float(match.group(1)), float(match.group(2) or 0.0)
    return Restitution(value, sigma, "given")
