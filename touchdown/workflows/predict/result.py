"""What :func:`~touchdown.workflows.predict.prediction.predict` returns: the prediction of one touchdown (its
drag parameters, penetration, regimes, energy budget, model cases, warnings and Monte Carlo percentiles) and the
state at a time since contact, with their reports."""

from __future__ import annotations

from dataclasses import dataclass

import astropy.units as u
import numpy as np

from ...exceptions import InputError
from ...kernels.trajectory import Trajectory, sample_motion, trajectory
from ...physics.laws import MODEL_CASES, DragLaw
from ...physics.quantities import STANDARD_GRAVITY
from ..common.hops import SPIN_TURN_LIMIT, Hops, format_duration
from ..common.oblique import ObliqueContact
from ..common.reporting import Reported
from ..common.scene import Scene

_UNITS = {
    "d1": u.m,
    "k": u.kg / u.s**2,
    "d1s": u.m,
    "ks": u.kg / u.s**2,
    "z_max": u.m,
    "t_stop": u.s,
    "peak_deceleration": u.m / u.s**2,
    "k_over_ks": u.one,
    "pi_prime": u.one,
    "froude": u.one,
}


@dataclass(frozen=True)
class ContactState:
    """The probe's state at a time after contact (``predict --until``): where a contact was cut before the stop
    (thrusters fired, an arm retracted), what the law says of it then."""

    time: u.Quantity  #: since contact
    depth: u.Quantity  #: below the contact point
    speed: u.Quantity  #: downward; 0 at rest
    deceleration: u.Quantity  #: upward (the drag less gravity); 0 at rest
    moving: bool  #: the probe is still moving at ``time`` (the stop comes later)

    def to_dict(self) -> dict:
        """JSON-ready: each value as {"value", "unit"} in SI (an infinite time as null), and ``moving``."""

        def q(x):
            return {"value": _finite(x.si.value), "unit": x.si.unit.to_string()}

        return {name: q(getattr(self, name)) for name in ("time", "depth", "speed", "deceleration")} | {
            "moving": self.moving
        }

    def describe(self) -> str:
        """One line: 'depth 0.31 m, speed 0.012 m/s, deceleration ... (still moving)'."""
        state = "still moving: the stop comes later" if self.moving else "at rest: the probe stopped before"
        return (
            f"depth {self.depth.to_value(u.m):.4g} m, speed {self.speed.to_value(u.m / u.s):.4g} m/s, deceleration "
            f"{self.deceleration.to_value(u.m / u.s**2):.4g} m/s2 ({state})"
        )


@dataclass(frozen=True, repr=False)
class Prediction(Reported):
    """Result of :func:`predict`: values in SI with units, regimes, energy budget, warnings, optional percentiles."""

    scene: Scene  #: the scene the law saw (an oblique contact's normal part), SI floats with their labels
    model: str  #: the model constants' name and gravity scaling
    d1: u.Quantity  #: inertial drag length d1 [m] (inf: none)
    k: u.Quantity  #: depth-drag coefficient k [kg/s2]
    d1s: u.Quantity | None  #: d1 of the rigid-grain scaling [m] (None when d1 and k were given)
    ks: u.Quantity | None  #: k of the rigid-grain scaling [kg/s2]
    k_over_ks: u.Quantity | None  #: max(R, C Pi'^-alpha): the grains' strength in k
    pi_prime: u.Quantity | None  #: Pi', the grain strength over the dynamic pressure
    froude: u.Quantity  #: Froude number v0^2/(g D_p)
    strength_regime: str  #: 'rigid' or 'fracture' (or 'given d1 and k')
    flow_regime: str  #: 'inertial' or 'quasi-static'
    method: str  #: how the stop was solved (the kernel's closed form, or why not)
    z_max: u.Quantity  #: stopping depth [m] (inf: never stops)
    t_stop: u.Quantity  #: stopping time [s]
    peak_deceleration: u.Quantity  #: peak deceleration [m/s2]
    peak_location: str  #: where the peak is: 'contact' or 'the stop'
    energy: dict[str, u.Quantity]  #: the energy budget [J] by term
    energy_shares: dict[str, float]  #: each term's share of the input
    warnings: tuple[str, ...]  #: every domain and assumed-value warning, as text
    percentiles: dict[str, dict[str, u.Quantity]] | None = None  #: with samples: {"z_max": {"p5": ..., "p50", "p95"}, ...}
    samples: int = 0  #: Monte Carlo draws made
    seed: int | None = None  #: their seed
    model_cases: dict[str, dict[str, u.Quantity]] | None = None  #: by gravity scaling: z_max, t_stop, peak
    model_robustness: str | None = None  #: robust, sensitive or limited: how much the cases differ
    law: DragLaw = DragLaw()  #: the model's drag law (its gravity scaling and extra terms)
    until: ContactState | None = None  #: the state at the time asked for (a contact cut before the stop)
    hops: Hops | None = None  #: the rebound and the contacts after it (with a restitution)
    outside: tuple[str, ...] = ()  #: the calibrated-domain flags the scene raises (rows.FLAGS: outside_*, extrapolated_froude)
    fidelity: object = None  #: which model answered and why (touchdown.workflows.dem.fidelity.Fidelity), when asked
    rebound_percentiles: dict | None = None  #: Monte Carlo of the rebound: percentiles and the escape probability
    contact: ObliqueContact | None = None  #: the tangential part of an oblique contact (``scene`` is its normal part)

    @property
    def kernel_inputs(self) -> tuple[float, float, float, float, float]:
        """(m, d1, k, g, v0) in SI, as :func:`touchdown.kernels.penetration` takes them."""
        s = self.scene
        return s.mass, self.d1.to_value(u.m), self.k.to_value(u.kg / u.s**2), s.gravity, s.contact_speed

    @property
    def kernel_terms(self) -> dict:
        """The law's extra terms of the kernels for this scene, as keyword arguments (e.g. ``bulk``; {} for the
        seed's law)."""
        return self.law.terms(self.scene.values())

    def headline(self) -> str:
        """The report's first line with the depth, the stop and the regime."""
        first = self.report().splitlines()[0].strip()
        return (f"{first}: z_max {_fmt(self.z_max, u.m)}, t_stop {_fmt(self.t_stop, u.s)}, {self.regime}"
                f"{f' ({len(self.warnings)} warnings)' if self.warnings else ''}")

    @property
    def regime(self) -> str:
        """Strength and flow regime together, e.g. 'rigid, inertial'."""
        return f"{self.strength_regime}, {self.flow_regime}"

    def trajectory(self, samples: int = 400) -> dict[str, u.Quantity]:
        """z(t), v(t), a(t) from contact to the stop, as Quantities (empty when the probe never stops)."""
        if not np.isfinite(self.z_max.value):
            return {}
        path: Trajectory = trajectory(*self.kernel_inputs, samples, **self.kernel_terms)
        return {
            "time": path.time * u.s,
            "depth": path.depth * u.m,
            "velocity": path.velocity * u.m / u.s,
            "acceleration": path.acceleration * u.m / u.s**2,
        }

    def hops_table(self) -> str:
        """The rebound sequence, one line per contact: speed in, z_max, t_stop, and the hop after it."""
        if self.hops is None:
            return ""
        h = self.hops
        c = self.contact
        along = "  along in/out [m/s]    distance [m]" if c is not None else ""
        lines = ["  contact  speed in [m/s]  z_max [m]   t_stop [s]  exit [m/s]  hop [s]     height [m]" + along]
        for i in range(h.contacts):
            hop = (f"{h.exit_speeds[i]:<11.4g} {h.hop_times[i]:<11.4g} {h.hop_heights[i]:<10.4g}"
                   if i < h.exit_speeds.size else f"{'stays':<34s}")
            if c is not None and i < c.tangential_speeds.size:
                hop += f" {c.tangential_speeds[i]:.4g} / {c.tangential_exits[i]:<12.4g}"
                hop += f"{c.hop_distances[i]:.4g}" if i < c.hop_distances.size else ""
            lines.append(f"  {i + 1:<8d} {h.contact_speeds[i]:<15.4g} {h.depths[i]:<11.4g} {h.contact_times[i]:<11.4g} {hop}".rstrip())
        return "\n".join(lines)

    def state_at(self, time: float) -> ContactState:
        """The state ``time`` [s, SI float, >= 0] after contact: depth, speed and deceleration on the law's
        trajectory (the closed-form samples of :func:`~touchdown.kernels.trajectory.trajectory`, interpolated by cubic
        Hermite splines through their exact depth, speed and acceleration: docs/validation.md states the accuracy),
        and rest at z_max after the stop. :class:`InputError` for a negative or NaN time, or a probe that never
        stops."""
        if not time >= 0:  # NaN too
            raise InputError(f"`until` must be a time since contact >= 0, got {time:g} s")
        if not np.isfinite(self.z_max.value):
            raise InputError("the probe never stops (k = 0): the law has no trajectory to give a state on")
        t_stop = float(self.t_stop.to_value(u.s))
        moving = time < t_stop
        if moving:
            depth, velocity, acceleration = (
                float(a[0]) for a in sample_motion(*self.kernel_inputs, np.array([time]), **self.kernel_terms)
            )
        else:
            depth, velocity, acceleration = float(self.z_max.to_value(u.m)), 0.0, 0.0
        deceleration = 0.0 - acceleration  # 0, not -0, at rest
        return ContactState(time * u.s, depth * u.m, velocity * u.m / u.s, deceleration * u.m / u.s**2, moving)

    def trajectory_table(self, samples: int = 400):
        """The trajectory as a pandas DataFrame with unit headers ('time [s]', 'depth [m]', ...); an
        :class:`InputError` when the probe never stops (k = 0: there is no trajectory to the stop to tabulate)."""
        import pandas as pd

        if not np.isfinite(self.z_max.value):
            raise InputError("the probe never stops (k = 0): there is no trajectory to the stop to write")

        return pd.DataFrame({f"{name} [{q.unit.to_string()}]": q.value for name, q in self.trajectory(samples).items()})

    def to_dict(self) -> dict:
        """JSON-ready: physical values as {"value", "unit"} in SI, plus regime, warnings, inputs, percentiles."""

        def q(x):
            return None if x is None else {"value": _finite(x.si.value), "unit": x.si.unit.to_string()}

        out = {name: q(getattr(self, name)) for name in _UNITS}
        out.update(
            regime=self.strength_regime,
            flow_regime=self.flow_regime,
            method=self.method,
            model=self.model,
            peak_location=self.peak_location,
            energy={k: q(v) for k, v in self.energy.items()},
            energy_shares=dict(self.energy_shares),
            warnings=list(self.warnings),
            inputs={k: (q(v) if isinstance(v, u.Quantity) else v) for k, v in self.scene.inputs().items()},
        )
        if self.model_cases is not None:
            out["model_cases"] = {
                name: {quantity: q(value) for quantity, value in case.items()} for name, case in self.model_cases.items()
            }
            out["model_robustness"] = self.model_robustness
        if self.until is not None:
            out["until"] = self.until.to_dict()
        if self.fidelity is not None:
            out["fidelity"] = self.fidelity.to_dict()
        if self.contact is not None:
            out["oblique"] = self.contact.to_dict()
        if self.hops is not None:
            out["rebound"] = self.hops.to_dict() | (
                {"percentiles": {name: {k: _finite(v) for k, v in value.items()} if isinstance(value, dict) else value
                                 for name, value in self.rebound_percentiles.items()}}  # a level no draw has: null
                if self.rebound_percentiles is not None else {}
            )
        if self.percentiles is not None:
            out["percentiles"] = {
                name: {**{k: _finite(v.si.value) for k, v in levels.items()}, "unit": _UNITS[name].si.to_string()}
                for name, levels in self.percentiles.items()
            }
            out["samples"], out["seed"] = self.samples, self.seed
        return out

    def report(self) -> str:
        """A readable multi-line summary."""
        labels = self.scene.labels
        lines = [
            "touchdown prediction"
            + (
                f": {labels.get('probe', 'custom probe')} on {labels.get('body', 'custom gravity')}"
                f", regolith {labels.get('regolith', 'custom')}"
                if labels
                else ""
            ),
            f"  contact speed      {self.scene.contact_speed:.4g} m/s   gravity {self.scene.gravity:.4g} m/s2"
            + (" (normal to the surface)" if self.contact is not None else ""),
            f"  probe              m = {self.scene.mass:.4g} kg, D_p = {self.scene.diameter:.4g} m",
            f"  model              {self.model}"
            + (f" (p_b = {self.scene.bulk_strength:.4g} Pa)" if "bulk_strength" in self.law.needs else ""),
            f"  regime             {self.regime} (Froude {self.froude.value:.3g}"
            + (f", Pi' {_number(self.pi_prime.value, 'no dynamic pressure')}" if self.pi_prime is not None else "")
            + ")",
            f"  d1                 {_fmt(self.d1, u.m, 'no inertial drag')}"
            + (f"   (d1s {self.d1s:.4g})" if self.d1s is not None else ""),
            f"  k                  {self.k:.4g}"
            + (f"   (k/k_s {self.k_over_ks.value:.3g})" if self.k_over_ks is not None else ""),
            f"  z_max              {_fmt(self.z_max, u.m)}",
            f"  t_stop             {_fmt(self.t_stop, u.s)}",
            f"  peak deceleration  {_fmt(self.peak_deceleration, u.m / u.s**2)} ({self.peak_deceleration.to_value(u.m / u.s**2) / STANDARD_GRAVITY:.3g} g0) at {self.peak_location}",
        ]
        if self.until is not None:
            time = self.until.time.to_value(u.s)
            label = f"at t = {time:.4g} s" if np.isfinite(time) else "long after contact"
            lines.append(f"  {label:<19s}{self.until.describe()}")
        if self.hops is not None:
            lines += _rebound_lines(self.hops, self.rebound_percentiles)
        if self.contact is not None:
            lines += self.contact.report_lines()
        if self.fidelity is not None:
            lines += self.fidelity.report_lines()
        if self.energy_shares:
            s = self.energy_shares
            lines.append(
                f"  energy             inertial drag {s['inertial_drag']:.1%}, depth drag {s['depth_drag']:.1%}"
                + (f", bulk strength {s['bulk_resistance']:.1%}" if "bulk_resistance" in s else "")
                + f" (gravity work supplied {s['gravity_work']:.1%} of the input)"
            )
        if self.model_cases is not None:
            cases = "; ".join(
                f"{CASE_LABELS.get(name, name)}: z_max {_fmt(case['z_max'], u.m)}, t_stop {_fmt(case['t_stop'], u.s)}"
                for name, case in self.model_cases.items()
            )
            lines.append(f"  model cases        {cases} ({self.model_robustness})")
        if self.percentiles:
            lines.append(f"  Monte Carlo        {self.samples} draws (seed {self.seed}): 5 / 50 / 95 %")
            for name in ("z_max", "t_stop", "peak_deceleration"):
                p = self.percentiles[name]
                p5, p50, p95 = (p[level].to_value(_UNITS[name]) for level in ("p5", "p50", "p95"))
                lines.append(f"    {name:19s}{p5:.4g} / {p50:.4g} / {p95:.4g} {_UNITS[name]:s}")
        for warning in self.warnings:
            lines.append(f"  warning: {warning}")
        return "\n".join(lines)


def _rebound_lines(hops: Hops, sampled: dict | None) -> list[str]:
    """The report's lines on the rebound and the contacts after it."""
    exit_speed = hops.first_exit_speed
    first = (
        f"leaves at {exit_speed:.3g} m/s, hop {format_duration(hops.hop_times[0])} up to {hops.hop_heights[0]:.3g} m"
        if exit_speed > 0
        else "stays in its first crater"
    )
    lines = [
        f"  rebound            {hops.restitution.describe()}",
        f"  after the stop     {first}; {hops.contacts} contact(s), "
        f"{'settles after ' + format_duration(hops.settle_time) if np.isfinite(hops.settle_time) else 'never settles'}; "
        f"{hops.ends}",
    ]
    if hops.spin_drift is not None:
        bound = "a bound" if hops.spin_turn <= SPIN_TURN_LIMIT else "not a bound: see the warning"
        lines.append(f"  the body's spin    the landings drift up to {hops.spin_drift:.3g} m west in all (Coriolis at the "
                     f"equator, Omega t_hop up to {hops.spin_turn:.2g}: {bound}); the sequence above lands where it left")
    if sampled is not None:
        p = sampled["settle_time"]
        which = " of the draws that stay" if sampled["escape_probability"] > 0 else ""
        settles = (f"settle time{which} {format_duration(p['p5'])} / {format_duration(p['p50'])} / {format_duration(p['p95'])} "
                   "(5 / 50 / 95 %)" if np.isfinite(p["p50"]) else "no draw settles")
        lines.append(f"    Monte Carlo      escape probability {sampled['escape_probability']:.3g}; {settles}")
    return lines


#: How the report names each gravity scaling of the model cases, and what each robustness level says.
CASE_LABELS = {case.case: case.case_label for case in MODEL_CASES}
ROBUSTNESS = ("robust", "sensitive", "limited")


def _finite(x):
    x = float(x)
    return x if np.isfinite(x) else None


def _fmt(q: u.Quantity, unit, infinite: str = "never (no stop)") -> str:
    """The value of ``q`` in ``unit``, or the words ``infinite`` says when it is infinite (no number is printed)."""
    v = q.to_value(unit)
    return infinite if not np.isfinite(v) else f"{v:.4g} {unit:s}"


def _number(value: float, infinite: str) -> str:
    return f"{value:.3g}" if np.isfinite(value) else infinite
