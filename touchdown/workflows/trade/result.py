"""The result of a trade: its table (long layout, units in the headers), envelope and notes, with the columns and
their units, a wide pivot for people, a report and a JSON form."""

from __future__ import annotations

from dataclasses import dataclass, field

import pandas as pd

from ...exceptions import InputError
from ...physics.laws import MODEL_CASES
from ..common.reporting import Reported
from .tables import records

#: Monte Carlo percentiles reported per row.
PERCENTILE_LEVELS = (5, 50, 95)
#: Quantities with Monte Carlo percentiles, and those of the rebound (with a restitution).
SAMPLED = ("z_max", "t_stop", "peak_deceleration")
SAMPLED_REBOUND = ("first_hop_time", "settle_time")
#: Output columns and their units ('' for dimensionless, None for labels and flags), in table order.
UNITS = {
    "body": None,
    "gravity_case": None,
    "probe": None,
    "regolith": None,
    "drop_height": "m",
    "contact_speed": "m/s",
    "gravity": "m/s2",
    "d1": "m",
    "k": "kg/s2",
    "k_over_ks": "",
    "pi_prime": "",
    "regime": None,
    "flow_regime": None,
    "z_max": "m",
    "t_stop": "s",
    "peak_deceleration": "m/s2",
    "peak_deceleration_g0": "g0",
    "peak_force": "N",
    "inertial_drag_share": "",
    "depth_drag_share": "",
    "gravity_work_share": "",
    "buried": None,
    "beyond_layer": None,
    "below_grain_size": None,
    "outside_domain": None,
    "extrapolated_froude": None,
    **{  # each model case's answer (physics.laws.MODEL_CASES)
        f"{quantity}_{case.case}": unit
        for case in MODEL_CASES
        for quantity, unit in (("z_max", "m"), ("t_stop", "s"), ("peak_deceleration", "m/s2"))
    },
    "model_spread": "",
    "model_robustness": None,
    # with a restitution (docs/model.md, After the stop)
    "first_exit_speed": "m/s",
    "first_hop_time": "s",
    "settle_time": "s",
    "contacts": None,
    "escapes": None,
    "escape_probability": "",
}
for _name in (*SAMPLED, *SAMPLED_REBOUND):
    for _level in PERCENTILE_LEVELS:
        UNITS[f"{_name}_p{_level}"] = UNITS[_name]
FLAGS = ("buried", "beyond_layer", "below_grain_size", "outside_domain", "extrapolated_froude")


def header(name: str) -> str:
    """Column header with its unit, e.g. 'z_max [m]'; labels, flags and dimensionless numbers have none."""
    unit = UNITS.get(name)
    return f"{name} [{unit}]" if unit else name


@dataclass(frozen=True, repr=False)
class TradeResult(Reported):
    """A trade table (long layout: one row per scene, units in the headers), its envelope, and notes."""

    table: pd.DataFrame  #: one row per scene (long layout), units in the headers
    envelope: pd.DataFrame | None  #: the safe contact speeds per group under the study's limits (None: no limits)
    variable: str  #: the swept quantity (the x axis of the table's figure)
    samples: int  #: Monte Carlo draws per scene (0: nominal values only)
    seed: int  #: seed of the draws
    model: str  #: the model's label with its gravity option
    notes: tuple[str, ...] = ()  #: what the reader must know (cut groups, assumed values, extrapolations)
    rows: int = 0  #: rows evaluated (all of them, also when streamed)
    flag_counts: dict[str, int] = field(default_factory=dict)  #: how many rows carry each flag (never_stops, buried, outside_domain, ...)
    streamed: bool = False  #: the rows went to a file as they were evaluated; ``table`` keeps the first ones
    #: With ``fidelity="auto"``: the rows the law is not trusted on, why, and the discrete-element run of each
    #: (grains, estimated wall time on one core, or why none can be set up); None otherwise.
    fidelity: pd.DataFrame | None = None
    max_depth: float | None = None  #: [m] the study's depth limit, if any
    max_deceleration: float | None = None  #: [m/s2] its peak-deceleration limit, if any

    def wide(self, value: str = "z_max") -> pd.DataFrame:
        """A pivot for people: ``value`` by the swept quantity (columns) for each body, gravity case, regolith
        and probe (rows)."""
        if self.streamed:
            raise InputError("the wide layout needs the whole table in memory: it cannot be made of a streamed run")
        name = header(value)
        if name not in self.table.columns or UNITS.get(value) is None:
            numeric = [n for n, unit in UNITS.items() if unit is not None and header(n) in self.table.columns]
            raise InputError(f"cannot pivot '{value}': choose one of {', '.join(numeric)}")
        swept = header(self.variable)
        keys = ["body", "gravity_case", "regolith", "probe"]
        pivot = self.table.pivot_table(index=keys, columns=swept, values=name, observed=True, sort=False)
        unit = UNITS[self.variable]
        pivot.columns = [f"{name} at {self.variable} = {v:.4g} {unit}" for v in pivot.columns]
        return pivot.reset_index()

    def report(self, max_rows: int = 40) -> str:
        """A readable summary: the grid's size, the table's main columns, the envelope and the notes."""
        shown = [
            "body",
            "gravity_case",
            "probe",
            "regolith",
            self.variable,
            "regime",
            "z_max",
            "t_stop",
            "peak_deceleration_g0",
        ]
        if self.samples:
            shown += ["z_max_p5", "z_max_p95"]
        columns = [header(n) for n in shown if header(n) in self.table.columns]
        lines = [
            f"touchdown trade: {self.rows} scenes"
            + (f", {self.samples} Monte Carlo draws each (seed {self.seed})" if self.samples else "")
            + f"; model {self.model}"
        ]
        lines.append(self.table[columns].head(max_rows).to_string(index=False, float_format=lambda x: f"{x:.4g}"))
        if self.rows > max_rows:
            lines.append(
                f"... {self.rows - max_rows} more rows"
                + (" in the output file" if self.streamed else ": write them all to a file (out)")
            )
        if any(self.flag_counts.values()):
            lines.append("flags: " + ", ".join(f"{flag} {n}" for flag, n in self.flag_counts.items() if n))
        if self.envelope is not None:
            lines.append("design envelope:")
            lines.append(self.envelope.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
        if self.fidelity is not None:
            lines += self._fidelity_lines()
        lines += [f"note: {note}" for note in self.notes]
        return "\n".join(lines)

    def _fidelity_lines(self) -> list[str]:
        table = self.fidelity
        if table is None or table.empty:
            return ["fidelity auto: the law answers every row (inside its calibrated domain, robust)"]
        costed = table["dem_estimated_seconds"].notna()
        lines = [f"fidelity auto: the law answers, but is not trusted on {len(table)} of {self.rows} rows; "
                 f"{int(costed.sum())} can be settled by a discrete-element run, about "
                 f"{table.loc[costed, 'dem_estimated_seconds'].sum():.3g} s on one core in all"
                 + (f"; {int((~costed).sum())} cannot be set up here" if (~costed).any() else "")]
        lines.append(table.head(20).to_string(index=False, float_format=lambda x: f"{x:.4g}"))
        return lines

    def to_dict(self) -> dict:
        """JSON-ready: the table (and envelope) as column units plus row records, with the study's settings."""
        out = {
            "variable": self.variable,
            "samples": self.samples,
            "seed": self.seed,
            "model": self.model,
            "notes": list(self.notes),
            "rows": self.rows,
            "flag_counts": dict(self.flag_counts),
            "table": records(self.table),
        }
        if self.streamed:
            out["table_note"] = f"the first {len(self.table)} of {self.rows} rows; all of them are in the output file"
        if self.envelope is not None:
            out["envelope"] = records(self.envelope)
        if self.fidelity is not None:
            out["fidelity"] = self.fidelity.to_dict(orient="records")
        return out
