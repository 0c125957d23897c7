"""Batch prediction of many scenarios from a table whose headers carry units, e.g. ``mass [kg]``; a row may name a
catalogue probe, body and regolith instead (columns ``probe``, ``body``, ``regolith``), resolved as the command line
resolves them (:func:`~touchdown.workflows.common.scene.build_scene`), its own cells overriding the catalogue's."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import astropy.units as u
import numpy as np
import pandas as pd

from ...catalogue import Catalog
from ...exceptions import CatalogError, InputError
from ...physics.constants import ModelConstants
from ...physics.laws import laws_reading
from ...physics.quantities import parse_unit, split_header
from ...physics.scene_fields import SCENE_QUANTITIES
from ...physics.validation import check_representable, read_text
from ..common.rows import evaluate_scenes
from ..common.scene import SceneRequest, build_scene

#: Input columns: SI unit, and whether zero is allowed (the scene's field table; a column may name its field
#: otherwise, e.g. 'speed').
COLUMNS = {q.column: (q.unit, q.zero) for q in SCENE_QUANTITIES.values()}
REGOLITH_SET = ("diameter", "friction", "bulk_density", "grain_strength")
#: Input columns by their field's name, where the two differ (the representable ranges go by the field's).
_RANGES = {q.column: q.name for q in SCENE_QUANTITIES.values() if q.column != q.name}
#: Columns naming catalogue entries (no unit): each row's empty numeric cells come from them.
NAME_COLUMNS = ("probe", "body", "regolith")
#: Numeric outputs: column, and the key of the row evaluation (common.rows.evaluate_scenes).
OUTPUTS = {
    "d1 [m]": "d1",
    "k [kg/s2]": "k",
    "k_over_ks": "k_over_ks",
    "pi_prime": "pi_prime",
    "froude": "froude",
    "z_max [m]": "z_max",
    "t_stop [s]": "t_stop",
    "peak_deceleration [m/s2]": "peak_deceleration",
}
#: Flag columns (True where the flag holds; empty for invalid rows), and the warning each gives.
FLAG_COLUMNS = {
    "never_stops": "k = 0: never stops",
    "buried": "z_max exceeds the contact diameter",
    "below_seed_depth": "z_max below 2 mm, where the seed experiments were not fitted",
    "outside_domain": "outside the calibrated domain (Pi', rho_p/rho_g, contact speed or Froude number)",
    "extrapolated_froude": "Froude number outside the calibrated range (the law is extrapolated in Fr)",
}


@dataclass(frozen=True)
class RowProblem:
    """A bad input cell: 1-based data row, column, and what is wrong."""

    row: int
    column: str
    message: str

    def __str__(self) -> str:
        return f"row {self.row}, column '{self.column}': {self.message}"


@dataclass(frozen=True)
class BatchResult:
    """The input columns plus the outputs, one row per scenario; ``problems`` lists the bad rows."""

    table: pd.DataFrame  #: the input columns, the values taken from the catalogue, and the outputs, one row per scene
    problems: tuple[RowProblem, ...]  #: the bad cells (row, column, message); their rows are flagged, not computed

    def to_csv(self, path: str | Path | None = None) -> str | None:
        return self.table.to_csv(path, index=False)


def _parse_headers(frame: pd.DataFrame, source: str, named: bool = False) -> dict[str, tuple[str, float]]:
    """Map physical column name -> (header, factor to SI); other columns (e.g. 'name') pass through. A column
    given twice (``mass [kg]`` and ``mass [g]``) or a dimensional one without a unit is an error. With catalogue
    name columns (``named``) a missing column is each row's question, not the table's."""
    found = {}
    for header in frame.columns:
        parts = split_header(str(header))
        if parts is None or parts[0] not in COLUMNS:
            continue
        name, unit_text = parts
        unit, _ = COLUMNS[name]
        if name in found:
            raise InputError(f"{source}: columns '{found[name][0]}' and '{header}' both give {name}: keep one")
        if not unit_text and unit != u.one:
            raise InputError(f"{source}: column '{header}' has no unit (write it as '{name} [{unit:s}]')")
        given = parse_unit(unit_text, f"{source}: column '{header}'") if unit_text else unit
        if not given.is_equivalent(unit):
            raise InputError(f"{source}: column '{header}': unit '{unit_text}' is not convertible to {unit:s}")
        found[name] = (header, given.to(unit))
    missing = [c for c in ("mass", "gravity", "speed") if c not in found]
    has_regolith = all(c in found for c in REGOLITH_SET)
    has_drag = "d1" in found and "k" in found
    if not named and (missing or not (has_regolith or has_drag)):
        need = ", ".join(missing) if missing else "either diameter, friction, bulk_density, grain_strength or d1, k"
        raise InputError(f"{source}: missing column(s): {need} (headers are 'name [unit]', e.g. 'mass [kg]')")
    return found


def _header(name: str) -> str:
    """The header of an input column in SI ('gravity [m/s2]', 'friction')."""
    unit = COLUMNS[name][0]
    return name if unit == u.one else f"{name} [{unit.to_string().replace(' ', '')}]"


def _from_catalogue(
    frame: pd.DataFrame, columns: dict, values: dict[str, np.ndarray], used: tuple[str, ...], catalog: Catalog | None,
    source: str,
) -> tuple[dict[str, np.ndarray], list[RowProblem], dict[int, tuple[str, ...]], dict[int, float | None]]:
    """Fill, in SI, the empty cells of ``used`` fields of each row that names a catalogue probe, body or regolith,
    from the scene :func:`build_scene` makes of its names and its own cells (as ``touchdown predict --probe ...``
    would). Returns which cells were filled (by field, a bool array per row), the rows that cannot be resolved, and
    the notes (assumed values, overridden gravity) and regolith layer thickness [m] of each resolved scene, by row
    index."""
    names = [column for column in NAME_COLUMNS if column in frame.columns]
    filled = {name: np.zeros(len(frame), bool) for name in used}
    problems: list[RowProblem] = []
    notes: dict[int, tuple[str, ...]] = {}
    layers: dict[int, float | None] = {}
    if not names:
        return filled, problems, notes, layers
    if catalog is None:
        raise InputError(f"{source}: the columns {', '.join(names)} name catalogue entries: give a catalogue")
    fields = {q.column: q.name for q in SCENE_QUANTITIES.values()}
    for i in range(len(frame)):
        asked = {column: str(frame[column].iloc[i]).strip() or None for column in names}
        if not any(asked.values()):
            continue
        own = {fields[name]: values[name][i] for name in columns if np.isfinite(values[name][i])}
        try:
            scene = build_scene(catalog, SceneRequest(**asked, **own))
        except (InputError, CatalogError) as exc:
            problems.append(RowProblem(i + 1, "/".join(c for c in names if asked[c]), str(exc)))
            continue
        resolved, notes[i], layers[i] = scene.values(), scene.notes, scene.layer_thickness
        for name in used:
            value = resolved.get(fields.get(name, name))
            empty = name not in columns or not str(frame[columns[name][0]].iloc[i]).strip()  # a bad cell stays bad
            if value is not None and empty:
                values[name][i] = value
                filled[name][i] = True
    return filled, problems, notes, layers


def predict_scenarios(
    frame: pd.DataFrame, model: ModelConstants, source: str = "scenarios", catalog: Catalog | None = None
) -> BatchResult:
    """Predict every row of ``frame``; a bad row is reported (row, column) and flagged, the others computed. A row
    naming a catalogue probe, body or regolith takes its empty cells from ``catalog``."""
    if frame.empty:
        raise InputError(f"{source}: no scenarios (the table is empty)")
    named = any(column in frame.columns for column in NAME_COLUMNS)
    columns = _parse_headers(frame, source, named)
    given_drag = "d1" in columns and "k" in columns
    used = ("mass", "gravity", "speed") + (("d1", "k") if given_drag else REGOLITH_SET)
    law = model.law
    if not named and any(name not in columns for name in law.needs):
        needed = " and ".join(f"'{name} [{COLUMNS[name][0]}]'" for name in law.needs)
        raise InputError(f"{source}: the {law.name} gravity model needs the columns {needed}")
    used += tuple(name for name in law.needs if name not in used)
    for name in columns:
        readers = laws_reading(name)
        if readers and name not in law.needs:
            raise InputError(
                f"{source}: the {name} column applies to the {' or '.join(readers)} gravity model only "
                f"(give --gravity-model {readers[0]}, or drop the column)"
            )
    n = len(frame)
    values: dict[str, np.ndarray] = {}
    for name, (header, factor) in columns.items():
        values[name] = pd.to_numeric(frame[header], errors="coerce").to_numpy(float) * factor
    for name in used:
        values.setdefault(name, np.full(n, np.nan))
    filled, problems, scene_notes, scene_layers = _from_catalogue(frame, columns, values, used, catalog, source)
    unresolved = {p.row for p in problems}
    for name in used:
        header = columns[name][0] if name in columns else _header(name)
        _, zero_ok = COLUMNS[name]
        for i, v in enumerate(values[name]):
            if filled[name][i] or i + 1 in unresolved:
                continue
            cell = str(frame[header].iloc[i]).strip() if name in columns else ""
            if np.isnan(v):
                problems.append(RowProblem(i + 1, header, f"'{cell}' is not a number" if cell else
                                           "empty (give a value, or name a probe, body or regolith)"))
            elif np.isinf(v):
                problems.append(RowProblem(i + 1, header, "value is infinite"))
            elif v < 0 or (v == 0 and not zero_ok):
                problems.append(RowProblem(i + 1, header, f"must be {'>=' if zero_ok else '>'} 0, got {v:g}"))
            else:
                try:
                    check_representable(_RANGES.get(name, name), v)
                except InputError as exc:
                    problems.append(RowProblem(i + 1, header, str(exc)))
    problems.sort(key=lambda p: p.row)
    bad = np.zeros(n, bool)
    for p in problems:
        bad[p.row - 1] = True
    ok = ~bad
    out = {column: np.full(n, np.nan) for column in OUTPUTS}
    regime = np.full(n, "invalid input", dtype=object)
    flow = np.full(n, "", dtype=object)
    flags = {name: np.full(n, None, dtype=object) for name in FLAG_COLUMNS}
    notes = np.full(n, "", dtype=object)
    for p in problems:
        notes[p.row - 1] = (notes[p.row - 1] + "; " if notes[p.row - 1] else "") + str(p)
    if ok.any():
        v = {name: a[ok] for name, a in values.items()}
        regolith = {} if given_drag else {name: v[name] for name in ("friction", "bulk_density", "grain_strength")}
        scene = {"mass": v["mass"], "diameter": v.get("diameter", np.full(int(ok.sum()), np.nan)),
                 "gravity": v["gravity"], "contact_speed": v["speed"], "bulk_strength": v.get("bulk_strength")}
        if given_drag:
            scene |= {"d1": v.get("d1"), "k": v.get("k")}
        row = evaluate_scenes(model, scene | regolith, energy=False)
        for column, key in OUTPUTS.items():
            out[column][ok] = np.where(np.isfinite(row[key]), row[key], np.nan)
        regime[ok] = "given d1 and k" if given_drag else np.where(row["fracture"], "fracture", "rigid")
        flow[ok] = np.where(row["quasi_static"], "quasi-static", "inertial")
        words = [[] for _ in range(int(ok.sum()))]
        for name, text in FLAG_COLUMNS.items():
            flags[name][ok] = row[name]
            for i in np.flatnonzero(row[name]):
                words[i].append(text)
        for j, i in enumerate(np.flatnonzero(ok)):
            layer = scene_layers.get(int(i))
            if layer is not None and out["z_max [m]"][i] > layer:  # as predict warns
                words[j].append(f"z_max = {out['z_max [m]'][i]:.3g} m exceeds the regolith layer thickness {layer:.3g} m")
            words[j][:0] = scene_notes.get(int(i), ())
        notes[ok] = ["; ".join(w) for w in words]
    table = frame.copy()
    for name in used:  # the values a named row took from the catalogue, in the column's unit
        if filled[name].any():
            header, factor = columns.get(name, (_header(name), 1.0))
            cells = table[header].to_numpy(object) if header in table else np.full(n, "", dtype=object)
            cells[filled[name]] = [f"{value:.10g}" for value in values[name][filled[name]] / factor]
            table[header] = cells
    for column in OUTPUTS:
        table[column] = out[column]
    table["regime"] = regime
    table["flow_regime"] = flow
    for name in FLAG_COLUMNS:
        table[name] = flags[name]
    table["warnings"] = notes
    return BatchResult(table, tuple(problems))


def read_scenarios(path: str | Path) -> pd.DataFrame:
    """Read a scenario CSV (strings kept as given so that bad cells can be reported)."""
    text = read_text(path, "scenario file")
    try:
        return pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False, skipinitialspace=True)
    except pd.errors.EmptyDataError:
        raise InputError(f"{path}: no scenarios (the file is empty)") from None
    except pd.errors.ParserError as exc:  # a ragged row: more fields than the header names
        message = str(exc).strip().splitlines()[0].split("C error: ")[-1]
        raise InputError(f"{path}: not a table of the header's columns ({message})") from None
