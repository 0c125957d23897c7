"""The trade file and the trade options: the keys a study takes, the type each may hold, and the
:class:`~touchdown.workflows.trade.study.TradeStudy` they make (:func:`load_study`)."""

from __future__ import annotations

import numbers
from pathlib import Path

import astropy.units as u

from ...catalogue import Catalog
from ...exceptions import InputError
from ...physics.constants import read_toml
from ...physics.quantities import parse_quantity
from ..common.hops import choose_restitution
from ..common.oblique import incidence_of
from .grid import ALL, HOME, parse_names, parse_values
from .study import GRAVITY_CASES, TradeStudy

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
