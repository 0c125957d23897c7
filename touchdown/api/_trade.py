"""touchdown trade as a function."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import astropy.units as u

from ..catalogue import load_catalog
from ..exceptions import InputError
from ..files import check_distinct, check_target
from ..physics import ModelConstants
from ..physics.constants import load_model_with
from ..physics.quantities import as_quantity
from ..workflows.dem.fidelity import trade_fidelity
from ..workflows.trade import TradeResult, build_grid, load_study, run_trade
from ..workflows.trade.run import MAX_EVALUATIONS, MAX_MEMORY
from ..workflows.trade.tables import FORMATS, table_format, write_table
from ._common import as_text, warns_at_caller

__all__ = ["FORMATS", "MAX_EVALUATIONS", "table_format", "trade"]


@warns_at_caller
def trade(
    probe=None,
    body=None,
    regolith=None,
    *,
    speed=None,
    drop_height=None,
    separation_speed=None,
    gravity_case=None,
    samples: int | None = None,
    seed: int | None = None,
    max_depth=None,
    max_deceleration=None,
    percentile: float | None = None,
    envelope_resolution: float | None = None,
    restitution=None,
    max_hop_time=None,
    no_escape: bool = False,
    incidence_angle=None,
    slope=None,
    file: str | Path | None = None,
    out: str | Path | None = None,
    fmt: str | None = None,
    layout: str = "long",
    value: str = "z_max",
    stream: bool | None = None,
    force: bool = False,
    chunk_size: int | None = None,
    workers: int = 1,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    max_evaluations: float = MAX_EVALUATIONS,
    max_memory=None,
    fidelity: str = "law",
    model: str | Path | ModelConstants | None = None,
    gravity_model: str | None = None,
    gravity_exponent: float | None = None,
    catalogs=(),
) -> TradeResult:
    """A mission trade table over bodies, probes, regoliths, gravity cases and speeds (or drop heights), with its
    design envelope when limits are given: ``touchdown trade`` as a function.

    Parameters
    ----------
    probe, body, regolith : str or sequence of str, optional
        Comma lists or sequences of catalogue names, 'all', or 'home' (each probe's home body, each body's regolith
        analogue). Unless ``file`` says otherwise: every probe, home bodies, home regoliths.
    speed : str, Quantity or sequence, optional
        Contact speeds: a list ("0.05, 0.1 m/s"), a range ("0.1:1:10 m/s", "log:1 cm/s:1 m/s:9") or values
        (default: each probe's nominal).
    drop_height, separation_speed : str or Quantity, optional
        Drop heights instead of speeds (the same forms), v0 = sqrt(v_sep^2 + 2 g h).
    gravity_case : str, optional
        'nominal' (the default), 'min', 'max' (the body's gravity range), a comma list, or 'all'.
    samples : int, optional
        Monte Carlo draws per scene for the 5/50/95 % columns (default 0).
    seed : int, optional
        Seed of the draws (default 0); each group of rows draws from it and its names alone.
    max_depth, max_deceleration : str or Quantity, optional
        Envelope limits: the depth [m] and peak deceleration ("5 g0") not to exceed; the envelope is the speeds
        that keep within them (at ``percentile``, 95 by default, with samples), scanned at ``envelope_resolution``
        (relative, 0.01 by default).
    restitution : float or str, optional
        e_n as for :func:`predict`: adds the rebound columns (first exit speed and hop, settle time, contacts,
        escapes; with samples, the escape probability); the envelope then takes ``max_hop_time`` ("10 min") and
        ``no_escape`` (the first exit below the escape speed).
    incidence_angle, slope : str or Quantity, optional
        An oblique contact for every scene, as for :func:`predict` ("30 deg"; bare numbers in degrees): the columns
        are the law's normal part (v cos theta, g cos s) beside the contact speed swept; the part along the surface
        is predict's only, and an escape counts the normal exit (a lower bound), as the notes say.
    file : str or Path, optional
        A trade file (TOML) with the same keys; the arguments override it.
    out : str or Path, optional
        Write the table here (format ``fmt`` or the extension's: csv, ecsv, md, tex, html, json, parquet; ``layout``
        'long' or 'wide', a pivot of ``value``) and the envelope beside it (``NAME_envelope.EXT``); checked before
        any work (refused if it exists unless ``force``). The long table streams with flat memory unless ``stream``
        is False or the rows are needed in memory (wide, fidelity auto).
    chunk_size, workers, scheduler, progress
        Rows per chunk (memory, not results); threads, or Dask workers with ``scheduler`` 'local' or an address;
        ``progress(done_rows, total_rows)`` after each chunk.
    max_evaluations, max_memory
        Refuse before any work a trade above this many scene evaluations or this memory ("4 GiB"; 2 GiB by
        default); ``inf`` lifts a limit.
    fidelity : {"law", "auto"}, default "law"
        "auto" adds ``result.fidelity``: the rows the law is not trusted on, why, and the discrete-element run that
        would settle each (grains, estimated wall time) or why none can be set up. A trade makes no run.
    model, gravity_model, gravity_exponent, catalogs
        As for :func:`predict`.

    Returns
    -------
    TradeResult
        ``table`` (long layout, units in the headers; the first rows only when streamed), ``envelope`` (with
        limits), ``fidelity`` (auto), notes and flag counts; ``wide()`` pivots it.

    Raises
    ------
    InputError
        An unknown name or option, a bad speed grammar, an output that exists, a trade over its limits.

    See Also
    --------
    predict : one scene, with its full report.

    Examples
    --------
    >>> import touchdown
    >>> result = touchdown.trade("mascot", "ryugu", "ryugu", speed="0.05, 0.1, 0.2 m/s", max_depth="15 cm")
    >>> result.rows, list(result.envelope["limited_by"])
    (3, ['depth'])
    """
    if fidelity not in ("law", "auto"):  # before any work
        raise InputError(f"`fidelity` '{fidelity}' is not one of law, auto (a trade lists the discrete-element runs; "
                         "touchdown.dem or predict(fidelity='dem') makes one)")
    if layout not in ("long", "wide"):
        raise InputError(f"`layout` must be long or wide, got '{layout}'")
    catalog = load_catalog(catalogs)
    study = load_study(
        catalog, file, probe=probe, body=body, regolith=regolith, speed=as_text(speed), drop_height=as_text(drop_height),
        separation_speed=as_text(separation_speed), gravity_case=gravity_case, samples=samples, seed=seed,
        max_depth=as_text(max_depth), max_deceleration=as_text(max_deceleration), percentile=percentile,
        envelope_resolution=envelope_resolution, restitution=restitution, max_hop_time=as_text(max_hop_time),
        no_escape=no_escape or None, incidence_angle=as_text(incidence_angle), slope=as_text(slope),
    )
    if fidelity == "auto" and not study.incidence.head_on:
        raise InputError("`fidelity` auto with an oblique contact: the discrete-element tier runs head-on contacts "
                         "only (drop the angles, or use fidelity 'law')")
    beside = None if out is None or not study.limits else Path(out).with_name(f"{Path(out).stem}_envelope{Path(out).suffix}")
    check_distinct(out=out, envelope=beside, file=file)
    for target in (out, beside):  # refuse before any work, and before either file
        if target is not None:
            check_target(target, force)
    if out is not None:
        table_format(out, fmt)
    memory = MAX_MEMORY if max_memory is None else as_quantity(max_memory, u.byte, "`max_memory`").to_value(u.byte)
    grid = build_grid(catalog, study)
    constants = load_model_with(model, gravity_model, gravity_exponent)
    meta = {"touchdown": "trade", "model": constants.name, "samples": study.samples, "seed": study.seed}
    streams = out is not None and layout == "long" and fidelity == "law" and stream is not False
    result = run_trade(grid, constants, chunk_size=chunk_size, workers=workers, scheduler=scheduler, progress=progress,
                       out=out if streams else None, fmt=fmt, force=force, meta=meta,
                       max_evaluations=max_evaluations, max_memory=memory)
    if fidelity == "auto":
        result = trade_fidelity(result, catalog, constants)
    if out is not None and not streams:
        write_table(result.wide(value) if layout == "wide" else result.table, out, fmt, force=force, meta=meta)
    if beside is not None and result.envelope is not None:
        write_table(result.envelope, beside, fmt, force=force, meta=meta)
    return result
