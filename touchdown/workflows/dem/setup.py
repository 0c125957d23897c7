"""A discrete-element scene: the bed, the probe and the numerics of one LAMMPS run, derived from a touchdown scene and
the regolith's catalogue entry (issue 22; docs/model.md, The discrete-element tier).

Everything is SI. The bed is spheres of the regolith's grain size (uniform between its smallest and largest typical
diameter, the ratio kept between 1.2 and 2), of density rho_g / 0.6 (spheres packed at 0.6), with the regolith's friction as the sliding friction
of every contact; the contact is Hertz-Mindlin with a softened Young's modulus, a restitution coefficient and a
rolling resistance that stand for what spheres lack (stated in ``assumptions``). The box is periodic sideways, with a
frictional floor.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

from ...exceptions import InputError
from ...physics.validation import check_count

#: Contact parameters that the catalogue does not give (docs/model.md, The discrete-element tier).
YOUNGS_MODULUS = 1e7  # Pa: softened from a glass's 6e10, so that a time step is 1e-6-1e-5 s; overlaps stay ~3 %
POISSON_RATIO = 0.3
RESTITUTION = 0.5  # normal coefficient of restitution of a grain-grain contact (tsuji damping)
ROLLING_FRICTION = 0.1  # rolling resistance coefficient (sds): stands for the grains' non-sphericity
#: Packing fraction of the bed's spheres (random loose to close packing: 0.55-0.64), which sets a grain's density.
DEFAULT_PACKING = 0.6
#: The largest ratio of largest to smallest grain diameter the bed takes (a wider catalogue range is capped), and the
#: smallest (a narrower one is widened about its mean).
MAX_SIZE_RATIO = 2.0
MIN_SIZE_RATIO = 1.2
#: Time step as a share of the Hertz collision time of two grains at the contact speed.
STEP_SHARE = 0.05
#: Box: width in probe diameters, and the bed's depth in predicted penetration depths (plus one probe diameter).
WIDTH_DIAMETERS = 8.0
DEPTH_PENETRATIONS = 3.0
#: The bed is relaxed when its kinetic energy per grain falls below this share of m_grain g d (the energy of a grain
#: lifted by its own diameter), checked every RELAX_CHUNK_COLLISIONS collision times, at most MAX_RELAX_CHUNKS times.
RELAX_ENERGY_SHARE = 1e-3
#: ... and when no grain holds more than this share of m_grain g d (the mean grain's): a bed whose mean has settled
#: can still have grains falling onto it (6 % of a bed of 2-4 mm grains at 9.81 m/s2 were, 50 mm above its surface,
#: when the mean alone was checked), and the probe placed above the highest grain then falls through the air to the
#: bed. A grain falling at its damped terminal speed, half sqrt(g d), holds 0.125 m g d; one at rest in the bed holds
#: far less than RELAX_ENERGY_SHARE.
RELAX_HOTTEST_SHARE = 1e-2
#: ... and, where the bed is poured, when no grain moves at more than this share of its own damped terminal speed
#: m_i g / gamma: a grain still falling onto the bed moves at that speed whatever its size, while the bound above
#: holds a small one falling (its terminal speed goes as its mass, d_i^3: grains of 2 mm in a bed of 2-4 mm were still
#: raining at 0.03 m/s, 25 mm above the surface under the probe, with the mean and the hottest grain within their
#: bounds). For a bed whose grains span a ratio up to 1.27 (the glass beads' 1.2) the hottest-grain bound implies
#: this one, so their beds are the same as before it.
RELAX_FALLING_SHARE = 0.5
#: The settled bed must be level: the highest grain of each of LEVEL_COLUMNS x LEVEL_COLUMNS columns of the box within
#: LEVEL_TOLERANCE largest grain diameters of the others (the poured beds measured: 0.5-0.7 of a 4 mm grain; the bed
#: thrown by grains that started overlapping across the periodic sides: 4.4 of a 2.2 mm grain, a mound under the
#: probe that went twice as deep as the laboratory's drop).
LEVEL_COLUMNS = 4
LEVEL_TOLERANCE = 2.0
RELAX_CHUNK_COLLISIONS = 100
MAX_RELAX_CHUNKS = 200
#: The impact runs for at least this many of the law's stopping times (and MIN_IMPACT_DURATION_DIAMETERS D_p / v0),
#: then on in quarters of that until the probe's speed has stayed below STOP_SPEED_SHARE of the contact speed (or
#: REST_SPEED_SHARE sqrt(g d), whichever is larger: ``DemSetup.rest_speed``) at
#: STOP_HELD_CHECKS checks in a row, or for MAX_IMPACT_EXTENSIONS quarters more (the law's stopping time can be far
#: off where the law is: a rebound is recorded, not cut); the probe's trace is recorded this many times per law
#: stopping time.
IMPACT_DURATION_STOPS = 3.0
MIN_IMPACT_DURATION_DIAMETERS = 4.0
STOP_SPEED_SHARE = 1e-3
#: ... or below this share of sqrt(g d), the speed of a grain's rattling in a soft bed (the larger of the two).
REST_SPEED_SHARE = 0.05
STOP_HELD_CHECKS = 2
MAX_IMPACT_EXTENSIONS = 68
RECORD_POINTS_PER_STOP = 400
#: A bed for a gravity below this [m/s2] is poured and settled at it, then relaxed at the scene's gravity (the time a
#: bed takes to settle grows as g^-1/2; the packing of cohesionless grains is set by their friction and the pouring,
#: not by g: docs/model.md).
POUR_GRAVITY = 9.81
#: The stiffness number E / (rho_s max(v0^2, g D_p)) of the run whose depth was checked against a stiffer one (1e7 Pa
#: glass grains at 0.5 m/s; tripling E moved z_max by 4 %): a similar scene keeps it (matched_youngs_modulus).
STIFFNESS_NUMBER = 1.6e4
#: A similar scene's probe, in mean grain diameters (at least 5 for a continuum drag: docs/model.md, Similar scenes).
SIMILAR_GRAINS_ACROSS = 6.0
#: Atom-steps a LAMMPS granular run takes per second on one core (measured on the CI machine: 1-2e6; the lower
#: rounded down), for the cost estimate before a run.
ATOM_STEPS_PER_SECOND = 1e6
#: Most grains a run may hold unless a budget allows more (about an hour on two cores at 1e5 steps).
MAX_GRAINS = 2_000_000


@dataclass(frozen=True)
class DemSetup:
    """One discrete-element run: probe, bed, contact, box and numerics (SI), and what was assumed.

    ``grain_diameter`` is the mean, ``grain_ratio`` the largest over the smallest diameter; ``width`` and ``depth`` the
    box's side and the bed's settled depth; ``time_step`` [s]; ``relax_steps`` per relaxation chunk; ``impact_steps``;
    ``record_every`` steps between two samples of the probe's trace; ``predicted_depth`` and ``predicted_stop`` the
    law's for the scene asked; ``length_scale`` the scene's probe diameter over the run's (1, or a similar scene's
    lambda: the run's lengths are the scene's / lambda, its times and speeds / lambda^1/2); ``pour_gravity`` the gravity the bed settled
    under before it was relaxed at ``gravity`` (the same where the scene's gravity is POUR_GRAVITY or more);
    ``incidence_angle`` the probe's path from the level bed's normal [rad] (``contact_speed`` is the whole speed)."""

    probe_mass: float
    probe_diameter: float
    gravity: float
    pour_gravity: float
    contact_speed: float
    grain_diameter: float
    grain_ratio: float
    grain_density: float
    friction: float
    youngs_modulus: float
    poisson_ratio: float
    restitution: float
    rolling_friction: float
    width: float
    depth: float
    time_step: float
    relax_steps: int
    impact_steps: int
    record_every: int
    seed: int
    predicted_depth: float
    predicted_stop: float
    length_scale: float = 1.0
    incidence_angle: float = 0.0  # rad from the normal of the level bed (0: head-on)
    assumptions: tuple[str, ...] = ()
    notes: tuple[str, ...] = field(default=(), compare=False)

    @property
    def grains(self) -> int:
        """Grains in the bed (its volume at the packing fraction over a mean grain's volume)."""
        return _grains(self.width, self.depth, self.grain_diameter)

    @property
    def cost(self) -> float:
        """Atom-steps of the run at most: the impact with all its extensions, and MAX_RELAX_CHUNKS relaxation chunks."""
        impact = self.impact_steps + MAX_IMPACT_EXTENSIONS * self.extension_steps
        return self.grains * (impact + MAX_RELAX_CHUNKS * self.relax_steps)

    @property
    def extension_steps(self) -> int:
        """Steps of one extension of the impact (a quarter of its shortest duration)."""
        return max(1, self.impact_steps // 4)

    @property
    def rest_speed(self) -> float:
        """The speed [m/s] below which the probe is at rest (the impact's stop criterion)."""
        return max(STOP_SPEED_SHARE * self.contact_speed, REST_SPEED_SHARE * math.sqrt(self.gravity * self.grain_diameter))

    def estimated_seconds(self, processes: int = 1, *, bed: bool = True, impacts: int = 1) -> float:
        """Wall time on ``processes`` of a typical relaxation (a tenth of the chunks allowed; with ``bed``) and of
        ``impacts`` impacts of their shortest duration."""
        typical = self.grains * (impacts * self.impact_steps + bed * 0.1 * MAX_RELAX_CHUNKS * self.relax_steps)
        return typical / (ATOM_STEPS_PER_SECOND * max(processes, 1))

    def to_dict(self) -> dict:
        return asdict(self) | {"grains": self.grains}


def _grains(width: float, depth: float, grain_diameter: float) -> int:
    """Grains in a bed ``width`` wide and ``depth`` deep [m] of grains of mean diameter ``grain_diameter`` [m]."""
    return int(width**2 * depth * DEFAULT_PACKING / (math.pi / 6 * grain_diameter**3))


def collision_time(diameter: float, density: float, youngs_modulus: float, poisson_ratio: float, speed: float) -> float:
    r"""Duration of a Hertz collision of two equal spheres at relative speed ``speed``.

    .. math:: t_c = 2.87 \left(\frac{m_*^2}{R_* E_*^2 v}\right)^{1/5}

    with :math:`m_* = m/2`, :math:`R_* = R/2` (R = d/2) and :math:`E_* = E / (2 (1 - \nu^2))`, SI throughout.
    Valid for elastic Hertz contact (Johnson 1985, Contact Mechanics, Sect. 11.4); the time step of a
    discrete-element run is a small share of it.
    """
    mass = density * math.pi / 6 * diameter**3
    effective_modulus = youngs_modulus / (2 * (1 - poisson_ratio**2))
    return 2.87 * ((mass / 2) ** 2 / (diameter / 4 * effective_modulus**2 * max(speed, 1e-9))) ** 0.2


def matched_youngs_modulus(grain_density: float, contact_speed: float, gravity: float, probe_diameter: float) -> float:
    r"""The softened Young's modulus [Pa] that gives a scene the stiffness number of the checked run.

    .. math:: E = \kappa \, \rho_s \max(v_0^2, g D_p)

    with :math:`\kappa` = STIFFNESS_NUMBER, :math:`\rho_s` the grains' density [kg/m3], :math:`v_0` the contact speed
    [m/s], g [m/s2] and :math:`D_p` the probe's diameter [m]: the dynamic (or, in a slow drop, the static) pressure of
    the impact stays the same small share of E, so the overlaps, and what the softening does to the depth, stay as in
    the run that was checked against a stiffer one. A slow, low-gravity scene then runs on a much softer contact
    and a longer time step (t_c grows as E^-2/5): its cost is that of a 1 g drop at the same Froude number.
    """
    return STIFFNESS_NUMBER * grain_density * max(contact_speed**2, gravity * probe_diameter)


def bed_grain_sizes(regolith) -> tuple[float, float, list[str], list[str]]:
    """The bed's smallest grain diameter [m] and its ratio of largest to smallest (the catalogue's range kept
    between MIN_SIZE_RATIO and MAX_SIZE_RATIO), with the notes and assumptions that says. The mean diameter is
    smallest (1 + ratio) / 2. ``regolith`` is a catalogue entry with a grain size."""
    if regolith.grain_size_min is None or not math.isfinite(regolith.grain_size_min.si.value):
        raise InputError(
            f"regolith {regolith.name} has no grain size in the catalogue: the discrete-element bed needs one (give "
            "a --catalog entry with grain_size_min and grain_size_max)"
        )
    notes, assumptions = [], []
    smallest = float(regolith.grain_size_min.si.value)
    largest = float(regolith.grain_size_max.si.value) if regolith.grain_size_max is not None else smallest
    largest = smallest if not math.isfinite(largest) else largest
    ratio = max(1.0, largest / smallest)
    if ratio < MIN_SIZE_RATIO:  # equal spheres crystallize; a small spread keeps the packing random
        assumptions.append(f"grain sizes spread by a ratio {MIN_SIZE_RATIO:g} about {smallest:.3g} m (the catalogue's "
                           f"range is {ratio:.3g}; equal spheres would crystallize)")
        smallest, ratio = smallest * 2 / (1 + MIN_SIZE_RATIO), MIN_SIZE_RATIO
    if ratio > MAX_SIZE_RATIO:
        notes.append(f"grain sizes {smallest:.3g}-{largest:.3g} m capped to a ratio {MAX_SIZE_RATIO:g} (the bed's cost "
                     "grows with the cube of the ratio)")
        ratio = MAX_SIZE_RATIO
    return smallest, ratio, notes, assumptions


def dem_setup(scene, regolith, predicted_depth: float, predicted_stop: float, *, seed: int = 0,
              width_diameters: float = WIDTH_DIAMETERS, depth_penetrations: float = DEPTH_PENETRATIONS,
              youngs_modulus: float | str = YOUNGS_MODULUS, impact_stops: float = IMPACT_DURATION_STOPS,
              similar: bool | None = None, incidence_angle: float = 0.0) -> DemSetup:
    """The run of ``scene`` (a :class:`~touchdown.workflows.common.scene.Scene`) on the bed of ``regolith`` (its
    catalogue entry), with the box sized from the law's ``predicted_depth`` [m] and ``predicted_stop`` [s].
    ``youngs_modulus`` [Pa], or "matched" for :func:`matched_youngs_modulus`; ``impact_stops`` the impact's shortest
    duration in law stopping times (it runs on until the probe rests). ``similar``: run a similar scene
    (docs/model.md, Similar scenes) with the probe SIMILAR_GRAINS_ACROSS grains across, always (True), never (False), or where
    the scene's own bed would hold more than MAX_GRAINS grains (None); the setup's probe and speed are then the
    similar scene's, ``length_scale`` says by how much, and the results scale back (:mod:`.result`).
    ``incidence_angle`` [rad, from the normal, -90 to 90 deg exclusive]: an oblique contact on level ground (the law's
    ``predicted_depth`` and ``predicted_stop`` are then its normal part's).

    Raises :class:`InputError` when the regolith has no grain size, or the box holds more than MAX_GRAINS grains."""
    if not (math.isfinite(width_diameters) and width_diameters > 0 and math.isfinite(depth_penetrations)
            and depth_penetrations > 0):
        raise InputError("`width` and `depth` of the box must be positive multiples")
    check_count("seed", seed)  # LAMMPS's random() needs a positive seed (seed + 1 and up)
    if not (isinstance(incidence_angle, int | float) and abs(incidence_angle) < math.pi / 2):
        raise InputError(f"`incidence_angle` must be above -90 and below 90 deg, got {incidence_angle!r} rad")
    if not (math.isfinite(impact_stops) and impact_stops > 0):
        raise InputError(f"`impact_stops` must be a positive number of law stopping times, got {impact_stops}")
    if isinstance(youngs_modulus, str) and youngs_modulus != "matched":
        raise InputError(f"`youngs_modulus` must be a number of Pa or 'matched', got {youngs_modulus!r}")
    smallest, ratio, notes, assumptions = bed_grain_sizes(regolith)
    mean = smallest * (1 + ratio) / 2
    full_grains = _grains(width_diameters * scene.diameter,
                          max(depth_penetrations * predicted_depth + scene.diameter, 6 * mean), mean)
    scale = 1.0
    if similar or (similar is None and full_grains > MAX_GRAINS):
        scale = max(1.0, float(scene.diameter) / (SIMILAR_GRAINS_ACROSS * mean))
    # the run's probe, speed and law depths: the scene's, or its similar scene's (lengths / scale, times and speeds
    # / scale^1/2, g kept: docs/model.md, Similar scenes)
    mass, diameter = float(scene.mass) / scale**3, float(scene.diameter) / scale
    speed, law_depth, law_stop = (float(scene.contact_speed) / math.sqrt(scale), float(predicted_depth) / scale,
                                  float(predicted_stop) / math.sqrt(scale))
    density = float(scene.bulk_density) / DEFAULT_PACKING
    if youngs_modulus == "matched":
        youngs_modulus = matched_youngs_modulus(density, speed, float(scene.gravity), diameter)
    if not (math.isfinite(youngs_modulus) and youngs_modulus > 0):
        raise InputError(f"`youngs_modulus` must be > 0 Pa, got {youngs_modulus:g}")
    if scale > 1:
        notes.append(
            f"a similar scene: the probe {diameter:.3g} m ({SIMILAR_GRAINS_ACROSS:g} grains across, not "
            f"{scene.diameter / mean:.3g}), {mass:.3g} kg, at {speed:.3g} m/s; the same Froude number, density ratio, "
            f"friction and gravity; depths scaled back by {scale:.4g}, times and speeds by {math.sqrt(scale):.4g}. Not "
            "kept: the probe-to-grain ratio, the grain strength (the strength number), cohesion (its Bond number)")
    # a grain of the bed is the catalogue's grain (an agglomerate where the regolith is hierarchical): the spheres pack
    # at about DEFAULT_PACKING, so each holds rho_g / DEFAULT_PACKING (the catalogue's packing fraction counts the pores
    # inside agglomerates too)
    assumptions.append(f"grain density rho_g / {DEFAULT_PACKING} = {density:.4g} kg/m3 (spheres packed at "
                       f"{DEFAULT_PACKING})")
    stiffness = youngs_modulus / (density * max(speed**2, float(scene.gravity) * diameter))
    assumptions += [
        f"Young's modulus {youngs_modulus:.3g} Pa (softened; stiffness number E / (rho_s max(v0^2, g D_p)) = "
        f"{stiffness:.3g}; at 1.6e4, z_max is within 4 % of a run three times stiffer, t_stop and the peak "
        "deceleration are not settled: docs/model.md)",
        f"Poisson ratio {POISSON_RATIO}", f"restitution {RESTITUTION}", f"rolling friction {ROLLING_FRICTION}",
        f"sliding friction = the regolith's bulk friction {scene.friction:.3g}",
        "no cohesion, no grain fracture (the grain strength does not enter)",
    ]
    pour_gravity = max(float(scene.gravity), POUR_GRAVITY)
    if pour_gravity > scene.gravity:
        assumptions.append(f"the bed poured and settled at {pour_gravity:g} m/s2, then relaxed at {scene.gravity:.3g} "
                           "m/s2 (a cohesionless packing does not depend on the gravity it settled in)")
    ratio_probe = diameter / mean
    if ratio_probe < 5:
        notes.append(f"the probe is {ratio_probe:.3g} grains across (fewer than 5): grain-scale, not a continuum drag")
    width = width_diameters * diameter
    depth = max(depth_penetrations * law_depth + diameter, 6 * mean)
    if width_diameters < WIDTH_DIAMETERS:
        notes.append(f"the box is {width_diameters:g} probe diameters wide (fewer than {WIDTH_DIAMETERS:g}): its "
                     "periodic sides may be felt")
    if depth_penetrations < DEPTH_PENETRATIONS:
        notes.append(f"the bed is {depth_penetrations:g} predicted depths deep (fewer than {DEPTH_PENETRATIONS:g}): "
                     "its floor may be felt")
    step = STEP_SHARE * collision_time(smallest, density, youngs_modulus, POISSON_RATIO,
                                       max(speed, math.sqrt(scene.gravity * mean)))
    collision = step / STEP_SHARE
    duration = max(impact_stops * law_stop, MIN_IMPACT_DURATION_DIAMETERS * diameter / max(speed, 1e-9))
    impact_steps = int(math.ceil(duration / step))
    record_every = max(1, int(law_stop / RECORD_POINTS_PER_STOP / step))
    setup = DemSetup(
        probe_mass=mass, probe_diameter=diameter, gravity=float(scene.gravity), pour_gravity=pour_gravity,
        contact_speed=speed, grain_diameter=mean, grain_ratio=ratio, grain_density=density,
        friction=float(scene.friction), youngs_modulus=float(youngs_modulus), poisson_ratio=POISSON_RATIO,
        restitution=RESTITUTION, rolling_friction=ROLLING_FRICTION, width=width, depth=depth, time_step=step,
        relax_steps=int(math.ceil(RELAX_CHUNK_COLLISIONS * collision / step)), impact_steps=impact_steps,
        record_every=record_every, seed=int(seed), predicted_depth=float(predicted_depth),
        predicted_stop=float(predicted_stop), length_scale=scale, incidence_angle=float(incidence_angle),
        assumptions=tuple(assumptions), notes=tuple(notes),
    )
    if setup.grains > MAX_GRAINS:
        raise InputError(
            f"the bed holds {setup.grains:.3g} grains (more than {MAX_GRAINS:.0e}): the probe is "
            f"{ratio_probe:.3g} grains across"
            + ("; a similar, smaller scene is needed (same Froude number and density ratio): allow `similar`"
               if similar is False else "; a smaller box (`width`, `depth`) or a coarser regolith is needed")
        )
    return setup
