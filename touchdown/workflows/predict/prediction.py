"""Forward prediction of one touchdown: the law on the scene (drag parameters, penetration, regimes, energy budget, model
cases), its warnings, the rebound and the oblique contact, and the Monte Carlo; the result types are in
:mod:`~touchdown.workflows.predict.result`."""

from __future__ import annotations

import warnings as _warnings_module
from dataclasses import replace

import astropy.units as u
import numpy as np

from ...exceptions import AssumedValueWarning, DomainWarning, InputError
from ...physics.constants import ModelConstants
from ...physics.rebound import MAX_DRAWN_RESTITUTION, NO_REBOUND, Restitution
from ...physics.validation import require_finite
from ..common.hops import hop_sequence, sampled_hops
from ..common.montecarlo import check_draws, draw, percentiles, scene_draws
from ..common.oblique import HEAD_ON, Incidence, oblique_contact, require_friction, sampled_contacts
from ..common.resolve import REGOLITH_VALUES, Spread
from ..common.rows import evaluate_scenes
from ..common.scene import Scene
from .result import _UNITS, CASE_LABELS, ROBUSTNESS, Prediction


def _evaluate(
    scene: Scene, model: ModelConstants, *, constants=None, energy=True, flags=True, cases=False, **draws
) -> dict[str, np.ndarray]:
    """:func:`~touchdown.workflows.common.rows.evaluate_scenes` of the scene; ``draws`` replace its gravity or
    regolith values, and ``constants`` the model constants, with arrays of Monte Carlo draws."""
    return evaluate_scenes(model, scene.values() | draws, constants=constants, energy=energy, flags=flags, cases=cases)


#: The flags that say the scene leaves the law's calibrated domain (kept on the prediction for ``--fidelity auto``).
OUTSIDE_FLAGS = ("outside_strength_number", "outside_density_ratio", "outside_contact_speed", "outside_froude",
                 "extrapolated_froude")

_DOMAIN_LABELS = {
    "strength_number": ("Pi'", "", "pi_prime"),
    "density_ratio": ("rho_p/rho_g", "", "density_ratio"),
    "contact_speed": ("contact speed", " m/s", None),
    "froude": ("Froude number v0^2/(g D_p)", "", "froude"),
}


def _warnings(scene: Scene, model: ModelConstants, row: dict) -> list[str]:
    """The scene's notes and the warnings its flags raise (:data:`~touchdown.workflows.common.rows.FLAGS`)."""
    out = list(scene.notes)
    domain, source = model.law.domain(model.domain), model.law.calibrated_on
    for key, (name, unit, column) in _DOMAIN_LABELS.items():
        if row[f"outside_{key}"]:
            low, high = domain[key]
            value = float(row[column]) if column else scene.contact_speed
            out.append(f"{name} = {value:.3g}{unit} is far outside the calibrated range {low:g}-{high:g}{unit} ({source})")
    if row["extrapolated_froude"] and not row["outside_froude"]:
        low, high = domain["froude"]
        out.append(
            f"Froude number v0^2/(g D_p) = {float(row['froude']):.3g} is outside the calibrated range {low:g}-{high:g} "
            f"({source}): the law is extrapolated in Fr, where its d1 and k/g are not known to hold"
        )
    z_max = float(row["z_max"])
    if row["never_stops"]:
        out.append("k = 0: the depth drag vanishes and the probe never stops in this model")
        return out
    if row["below_grain_size"]:
        out.append(
            f"z_max = {z_max:.3g} m is below the grain size {scene.grain_size:.3g} m: the continuum drag law does "
            "not hold"
        )
    elif row["below_seed_depth"]:
        out.append(f"z_max = {z_max:.3g} m is below 2 mm, where the seed experiments were not fitted")
    if row["buried"]:
        out.append(
            f"z_max = {z_max:.3g} m exceeds the probe's contact size {scene.diameter:.3g} m: the probe is buried "
            "and the equivalent-sphere drag is an extrapolation"
        )
    if row["beyond_layer"]:
        out.append(f"z_max = {z_max:.3g} m exceeds the regolith layer thickness {scene.layer_thickness:.3g} m")
    if "model_robustness" in row and int(row["model_robustness"]) == 2:
        depths = [
            f"{float(row[f'z_max_{name}']):.3g} m with {label}"
            for name, label in CASE_LABELS.items()
            if not np.isnan(row[f"z_max_{name}"])
        ]
        out.append(
            f"model-limited: z_max is {', '.join(depths)} (z_max, t_stop and the peak deceleration differ by up to a "
            f"factor {float(row['model_spread']):.3g}); the low-gravity evidence is split (Sunday et al. 2022 support "
            "k ~ g, Murdoch et al. 2017 k independent of g, touchdown's discrete-element series a k/g that falls "
            "beyond Fr 50, and real touchdowns a strength that gravity does not load: touchdown catalog list "
            "evidence, dem_series)"
        )
    return out


def predict(
    scene: Scene,
    model: ModelConstants,
    samples: int = 0,
    seed: int | None = None,
    until: float | None = None,
    restitution: Restitution = NO_REBOUND,
    incidence: Incidence = HEAD_ON,
) -> Prediction:
    """Predict the penetration of ``scene`` with ``model``; with ``samples`` > 0 add Monte Carlo percentiles.

    The Monte Carlo draws the catalogue uncertainties of friction, bulk density and grain strength, the body's
    gravity range, and the model constants C, alpha, R and the d1 factor (normal within their one-sigma spreads,
    truncated positive). ``seed`` makes it repeatable. ``until`` [s since contact] adds the state at that time
    (:meth:`Prediction.state_at`): where a contact was cut before the stop, the state to compare with what was seen.
    ``restitution`` (a :class:`~touchdown.physics.rebound.Restitution` above 0) adds the rebound and the contacts
    after it (:func:`~touchdown.workflows.common.hops.hop_sequence`; with ``samples``, e_n drawn within its spread
    too: the escape probability and the settle time's percentiles). The default, no rebound, is the seed's law.
    ``incidence`` (an :class:`~touchdown.workflows.common.oblique.Incidence` other than head-on on level ground)
    makes the contact oblique: the law takes its normal part (the result's ``scene``) and ``result.contact`` the
    part along the surface, contact by contact (docs/model.md, Contacts at an angle).
    """
    check_draws(samples, seed)
    if until is not None and not until >= 0:  # checked before any work
        raise InputError(f"`until` must be a time since contact >= 0, got {until:g} s")
    asked, scene = scene, incidence.normal_scene(scene)
    if not incidence.head_on:
        require_friction(asked)
    row = {name: value[()] for name, value in _evaluate(scene, model, cases=True).items()}  # 0-d arrays to scalars
    d1, k, z_max, t_stop, peak = (float(row[n]) for n in ("d1", "k", "z_max", "t_stop", "peak_deceleration"))
    froude, stops = float(row["froude"]), bool(row["stops"])
    checked = {"k": k, "froude": froude} | ({"d1": d1} if scene.d1 is None or np.isfinite(scene.d1) else {})
    if stops:
        checked |= {"z_max": z_max, "t_stop": t_stop, "peak_deceleration": peak}
    require_finite("prediction", **checked)

    given = scene.friction is None  # both d1 and k given: no regolith, no rigid-grain values
    strength = "given d1 and k" if given else ("fracture" if row["fracture"] else "rigid")
    if not given and (scene.d1 is not None or scene.k is not None):
        strength += " (d1/k overridden)"
    method = (
        "no stop (k = 0)"
        if not stops
        else "harmonic closed form (d1 = inf)"
        if np.isinf(d1)
        else model.law.method
    )

    energy, shares = {}, {}
    if stops and z_max > 0:
        resisted = model.law.resisting
        energy = {name: float(row[f"energy_{name}"]) * u.J for name in ("kinetic", "gravity_work", *resisted)}
        shares = {name: float(row[f"{name}_share"]) for name in (*resisted, "gravity_work", "kinetic")}

    model_cases = robustness = None
    if "model_spread" in row:
        units = {"z_max": u.m, "t_stop": u.s, "peak_deceleration": u.m / u.s**2}
        model_cases = {
            name: {q: float(row[f"{q}_{name}"]) * unit for q, unit in units.items()}
            for name in CASE_LABELS
            if not np.isnan(row[f"z_max_{name}"])  # NaN: the bulk-strength case without a bulk strength
        }
        robustness = ROBUSTNESS[int(row["model_robustness"])]
    messages = _warnings(scene, model, row)
    hops = hop_sequence(scene, model, restitution) if restitution.rebounds else None
    if hops is not None:
        messages += list(hops.notes)
    contact = None
    if not incidence.head_on:
        sequence = ((hops.contact_speeds, hops.depths, hops.contact_times, hops.exit_speeds, hops.hop_times, hops.d1)
                    if hops is not None else ([scene.contact_speed], [z_max], [t_stop], [], [], [d1]))
        contact = oblique_contact(asked, incidence, *sequence)
        messages += list(contact.notes)
        if hops is not None and samples > 0:
            messages.append("an oblique contact: the rebound's escape probability counts the normal exit only (a "
                            "lower bound); the part along the surface gives it on the whole speed")
    for message in messages:
        category = AssumedValueWarning if message in scene.notes else DomainWarning
        _warnings_module.warn(message, category, stacklevel=2)

    table = rebound = None
    if samples > 0:
        oblique = None if contact is None else (asked, incidence)
        table, rebound, along = _monte_carlo(scene, model, samples, seed, restitution if hops is not None else None,
                                             oblique)
        contact = contact if along is None else replace(contact, percentiles=along)

    def opt(name, unit):
        return None if given else float(row[name]) * unit

    result = Prediction(
        scene=scene,
        model=model.label,
        d1=d1 * u.m,
        k=k * u.kg / u.s**2,
        d1s=opt("d1s", u.m),
        ks=opt("ks", u.kg / u.s**2),
        k_over_ks=opt("k_over_ks", u.one),
        pi_prime=opt("pi_prime", u.one),
        froude=froude * u.one,
        strength_regime=strength,
        flow_regime="quasi-static" if row["quasi_static"] else "inertial",
        method=method,
        z_max=z_max * u.m,
        t_stop=t_stop * u.s,
        peak_deceleration=peak * u.m / u.s**2,
        peak_location="contact" if bool(row["peak_at_contact"]) else "the stop",
        energy=energy,
        energy_shares=shares,
        warnings=tuple(messages),
        percentiles=table,
        samples=samples,
        seed=seed,
        model_cases=model_cases,
        model_robustness=robustness,
        law=model.law,
        hops=hops,
        rebound_percentiles=rebound,
        outside=tuple(name for name in OUTSIDE_FLAGS if bool(row[name])),
        contact=contact,
    )
    return result if until is None else replace(result, until=result.state_at(float(until)))


def _monte_carlo(scene: Scene, model: ModelConstants, samples: int, seed: int | None, restitution=None, oblique=None):
    """Percentiles of the drawn scenes (and, with a ``restitution``, of their rebounds: e_n drawn last; with
    ``oblique``, the scene asked for and its incidence, of the part along the surface over the same draws)."""
    rng = np.random.default_rng(seed)
    inputs = (*(REGOLITH_VALUES if scene.friction is not None else ()), "gravity")
    drawn = scene_draws(rng, scene.values(), scene.spreads, model, samples, inputs=inputs)
    draws = {name: drawn.pop(name) for name in inputs}
    constants = drawn
    rows = _evaluate(scene, model, constants=constants, energy=False, flags=False, **draws)
    table = {name: {level: value * _UNITS[name] for level, value in percentiles(np.asarray(rows[name])).items()}
             for name in ("z_max", "t_stop", "peak_deceleration", "d1", "k")}
    e = rebound = None
    if restitution is not None:
        spread = Spread(sigma=restitution.sigma) if restitution.sigma > 0 else None
        e = np.clip(draw(rng, restitution.value, spread, samples, positive=False), 0.0, MAX_DRAWN_RESTITUTION)  # last
        hops = sampled_hops(scene, model, e, draws, constants)
        rebound = {name: percentiles(hops[name]) for name in ("first_exit_speed", "settle_time", "contacts")}
        rebound["escape_probability"] = float(np.mean(hops["escapes"]))  # settle_time's: of the draws that stay
    along = None if oblique is None else sampled_contacts(*oblique, model, draws, constants, rows, e)
    return table, rebound, along
