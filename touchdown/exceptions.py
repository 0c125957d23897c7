"""Every error and warning that touchdown raises, in one place.

Wrong units are astropy's own ``UnitConversionError``/``UnitsError``; everything else derives from
:class:`TouchdownError` so that a caller (and the CLI) can catch the project's errors in one clause.
"""

from __future__ import annotations


class TouchdownError(Exception):
    """Base class of touchdown's errors."""


class InputError(TouchdownError, ValueError):
    """An unphysical or malformed input; the message names the parameter."""


class QuantityFormatError(InputError):
    """A string that is not a number with a unit of the right dimension (a usage error: exit code 2)."""


class HiddenSignal(InputError):
    """A readable record whose signal (the contact, or the depth drag) does not stand out of its noise; ``signal``
    and ``noise`` are in the record's SI unit."""

    def __init__(self, message: str, signal: float, noise: float):
        super().__init__(message)
        self.signal, self.noise = signal, noise


class AmbiguousReading(InputError):
    """An acceleration record whose free fall and rest cannot tell accelerometer readings (a - g) from kinematic
    acceleration: at small-body gravity the two differ by g, below the noise."""


class CatalogError(TouchdownError):
    """A catalogue that cannot be read, or is malformed; the message names file, row and column."""


class UnknownNameError(CatalogError, KeyError):
    """A catalogue name that does not exist; the message lists the closest names."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class ConvergenceError(TouchdownError, RuntimeError):
    """An iterative method that did not meet its tolerance."""


class DomainWarning(UserWarning):
    """A scene outside the domain in which the model was calibrated; the result may be unreliable."""


class AssumedValueWarning(UserWarning):
    """A scene uses a catalogue value that is an assumption or a placeholder, not a measurement."""
