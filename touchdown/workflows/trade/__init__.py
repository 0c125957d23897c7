"""Job: mission trade tables (grid of bodies, probes, regoliths, gravity cases and speeds; evaluation in chunks;
design envelope; table writers; the Dask backend)."""

from .result import TradeResult
from .run import run_trade
from .study import TradeStudy, build_grid
from .study_file import load_study

__all__ = ["TradeResult", "TradeStudy", "build_grid", "load_study", "run_trade"]
