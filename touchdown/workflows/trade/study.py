"""A trade study and its grid: which bodies, gravity cases, probes, regoliths and speeds (or drop heights).

:func:`build_grid` expands a :class:`TradeStudy` into groups (one body, gravity case, probe and regolith each) and
rows (a group at one contact speed or drop height). Monte Carlo draws are made per group from the seed and the
group's names (:func:`group_draws`), so a row's percentiles depend neither on the chunking, nor on the executor, nor
on the rest of the grid, and every speed of a group sees the same draws (common random numbers: the percentile
curves are continuous in speed, though not monotonic, and the envelope scan refines their crossings). A study comes
from a trade file or options through :func:`~touchdown.workflows.trade.study_file.load_study`.
"""

from __future__ import annotations

import functools
import math
import zlib
from dataclasses import dataclass, field

import numpy as np

from ...catalogue import Catalog
from ...exceptions import InputError
from ...physics.constants import ModelConstants
from ...physics.rebound import MAX_DRAWN_RESTITUTION, NO_REBOUND, Restitution
from ...physics.validation import check_representable
from ..common.montecarlo import SHARED_CONSTANTS, check_draws, draw, scene_draws
from ..common.oblique import HEAD_ON, Incidence
from ..common.resolve import GRAVITY_CASES, REGOLITH_VALUES, Spread, assumed_notes, body_part, probe_part, regolith_part
from .grid import HOME


@dataclass(frozen=True)
class TradeStudy:
    """What to compare. ``bodies`` and ``regoliths`` may be ``("home",)``: each probe's home body, each body's
    regolith analogue. Give ``speeds`` (m/s) or ``drop_heights`` (m; v0 = sqrt(v_sep^2 + 2 g h)); with neither,
    each probe's nominal contact speed is used."""

    probes: tuple[str, ...]
    bodies: tuple[str, ...] = (HOME,)
    regoliths: tuple[str, ...] = (HOME,)
    speeds: np.ndarray | None = None
    drop_heights: np.ndarray | None = None
    separation_speed: float = 0.0
    gravity_cases: tuple[str, ...] = ("nominal",)
    samples: int = 0
    seed: int = 0
    max_depth: float | None = None
    max_deceleration: float | None = None
    max_hop_time: float | None = None  # s, the first hop's longest flight (with a restitution)
    no_escape: bool = False  # the first exit must stay below the body's escape speed (with a restitution)
    percentile: float = 95.0
    envelope_resolution: float = 0.01
    restitution: Restitution = NO_REBOUND  # the rebound after each contact (docs/model.md, After the stop)
    incidence: Incidence = HEAD_ON  # an oblique contact: the law takes its normal part (docs/model.md)

    def __post_init__(self):
        if self.speeds is not None and self.drop_heights is not None:
            raise InputError("give contact speeds or drop heights, not both")
        unknown = [c for c in self.gravity_cases if c not in GRAVITY_CASES]
        if unknown or not self.gravity_cases:
            raise InputError(f"gravity case must be one of {', '.join(GRAVITY_CASES)} or all, got {unknown or 'none'}")
        check_draws(self.samples)
        if self.seed < 0:
            raise InputError(f"seed must be >= 0, got {self.seed}")
        if not 0 < self.percentile < 100:
            raise InputError(f"percentile must be between 0 and 100, got {self.percentile:g}")
        for name in ("max_depth", "max_deceleration", "max_hop_time"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value > 0):
                raise InputError(f"{name} must be a positive finite limit, got {value:g}")
        rebound_limits = [f"`{n}`" for n in ("max_hop_time", "no_escape") if getattr(self, n) not in (None, False)]
        if rebound_limits and not self.restitution.rebounds:
            raise InputError(f"{' and '.join(rebound_limits)} limit the rebound: give `restitution` (e_n above 0) too")
        if not 1e-6 <= self.envelope_resolution <= 0.5:
            raise InputError(
                f"envelope_resolution must be a relative step between 1e-6 and 0.5, got {self.envelope_resolution:g}"
            )
        if not (np.isfinite(self.separation_speed) and self.separation_speed >= 0):
            raise InputError(f"separation speed must be >= 0 m/s, got {self.separation_speed:g}")
        check_representable("separation_speed", self.separation_speed)
        if self.speeds is not None:
            check_representable("contact_speed", self.speeds)

    @property
    def limits(self) -> dict[str, float]:
        """The envelope's limits by name (depth [m], deceleration [m/s2], hop_time [s], escape: the first exit over
        the escape speed, below 1); empty without an envelope."""
        limits = {"depth": self.max_depth, "deceleration": self.max_deceleration, "hop_time": self.max_hop_time,
                  "escape": 1.0 if self.no_escape else None}
        return {name: value for name, value in limits.items() if value is not None}

    @property
    def variable(self) -> str:
        """'drop_height' or 'contact_speed': the swept quantity."""
        return "drop_height" if self.drop_heights is not None else "contact_speed"


@dataclass(frozen=True)
class Group:
    """One body, gravity case, probe and regolith: everything but the swept speed or height (SI)."""

    body: str
    gravity_case: str
    probe: str
    regolith: str
    mass: float
    diameter: float
    gravity: float
    friction: float
    bulk_density: float
    grain_strength: float
    bulk_strength: float  # Pa, NaN where the regolith has none
    escape_speed: float  # m/s, the body's (inf where not known: no escape is checked)
    grain_size: float
    layer_thickness: float
    values: np.ndarray = field(compare=False)  # the swept speeds [m/s] or drop heights [m] (shared, not copied)
    spreads: dict[str, Spread] = field(default_factory=dict)


@dataclass(frozen=True)
class Grid:
    """The expanded study: its groups, each with its swept values. The rows (a group at one value, in group order)
    are not stored: :meth:`rows` gives those of a slice, so the memory of a grid does not grow with its rows."""

    study: TradeStudy
    groups: tuple[Group, ...]
    notes: tuple[str, ...] = ()

    @functools.cached_property
    def offsets(self) -> np.ndarray:
        """Index of each group's first row, and the number of rows at the end."""
        return np.concatenate([[0], np.cumsum([g.values.size for g in self.groups])])

    def __len__(self) -> int:
        return int(self.offsets[-1])

    def rows(self, part: slice) -> tuple[np.ndarray, np.ndarray]:
        """(group index, swept value) of the rows ``part.start`` to ``part.stop``."""
        index = np.arange(part.start, min(part.stop, len(self)))
        group = np.searchsorted(self.offsets, index, side="right") - 1
        local = index - self.offsets[group]
        values = np.empty(index.size)
        for g in np.unique(group):
            mine = group == g
            values[mine] = self.groups[g].values[local[mine]]
        return group, values


def _group(body, case, probe, regolith, values, parts) -> Group:
    """One group from its catalogue entries' parts (:mod:`~..common.resolve`, read once per entry: ``parts``): NaN
    where the regolith has no value, inf where the body's escape speed is not known."""
    gravity, own = parts(body, case), parts(regolith)
    spreads = {n: own.spreads[n] for n in REGOLITH_VALUES} | gravity.spreads
    nan = math.nan
    return Group(
        body=body.name,
        gravity_case=case,
        probe=probe.name,
        regolith=regolith.name,
        **{n: parts(probe).values[n] for n in ("mass", "diameter")},
        gravity=gravity.values["gravity"],
        **{n: own.values.get(n, nan) for n in (*REGOLITH_VALUES, "bulk_strength", "grain_size", "layer_thickness")},
        escape_speed=gravity.values.get("escape_speed", math.inf),
        values=values,
        spreads=spreads,
    )


def build_grid(catalog: Catalog, study: TradeStudy) -> Grid:
    """Expand ``study`` into groups and rows, ordered body, gravity case, probe, regolith, then the swept value.

    Implicit pairings (``home``, nominal speeds) skip the combinations they cannot make, with a note; named ones
    that cannot be made raise :class:`InputError`.
    """
    notes: list[str] = []
    if not study.incidence.head_on:
        notes.append(f"an oblique contact ({study.incidence.describe()}): every column is the law's normal part "
                     "(v cos theta, g cos s) beside the contact speed; the part along the surface (distance, roll-out, "
                     "ricochet bound) is predict's, not the table's, and an escape counts the normal exit only (a "
                     "lower bound)")
    probes = [catalog.get("probes", name) for name in study.probes]
    if study.bodies == (HOME,):
        pairs = [(catalog.get("bodies", p.body), p) for p in probes]
        order = {name: i for i, name in enumerate(catalog.names("bodies"))}
        pairs.sort(key=lambda pair: order[pair[0].name])
    else:
        pairs = [(catalog.get("bodies", b), p) for b in study.bodies for p in probes]
    usable: list[tuple] = []  # (body, probe, regoliths, swept values), in pair order
    for body, probe in pairs:
        if study.regoliths == (HOME,):
            if body.name not in catalog.regolith:
                notes.append(f"{probe.name} on {body.name} skipped: {body.name} has no regolith analogue")
                continue
            regoliths = [catalog.regolith[body.name]]
        else:
            regoliths = [catalog.get("regolith", name) for name in study.regoliths]
        if study.variable == "contact_speed" and study.speeds is None:
            nominal = probe_part(probe).values.get("contact_speed")
            if nominal is None:
                notes.append(f"{probe.name} skipped: it has no nominal contact speed (give speeds)")
                continue
            values = np.array([nominal])
        else:
            values = study.speeds if study.drop_heights is None else study.drop_heights
        usable.append((body, probe, regoliths, values))
    groups: list[Group] = []
    read = {"Probe": probe_part, "Body": body_part, "Regolith": regolith_part}

    @functools.cache
    def parts(entry, *case):  # each entry read once (a Quantity's .si costs ~0.1 ms; a grid may hold 1e4 groups)
        return read[type(entry).__name__](entry, *case)

    bodies = list(dict.fromkeys(body.name for body, *_ in usable))
    for body_name in bodies:
        for case in study.gravity_cases:
            for body, probe, regoliths, values in (entry for entry in usable if entry[0].name == body_name):
                notes += [note for note in parts(body, case).notes if note not in notes]
                for regolith in regoliths:
                    own = parts(regolith)
                    caveats = [*parts(probe).notes, *own.notes]
                    caveats += assumed_notes("regolith", regolith.name, own, REGOLITH_VALUES)
                    replaced = (catalog.replaced_note(kind, entry.name) for kind, entry in
                                (("bodies", body), ("probes", probe), ("regolith", regolith)))
                    caveats += [note for note in replaced if note]
                    notes += [c for c in caveats if c not in notes]
                    groups.append(_group(body, case, probe, regolith, values, parts))
    if not groups:
        raise InputError("the trade grid is empty: " + ("; ".join(notes) if notes else "nothing to combine"))
    if study.drop_heights is not None:  # the contact speeds the heights give must be representable too
        for group in groups:
            fastest = contact_speed(study.variable, group.values.max(), group.gravity, study.separation_speed)
            check_representable("contact_speed", fastest)
    return Grid(study=study, groups=tuple(groups), notes=tuple(notes))


GROUP_FIELDS = (
    "mass",
    "diameter",
    "gravity",
    "friction",
    "bulk_density",
    "grain_strength",
    "bulk_strength",
    "escape_speed",
    "grain_size",
    "layer_thickness",
)
DRAWN = (*REGOLITH_VALUES, "gravity")
#: The model's constants every group draws (then the law's own with a spread: :func:`~..common.montecarlo.law_draws`).
CONSTANTS = SHARED_CONSTANTS



def group_key(group: Group) -> int:
    """A stable 32-bit key of a group's body, gravity case, probe and regolith (CRC-32; not Python's salted hash)."""
    return zlib.crc32(f"{group.body}|{group.gravity_case}|{group.probe}|{group.regolith}".encode())


def group_draws(grid: Grid, model: ModelConstants, groups) -> dict[str, np.ndarray] | None:
    """Monte Carlo draws of the inputs and model constants for the group indices ``groups``: an array
    (len(groups), samples) per name; None without samples. Each group's draws come from the seed and the group's
    names alone (:func:`group_key`), so the same group draws the same values in any study."""
    samples = grid.study.samples
    if samples == 0:
        return None
    groups = np.atleast_1d(groups)
    law = [name for name, constant in model.law.constants().items() if constant.sigma > 0]
    restitution = grid.study.restitution
    rebound = Spread(sigma=restitution.sigma) if restitution.sigma > 0 else None
    drawn_rebound = ("restitution",) if rebound else ()
    out = {name: np.empty((groups.size, samples)) for name in DRAWN + CONSTANTS + tuple(law) + drawn_rebound}
    for row, i in enumerate(groups):
        group = grid.groups[int(i)]
        rng = np.random.default_rng([grid.study.seed, group_key(group)])
        nominal = {name: getattr(group, name) for name in DRAWN}
        for name, values in scene_draws(rng, nominal, group.spreads, model, samples, inputs=DRAWN,
                                        constants=CONSTANTS).items():
            out[name][row] = values
        if rebound:  # and e_n after everything else
            out["restitution"][row] = np.clip(draw(rng, grid.study.restitution.value, rebound, samples, positive=False),
                                              0.0, MAX_DRAWN_RESTITUTION)
    return out


def drawn_constants(draws: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The model's and its law's constants among a group's draws (:func:`group_draws`), by name."""
    return {name: values for name, values in draws.items() if name not in DRAWN and name != "restitution"}


def contact_speed(variable: str, values, gravity, separation_speed):
    """The contact speed [m/s] of the swept ``values``: themselves (``variable`` 'contact_speed'), or the speed a
    fall from drop heights [m] gives, v0 = sqrt(v_sep^2 + 2 g h)."""
    if variable == "contact_speed":
        return values
    return np.sqrt(separation_speed**2 + 2.0 * gravity * values)
