"""A contact at an angle (docs/model.md, Contacts at an angle): the scene's normal part for the drag law, and the
tangential part of each contact (friction on a sphere that spins up, the ricochet bound, the roll-out, the flight over
the slope) laid over the normal sequence."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import astropy.units as u
import numpy as np

from ...exceptions import InputError
from ...kernels.ballistic import eotvos_share
from ...kernels.oblique import lift_number, normal_impulse, rolls_out, slope_flight, tangential_exit
from ...physics.rebound import Restitution
from .hops import hop_sequence
from .montecarlo import percentiles
from .resolve import Spread
from .scene import Scene

#: The regolith's friction over the contact's while a sphere ploughs it (Wright et al. 2020: 4-5 times lower).
FLUIDIZED_FRICTION_FACTOR = 4.5
#: A contact farther than this from the normal is grazing: the normal law alone is not the contact (warned).
GRAZING_ANGLE = math.radians(60.0)


@dataclass(frozen=True)
class Incidence:
    """Where the probe meets the surface: the velocity's angle from the surface normal and the surface's slope [rad].

    ``incidence_angle`` is positive when the motion along the surface points down the fall line, negative up it;
    ``slope`` is from the horizontal. Head-on on level ground (0, 0) is the default and changes nothing."""

    incidence_angle: float = 0.0
    slope: float = 0.0

    def __post_init__(self):
        for name, value, low, high in (("incidence_angle", self.incidence_angle, -math.pi / 2, math.pi / 2),
                                       ("slope", self.slope, 0.0, math.pi / 2)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and low <= value < high
                    and (name == "slope" or value > low)):
                shown = f"{math.degrees(value):.6g} deg" if isinstance(value, (int, float)) else repr(value)
                raise InputError(f"`{name}` must be {'above -90 deg and ' if low < 0 else 'from 0 deg to '}below 90 deg, "
                                 f"got {shown}")

    @property
    def head_on(self) -> bool:
        return self.incidence_angle == 0.0 and self.slope == 0.0

    def normal(self, speed, gravity):
        """The normal speed v cos(theta) [m/s] and the normal gravity g cos(s) [m/s2] the drag law sees, of a contact
        speed and a gravity (floats or arrays; head-on on level ground they are unchanged to the bit)."""
        return speed * math.cos(self.incidence_angle), gravity * math.cos(self.slope)

    def normal_scene(self, scene: Scene) -> Scene:
        """The scene the drag law sees (:meth:`normal`; the gravity's spread scaled alike). Head-on on level ground it
        is ``scene`` itself."""
        if self.head_on:
            return scene
        speed, gravity = self.normal(scene.contact_speed, scene.gravity)
        spreads = dict(scene.spreads)
        if "gravity" in spreads:
            spread = spreads["gravity"]
            spreads["gravity"] = Spread(*(None if x is None else self.normal(0.0, x)[1]
                                          for x in (spread.sigma, spread.low, spread.high)))
        return replace(scene, contact_speed=speed, gravity=gravity, spreads=spreads)

    def describe(self) -> str:
        """The incidence in words, for reports and notes."""
        return (f"{math.degrees(self.incidence_angle):.3g} deg from the normal on a {math.degrees(self.slope):.3g} deg "
                "slope")


HEAD_ON = Incidence()


def incidence_of(incidence_angle=None, slope=None) -> Incidence:
    """The :class:`Incidence` of an incidence angle and a slope given as angles ("30 deg", Quantities, or bare
    numbers in degrees). A slope of None is level ground; an incidence angle of None is a vertical descent, which
    meets the slope at its own angle (head-on on level ground). :class:`InputError` names an angle out of range."""
    from ...physics.quantities import as_quantity

    def radians(value, name):
        angle = as_quantity(value, u.deg, f"`{name}`")
        return 0.0 if angle is None else float(angle.to_value(u.rad))

    tilt = radians(slope, "slope")
    return Incidence(tilt if incidence_angle is None else radians(incidence_angle, "incidence_angle"), tilt)


@dataclass(frozen=True)
class ObliqueContact:
    """The tangential part of each contact of an oblique touchdown, over its normal sequence (SI floats and arrays).

    Contact i arrives with ``tangential_speeds[i]`` and ``spins[i]`` (the rim speed omega R) and leaves with
    ``tangential_exits[i]``, ``exit_spins[i]``; ``rolling[i]`` the slip stopped; ``lift_numbers[i]`` the ricochet bound
    of its exit (>= 1: a ricochet is possible). Each hop covers ``hop_distances[i]`` along the slope."""

    incidence: Incidence  #: the incidence angle and slope
    speed: float  #: [m/s] the contact speed asked for
    gravity: float  #: [m/s2] the body's gravity
    normal_gravity: float  #: [m/s2] g cos(slope)
    downslope_gravity: float  #: [m/s2] g sin(slope)
    contact_friction: float  #: mu / FLUIDIZED_FRICTION_FACTOR
    tangential_speeds: np.ndarray  #: [m/s] along the surface at each contact
    spins: np.ndarray  #: [m/s] the rim speed omega R at each contact
    tangential_exits: np.ndarray  #: [m/s] along the surface as each contact ends
    exit_spins: np.ndarray  #: [m/s] the rim speed as each contact ends
    rolling: np.ndarray  #: the slip stopped during the contact (the probe rolls out at 5/7)
    lift_numbers: np.ndarray  #: the ricochet bound of each exit (>= 1: a ricochet is possible)
    hop_distances: np.ndarray  #: [m] along the slope covered by each hop
    rolls_out: bool  #: the last contact's tangential motion climbs out of its crater
    escapes_along: bool  #: an exit's whole speed (normal and tangential) reaches the escape speed
    ends: str  #: how the sequence ends along the surface, in words
    notes: tuple[str, ...] = ()  #: the thin evidence behind each part
    #: the largest share 2 Omega u / g_n (u the speed along the surface) by which the body's spin changes a landed hop's flight with its heading
    #: (Eotvos, at the equator; None: spin not known or no hop)
    eotvos_share: float | None = None
    #: Monte Carlo of the part along the surface (:func:`sampled_contacts`): the distance's p5/p50/p95 [m] (of the draws
    #: that stay) and the probabilities of a ricochet bound >= 1 at the first contact, a roll-out and an escape on the whole speed
    percentiles: dict | None = None

    @property
    def distance(self) -> float:
        """[m] along the slope from the first contact to the last it lands (a roll-out after it not counted)."""
        return float(np.sum(self.hop_distances))

    @property
    def ricochet_possible(self) -> bool:
        """The first contact's lift bound reaches its weight (:func:`~touchdown.kernels.oblique.lift_number` >= 1)."""
        return bool(self.lift_numbers[0] >= 1.0)

    def report_lines(self) -> list[str]:
        """The report's lines on the contact's geometry and its tangential part."""
        theta, slope = (math.degrees(x) for x in (self.incidence.incidence_angle, self.incidence.slope))
        first = 0
        lines = [
            f"  oblique contact    {self.speed:.4g} m/s at {theta:.3g} deg from the normal on a {slope:.3g} deg slope: "
            f"the law takes the normal part (g_n = {self.normal_gravity:.4g} m/s2)",
            f"  along the surface  in {self.tangential_speeds[first]:.4g} m/s, out {self.tangential_exits[first]:.4g} m/s "
            f"({'rolling' if self.rolling[first] else 'sliding'}; contact friction {self.contact_friction:.3g}); "
            f"ricochet bound Lambda = {self.lift_numbers[first]:.3g} "
            f"({'a ricochet is possible' if self.ricochet_possible else 'no ricochet'})",
        ]
        if self.hop_distances.size:
            lines.append(f"  distance           {self.distance:.4g} m along the slope over {self.hop_distances.size} hop(s)")
        if self.eotvos_share is not None:
            lines.append(f"  the body's spin    changes a hop's flight by up to {self.eotvos_share:.2g} of itself with its "
                         "heading (Eotvos, at the equator; east longer, west shorter)")
        lines.append(f"  ends               {self.ends}")
        if self.percentiles is not None:
            p, d = self.percentiles, self.percentiles["distance"]
            distance = (f"distance {d['p5']:.3g} / {d['p50']:.3g} / {d['p95']:.3g} m (staying draws)"
                        if d["p50"] is not None else "no draw stays on the body")
            lines.append(f"  along, 5-50-95 %   {distance}; "
                         f"ricochet possible {p['ricochet_probability']:.0%}, rolls out {p['roll_out_probability']:.0%}, "
                         f"escapes {p['escape_probability']:.0%} (whole speed; {p['draws']} draws)")
        return lines

    def to_dict(self) -> dict:
        def q(value, unit):
            value = float(value)
            return {"value": value if math.isfinite(value) else None, "unit": unit}

        return {
            "incidence_angle": q(math.degrees(self.incidence.incidence_angle), "deg"),
            "slope": q(math.degrees(self.incidence.slope), "deg"),
            "speed": q(self.speed, "m / s"),
            "normal_gravity": q(self.normal_gravity, "m / s2"),
            "downslope_gravity": q(self.downslope_gravity, "m / s2"),
            "contact_friction": self.contact_friction,
            "ricochet_possible": self.ricochet_possible,
            "rolls_out": self.rolls_out,
            "escapes_along": self.escapes_along,
            "distance": q(self.distance, "m"),
            "eotvos_share": self.eotvos_share,
            "ends": self.ends,
            **({"percentiles": self.percentiles} if self.percentiles is not None else {}),
            "contacts": [
                {"tangential_speed_in": q(self.tangential_speeds[i], "m / s"),
                 "tangential_speed_out": q(self.tangential_exits[i], "m / s"),
                 "spin_out": q(self.exit_spins[i], "m / s"), "rolling": bool(self.rolling[i]),
                 "lift_number": float(self.lift_numbers[i]),
                 **({"hop_distance": q(self.hop_distances[i], "m")} if i < self.hop_distances.size else {})}
                for i in range(self.tangential_speeds.size)
            ],
        }


def require_friction(scene: Scene) -> None:
    """:class:`InputError` unless ``scene`` has the regolith's friction, which an oblique contact's tangential part
    needs (a scene given only d1 and k has none)."""
    if scene.friction is None:
        raise InputError("an oblique contact needs the regolith's friction for its tangential part: give a regolith "
                         "or --friction (a given d1 and k has none)")


def oblique_contact(scene: Scene, incidence: Incidence, normal_speeds, depths, contact_times, exit_speeds, hop_times,
                    d1s) -> ObliqueContact:
    """The tangential part of each contact of ``scene`` (the scene asked for, before :meth:`Incidence.normal_scene`)
    over its normal sequence: per contact the normal speed [m/s], z_max [m], stopping time [s] and d1 [m]; per hop
    (one fewer, or as many if the last exit escapes) the normal exit speed [m/s] and flight time [s]. The first
    contact starts without spin. :class:`InputError` without the regolith's friction (:func:`require_friction`), or
    when a contact never stops (its stopping time or depth infinite)."""
    require_friction(scene)
    speeds, depths, times, d1s = (np.asarray(a, float) for a in (normal_speeds, depths, contact_times, d1s))
    exits, flights = np.asarray(exit_speeds, float), np.asarray(hop_times, float)
    if not (np.isfinite(times).all() and np.isfinite(depths).all()):  # k = 0: the normal part never ends
        raise InputError("an oblique contact whose normal part never stops (k = 0 in the law) has no end along the "
                         "surface either: it is not computed")
    g_n, g_t = scene.gravity * math.cos(incidence.slope), scene.gravity * math.sin(incidence.slope)
    mu_c = scene.friction / FLUIDIZED_FRICTION_FACTOR
    n = speeds.size
    v_in, w_in, v_out, w_out = (np.zeros(n) for _ in range(4))
    rolling, distances = np.zeros(n, bool), np.zeros(exits.size)
    v, w = scene.contact_speed * math.sin(incidence.incidence_angle), 0.0
    escapes_at = None
    for i in range(n):
        leaves = i < exits.size
        out = exits[i] if leaves else 0.0
        v_in[i], w_in[i] = v, w
        v, w, rolled = (float(x) for x in tangential_exit(v, w, normal_impulse(speeds[i], out, g_n, times[i]), mu_c))
        v_out[i], w_out[i], rolling[i] = v, w, rolled
        if scene.escape_speed is not None and math.hypot(out, v) >= scene.escape_speed:
            escapes_at = i
            n = i + 1
            break
        if leaves and math.isfinite(flights[i]):
            distance, v = (float(x) for x in slope_flight(v, flights[i], g_t))
            distances[i] = distance
    keep = slice(0, n)
    lifts = lift_number(v_out[keep], g_n, d1s[keep])
    climbs = escapes_at is None and bool(rolls_out(v_out[n - 1], w_out[n - 1], g_n, depths[n - 1]))
    if escapes_at is not None:
        ends = (f"escapes at contact {escapes_at + 1}: its exit's whole speed "
                f"{math.hypot(exits[escapes_at] if escapes_at < exits.size else 0.0, v_out[escapes_at]):.3g} m/s "
                f"reaches the escape speed {scene.escape_speed:.3g} m/s")
    elif climbs:
        ends = (f"rolls out of the crater of contact {n} at {abs(v_out[n - 1]):.3g} m/s along the surface: it has not "
                "settled there (where it stops needs a rolling resistance the catalogue does not have: not computed)")
    else:
        ends = f"stops in the crater of contact {n} (its motion along the surface cannot climb out)"
    notes = []
    if abs(incidence.incidence_angle) > GRAZING_ANGLE:
        notes.append(f"a grazing contact ({math.degrees(incidence.incidence_angle):.3g} deg from the normal, beyond "
                     f"{math.degrees(GRAZING_ANGLE):.0f}): the normal law alone is not the contact (untested)")
    if incidence.slope > math.atan(scene.friction):
        notes.append(f"a {math.degrees(incidence.slope):.3g} deg slope is steeper than the regolith's friction angle "
                     f"atan(mu) = {math.degrees(math.atan(scene.friction)):.3g} deg: loose grains would not stay on it")
    landed = distances[: n if escapes_at is None else escapes_at]
    eotvos = None
    if scene.spin is not None and landed.size:
        eotvos = float(np.max(eotvos_share(v_out[: landed.size], g_n, scene.spin)))
        if eotvos >= 1.0:
            notes.append(f"a hop's speed along the surface makes the Coriolis force's vertical part as large as gravity "
                         f"(its Eotvos share 2 Omega u / g_n is {eotvos:.2g}): the flight in the body's turning frame "
                         "decides it, and it is not computed")
    if lifts.size and lifts[0] >= 1.0:
        notes.append(f"a ricochet is possible at the first contact (its lift bound is {lifts[0]:.3g} times the weight): "
                     "the contacts computed after it have none and may not be what happens")
    return ObliqueContact(incidence, scene.contact_speed, scene.gravity, g_n, g_t, mu_c, v_in[keep], w_in[keep],
                          v_out[keep], w_out[keep], rolling[keep], lifts, landed, climbs, escapes_at is not None, ends,
                          tuple(notes), eotvos)


#: Most Monte Carlo draws whose part along the surface is followed contact by contact (each is a loop over its own
#: sequence): the first this many of predict's draws, enough for the 5-95 % of the distance to a few per cent.
SAMPLED_CONTACTS = 2000


def sampled_contacts(asked: Scene, incidence: Incidence, model, draws: dict, constants: dict, rows: dict,
                     restitution_draws=None, limit: int | None = None) -> dict:
    """Monte Carlo of the part along the surface: for each of the first ``limit`` draws of predict's Monte Carlo
    (``draws`` of the normal scene's gravity and regolith, ``constants`` of the model's, ``rows`` their first contact
    and, with a rebound, ``restitution_draws`` of e_n), that draw's own normal sequence
    (:func:`~.hops.hop_sequence`) and its :func:`oblique_contact`.

    ``limit`` defaults to :data:`SAMPLED_CONTACTS`. Returns the distance's p5, p50 and p95 [m] over the draws that stay on the body (NaN if none does), the shares of
    draws whose first contact may ricochet (lift bound >= 1), that roll out of their last crater, and that escape on
    their whole speed (normal and along the surface; the rebound's own escape probability counts the normal exit
    only), and the number of draws followed. ``asked`` is the scene asked for (before
    :meth:`Incidence.normal_scene`), whose gravity each draw scales.
    """

    n = min(SAMPLED_CONTACTS if limit is None else limit, int(np.size(rows["z_max"])))
    normal = incidence.normal_scene(asked)
    tilt = math.cos(incidence.slope)
    distances, ricochets, rolls, escapes = np.empty(n), np.zeros(n, bool), np.zeros(n, bool), np.zeros(n, bool)
    for i in range(n):
        drawn = {name: float(np.asarray(values)[i]) for name, values in draws.items()}
        own = {name: np.asarray(values)[i] for name, values in constants.items()}
        mine = replace(asked, **drawn | {"gravity": drawn.get("gravity", normal.gravity) / tilt})
        if restitution_draws is not None and restitution_draws[i] > 0:
            hops = hop_sequence(replace(normal, **drawn), model, Restitution(float(restitution_draws[i])), own)
            sequence = (hops.contact_speeds, hops.depths, hops.contact_times, hops.exit_speeds, hops.hop_times, hops.d1)
        else:
            sequence = ([normal.contact_speed], [rows["z_max"][i]], [rows["t_stop"][i]], [], [], [rows["d1"][i]])
        contact = oblique_contact(mine, incidence, *sequence)
        distances[i] = math.nan if contact.escapes_along else contact.distance  # of the draws that stay
        ricochets[i] = contact.ricochet_possible
        rolls[i], escapes[i] = contact.rolls_out, contact.escapes_along
    distance = {level: (value if math.isfinite(value) else None) for level, value in percentiles(distances).items()}
    return {"distance": distance | {"unit": "m"}, "ricochet_probability": float(ricochets.mean()),
            "roll_out_probability": float(rolls.mean()), "escape_probability": float(escapes.mean()), "draws": n}
