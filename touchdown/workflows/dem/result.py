"""What a discrete-element impact gives: the probe's trace read back, and the numbers a prediction gives, with the
rebound the law has not (issue 22)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...exceptions import TouchdownError
from ..common.reporting import Reported
from ..invert.telemetry import Record
from .setup import DemSetup

#: Contact is the first sample whose force from the grains (gravity taken off) exceeds this share of the probe's
#: weight (without gravity, of the trace's largest force): far above the free fall's residual (2e-9 of the weight:
#: impact.in writes the probe's density with 8 digits) and below any grain's touch, so that a grazing touch of a
#: grain standing above the surface is the contact. A share of the largest force (1e-3 until 2026-12-23) read a
#: graze of 1.7 mN on the S850C01h sand as free fall.
CONTACT_FORCE_SHARE = 1e-6
#: The probe must meet the bed within this share of its contact speed (impact.in starts it so that it does): one that
#: arrives faster fell through the air to a surface lower than where it was placed, and the run is not the scene.
ARRIVAL_TOLERANCE = 0.05


#: A probe whose lowest point comes within this many probe diameters of the floor may have felt it (the grains it
#: pushes reach about a diameter ahead of it): its depth is then the bed's as much as the regolith's. The gravity
#: series' ``floor_gap`` is the same margin.
FLOOR_DIAMETERS = 1.0


@dataclass(frozen=True, repr=False)
class DemResult(Reported):
    """A discrete-element impact, in the scene asked (a similar scene's run scaled back, ``setup.length_scale``):
    the probe's trace from its release above the bed (``time`` [s] from contact,
    ``depth`` [m] below its height at contact, ``velocity`` [m/s] downward, ``deceleration`` [m/s2] upward:
    the grains' force over the mass), and what it gives: ``z_max`` [m], ``t_stop`` [s] (the speed's first zero after
    contact; for a probe that creeps to rest without reversing, the time its speed fell for good below the run's rest
    speed; NaN when the run ends first), the peak deceleration [m/s2], the ``rebound_speed`` [m/s] (the largest
    upward speed after the stop, 0 without one), the share of the contact's kinetic energy left at the end, the bed's
    grain count, the LAMMPS release, the wall time [s] and the setup."""

    setup: DemSetup  #: the run: probe, bed, contact, box and numerics
    time: np.ndarray  #: [s] since contact (negative before it)
    depth: np.ndarray  #: [m] below the probe's height at contact
    velocity: np.ndarray  #: [m/s] downward
    deceleration: np.ndarray  #: [m/s2] upward: the grains' force over the mass
    z_max: float  #: [m] the deepest point
    t_stop: float  #: [s] the speed's first zero after contact, or its fall below the rest speed (NaN: not stopped)
    peak_deceleration: float  #: [m/s2] the largest deceleration after contact
    rebound_speed: float  #: [m/s] the largest upward speed after the stop (0: none)
    energy_left: float  #: share of the contact's kinetic energy left at the end
    grains: int  #: grains in the bed
    lammps_version: str  #: the LAMMPS release that ran it
    wall_time: float  #: [s] of the run (0 when cached)
    cached: bool = False  #: read from the cache instead of run
    notes: tuple[str, ...] = ()  #: what the run kept and did not (similarity, box, floor)
    #: Every impact point on the bed: (x [m], y [m], z_max [m], t_stop [s], peak deceleration [m/s2], rebound [m/s]).
    points: tuple[tuple[float, ...], ...] = ()
    #: An oblique contact's motion along the bed: [m] from the contact point (+ the way it came), and [m/s]
    along: np.ndarray | None = None
    along_speed: np.ndarray | None = None

    @property
    def slide(self) -> float:
        """[m] along the bed from contact to the stop of the normal motion (at the run's end where it does not stop;
        NaN head-on)."""
        return math.nan if self.along is None else float(np.interp(self._stop_or_end, self.time, self.along))

    @property
    def along_speed_at_stop(self) -> float:
        """[m/s] along the bed when the normal motion stops (at the run's end where it does not; NaN head-on): above 0
        the probe is still sliding or rolling out of its crater."""
        return math.nan if self.along_speed is None else float(np.interp(self._stop_or_end, self.time, self.along_speed))

    @property
    def _stop_or_end(self) -> float:
        return self.t_stop if self.stopped else float(self.time[-1])

    @property
    def stopped(self) -> bool:
        return math.isfinite(self.t_stop)

    @property
    def floor_clearance(self) -> float:
        """[m] How far the probe's lowest point stayed above the box's floor at its deepest (in the scene asked)."""
        return self.setup.depth * self.setup.length_scale - self.z_max

    @property
    def floor_limited(self) -> bool:
        """The probe came within FLOOR_DIAMETERS probe diameters of the floor: z_max is set by the bed's depth as much
        as by the regolith (a lower bound if it went to the floor)."""
        return self.floor_clearance < FLOOR_DIAMETERS * self.setup.probe_diameter * self.setup.length_scale

    def record(self) -> Record:
        """The trace as a camera record (depth against time, the free fall before contact included), which
        :func:`touchdown.invert` reads."""
        return Record("touchdown dem", "depth", self.time.copy(), self.depth.copy(), 0,
                      ("a discrete-element run (touchdown dem)",))

    def to_dict(self) -> dict:
        def finite(x):
            return x if math.isfinite(x) else None

        return {
            "z_max": {"value": self.z_max, "unit": "m"},
            "t_stop": {"value": finite(self.t_stop), "unit": "s"},
            "peak_deceleration": {"value": self.peak_deceleration, "unit": "m / s2"},
            "rebound_speed": {"value": self.rebound_speed, "unit": "m / s"},
            "energy_left": self.energy_left,
            "law": {"z_max": {"value": self.setup.predicted_depth, "unit": "m"},
                    "t_stop": {"value": self.setup.predicted_stop, "unit": "s"}},
            "grains": self.grains,
            "lammps": self.lammps_version,
            "wall_time": {"value": self.wall_time, "unit": "s"},
            "cached": self.cached,
            "impact_points": [dict(zip(("x", "y", "z_max", "t_stop", "peak_deceleration", "rebound_speed"),
                                       (v if math.isfinite(v) else None for v in p), strict=True)) for p in self.points],
            "setup": self.setup.to_dict(),
            "floor_limited": self.floor_limited,
            **({"incidence_angle": {"value": math.degrees(self.setup.incidence_angle), "unit": "deg"},
                "slide": {"value": self.slide, "unit": "m"},
                "along_speed_at_stop": {"value": self.along_speed_at_stop, "unit": "m / s"}}
               if self.along is not None else {}),
            "notes": list(self.notes),
        }

    def report(self) -> str:
        s = self.setup
        lines = [
            f"touchdown dem: {s.probe_mass * s.length_scale**3:.4g} kg, {s.probe_diameter * s.length_scale:.4g} m probe "
            f"at {s.contact_speed * math.sqrt(s.length_scale):.4g} m/s, "
            f"g = {s.gravity:.4g} m/s2",
            f"  bed                {self.grains} grains of {s.grain_diameter:.3g} m (x{s.grain_ratio:.2g} size range), "
            f"{s.width:.3g} m wide, {s.depth:.3g} m deep, friction {s.friction:.3g}",
            f"  z_max              {self.z_max:.4g} m (the law: {s.predicted_depth:.4g} m)",
            "  t_stop             " + (f"{self.t_stop:.4g} s (the law: {s.predicted_stop:.4g} s)" if self.stopped
                                       else "not reached before the run ended"),
            f"  peak deceleration  {self.peak_deceleration:.4g} m/s2 ({self.peak_deceleration / 9.80665:.3g} g0)",
            *([f"  along the bed      {math.degrees(s.incidence_angle):.3g} deg from the normal: {self.slide:.4g} m from "
               f"contact to the stop, {self.along_speed_at_stop:.3g} m/s along it then (z_max, t_stop and the law's are "
               "the normal part's)"] if self.along is not None else []),
            f"  rebound            {self.rebound_speed:.3g} m/s upward after the stop; {self.energy_left:.2%} of the "
            "contact's kinetic energy left at the end",
            f"  run                LAMMPS {self.lammps_version}, {s.time_step:.3g} s steps, "
            + ("from the cache" if self.cached else f"{self.wall_time:.3g} s wall time"),
        ]
        if len(self.points) > 1:
            depths, stops = np.array([p[2] for p in self.points]), np.array([p[3] for p in self.points])
            lines.append(
                f"  impact points      {len(self.points)} on one bed: z_max {depths.mean():.4g} +- "
                f"{depths.std(ddof=1):.2g} m ({depths.min():.4g}-{depths.max():.4g}), t_stop "
                + (f"{np.nanmean(stops):.4g} s" if np.isfinite(stops).any() else "not reached")
                + " (the lines above are the first point's)"
            )
        lines += [f"  assumed: {a}" for a in s.assumptions]
        lines += [f"  note: {n}" for n in (*s.notes, *self.notes)]
        return "\n".join(lines)


def read_trace(path: Path, setup: DemSetup, lammps_version: str, wall_time: float, grains: int,
               cached: bool = False) -> DemResult:
    """The :class:`DemResult` of a run's ``trace.txt`` (time, probe height, vertical speed, vertical force; and for an
    oblique contact the probe's position and speed along the bed)."""
    try:
        data = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise TouchdownError(f"{path}: the probe's trace cannot be read ({exc})") from None
    oblique = setup.incidence_angle != 0.0
    if data.shape[0] < 3 or data.shape[1] != (6 if oblique else 4) or not np.all(np.isfinite(data)):
        raise TouchdownError(f"{path}: the probe's trace is empty, short or not finite: the run did not complete")
    t, z, vz, fz = data.T[:4]
    m = setup.probe_mass
    contact_force = fz + m * setup.gravity  # the grains' force on the probe (gravity taken off)
    weight = m * setup.gravity if setup.gravity > 0 else np.max(np.abs(contact_force))
    touching = np.flatnonzero(np.abs(contact_force) > CONTACT_FORCE_SHARE * weight)
    if touching.size == 0:
        raise TouchdownError(f"{path}: the probe never touched the bed in the run")
    first = int(touching[0])
    # contact between the last free sample and the first touching one: the free fall extrapolated to the surface
    t_contact = t[first - 1] if first > 0 else t[0]
    z_contact = z[first - 1] if first > 0 else z[0]
    arrival = -vz[first - 1] if first > 0 else -vz[0]
    normal = setup.contact_speed * math.cos(setup.incidence_angle)
    if normal > 0 and abs(arrival / normal - 1.0) > ARRIVAL_TOLERANCE:
        raise TouchdownError(
            f"{path}: the probe met the bed at {arrival:.3g} m/s, not its {'normal ' if oblique else ''}contact speed "
            f"{normal:.3g} m/s: "
            f"it fell {1e3 * (z[0] - z_contact):.3g} mm before its first touch (a bed whose surface is not where the "
            "probe was placed, or grains still falling onto it): the run is not the scene asked")
    # back to the scene asked from a similar scene's run (lengths x lambda, times and speeds x lambda^1/2, g kept)
    scale = setup.length_scale
    time, depth, velocity = (t - t_contact) * math.sqrt(scale), (z_contact - z) * scale, -vz * math.sqrt(scale)
    deceleration = contact_force / m
    after = time >= 0
    if not velocity[np.argmax(after)] > 0:
        raise TouchdownError(f"{path}: the probe does not move into the bed at contact (speed "
                             f"{velocity[np.argmax(after)]:.3g} m/s): the run is not an impact")
    z_max = float(np.max(depth[after]))
    crossing = np.flatnonzero(after[1:] & (velocity[1:] <= 0) & (velocity[:-1] > 0)) + 1  # moving in, then not
    notes = []
    clearance = setup.depth - z_max / scale  # in the run's own lengths
    if clearance < FLOOR_DIAMETERS * setup.probe_diameter:
        notes.append(f"the probe came within {clearance / setup.probe_diameter:.2g} probe diameters of the box's floor: "
                     "z_max is set by the bed's depth as much as by the regolith (a lower bound if it went to the "
                     "floor); run a deeper bed (`depth`)")
    rest_speed = setup.rest_speed * math.sqrt(scale)
    moving = np.flatnonzero(after & (np.abs(velocity) >= rest_speed))  # the samples not at rest
    rested = time[-1] - time[moving[-1] + 1] if moving.size and moving[-1] + 1 < time.size else -math.inf
    if crossing.size:
        i = int(crossing[0])
        t_stop = float(time[i - 1] + (time[i] - time[i - 1]) * velocity[i - 1] / (velocity[i - 1] - velocity[i]))
        rebound = float(max(0.0, -np.min(velocity[i:])))
    elif rested >= setup.extension_steps * setup.time_step * math.sqrt(scale):
        # crept to rest without reversing, and stayed so over the span between two of the run's rest checks
        t_stop, rebound = float(time[moving[-1] + 1]), 0.0
        notes.append(f"the probe crept to rest without its speed reversing: t_stop is when its speed fell for good "
                     f"below the run's rest speed, {rest_speed:.2g} m/s")
    else:
        t_stop, rebound = math.nan, 0.0
        notes.append("the run ended before the probe stopped: lengthen it (the law's stopping time sets it)")
    along = along_speed = None
    left = velocity[-1] ** 2
    if oblique:
        x, vx = data.T[4:]
        x_contact = x[first - 1] if first > 0 else x[0]
        along, along_speed = (x - x_contact) * scale, vx * math.sqrt(scale)
        left += along_speed[-1] ** 2
        if abs(along[-1]) > 0.5 * setup.width * scale:
            notes.append(f"the probe went {abs(along[-1]):.3g} m along the bed, more than half the periodic box "
                         f"({setup.width * scale:.3g} m): it may have met its own wake")
    energy_left = float(left / (setup.contact_speed**2 * scale)) if setup.contact_speed > 0 else 0.0
    return DemResult(setup, time, depth, velocity, deceleration, z_max, t_stop, float(np.max(deceleration[after])),
                     rebound, energy_left, grains, lammps_version, wall_time, cached, tuple(notes), (), along,
                     along_speed)
