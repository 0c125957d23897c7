"""After the stop: the rebound, the flight, the next contact, to rest in a crater or to escape (docs/model.md, After
the stop). Head-on on level ground, without spin; each contact is the drag law's penetration at its own speed."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...catalogue.evidence import read_reference
from ...exceptions import ConvergenceError, InputError
from ...kernels.ballistic import coriolis_drift, hop_height, hop_time, leaves_crater
from ...physics.constants import ModelConstants
from ...physics.rebound import NO_REBOUND, Restitution, parse_restitution
from .rows import evaluate_scenes
from .scene import Scene

#: Contacts evaluated at a time (vectorized), and the most a sequence may take before it is refused: at e_n = 0.999
#: a 1 m/s contact settles after about 9,000.
CONTACT_BLOCK = 256
MAX_CONTACTS = 100_000
#: A hop higher than this share of the body's radius is warned: uniform gravity no longer describes its flight.
HOP_RADIUS_SHARE = 0.01
#: Beyond this Omega t_hop the spin's first-order drift no longer bounds a hop (the next term, of relative order
#: (Omega t)^2, is about a tenth of it here; docs/model.md, The body's spin during a hop).
SPIN_TURN_LIMIT = 0.3


@dataclass(frozen=True)
class Hops:
    """The sequence of contacts of one scene under a restitution: each contact's speed in, depth and duration, each
    hop's exit speed, time and height (SI arrays), how it ends, and its totals."""

    restitution: Restitution  #: the restitution model and its e_n
    contact_speeds: np.ndarray  #: [m/s] speed at each contact, the first the scene's
    depths: np.ndarray  #: [m] z_max of each contact
    contact_times: np.ndarray  #: [s] t_stop of each contact
    exit_speeds: np.ndarray  #: [m/s] speed leaving the surface after each contact that leaves it
    hop_times: np.ndarray  #: [s] flight after each such contact (inf for an escape)
    hop_heights: np.ndarray  #: [m] apex of each flight (inf for an escape)
    escapes: bool | None  #: the first exit reaches the escape speed (None: the body's escape speed is not known)
    escape_speed: float | None  #: [m/s]
    ends: str  #: how the sequence ends, in words
    notes: tuple[str, ...] = ()  #: caveats (spin, shape and slope are not modelled)
    d1: np.ndarray | None = None  #: [m] the law's d1 at each contact (its own speed)
    k: np.ndarray | None = None  #: [kg/s2] the law's k at each contact
    #: [m] the body's spin's westward drift over the landed hops, a bound at the equator (None: spin not known)
    spin_drift: float | None = None
    spin_turn: float | None = None  #: the largest Omega t_hop of a landed hop (the drift bounds it below 0.3)

    @property
    def contacts(self) -> int:
        """The number of contacts, the first included."""
        return int(self.contact_speeds.size)

    @property
    def first_exit_speed(self) -> float:
        """[m/s] e_n times the contact speed: the speed the first contact returns (0 if it stays in its crater)."""
        return float(self.exit_speeds[0]) if self.exit_speeds.size else 0.0

    @property
    def settle_time(self) -> float:
        """[s] from the first contact to rest: every contact's stopping time and every flight (inf if it escapes or
        never stops)."""
        return float(np.sum(self.contact_times) + np.sum(self.hop_times))

    def to_dict(self) -> dict:
        def q(value, unit):
            value = float(value)
            return {"value": value if math.isfinite(value) else None, "unit": unit}

        return {
            "restitution": {"value": self.restitution.value, "sigma": self.restitution.sigma,
                            "source": self.restitution.source},
            "contacts": self.contacts,
            "first_exit_speed": q(self.first_exit_speed, "m / s"),
            "first_hop_time": q(self.hop_times[0] if self.hop_times.size else 0.0, "s"),
            "first_hop_height": q(self.hop_heights[0] if self.hop_heights.size else 0.0, "m"),
            "settle_time": q(self.settle_time, "s"),
            "escapes": self.escapes,
            "escape_speed": None if self.escape_speed is None else q(self.escape_speed, "m / s"),
            "ends": self.ends,
            "spin_drift": None if self.spin_drift is None else q(self.spin_drift, "m"),
            "spin_turn": self.spin_turn,
            "sequence": [
                {
                    "speed_in": q(v, "m / s"),
                    "z_max": q(z, "m"),
                    "t_stop": q(t, "s"),
                    **({"exit_speed": q(self.exit_speeds[i], "m / s"), "hop_time": q(self.hop_times[i], "s"),
                        "hop_height": q(self.hop_heights[i], "m")} if i < self.exit_speeds.size else {}),
                }
                for i, (v, z, t) in enumerate(zip(self.contact_speeds, self.depths, self.contact_times, strict=True))
            ],
        }


def choose_restitution(option: str | float | Restitution | None) -> Restitution:
    """The restitution a user asked for: None (no rebound), a :class:`~touchdown.physics.rebound.Restitution`, a
    number, a text '0.33' or '0.33 +- 0.05', or a case of the restitution catalogue that gives an e_n
    (``touchdown catalog list restitution``). :class:`InputError` names the cases when the text is none of these."""
    if option is None:
        return NO_REBOUND
    if isinstance(option, Restitution):
        return option
    if isinstance(option, bool) or not isinstance(option, (str, int, float)):
        raise InputError(f"`restitution` must be a number, 'e +- sigma' or a catalogue case, got {type(option).__name__}")
    parsed = parse_restitution(str(option))
    if parsed is not None:
        return parsed
    table = read_reference("restitution")
    cases = {str(name).lower(): i for i, name in enumerate(table["case"])}
    given = {str(name) for name, value in zip(table["case"], table["restitution"], strict=True) if np.isfinite(value)}
    key = str(option).strip().lower()
    if key not in cases:
        raise InputError(f"`restitution` '{option}' is not a number nor a case of the restitution catalogue "
                         f"(cases with an e_n: {', '.join(sorted(given))})")
    row = table[cases[key]]
    value, error = float(row["restitution"]), float(row["restitution_error"])
    if not np.isfinite(value):
        raise InputError(f"`restitution` case '{option}' gives no e_n ({row['status']}: {row['note']}); cases with an "
                         f"e_n: {', '.join(sorted(given))}")
    return Restitution(value, error if np.isfinite(error) else 0.0, f"{row['case']}: {row['source']}")


def hop_sequence(scene: Scene, model: ModelConstants, restitution: Restitution, constants: dict | None = None) -> Hops:
    """The contacts of ``scene`` under ``model`` and ``restitution`` (its nominal e_n), from the first to rest.

    Each contact at speed v is the law's penetration at v (its own d1 and k); the probe leaves the surface at e_n v
    if that lifts it out of its crater (:func:`~touchdown.kernels.ballistic.leaves_crater`), flies 2 e_n v / g and
    lands at e_n v. The sequence ends in the first crater it cannot leave, or at an exit at or above the body's
    escape speed. ``constants`` replaces model constants by name (one Monte Carlo draw's). :class:`InputError` at
    zero gravity with a rebound (it never returns); :class:`ConvergenceError` beyond :data:`MAX_CONTACTS` contacts."""
    e, g = restitution.value, scene.gravity
    if e > 0 and g == 0:
        raise InputError("`restitution` at zero gravity: a rebound never returns (give a gravity > 0)")
    speeds, depths, times, d1s, ks = [], [], [], [], []
    start = 0
    while True:
        block = scene.contact_speed * e ** np.arange(start, start + CONTACT_BLOCK, dtype=float)
        row = _contacts(scene, model, block, constants)
        z, t = row["z_max"], row["t_stop"]
        out = ~leaves_crater(e * block, g, np.where(row["stops"], z, np.inf))
        escape = np.zeros(block.size, bool)
        if scene.escape_speed is not None:
            escape = e * block >= scene.escape_speed
        last = np.flatnonzero(out | escape)
        if last.size:
            n = int(last[0]) + 1
            for kept, values in zip((speeds, depths, times, d1s, ks), (block, z, t, row["d1"], row["k"]), strict=True):
                kept.append(np.broadcast_to(values, block.shape)[:n])
            escaped = bool(escape[n - 1])
            break
        for kept, values in zip((speeds, depths, times, d1s, ks), (block, z, t, row["d1"], row["k"]), strict=True):
            kept.append(np.broadcast_to(values, block.shape))
        start += CONTACT_BLOCK
        if start >= MAX_CONTACTS:
            raise ConvergenceError(
                f"the rebounds at e_n = {e:g} do not settle within {MAX_CONTACTS} contacts: give a smaller e_n"
            )
    speeds, depths, times, d1s, ks = (np.concatenate(a) for a in (speeds, depths, times, d1s, ks))
    leaving = speeds[:-1] * e if not escaped else speeds * e
    flights, heights = hop_time(leaving, g), hop_height(leaving, g)
    if escaped:
        flights[-1] = heights[-1] = np.inf
        ends = f"escapes: the first exit at {leaving[-1]:.3g} m/s reaches the escape speed {scene.escape_speed:.3g} m/s"
    elif not np.isfinite(times[-1]):
        ends = "the first contact never stops (k = 0)"
    else:
        ends = f"settles in the crater of contact {speeds.size} (its rebound cannot lift it out)"
    notes = []
    if scene.escape_speed is None:
        notes.append("the body's escape speed is not known: whether a rebound escapes is not checked")
    if scene.body_radius is not None and heights.size and np.isfinite(heights[0]):
        if heights[0] > HOP_RADIUS_SHARE * scene.body_radius:
            notes.append(
                f"the first hop rises {heights[0]:.3g} m, above {HOP_RADIUS_SHARE:.0%} of the body's radius "
                f"{scene.body_radius:.3g} m: uniform gravity underestimates its flight"
            )
    drift = turn = None
    landed = np.isfinite(flights)
    if scene.spin is not None and landed.any():
        drift = float(np.sum(coriolis_drift(leaving[landed], g, scene.spin)))
        turn = float(np.max(scene.spin * flights[landed]))
        if turn > SPIN_TURN_LIMIT:
            notes.append(f"a hop lasts {turn:.2g} rad of the body's turn (Omega t_hop above {SPIN_TURN_LIMIT}): the spin's "
                         f"first-order drift ({drift:.3g} m west at the equator) no longer bounds it, and the flight in "
                         "the body's turning frame is not computed")
    escapes = True if escaped else (None if scene.escape_speed is None else False)
    return Hops(restitution, speeds, depths, times, leaving, flights, heights, escapes, scene.escape_speed, ends,
                tuple(notes), d1s, ks, drift, turn)


def _contacts(scene: Scene, model: ModelConstants, speeds: np.ndarray, constants=None) -> dict[str, np.ndarray]:
    """z_max, t_stop and whether it stops, of the scene's contact at each speed (the one row evaluation)."""
    return evaluate_scenes(model, scene.values() | {"contact_speed": speeds}, constants=constants, energy=False,
                           flags=False)


def sampled_hops(scene: Scene, model: ModelConstants, restitution_draws: np.ndarray, draws: dict,
                 constants: dict | None = None) -> dict[str, np.ndarray]:
    """Monte Carlo of the sequence: for each draw of e_n (``restitution_draws``) with its draws of the gravity and
    the regolith (``draws``, arrays by field name) and of the model constants (``constants``), the contact count,
    the first exit speed [m/s] and hop [s], the settle time [s] (inf for an escape) and whether it escapes
    (:func:`hops_of_rows`)."""
    n = np.size(restitution_draws)
    fields = {name: np.broadcast_to(np.asarray(getattr(scene, name), float), (n,)) for name in SCENE_FIELDS
              if getattr(scene, name) is not None}
    fields |= {name: np.broadcast_to(np.asarray(value, float), (n,)) for name, value in draws.items()}
    escape = np.full(n, np.inf if scene.escape_speed is None else scene.escape_speed)
    return hops_of_rows(model, restitution_draws, fields, escape, constants)


#: The scene fields a contact is evaluated from (:func:`~touchdown.workflows.common.rows.evaluate_scenes`).
SCENE_FIELDS = ("mass", "diameter", "gravity", "contact_speed", "friction", "bulk_density", "grain_strength",
                "bulk_strength", "d1", "k")


def hops_of_rows(model: ModelConstants, restitution, fields: dict, escape_speed, constants: dict | None = None,
                 block: int = CONTACT_BLOCK) -> dict[str, np.ndarray]:
    """The rebound sequence of many scenes at once: ``fields`` holds each scene's :data:`SCENE_FIELDS` (arrays of n,
    or absent), ``restitution`` its e_n (a float or n of them), ``escape_speed`` its body's [m/s] (inf: not known),
    ``constants`` model constants by name (arrays of n). The rule is :func:`hop_sequence`'s, evaluated ``block``
    contacts at a time (a smaller block for many scenes that settle in a few contacts; the answers do not depend on
    it beyond the rounding of the sums). Returns arrays of n: ``contacts``, ``first_exit_speed`` [m/s] (0 where the first crater holds
    the probe), ``first_hop_time`` [s] (0 there; inf for an escape), ``settle_time`` [s] (inf for an escape or a
    contact that never stops) and ``escapes``."""
    speed0 = np.asarray(fields["contact_speed"], float)
    n = speed0.size
    e = np.broadcast_to(np.asarray(restitution, float), (n,))
    gravity = np.broadcast_to(np.asarray(fields["gravity"], float), (n,))
    escape = np.broadcast_to(np.asarray(escape_speed, float), (n,))
    if np.any((e > 0) & (gravity == 0)):
        raise InputError("`restitution` at zero gravity: a rebound never returns (give a gravity > 0)")
    contacts, settle, first_hop = np.zeros(n, int), np.zeros(n), np.zeros(n)
    escapes, done = np.zeros(n, bool), np.zeros(n, bool)
    start = 0
    while not done.all():
        if start >= MAX_CONTACTS:
            raise ConvergenceError(f"some rebounds do not settle within {MAX_CONTACTS} contacts: lower e_n")
        live = np.flatnonzero(~done)
        steps = np.arange(start, start + block, dtype=float)[None, :]
        speeds = speed0[live, None] * e[live, None] ** steps
        inputs = {name: np.asarray(v, float)[live, None] for name, v in fields.items() if name != "contact_speed"}
        row = evaluate_scenes(
            model, inputs | {"contact_speed": speeds}, energy=False, flags=False,
            constants={name: np.asarray(v, float)[live, None] for name, v in (constants or {}).items()},
        )
        g = gravity[live, None]
        leaving = e[live, None] * speeds
        away = leaving >= escape[live, None]
        stays = ~leaves_crater(leaving, g, np.where(row["stops"], row["z_max"], np.inf)) | away
        ended = stays.any(axis=1)
        last = np.where(ended, np.argmax(stays, axis=1), block - 1)
        taken = np.arange(block)[None, :] <= last[:, None]
        flights = np.where(taken & ~stays, hop_time(leaving, g), 0.0)  # a contact that stays has no flight after it
        settle[live] += np.sum(np.where(taken, row["t_stop"], 0.0), axis=1) + np.sum(flights, axis=1)
        if start == 0:
            first_hop[live] = flights[:, 0]
        contacts[live] += last + 1
        escaped = ended & away[np.arange(live.size), last]
        escapes[live[escaped]] = True
        done[live[ended]] = True
        start += block
    settle[escapes] = np.inf
    first_hop[escapes & (contacts == 1)] = np.inf
    first = np.where((contacts > 1) | escapes, e * speed0, 0.0)  # 0: the first crater holds it
    return {"contacts": contacts, "first_exit_speed": first, "first_hop_time": first_hop, "settle_time": settle,
            "escapes": escapes}


def format_duration(seconds) -> str:
    """A duration as it reads best: in s below 2 min, in min below 2 h, else in h; 'never' when infinite, '-' when
    NaN (no such duration)."""
    seconds = float(seconds)
    if math.isnan(seconds):
        return "-"
    if not math.isfinite(seconds):
        return "never"
    if seconds < 120:
        return f"{seconds:.3g} s"
    return f"{seconds / 60:.3g} min" if seconds < 7200 else f"{seconds / 3600:.3g} h"
