"""The project's discrete-element gravity series (issue 22, item 2): one probe into one regolith's bed at a ladder of
gravities and speeds, several impact points each, with the seed's d1 and k fitted to every trace. It is the
calibration set of the Froude-aware law (issue 23); ``touchdown dem series`` regenerates it.

The scenes are similar scenes (docs/model.md, The discrete-element tier): a steel sphere SERIES_GRAINS_ACROSS grains
across, the contact stiffness matched to each scene's impact pressure (:func:`~.setup.matched_youngs_modulus`), so
that what varies along the series is the Froude number v0^2/(g D_p), with the density ratio, the friction and the
probe-to-grain ratio held.
"""

from __future__ import annotations

import math
import platform
import time
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from datetime import UTC, datetime

import numpy as np

from ..._version import __version__
from ...exceptions import DomainWarning, InputError, TouchdownError
from ..common.reporting import Reported
from ..common.scene import build_scene
from .drag_fit import fit_drag
from .result import FLOOR_DIAMETERS
from .run import DEFAULT_BUDGET, run_impacts
from .setup import DemSetup, bed_grain_sizes, dem_setup

#: The series' ladder (issue 22: at least 9.81 down to 0.001 m/s2, two speeds, three points each).
SERIES_GRAVITIES = (9.81, 1.0, 0.1, 0.01, 0.001)
SERIES_SPEEDS = (0.1, 0.2)
SERIES_IMPACTS = 3
#: Scenes of the ladder above this Froude number are left out: a scene's cost grows with Fr (its depth and its
#: duration in grain collision times), and the 0.001 m/s2, 0.2 m/s scene (Fr 4,000) alone would cost as much as the
#: rest of the series on two cores. The law beyond it is an extrapolation, said so (docs/model.md).
SERIES_MAX_FROUDE = 1500.0
#: Scenes added to the ladder to test its Froude collapse: (gravity [m/s2], speed [m/s]) at the Froude number of a
#: ladder scene at another gravity (g = 1 m/s2 at 0.1 sqrt(10) m/s is the Fr = 10 of g = 0.1 m/s2 at 0.1 m/s).
SERIES_COLLAPSE = ((1.0, 0.1 * math.sqrt(10.0)),)
#: The probe: a steel sphere (7,800 kg/m3) this many mean grain diameters across (the tier's smallest continuum
#: probe, 5: docs/model.md), in a box this many probe diameters wide (narrower than a single run's 8, reported) and
#: this many of the law's depths deep (plus one diameter), run for at least this many law stopping times.
SERIES_PROBE_DENSITY = 7800.0
SERIES_GRAINS_ACROSS = 5.0
SERIES_WIDTH_DIAMETERS = 3.0
SERIES_DEPTH_PENETRATIONS = 2.5
SERIES_IMPACT_STOPS = 1.5


@dataclass(frozen=True)
class SeriesPlan:
    """What a series runs: the regolith (a catalogue name with a grain size), the gravities [m/s2] and contact speeds
    [m/s] (every pair whose Froude number is at most ``max_froude``), the ``collapse`` scenes (gravity, speed),
    each run where the ladder holds its Froude number at another gravity, the impact points per scene, the probe (density [kg/m3] and size in grains), the box, the
    impact's shortest duration in law stopping times, and the bed's seed."""

    regolith: str = "glass_beads"
    gravities: tuple[float, ...] = SERIES_GRAVITIES
    speeds: tuple[float, ...] = SERIES_SPEEDS
    impacts: int = SERIES_IMPACTS
    probe_density: float = SERIES_PROBE_DENSITY
    grains_across: float = SERIES_GRAINS_ACROSS
    width_diameters: float = SERIES_WIDTH_DIAMETERS
    depth_penetrations: float = SERIES_DEPTH_PENETRATIONS
    impact_stops: float = SERIES_IMPACT_STOPS
    seed: int = 0
    max_froude: float = SERIES_MAX_FROUDE
    collapse: tuple[tuple[float, float], ...] = SERIES_COLLAPSE

    def __post_init__(self):
        for name in ("gravities", "speeds"):
            values = getattr(self, name)
            if not values or not all(isinstance(v, (int, float)) and math.isfinite(v) and v > 0 for v in values):
                raise InputError(f"`{name}` of a series must be positive finite numbers, got {values!r}")
        for name in ("probe_density", "grains_across", "width_diameters", "depth_penetrations", "impact_stops",
                     "max_froude"):
            value = getattr(self, name)
            if not (value > 0 and (math.isfinite(value) or name == "max_froude")):
                raise InputError(f"`{name}` of a series must be a positive number, got {value!r}")
        if isinstance(self.impacts, bool) or not isinstance(self.impacts, int) or self.impacts < 1:
            raise InputError(f"`impacts` must be a whole number >= 1, got {self.impacts!r}")
        if not all(len(pair) == 2 and all(math.isfinite(x) and x > 0 for x in pair) for pair in self.collapse):
            raise InputError(f"`collapse` scenes are (gravity, speed) pairs of positive numbers, got {self.collapse!r}")

    def probe(self, catalog) -> tuple[float, float]:
        """The probe's mass [kg] and diameter [m]: ``grains_across`` of the regolith's mean grain diameter (as the
        bed makes it, :func:`~.setup.dem_setup`)."""
        smallest, ratio, _, _ = bed_grain_sizes(catalog.get("regolith", self.regolith))
        mean = smallest * (1 + ratio) / 2
        diameter = self.grains_across * mean
        return self.probe_density * math.pi / 6 * diameter**3, diameter


@dataclass(frozen=True)
class SeriesScene:
    """One scene of a series: its setup, and per impact point the discrete-element numbers and the fitted law."""

    setup: DemSetup
    law_d1: float
    law_k: float
    rows: tuple[dict, ...]
    traces: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...] = field(repr=False, default=())


@dataclass(frozen=True, repr=False)
class Series(Reported):
    """A finished series: its plan, its scenes, and its provenance (LAMMPS release, touchdown version, date,
    machine, wall time [s])."""

    plan: SeriesPlan  #: what was run
    scenes: tuple[SeriesScene, ...]  #: each scene's setup and, per impact point, its numbers and fitted law
    provenance: dict  #: LAMMPS release, touchdown version, date, machine, wall time [s]

    @property
    def rows(self) -> list[dict]:
        return [row for scene in self.scenes for row in scene.rows]

    def report(self) -> str:
        lines = [f"touchdown dem series: {self.plan.regolith}, {len(self.scenes)} scenes x {self.plan.impacts} "
                 f"points (LAMMPS {self.provenance['lammps']}, impacts {self.provenance['impact_wall_time']:.0f} s of "
                 "wall time)",
                 f"  {'g [m/s2]':>9} {'v0 [m/s]':>8} {'Fr':>8} {'z_max [mm]':>14} {'law [mm]':>8} "
                 f"{'d1_law/d1':>13} {'k/k_law':>12}"]
        for scene in self.scenes:
            z = np.array([r["z_max"] for r in scene.rows])
            d1 = scene.law_d1 * np.array([r["inverse_d1"] for r in scene.rows])  # d1_law / d1
            k = np.array([r["k"] for r in scene.rows]) / scene.law_k
            s = scene.setup
            lines.append(f"  {s.gravity:9.4g} {s.contact_speed:8.3g} {scene.rows[0]['froude']:8.3g} "
                         f"{1e3 * z.mean():8.3g} +-{1e3 * z.std():4.2g} {1e3 * s.predicted_depth:8.3g} "
                         f"{d1.mean():6.3g} +-{d1.std():4.2g} {np.exp(np.log(k).mean()):6.3g} "
                         f"x{_spread(k):4.2g}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"plan": asdict(self.plan), "provenance": self.provenance, "rows": self.rows}


def _spread(ratios: np.ndarray) -> float:
    """The geometric standard deviation of a set of ratios (1 for one)."""
    return float(np.exp(np.log(ratios).std())) if ratios.size > 1 else 1.0


def series_setups(plan: SeriesPlan, catalog, model) -> list[tuple[DemSetup, float, float]]:
    """Every scene of ``plan`` as its setup, with the law's d1 [m] and k [N/m] for it (the fit's start)."""
    from ..predict import predict

    mass, diameter = plan.probe(catalog)
    regolith = catalog.get("regolith", plan.regolith)
    setups = []
    ladder = [(g, v) for g in plan.gravities for v in plan.speeds if v**2 / (g * diameter) <= plan.max_froude]

    def matches(pair) -> bool:  # a collapse scene runs where the ladder has its Froude number at another gravity
        froude = pair[1] ** 2 / (pair[0] * diameter)
        return pair not in ladder and any(math.isclose(v**2 / (g * diameter), froude, rel_tol=1e-9) and g != pair[0]
                                          for g, v in ladder)

    for gravity, speed in [*ladder, *filter(matches, plan.collapse)]:
        scene = build_scene(catalog, mass=f"{mass!r} kg", diameter=f"{diameter!r} m", gravity=f"{gravity!r} m/s2",
                            regolith=plan.regolith, contact_speed=f"{speed!r} m/s")
        with warnings.catch_warnings():  # the law only sizes the box here: its domain warnings are the point
            warnings.simplefilter("ignore", DomainWarning)
            law = predict(scene, model)
        setup = dem_setup(scene, regolith, float(law.z_max.to_value("m")), float(law.t_stop.to_value("s")),
                          seed=plan.seed, width_diameters=plan.width_diameters,
                          depth_penetrations=plan.depth_penetrations, youngs_modulus="matched",
                          impact_stops=plan.impact_stops, similar=False)
        setups.append((setup, float(law.d1.to_value("m")), float(law.k.to_value("N/m"))))
    return setups


def run_series(plan: SeriesPlan, catalog, model, *, processes: int = 1, budget: float = DEFAULT_BUDGET,
               cache=None, refresh: bool = False, progress: Callable[[str], None] | None = None) -> Series:
    """Run every scene of ``plan`` (:func:`~.run.run_impacts`, cached: an interrupted series resumes where it
    stopped) and fit the law to each trace (:func:`~.drag_fit.fit_drag`). ``budget`` [s] bounds the whole series'
    estimated wall time (refused before the first run); ``progress`` is called with a line per scene."""
    setups = series_setups(plan, catalog, model)
    estimate = sum(s.estimated_seconds(processes, impacts=plan.impacts) for s, _, _ in setups)
    if estimate > budget:
        raise InputError(f"the series is estimated at {estimate:.3g} s of wall time on {processes} process(es) "
                         f"({len(setups)} scenes x {plan.impacts} points); the budget is {budget:.3g} s: raise "
                         "`budget` or give more `processes`")
    started, scenes, release = time.monotonic(), [], None
    for number, (setup, law_d1, law_k) in enumerate(setups, 1):
        if progress is not None:
            progress(f"[{number}/{len(setups)}] g = {setup.gravity:g} m/s2, v0 = {setup.contact_speed:g} m/s: "
                     f"{setup.grains} grains, about {setup.estimated_seconds(processes, impacts=plan.impacts):.0f} s")
        results, _, _ = run_impacts(setup, impacts=plan.impacts, processes=processes, budget=math.inf, cache=cache,
                                    refresh=refresh)
        release = results[0].lammps_version
        rows = []
        for point, result in enumerate(results):
            if result.floor_limited:  # a depth the floor set is not the regolith's: no data point
                raise TouchdownError(
                    f"the series scene at g = {setup.gravity:g} m/s2, v0 = {setup.contact_speed:g} m/s (point {point}) "
                    f"came within {result.floor_clearance / setup.probe_diameter:.2g} probe diameters of its floor: "
                    f"give it a deeper bed (`depth`, now {plan.depth_penetrations:g} law depths)")
            fit = fit_drag(result, law_d1, law_k)
            rows.append(_row(plan, setup, point, result, fit, law_d1, law_k))
        traces = tuple((r.time, r.depth, r.velocity) for r in results)
        scenes.append(SeriesScene(setup, law_d1, law_k, tuple(rows), traces))
    provenance = {
        "lammps": release, "touchdown": __version__, "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": f"{platform.machine()} {platform.system()}, {processes} process(es)",
        "elapsed": time.monotonic() - started,
        "impact_wall_time": sum(row["wall_time"] for scene in scenes for row in scene.rows),
    }
    return Series(plan, tuple(scenes), provenance)


def _row(plan, setup: DemSetup, point: int, result, fit, law_d1: float, law_k: float) -> dict:
    """One impact point's line of the series table (SI)."""
    s = setup
    floor_gap = result.floor_clearance - FLOOR_DIAMETERS * s.probe_diameter * s.length_scale
    return {
        "regolith": plan.regolith, "gravity": s.gravity, "contact_speed": s.contact_speed,
        "froude": s.contact_speed**2 / (s.gravity * s.probe_diameter), "point": point,
        "probe_mass": s.probe_mass, "probe_diameter": s.probe_diameter, "grain_diameter": s.grain_diameter,
        "z_max": result.z_max, "t_stop": result.t_stop, "peak_deceleration": result.peak_deceleration,
        "rebound_speed": result.rebound_speed, "d1": fit.d1, "inverse_d1": fit.inverse_d1,
        "inverse_d1_err": fit.inverse_d1_err, "k": fit.k, "k_err": fit.k_err,
        "fit_rms": fit.rms, "law_z_max": s.predicted_depth, "law_t_stop": s.predicted_stop, "law_d1": law_d1,
        "law_k": law_k, "grains": result.grains, "box_width": s.width, "bed_depth": s.depth,
        "floor_gap": floor_gap, "youngs_modulus": s.youngs_modulus, "time_step": s.time_step, "seed": s.seed,
        "wall_time": result.wall_time,
    }


#: The series table's columns: unit (None: dimensionless or text) and description.
COLUMNS = {
    "regolith": (None, "catalogue regolith of the bed"),
    "gravity": ("m / s2", "gravity of the scene (the bed relaxed at it)"),
    "contact_speed": ("m / s", "probe's speed at contact"),
    "froude": (None, "Froude number v0^2 / (g D_p)"),
    "point": (None, "impact point on the bed (0, 1, ... along its diagonal)"),
    "probe_mass": ("kg", "mass of the steel sphere"),
    "probe_diameter": ("m", "diameter of the steel sphere"),
    "grain_diameter": ("m", "mean grain diameter of the bed"),
    "z_max": ("m", "deepest penetration of the probe"),
    "t_stop": ("s", "time from contact to the speed's first zero (nan: not reached)"),
    "peak_deceleration": ("m / s2", "largest deceleration by the grains' force"),
    "rebound_speed": ("m / s", "largest upward speed after the stop"),
    "d1": ("m", "the seed's d1 fitted to the trace (motion and rest; inf: no inertial drag found)"),
    "inverse_d1": ("1 / m", "1 / d1 (0: no inertial drag found, which a slow drop cannot tell from a weak one)"),
    "inverse_d1_err": ("1 / m", "standard error of 1 / d1 (from the fit's residual; a lower bound)"),
    "k": ("N / m", "the seed's k fitted to the trace (motion and rest)"),
    "k_err": ("N / m", "standard error of k (from the fit's residual; a lower bound)"),
    "fit_rms": ("m", "rms depth residual of the fit"),
    "law_z_max": ("m", "z_max of the lithostatic law (the shipped model) for the scene"),
    "law_t_stop": ("s", "t_stop of the lithostatic law for the scene"),
    "law_d1": ("m", "d1 of the lithostatic law for the scene"),
    "law_k": ("N / m", "k of the lithostatic law for the scene"),
    "grains": (None, "grains in the bed"),
    "box_width": ("m", "side of the periodic box"),
    "bed_depth": ("m", "settled depth of the bed"),
    "floor_gap": ("m", "bed depth less z_max less a probe diameter (negative: the floor may have been felt)"),
    "youngs_modulus": ("Pa", "softened Young's modulus of the contact (matched to the scene's impact pressure)"),
    "time_step": ("s", "time step of the run"),
    "seed": (None, "seed of the bed's grains"),
    "wall_time": ("s", "wall time of the impact run"),
}
#: Samples of each trace kept in the traces table (evenly in time from the start of the record to its end).
TRACE_SAMPLES = 200


def series_table(series: Series):
    """The series as an astropy Table with units, descriptions and provenance in its meta."""
    from astropy.table import Table

    rows = series.rows
    table = Table()
    for name, (unit, description) in COLUMNS.items():
        table[name] = [row[name] for row in rows]
        table[name].unit = unit
        table[name].description = description
    table.meta.update(_meta(series, "touchdown's discrete-element gravity series: one row per impact point"))
    return table


def traces_table(series: Series):
    """Every trace of the series (TRACE_SAMPLES samples each) as an astropy Table keyed by scene and point."""
    from astropy.table import Table

    columns = {"gravity": [], "contact_speed": [], "point": [], "time": [], "depth": [], "velocity": []}
    for scene in series.scenes:
        for point, (t, z, v) in enumerate(scene.traces):
            keep = np.unique(np.linspace(0, t.size - 1, min(TRACE_SAMPLES, t.size)).round().astype(int))
            for name, values in (("time", t[keep]), ("depth", z[keep]), ("velocity", v[keep])):
                columns[name] += list(values)
            columns["gravity"] += [scene.setup.gravity] * keep.size
            columns["contact_speed"] += [scene.setup.contact_speed] * keep.size
            columns["point"] += [point] * keep.size
    table = Table(columns)
    for name, unit, description in (("gravity", "m / s2", "gravity of the scene"),
                                    ("contact_speed", "m / s", "contact speed of the scene"),
                                    ("point", None, "impact point"), ("time", "s", "time from contact"),
                                    ("depth", "m", "depth below the probe's height at contact"),
                                    ("velocity", "m / s", "downward speed")):
        table[name].unit, table[name].description = unit, description
    table.meta.update(_meta(series, "the probe's traces of touchdown's discrete-element gravity series"))
    return table


def _listed(value):
    """Tuples as lists (nested too), for the table's YAML header."""
    return [_listed(v) for v in value] if isinstance(value, (tuple, list)) else value


def _meta(series: Series, description: str) -> dict:
    plan = series.plan
    return {
        "description": description,
        "regenerate": (f"touchdown dem series --regolith {plan.regolith} --gravities "
                       f"{','.join(f'{g:g}' for g in plan.gravities)} --speeds {','.join(f'{v:g}' for v in plan.speeds)} "
                       f"--impacts {plan.impacts} --seed {plan.seed} --max-froude {plan.max_froude:g}"),
        "plan": {name: _listed(value) for name, value in asdict(plan).items()},
        "provenance": series.provenance,
        "bed": {"contact": "Hertz-Mindlin (hertz/material, tangential mindlin, rolling sds, twisting marshall)",
                "assumptions": list(series.scenes[0].setup.assumptions) if series.scenes else []},
        "status": "simulated (touchdown dem; the bed and contact parameters of docs/model.md)",
    }
