"""Evaluating a trade grid: the table of every scene, with Monte Carlo percentiles and flags, and its envelope.

:func:`run_trade` evaluates the rows of a :class:`~touchdown.workflows.trade.study.Grid` in chunks (serially, on threads
or on a Dask cluster, with the same results) and solves the design envelope if the study sets limits.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ...exceptions import InputError
from ...files import check_disk_space
from ...physics.constants import ModelConstants
from ...physics.laws import own_fields
from ...physics.quantities import STANDARD_GRAVITY
from ..common.hops import CONTACT_BLOCK, hops_of_rows
from ..common.resolve import REGOLITH_VALUES
from ..common.rows import evaluate_scenes
from .envelope import design_envelope, scan_size
from .result import FLAGS, PERCENTILE_LEVELS, SAMPLED, SAMPLED_REBOUND, UNITS, TradeResult, header
from .study import GROUP_FIELDS, Grid, TradeStudy, contact_speed, drawn_constants, group_draws
from .tables import STREAMED_FORMATS, table_format, write_table

#: Contacts evaluated at a time per Monte Carlo draw of a rebound sequence (most settle within a few).
DRAWN_CONTACT_BLOCK = 8
#: Scene evaluations per chunk (rows x Monte Carlo draws) unless a chunk size is given.
EVALUATIONS_PER_CHUNK = 200_000
#: Chunks pending per worker of an executor.
IN_FLIGHT_PER_WORKER = 2
#: Rows a streamed run keeps for its report.
REPORT_ROWS = 40
#: Refusal limits of a trade (run_trade's max_evaluations and max_memory): 2e8 scene evaluations is a few minutes
#: on two cores, 2 GiB the memory a laptop spares.
MAX_EVALUATIONS = 2e8
MAX_MEMORY = 2 * 2**30
#: Memory model of trade_size: a table row in pandas (about 40 columns, categories, and the copy of a
#: concatenation), a scene evaluation in flight (inputs, drag parameters, kernel outputs, percentile scratch), and
#: the process with numpy, pandas, pyarrow and numba loaded.
BYTES_PER_ROW = 700
BYTES_PER_EVALUATION = 400
BASE_MEMORY = 350e6
#: Kernel time per scene evaluation on one core [s] (docs/performance.md: about 1 us, percentiles included).
SECONDS_PER_EVALUATION = 1.2e-6
#: Bytes a table row takes on disk, per format (measured: 506 per CSV row and 171 per Parquet row for 3.6e6 rows
#: without percentiles, 657 per CSV row with them; the text formats with markup are wider), rounded up.
DISK_BYTES_PER_ROW = {"csv": 700, "parquet": 250, "ecsv": 700, "md": 800, "tex": 800, "json": 1500, "html": 2000}


def evaluate_rows(columns: dict[str, np.ndarray], model: ModelConstants, study: TradeStudy, draws=None) -> dict:
    """Outputs of one chunk of rows: ``columns`` holds the group fields gathered per row and the swept ``value``;
    ``draws`` the Monte Carlo draws gathered per row, (rows, samples). Plain arrays in, plain arrays out: the row
    evaluation every job shares (:func:`~touchdown.workflows.common.rows.evaluate_scenes`), and the percentiles."""
    c = columns
    speed = contact_speed(study.variable, c["value"], c["gravity"], study.separation_speed)
    normal_speed, normal_gravity = study.incidence.normal(speed, c["gravity"])  # the law's part of an oblique contact
    scene = {name: c[name] for name in ("mass", "diameter", "friction", "bulk_density", "grain_strength",
                                        "bulk_strength")} | {"gravity": normal_gravity}
    scene |= {"contact_speed": normal_speed, "grain_size": c["grain_size"], "layer_thickness": c["layer_thickness"]}
    out = evaluate_scenes(model, scene, cases=True)
    out["contact_speed"] = speed
    out["peak_deceleration_g0"] = out["peak_deceleration"] / STANDARD_GRAVITY
    out["peak_force"] = c["mass"] * out["peak_deceleration"]
    if draws is not None:
        rows, samples = draws["gravity"].shape
        sampled_speed = contact_speed(study.variable, c["value"][:, None], draws["gravity"], study.separation_speed)
        sampled_speed, sampled_gravity = study.incidence.normal(sampled_speed, draws["gravity"])
        sampled_scene = {name: c[name][:, None] for name in ("mass", "diameter", "bulk_strength")}
        sampled_scene |= {name: draws[name] for name in REGOLITH_VALUES}
        sampled_scene |= {"gravity": sampled_gravity, "contact_speed": np.broadcast_to(sampled_speed, (rows, samples))}
        sampled = evaluate_scenes(model, sampled_scene, constants=drawn_constants(draws), energy=False, flags=False)
        for name in SAMPLED:
            levels = np.percentile(sampled[name], PERCENTILE_LEVELS, axis=1)
            for level, row in zip(PERCENTILE_LEVELS, levels, strict=True):
                out[f"{name}_p{level}"] = row
    if study.restitution.rebounds:
        drawn = None if draws is None else (np.broadcast_to(sampled_speed, (rows, samples)), sampled_gravity)
        out |= _rebounds(c | {"gravity": normal_gravity}, model, study, normal_speed, draws, drawn)
    return out


def _rebounds(c: dict, model: ModelConstants, study: TradeStudy, speed, draws, drawn=None) -> dict:
    """The rebound columns of a chunk at the nominal e_n (:func:`~touchdown.workflows.common.hops.hops_of_rows`),
    and with draws the escape probability (on level ground only the first exit can escape, so it is the share of
    draws with e_n v0 at or above the escape speed) and the percentiles of the first hop and the settling time over
    the draws' whole sequences. ``c`` and ``speed`` are the contact's normal part, ``drawn`` the draws' normal speed
    and gravity, (rows, samples) each."""
    fields = {name: c[name] for name in ("mass", "diameter", "gravity", "friction", "bulk_density",
                                         "grain_strength", "bulk_strength")} | {"contact_speed": speed}
    hops = hops_of_rows(model, study.restitution.value, fields, c["escape_speed"])
    out = {name: hops[name] for name in ("first_exit_speed", "first_hop_time", "settle_time", "contacts", "escapes")}
    if draws is not None:
        e = draws["restitution"] if "restitution" in draws else np.full(draws["gravity"].shape, study.restitution.value)
        out["escape_probability"] = np.mean(e * speed[:, None] >= c["escape_speed"][:, None], axis=1)
        rows, samples = e.shape
        fields = {"mass": c["mass"][:, None], "diameter": c["diameter"][:, None],
                  "bulk_strength": c["bulk_strength"][:, None], "contact_speed": drawn[0], "gravity": drawn[1],
                  **{name: draws[name] for name in ("friction", "bulk_density", "grain_strength")}}
        flat = {name: np.broadcast_to(value, (rows, samples)).ravel() for name, value in fields.items()}
        constants = {name: np.broadcast_to(value, (rows, samples)).ravel()
                     for name, value in drawn_constants(draws).items()}
        sampled = hops_of_rows(model, e.ravel(), flat, np.repeat(c["escape_speed"], samples), constants,
                               block=DRAWN_CONTACT_BLOCK)
        for name in SAMPLED_REBOUND:  # 'nearest': an escape's infinite time stays infinite, not NaN
            levels = np.percentile(sampled[name].reshape(rows, samples), PERCENTILE_LEVELS, axis=1, method="nearest")
            for level, row in zip(PERCENTILE_LEVELS, levels, strict=True):
                out[f"{name}_p{level}"] = row
    return out


def _fields(group, names) -> dict:
    return {name: getattr(group, name) for name in names}


def _chunks(rows: int, size: int) -> list[slice]:
    return [slice(start, min(start + size, rows)) for start in range(0, rows, size)]


#: Label columns of the table (categorical), in order.
LABELS = ("body", "gravity_case", "probe", "regolith")


def _label_codes(grid: Grid, attribute: str) -> tuple[np.ndarray, list[str]]:
    """Per group, the code of its ``attribute`` among the categories (in order of first appearance)."""
    names = [getattr(g, attribute) for g in grid.groups]
    code_of = {name: code for code, name in enumerate(dict.fromkeys(names))}
    return np.array([code_of[n] for n in names]), list(code_of)


@dataclass(frozen=True)
class TradeSize:
    """What a trade will cost, estimated before any work: rows, scene evaluations (Monte Carlo draws and the
    envelope scan included), peak memory [bytes] and time on one core [s]."""

    rows: int
    evaluations: int
    memory: float
    seconds: float

    def describe(self) -> str:
        return (
            f"{self.rows:,} rows, {self.evaluations:.3g} scene evaluations (about {self.seconds:.3g} s on one core), "
            f"about {self.memory / 2**30:.3g} GiB of memory"
        )


def trade_size(grid: Grid, *, in_memory: bool, workers: int = 1, chunk_size: int | None = None) -> TradeSize:
    """Estimate the cost of :func:`run_trade` on ``grid``. ``in_memory``: the whole table is kept (no streamed
    output), so memory grows with the rows; otherwise only the chunks in flight and the report's rows are held."""
    study = grid.study
    rows, draws = len(grid), max(1, study.samples)
    evaluations = rows * draws + scan_size(grid)
    if study.restitution.rebounds:  # the nominal sequences, and each draw's (a block of contacts at least)
        evaluations += rows * CONTACT_BLOCK + (rows * study.samples * DRAWN_CONTACT_BLOCK)
    rows_per_chunk = chunk_size or max(1, EVALUATIONS_PER_CHUNK // draws)
    chunks = -(-rows // rows_per_chunk)
    # the chunks pending at once: bounded by the workers' queue, and by how many chunks the trade has
    pending = min(IN_FLIGHT_PER_WORKER * workers + 1, chunks)
    per_chunk = min(rows_per_chunk, rows) * draws
    in_flight = pending * per_chunk * BYTES_PER_EVALUATION
    table = (rows if in_memory else min(rows, rows_per_chunk + REPORT_ROWS)) * BYTES_PER_ROW
    return TradeSize(rows, evaluations, BASE_MEMORY + in_flight + table, evaluations * SECONDS_PER_EVALUATION)


def run_trade(
    grid: Grid,
    model: ModelConstants,
    *,
    chunk_size: int | None = None,
    workers: int = 1,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    out: str | Path | None = None,
    fmt: str | None = None,
    force: bool = False,
    meta: dict | None = None,
    max_evaluations: float = MAX_EVALUATIONS,
    max_memory: float = MAX_MEMORY,
) -> TradeResult:
    """Evaluate every row of ``grid`` (and the envelope if the study sets limits).

    Parameters
    ----------
    chunk_size : int, optional
        Rows per chunk (default: about 2e5 scene evaluations per chunk, Monte Carlo draws included). Results do not
        depend on it; memory grows with it.
    workers : int
        Threads evaluating chunks at once (the kernels release the GIL), or Dask workers with ``scheduler``
        'local'. At most ``IN_FLIGHT_PER_WORKER`` chunks per worker are pending, so memory stays bounded.
    scheduler : str, optional
        'local' (a Dask LocalCluster on this machine) or a Dask scheduler's address; needs dask.distributed.
    progress : callable(done_rows, total_rows), optional
        Called after each chunk.
    out, fmt, force, meta : optional
        Write the table to ``out`` (format ``fmt`` or the extension's; see :func:`write_table`) chunk by chunk as it
        is evaluated: CSV and Parquet stream with flat memory, the other formats are written at the end. The
        result then keeps only the first ``REPORT_ROWS`` rows, and the flag counts of all.
    max_evaluations, max_memory : float
        Refuse (:class:`InputError`, before any work) a trade whose estimate (:func:`trade_size`) exceeds them.
    """
    study = grid.study
    rows = len(grid)
    own = own_fields(model.law)
    unknown = sorted({g.regolith for g in grid.groups if not np.all(model.law.available(_fields(g, own)))})
    if unknown:
        raise InputError(
            f"the {model.gravity_model} gravity model needs each regolith's {', '.join(own)} and {', '.join(unknown)} "
            "lack one: choose other regoliths, or give them one in a --catalog file"
        )
    if chunk_size is not None and chunk_size < 1:
        raise InputError(f"chunk size must be >= 1, got {chunk_size}")
    if workers < 1:
        raise InputError(f"workers must be >= 1, got {workers}")
    for name, limit in (("max_evaluations", max_evaluations), ("max_memory", max_memory)):
        if not limit > 0:  # NaN too; inf lifts the limit
            raise InputError(f"`{name}` must be a positive limit (inf for none), got {limit:g}")
    streamed = out is not None and table_format(out, fmt) in STREAMED_FORMATS
    size = trade_size(grid, in_memory=not streamed, workers=workers, chunk_size=chunk_size)
    if size.evaluations > max_evaluations or size.memory > max_memory:
        raise InputError(
            f"this trade is too large: {size.describe()}; the limits are {max_evaluations:.3g} evaluations and "
            f"{max_memory / 2**30:.3g} GiB (raise them with `max_evaluations` and `max_memory`"
            + ("" if streamed else ", or write CSV or Parquet to out, which stream to the file")
            + ")"
        )
    if out is not None:
        check_disk_space(out, rows * DISK_BYTES_PER_ROW[table_format(out, fmt)])
    per_chunk = chunk_size or max(1, EVALUATIONS_PER_CHUNK // max(1, study.samples))
    parts = _chunks(rows, per_chunk)
    fields = {name: np.array([getattr(g, name) for g in grid.groups]) for name in GROUP_FIELDS}

    def tasks():
        for part in parts:
            index, values = grid.rows(part)
            columns = {name: array[index] for name, array in fields.items()} | {"value": values}
            chunk_draws = None
            if study.samples:
                present, inverse = np.unique(index, return_inverse=True)
                drawn = group_draws(grid, model, present)
                chunk_draws = {name: array[inverse] for name, array in drawn.items()}
            yield columns, model, study, chunk_draws

    labels = {name: _label_codes(grid, name) for name in LABELS}
    summary = _Summary(keep_all=out is None)

    def frames():
        if scheduler is not None:
            from .distributed import DaskExecutor

            executor = DaskExecutor(scheduler, workers)
        else:
            executor = ThreadPoolExecutor(workers) if workers > 1 else None
        done = 0
        try:
            pieces = _ordered(executor, tasks(), IN_FLIGHT_PER_WORKER * workers)
            for part, piece in zip(parts, pieces, strict=True):
                frame = summary.add(_assemble(grid, part, piece, labels))
                done += len(frame)
                if progress is not None:
                    progress(done, rows)
                yield frame
        finally:
            if executor is not None:
                executor.shutdown()

    if out is not None:
        write_table(frames(), out, fmt, force=force, meta=meta)
    else:
        for _ in frames():
            pass
    envelope = design_envelope(grid, model) if study.limits else None
    return TradeResult(
        summary.table(),
        envelope,
        study.variable,
        study.samples,
        study.seed,
        model.label,
        grid.notes,
        rows=rows,
        flag_counts=summary.flags,
        streamed=out is not None,
        max_depth=study.max_depth,
        max_deceleration=study.max_deceleration,
    )


class _Summary:
    """What a run keeps of its chunks: every one, or (when they stream to a file) the first REPORT_ROWS rows; and
    the flag counts of every row."""

    def __init__(self, keep_all: bool):
        self.keep_all = keep_all
        self.frames: list[pd.DataFrame] = []
        self.kept = 0
        self.flags = dict.fromkeys((*FLAGS, "model_limited"), 0)

    def add(self, frame: pd.DataFrame) -> pd.DataFrame:
        for flag in FLAGS:
            self.flags[flag] += int(frame[header(flag)].sum())
        self.flags["model_limited"] += int((frame["model_robustness"] == "limited").sum())
        if self.keep_all or self.kept < REPORT_ROWS:
            self.frames.append(frame if self.keep_all else frame.iloc[: REPORT_ROWS - self.kept])
            self.kept += len(self.frames[-1])
        return frame

    def table(self) -> pd.DataFrame:
        return pd.concat(self.frames, ignore_index=True) if len(self.frames) > 1 else self.frames[0]


def _assemble(grid: Grid, part: slice, values: dict[str, np.ndarray], labels: dict) -> pd.DataFrame:
    """The table of the rows ``part``: labels, swept value, gravity, and the outputs ``values`` of those rows."""
    index, swept = grid.rows(part)
    columns: dict[str, object] = {
        name: pd.Categorical.from_codes(codes[index], categories=categories)
        for name, (codes, categories) in labels.items()
    }
    if grid.study.variable == "drop_height":
        columns["drop_height"] = swept
    values = dict(values)
    values["gravity"] = np.array([g.gravity for g in grid.groups])[index]
    values["regime"] = pd.Categorical.from_codes(values.pop("fracture").astype(int), categories=["rigid", "fracture"])
    values["flow_regime"] = pd.Categorical.from_codes(
        values.pop("quasi_static").astype(int), categories=["inertial", "quasi-static"]
    )
    values["model_robustness"] = pd.Categorical.from_codes(
        values["model_robustness"].astype(int), categories=["robust", "sensitive", "limited"]
    )
    for name in UNITS:
        if name in values and name not in columns:
            columns[name] = values[name]
    return pd.DataFrame({header(name): column for name, column in columns.items()})


def _ordered(executor, tasks, limit: int):
    """Results of :func:`evaluate_rows` over ``tasks`` in order: serially, or with a bounded number pending."""
    if executor is None:
        for task in tasks:
            yield evaluate_rows(*task)
        return
    pending: deque = deque()
    for task in tasks:
        pending.append(executor.submit(evaluate_rows, *task))
        if len(pending) >= limit:
            yield pending.popleft().result()
    while pending:
        yield pending.popleft().result()
