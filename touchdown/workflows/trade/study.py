"""A trade study and its grid: which bodies, gravity cases, probes, regoliths and speeds (or drop heights).

:func:`build_grid` expands a :class:`TradeStudy` into groups (one body, gravity case, probe and regolith each) and
rows (a group at one contact speed or drop height). Monte Carlo draws are made per group from the seed and the
group's names (:func:`group_draws`), so a row's percentiles depend neither on the chunking, nor on the executor, nor
on the rest of the grid, and every speed of a group sees the same draws (common random numbers: the percentile
curves are continuous in speed, though not monotonic, and the envelope scan refines their crossings).
"""

from __future__ import annotations

import functools
import math
import numbers
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import astropy.units as u
import numpy as np

from ...catalogue import Catalog
from ...exceptions import InputError
from ...physics.constants import ModelConstants, read_toml
from ...physics.quantities import parse_quantity
from ...physics.rebound import MAX_DRAWN_RESTITUTION, NO_REBOUND, Restitution
from ...physics.validation import check_representable
from ..common.hops import choose_restitution
from ..common.montecarlo import SHARED_CONSTANTS, check_draws, constant_draws, draw, law_draws
from ..common.oblique import HEAD_ON, Incidence, incidence_of
from ..common.scene import Spread, spread_of
from .grid import ALL, HOME, parse_names, parse_values

GRAVITY_CASES = ("min", "nominal", "max")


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


def _gravity(body, case: str) -> tuple[float, Spread | None, str | None]:
    nominal = float(body.gravity.quantity.si.value)
    low = None if body.gravity_min is None else float(body.gravity_min.si.value)
    high = None if body.gravity_max is None else float(body.gravity_max.si.value)
    if case == "nominal":
        spread = Spread(low=low, high=high) if low is not None and high is not None else None
        return nominal, spread, None
    bound = low if case == "min" else high
    if bound is None:
        return nominal, None, f"body {body.name} has no gravity range: the {case} case uses the nominal gravity"
    return bound, None, None


def _si(value) -> float:
    return float("nan") if value is None else float(value.si.value)


def _group(body, case, gravity, gravity_spread, probe, regolith, values) -> Group:
    spreads = {n: spread_of(getattr(regolith, n)) for n in ("friction", "bulk_density", "grain_strength")}
    if gravity_spread is not None:
        spreads["gravity"] = gravity_spread
    return Group(
        body=body.name,
        gravity_case=case,
        probe=probe.name,
        regolith=regolith.name,
        mass=_si(probe.mass.quantity),
        diameter=_si(probe.contact_diameter.quantity),
        gravity=gravity,
        friction=_si(regolith.friction.quantity),
        bulk_density=_si(regolith.bulk_density.quantity),
        grain_strength=_si(regolith.grain_strength.quantity),
        bulk_strength=_si(None if regolith.bulk_strength is None else regolith.bulk_strength.quantity),
        escape_speed=math.inf if body.escape_speed is None else _si(body.escape_speed),
        grain_size=_si(regolith.grain_size_min),
        layer_thickness=_si(regolith.layer_thickness),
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
            if probe.contact_speed is None or not np.isfinite(probe.contact_speed.quantity.value):
                notes.append(f"{probe.name} skipped: it has no nominal contact speed (give speeds)")
                continue
            values = np.array([float(probe.contact_speed.quantity.si.value)])
        else:
            values = study.speeds if study.drop_heights is None else study.drop_heights
        usable.append((body, probe, regoliths, values))
    groups: list[Group] = []
    bodies = list(dict.fromkeys(body.name for body, *_ in usable))
    for body_name in bodies:
        for case in study.gravity_cases:
            for body, probe, regoliths, values in (entry for entry in usable if entry[0].name == body_name):
                gravity, gravity_spread, note = _gravity(body, case)
                if note and note not in notes:
                    notes.append(note)
                for regolith in regoliths:
                    caveats = [f"probe {probe.name}: {n} is a placeholder" for n in probe.placeholders]
                    caveats += [f"regolith {regolith.name}: {n} is an assumption" for n in regolith.assumed_inputs]
                    replaced = (catalog.replaced_note(kind, entry.name) for kind, entry in
                                (("bodies", body), ("probes", probe), ("regolith", regolith)))
                    caveats += [note for note in replaced if note]
                    notes += [c for c in caveats if c not in notes]
                    groups.append(_group(body, case, gravity, gravity_spread, probe, regolith, values))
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
DRAWN = ("friction", "bulk_density", "grain_strength", "gravity")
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
        for name in DRAWN:
            out[name][row] = draw(rng, getattr(group, name), group.spreads.get(name), samples)
        for name, values in constant_draws(rng, model, samples, CONSTANTS).items():
            out[name][row] = values
        for name, values in law_draws(rng, model.law, samples).items():  # last: the earlier draws stay as they were
            out[name][row] = values
        if rebound:  # and e_n after everything else
            out["restitution"][row] = np.clip(draw(rng, grid.study.restitution.value, rebound, samples, positive=False),
                                              0.0, MAX_DRAWN_RESTITUTION)
    return out


def drawn_constants(draws: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The model's and its law's constants among a group's draws (:func:`group_draws`), by name."""
    return {name: values for name, values in draws.items() if name not in DRAWN and name != "restitution"}


def contact_speed(variable: str, values, gravity, separation_speed):
    if variable == "contact_speed":
        return values
    return np.sqrt(separation_speed**2 + 2.0 * gravity * values)


#: Keys of a trade file (TOML; also accepted under a [trade] table), the same as the command's options.
STUDY_KEYS = (
    "body",
    "probe",
    "regolith",
    "speed",
    "drop_height",
    "separation_speed",
    "gravity_case",
    "samples",
    "seed",
    "max_depth",
    "max_deceleration",
    "max_hop_time",
    "no_escape",
    "percentile",
    "envelope_resolution",
    "restitution",
    "incidence_angle",
    "slope",
)


_TEXT, _NUMBER, _LIST = (str,), (numbers.Real,), (list, tuple)
#: What each key of a trade file may hold (TOML types): names and value lists as a string or a list, counts as
#: integers, limits as a quantity string or a bare SI number.
_KEY_TYPES = {
    "body": _TEXT + _LIST,
    "probe": _TEXT + _LIST,
    "regolith": _TEXT + _LIST,
    "speed": _TEXT + _NUMBER + _LIST,
    "drop_height": _TEXT + _NUMBER + _LIST,
    "separation_speed": _TEXT + _NUMBER,
    "gravity_case": _TEXT + _LIST,
    "samples": (numbers.Integral,),
    "seed": (numbers.Integral,),
    "max_depth": _TEXT + _NUMBER,
    "max_deceleration": _TEXT + _NUMBER,
    "max_hop_time": _TEXT + _NUMBER,
    "no_escape": (bool,),
    "percentile": _NUMBER,
    "envelope_resolution": _NUMBER,
    "restitution": _TEXT + _NUMBER,
    "incidence_angle": _TEXT + _NUMBER,
    "slope": _TEXT + _NUMBER,
}
_TYPE_NAMES = {bool: "true or false", str: "a string", numbers.Integral: "an integer", numbers.Real: "a number", list: "a list", tuple: "a list"}


def read_study_file(path: str | Path) -> dict:
    """The settings of a trade file (TOML), checked against :data:`STUDY_KEYS` and the type each key may hold."""
    data = read_toml(path, "trade file")
    data = data.get("trade", data)
    if not isinstance(data, dict):
        raise InputError(f"trade file {path}: [trade] must be a table of settings")
    unknown = sorted(set(data) - set(STUDY_KEYS))
    if unknown:
        raise InputError(f"trade file {path}: unknown key(s) {', '.join(unknown)}; known: {', '.join(STUDY_KEYS)}")
    check_study_types(data, f"trade file {path}:")
    return data


def check_study_types(settings: dict, where: str) -> None:
    """:class:`InputError` naming the key (and ``where`` it was set) when a setting is not of a type its key may
    hold (:data:`_KEY_TYPES`): a trade file's keys and the API's options are checked alike."""
    for key, value in settings.items():
        allowed = _KEY_TYPES[key]
        items = value if isinstance(value, list | tuple) else [value]
        scalar_types = tuple(t for t in allowed if t not in _LIST) or allowed
        if allowed == (bool,):
            if not isinstance(value, bool):
                raise InputError(f"{where} {key} = {value!r} must be true or false")
            continue
        if (
            isinstance(value, bool)
            or not isinstance(value, allowed)
            or any(isinstance(item, bool) or not isinstance(item, scalar_types) for item in items)
        ):
            kinds = list(dict.fromkeys(_TYPE_NAMES[t] for t in allowed))
            kinds = ", ".join(kinds[:-1]) + " or " + kinds[-1] if len(kinds) > 1 else kinds[0]
            raise InputError(f"{where} {key} = {value!r} must be {kinds}")


def _quantity(value, unit, name) -> float | None:
    if value is None:
        return None
    text = value if isinstance(value, str) else repr(float(value))
    return float(parse_quantity(text, unit, name).value)


def load_study(catalog: Catalog, file: str | Path | None = None, **options) -> TradeStudy:
    """A :class:`TradeStudy` from a trade file and/or options (options win; None means not given).

    Options are the :data:`STUDY_KEYS`, as strings in the grid syntax of :mod:`touchdown.workflows.grid` (or TOML
    values): ``probe`` (default ``all``), ``body`` and ``regolith`` (default ``home``), ``speed`` (default: each
    probe's nominal speed) or ``drop_height`` with ``separation_speed``, ``gravity_case`` (nominal, min, max, a
    comma list, or all), ``samples``, ``seed``, ``max_depth``, ``max_deceleration`` (e.g. '5 g0'), ``percentile``,
    ``restitution`` (e_n: '0.33', '0.33 +- 0.1' or a case of the restitution catalogue; default none), and with it
    ``max_hop_time`` (e.g. '10 min') and ``no_escape`` (true: the first exit below the escape speed);
    ``incidence_angle`` and ``slope`` (e.g. '30 deg'; bare numbers in degrees) an oblique contact for every scene.
    """
    unknown = sorted(set(options) - set(STUDY_KEYS))
    if unknown:
        raise InputError(f"unknown trade option(s) {', '.join(unknown)}")
    settings = read_study_file(file) if file is not None else {}
    given = {key: value for key, value in options.items() if value is not None}
    check_study_types(given, "trade option")
    settings.update(given)
    if "separation_speed" in settings and "drop_height" not in settings:
        raise InputError("separation_speed applies to drop heights only: give drop_height too, or drop it")
    cases = settings.get("gravity_case", "nominal")
    cases = [c.strip().lower() for c in (cases.split(",") if isinstance(cases, str) else cases)]
    speed = settings.get("speed")
    nominal = isinstance(speed, str) and speed.strip().lower() == "nominal"
    study = TradeStudy(
        probes=parse_names(catalog, "probes", settings.get("probe", ALL), "probe"),
        bodies=parse_names(catalog, "bodies", settings.get("body", HOME), "body", keywords=(HOME,)),
        regoliths=parse_names(catalog, "regolith", settings.get("regolith", HOME), "regolith", keywords=(HOME,)),
        speeds=None if speed is None or nominal else parse_values(speed, u.m / u.s, "speed"),
        drop_heights=None
        if settings.get("drop_height") is None
        else parse_values(settings["drop_height"], u.m, "drop height"),
        separation_speed=_quantity(settings.get("separation_speed", 0.0), u.m / u.s, "separation speed"),
        gravity_cases=GRAVITY_CASES if cases == [ALL] else tuple(cases),
        samples=int(settings.get("samples", 0)),
        seed=int(settings.get("seed", 0)),
        max_depth=_quantity(settings.get("max_depth"), u.m, "max depth"),
        max_deceleration=_quantity(settings.get("max_deceleration"), u.m / u.s**2, "max deceleration"),
        max_hop_time=_quantity(settings.get("max_hop_time"), u.s, "max hop time"),
        no_escape=bool(settings.get("no_escape", False)),
        percentile=float(settings.get("percentile", 95.0)),
        envelope_resolution=float(settings.get("envelope_resolution", 0.01)),
        restitution=choose_restitution(settings.get("restitution")),
        incidence=incidence_of(settings.get("incidence_angle"), settings.get("slope")),
    )
    given = [key for key in ("percentile", "envelope_resolution") if key in settings]
    if given and not study.limits:
        raise InputError(
            f"{' and '.join(f'`{key}`' for key in given)} apply to the design envelope: give `max_depth`, "
            "`max_deceleration`, `max_hop_time` or `no_escape` too"
        )
    if "percentile" in settings and study.samples == 0:
        raise InputError(
            "`percentile` is a level of the Monte Carlo draws: give `samples` (e.g. 200) too; without them the "
            "envelope is of the nominal values"
        )
    return study
