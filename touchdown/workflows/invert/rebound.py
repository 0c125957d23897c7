"""A record that rebounds after the stop (issue 24, item 4): found, cut at the stop so that the law fits only the
penetration it describes, and read for its exit speed and restitution (docs/model.md, After the stop).

The seed's law ends at rest at z_max; a probe that comes back up is outside it. Fitted through the rise, the law
misfits (56 times the noise on the seed's sphere into its wet target, rebounding at 0.3 m/s) and the strength is
lost; fitted up to the stop, it is the record's. The rise is a rebound
when, after the deepest sample, the depth comes back up by more than REBOUND_SIGMAS of the noise and REBOUND_SHARE of
z_max on REBOUND_SAMPLES samples in a row: a probe at rest stays at z_max within its noise, and the elastic recoil
of a bed is a few per cent of it. Depth and velocity records are read (a velocity record is integrated from the
contact); an acceleration record's rebound is not looked for yet, and the report does not claim one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .contact import Contact
from .telemetry import Record

REBOUND_SIGMAS = 5.0
REBOUND_SHARE = 0.1
REBOUND_SAMPLES = 3
#: The fewest samples of the flight above the surface that the exit speed is fitted on (all of the flight's are).
EXIT_SAMPLES = 4


@dataclass(frozen=True)
class Rebound:
    """A rebound after the stop: when the probe starts back up (``time``, the deepest sample) [s], the samples cut
    from the record after it, and the exit speed [m/s] where the probe crosses the surface upward with its standard
    error (from the ballistic flight above the surface, every sample of it; None where the record ends inside the
    crater or holds fewer than EXIT_SAMPLES of the flight), and e_n = exit speed / contact speed."""

    time: float
    cut_samples: int
    exit_speed: float | None
    exit_speed_stderr: float | None
    contact_speed: float | None = None

    @property
    def restitution(self) -> float | None:
        """e_n = exit speed / contact speed (None without either)."""
        if self.exit_speed is None or not self.contact_speed:
            return None
        return self.exit_speed / self.contact_speed

    def note(self) -> str:
        exit_text = (f"it leaves the surface at {self.exit_speed:.3g} +- {self.exit_speed_stderr:.2g} m/s, a "
                     f"restitution e_n = {self.restitution:.3g}" if self.exit_speed is not None
                     else "the record ends before it leaves its crater (no exit speed)")
        return (f"the probe rebounds after the stop at t = {self.time:.6g} s: the law ends at rest, so the "
                f"{self.cut_samples} samples after the stop are left out of the fit; {exit_text}")

    def to_dict(self) -> dict:
        return {"time": {"value": self.time, "unit": "s"}, "cut_samples": self.cut_samples,
                "contact_speed": None if self.contact_speed is None else {"value": self.contact_speed,
                                                                          "unit": "m / s"},
                "exit_speed": None if self.exit_speed is None else {"value": self.exit_speed, "unit": "m / s",
                                                                    "stderr": self.exit_speed_stderr},
                "restitution": self.restitution}


def _depth(record: Record, contact: Contact) -> np.ndarray | None:
    """The record's depth below the contact point (a velocity record integrated from the contact), or None."""
    if record.quantity == "depth":
        return record.values - contact.depth_offset
    if record.quantity == "velocity":
        steps = np.diff(record.time) * 0.5 * (record.values[1:] + record.values[:-1])
        depth = np.concatenate([[0.0], np.cumsum(steps)])
        return depth - np.interp(contact.time, record.time, depth)
    return None


def find_rebound(record: Record, contact: Contact, sigma: float, gravity: float) -> Rebound | None:
    """The :class:`Rebound` in ``record`` after ``contact``'s stop, with the record's noise ``sigma`` (in the
    record's unit; a velocity record's depth noise is taken as sigma times the time since contact) and the scene's
    ``gravity`` [m/s2] (the flight above the surface), or None."""
    depth = _depth(record, contact)
    if depth is None or not contact.stopped:
        return None
    after = np.flatnonzero(record.time >= contact.time)
    if after.size < REBOUND_SAMPLES + 2:
        return None
    deepest = int(after[np.argmax(depth[after])])
    z_max = float(depth[deepest])
    if z_max <= 0 or depth.size - deepest - 1 < REBOUND_SAMPLES:
        return None
    noise = sigma if record.quantity == "depth" else sigma * float(record.time[deepest] - contact.time)
    threshold = max(REBOUND_SIGMAS * noise, REBOUND_SHARE * z_max)
    risen = depth[deepest + 1:] < z_max - threshold
    if not np.any(np.convolve(risen.astype(int), np.ones(REBOUND_SAMPLES, int), "valid") >= REBOUND_SAMPLES):
        return None
    later = np.arange(deepest + 1, depth.size)
    crossing = later[depth[later] <= 0]
    exit_speed = exit_err = None
    if crossing.size:
        # the flight above the surface, every sample of it: a velocity record reads -v_out + g tau directly, a depth
        # record -(v_out tau - g tau^2 / 2), so in both the exit speed is a straight line's fit
        i = int(crossing[0])
        landed = np.flatnonzero(depth[i:] > 0)  # the flight ends where the probe comes back to the surface
        window = np.arange(i, i + (int(landed[0]) if landed.size else depth.size - i))
        if window.size >= EXIT_SAMPLES:
            tau = record.time[window] - record.time[i]
            if record.quantity == "velocity":
                level = record.values[window] - gravity * tau  # -v_out at every sample
                exit_speed = float(-level.mean())
                exit_err = float(level.std(ddof=1) / math.sqrt(window.size))
            else:
                line, covariance = np.polyfit(tau, depth[window] - 0.5 * gravity * tau**2, 1, cov=True)
                exit_speed, exit_err = float(-line[0]), float(math.sqrt(max(covariance[0, 0], 0.0)))
    return Rebound(float(record.time[deepest]), int(depth.size - deepest - 1), exit_speed, exit_err, contact.speed)


def cut_at_stop(record: Record, rebound: Rebound) -> Record:
    """``record`` up to the stop before ``rebound`` (the deepest sample), with a note saying so."""
    keep = record.time <= rebound.time
    return replace(record, time=record.time[keep], values=record.values[keep],
                   notes=(*record.notes, "cut at the stop before a rebound"))
