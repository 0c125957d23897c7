"""Job: predict one scene (drag parameters, penetration, regimes, energy, warnings, Monte Carlo) or a batch file
(:mod:`touchdown.workflows.predict.batch`, which needs pandas and is imported when used)."""

from .prediction import predict
from .result import ContactState, Prediction

__all__ = ["BatchResult", "ContactState", "Prediction", "predict", "predict_scenarios", "read_scenarios"]


def __getattr__(name: str):
    if name in ("BatchResult", "predict_scenarios", "read_scenarios"):
        from . import batch

        return getattr(batch, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
