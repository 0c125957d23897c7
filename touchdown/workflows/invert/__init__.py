"""Job: invert recorded telemetry (read, find contact and stop, fit d1 and k, infer the grain strength), and simulate
the telemetry of a scene."""

from .inversion import invert
from .result import Inversion
from .simulate import Telemetry, simulate
from .telemetry import Record, read_telemetry

__all__ = ["Inversion", "Record", "Telemetry", "invert", "read_telemetry", "simulate"]
