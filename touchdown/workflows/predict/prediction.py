"""Forward prediction of one touchdown: drag parameters, penetration, regimes, energy budget and warnings."""

from __future__ import annotations

import warnings as _warnings
from dataclasses import dataclass

import astropy.units as u
import numpy as np

from ...exceptions import AssumedValueWarning, DomainWarning
from ...kernels import penetration
from ...kernels.energy import energy_budget
from ...kernels.scaling import equivalent_density, froude_number
from ...kernels.trajectory import Trajectory, trajectory
from ...physics.constants import ModelConstants
from ...physics.drag import DragParameters, drag_parameters, flow_regime, outside_by_quantity, strength_regime
from ...physics.quantities import STANDARD_GRAVITY
from ...physics.validation import require_finite
from ..common.montecarlo import check_draws, draw, percentiles
from ..common.scene import Scene, Spread

#: z_max below this is not resolved by the seed's experiments (their smallest grains, 2 mm).
SEED_DEPTH_CUT = 2e-3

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
class Prediction:
    """Result of :func:`predict`: values in SI with units, regimes, energy budget, warnings, optional percentiles."""

    scene: Scene
    model: str
    d1: u.Quantity
    k: u.Quantity
    d1s: u.Quantity | None
    ks: u.Quantity | None
    k_over_ks: u.Quantity | None
    pi_prime: u.Quantity | None
    froude: u.Quantity
    strength_regime: str
    flow_regime: str
    method: str
    z_max: u.Quantity
    t_stop: u.Quantity
    peak_deceleration: u.Quantity
    peak_location: str
    energy: dict[str, u.Quantity]
    energy_shares: dict[str, float]
    warnings: tuple[str, ...]
    percentiles: dict[str, dict[str, float]] | None = None
    samples: int = 0
    seed: int | None = None

    @property
    def kernel_inputs(self) -> tuple[float, float, float, float, float]:
        """(m, d1, k, g, v0) in SI, as :func:`touchdown.kernels.penetration` takes them."""
        s = self.scene
        return s.mass, self.d1.to_value(u.m), self.k.to_value(u.kg / u.s**2), s.gravity, s.contact_speed

    @property
    def regime(self) -> str:
        """Strength and flow regime together, e.g. 'rigid, inertial'."""
        return f"{self.strength_regime}, {self.flow_regime}"

    def trajectory(self, samples: int = 400) -> dict[str, u.Quantity]:
        """z(t), v(t), a(t) from contact to the stop, as Quantities (empty when the probe never stops)."""
        if not np.isfinite(self.z_max.value):
            return {}
        path: Trajectory = trajectory(*self.kernel_inputs, samples=samples)
        return {
            "time": path.time * u.s,
            "depth": path.depth * u.m,
            "velocity": path.velocity * u.m / u.s,
            "acceleration": path.acceleration * u.m / u.s**2,
        }

    def trajectory_table(self, samples: int = 400):
        """The trajectory as a pandas DataFrame with unit headers ('time [s]', 'depth [m]', ...)."""
        import pandas as pd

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
        if self.percentiles is not None:
            out["percentiles"] = {
                name: {**{k: _finite(v) for k, v in levels.items()}, "unit": _UNITS[name].si.to_string()}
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
            f"  contact speed      {self.scene.contact_speed:.4g} m/s   gravity {self.scene.gravity:.4g} m/s2",
            f"  probe              m = {self.scene.mass:.4g} kg, D_p = {self.scene.diameter:.4g} m",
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
        if self.energy_shares:
            s = self.energy_shares
            lines.append(
                f"  energy             inertial drag {s['inertial_drag']:.1%}, depth drag {s['depth_drag']:.1%}"
                f" (gravity work supplied {s['gravity_work']:.1%} of the input)"
            )
        if self.percentiles:
            lines.append(f"  Monte Carlo        {self.samples} draws (seed {self.seed}): 5 / 50 / 95 %")
            for name in ("z_max", "t_stop", "peak_deceleration"):
                p = self.percentiles[name]
                lines.append(f"    {name:19s}{p['p5']:.4g} / {p['p50']:.4g} / {p['p95']:.4g} {_UNITS[name]:s}")
        for warning in self.warnings:
            lines.append(f"  warning: {warning}")
        return "\n".join(lines)


def _finite(x):
    x = float(x)
    return x if np.isfinite(x) else None


def _fmt(q: u.Quantity, unit, infinite: str = "never (no stop)") -> str:
    """The value of ``q`` in ``unit``, or the words ``infinite`` says when it is infinite (no number is printed)."""
    v = q.to_value(unit)
    return infinite if not np.isfinite(v) else f"{v:.4g} {unit:s}"


def _number(value: float, infinite: str) -> str:
    return f"{value:.3g}" if np.isfinite(value) else infinite


def _parameters(scene: Scene, model: ModelConstants, gravity=None, constants=None, regolith=None):
    """The DragParameters of the scene (d1s, ks, k/ks and Pi' None when d1 and k are both given), with optional
    arrays replacing gravity, constants or regolith values."""
    g = scene.gravity if gravity is None else gravity
    c = constants or {}
    r = regolith or {}
    if scene.friction is None:  # both d1 and k given
        return DragParameters(scene.d1, scene.k, None, None, None, None)
    drag = drag_parameters(
        model,
        scene.mass,
        scene.diameter,
        g,
        scene.contact_speed,
        r.get("friction", scene.friction),
        r.get("bulk_density", scene.bulk_density),
        r.get("grain_strength", scene.grain_strength),
        **c,
    )
    if scene.d1 is not None:
        drag = drag._replace(d1=np.broadcast_to(scene.d1, np.shape(drag.d1)) if np.ndim(drag.d1) else scene.d1)
    if scene.k is not None:
        drag = drag._replace(k=np.broadcast_to(scene.k, np.shape(drag.k)) if np.ndim(drag.k) else scene.k)
    return drag


def _domain_warnings(scene: Scene, model: ModelConstants, pi_prime, z_max) -> list[str]:
    out = list(scene.notes)
    values = {"contact_speed": scene.contact_speed}
    if pi_prime is not None and np.isfinite(pi_prime):
        values["strength_number"] = pi_prime
    if scene.bulk_density is not None:
        values["density_ratio"] = float(equivalent_density(scene.mass, scene.diameter)) / scene.bulk_density
    labels = {
        "strength_number": ("Pi'", ""),
        "density_ratio": ("rho_p/rho_g", ""),
        "contact_speed": ("contact speed", " m/s"),
    }
    for key, outside in outside_by_quantity(model, **values).items():
        if outside:
            (low, high), (name, unit) = model.domain[key], labels[key]
            out.append(
                f"{name} = {values[key]:.3g}{unit} is far outside the calibrated range {low:g}-{high:g}{unit} "
                f"(Okubo & Katsuragi 2022)"
            )
    if not np.isfinite(z_max):
        out.append("k = 0: the depth drag vanishes and the probe never stops in this model")
        return out
    grain = scene.grain_size
    if grain is not None and z_max < grain:
        out.append(f"z_max = {z_max:.3g} m is below the grain size {grain:.3g} m: the continuum drag law does not hold")
    elif z_max < SEED_DEPTH_CUT:
        out.append(f"z_max = {z_max:.3g} m is below 2 mm, where the seed experiments were not fitted")
    if z_max > scene.diameter:
        out.append(
            f"z_max = {z_max:.3g} m exceeds the probe's contact size {scene.diameter:.3g} m: the probe is buried "
            "and the equivalent-sphere drag is an extrapolation"
        )
    if scene.layer_thickness is not None and z_max > scene.layer_thickness:
        out.append(f"z_max = {z_max:.3g} m exceeds the regolith layer thickness {scene.layer_thickness:.3g} m")
    return out


def predict(scene: Scene, model: ModelConstants, samples: int = 0, seed: int | None = None) -> Prediction:
    """Predict the penetration of ``scene`` with ``model``; with ``samples`` > 0 add Monte Carlo percentiles.

    The Monte Carlo draws the catalogue uncertainties of friction, bulk density and grain strength, the body's
    gravity range, and the model constants C, alpha, R and the d1 factor (normal within their one-sigma spreads,
    truncated positive). ``seed`` makes it repeatable.
    """
    check_draws(samples)
    d1, k, d1s, ks, ratio, pi_prime = _parameters(scene, model)
    result = penetration(scene.mass, d1, k, scene.gravity, scene.contact_speed)
    z_max, t_stop, peak = (float(x) for x in (result.z_max, result.t_stop, result.peak_deceleration))
    froude = float(froude_number(scene.contact_speed, scene.gravity, scene.diameter))
    checked = {"k": k, "froude": froude} | ({"d1": d1} if scene.d1 is None or np.isfinite(scene.d1) else {})
    if result.stops:
        checked |= {"z_max": z_max, "t_stop": t_stop, "peak_deceleration": peak}
    require_finite("prediction", **checked)

    strength = "given d1 and k" if ratio is None else strength_regime(model, pi_prime)
    if scene.d1 is not None or scene.k is not None:
        strength += " (d1/k overridden)" if ratio is not None else ""
    flow = flow_regime(froude)
    method = (
        "no stop (k = 0)"
        if not result.stops
        else "harmonic closed form (d1 = inf)"
        if np.isinf(d1)
        else "closed form (Lambert W)"
    )

    energy, shares = {}, {}
    if result.stops and z_max > 0:
        budget = energy_budget(scene.mass, d1, k, scene.gravity, scene.contact_speed, z_max)
        energy = {name: float(getattr(budget, name)) * u.J for name in budget._fields}
        shares = {name: float(share) for name, share in budget.shares().items()}

    messages = _domain_warnings(scene, model, None if pi_prime is None else float(pi_prime), z_max)
    for message in messages:
        category = AssumedValueWarning if message in scene.notes else DomainWarning
        _warnings.warn(message, category, stacklevel=2)

    table = None
    if samples > 0:
        table = _monte_carlo(scene, model, samples, seed)

    def opt(x, unit):
        return None if x is None else float(x) * unit

    return Prediction(
        scene=scene,
        model=model.name,
        d1=float(d1) * u.m,
        k=float(k) * u.kg / u.s**2,
        d1s=opt(d1s, u.m),
        ks=opt(ks, u.kg / u.s**2),
        k_over_ks=opt(ratio, u.one),
        pi_prime=opt(pi_prime, u.one),
        froude=froude * u.one,
        strength_regime=strength,
        flow_regime=flow,
        method=method,
        z_max=z_max * u.m,
        t_stop=t_stop * u.s,
        peak_deceleration=peak * u.m / u.s**2,
        peak_location="contact" if bool(result.peak_at_contact) else "the stop",
        energy=energy,
        energy_shares=shares,
        warnings=tuple(messages),
        percentiles=table,
        samples=samples,
        seed=seed,
    )


def _monte_carlo(scene: Scene, model: ModelConstants, samples: int, seed: int | None) -> dict[str, dict[str, float]]:
    rng = np.random.default_rng(seed)
    spreads = scene.spreads
    gravity = draw(rng, scene.gravity, spreads.get("gravity"), samples)
    constants = {
        name: draw(rng, getattr(model, name).value, Spread(sigma=getattr(model, name).sigma), samples)
        for name in ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor")
    }
    regolith = {}
    if scene.friction is not None:
        regolith = {
            name: draw(rng, getattr(scene, name), spreads.get(name), samples)
            for name in ("friction", "bulk_density", "grain_strength")
        }
    drag = _parameters(scene, model, gravity=gravity, constants=constants, regolith=regolith)
    d1 = np.broadcast_to(drag.d1, (samples,))
    k = np.broadcast_to(drag.k, (samples,))
    result = penetration(scene.mass, d1, k, gravity, scene.contact_speed)
    return {
        "z_max": percentiles(result.z_max),
        "t_stop": percentiles(result.t_stop),
        "peak_deceleration": percentiles(result.peak_deceleration),
        "d1": percentiles(d1),
        "k": percentiles(k),
    }
