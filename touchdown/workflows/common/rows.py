"""One vectorized evaluation of many scenes: the drag parameters, the penetration, the regimes, the energy shares and
the flags that predict, a batch file and a trade table report. Plain SI arrays in (broadcast), plain arrays out.

predict renders its warnings from these flags, a batch file and a trade table write them as columns, so the three
say the same thing of the same scene.
"""

from __future__ import annotations

import numpy as np

from ...exceptions import InputError
from ...kernels import penetration
from ...kernels.energy import energy_budget
from ...kernels.scaling import equivalent_density, froude_number
from ...physics.constants import ModelConstants
from ...physics.drag import QUASI_STATIC_FROUDE, drag_parameters, fractured, outside_by_quantity
from ...physics.laws import MODEL_CASES, same_case

#: z_max below this is not resolved by the seed's experiments (their smallest grains, 2 mm).
SEED_DEPTH_CUT = 2e-3
#: The model cases agree (robust) when z_max, t_stop and the peak deceleration differ by less than this share
#: between them; they differ by more than MODEL_LIMITED_FACTOR, the answer depends on the open question (limited).
ROBUST_RTOL = 0.1
MODEL_LIMITED_FACTOR = 2.0
_CASE_QUANTITIES = ("z_max", "t_stop", "peak_deceleration")
#: The flags of a scene, each True where it holds.
FLAGS = (
    "never_stops",  # k = 0: the depth drag vanishes
    "buried",  # z_max beyond the contact diameter: the equivalent sphere is an extrapolation
    "beyond_layer",  # z_max beyond the regolith layer's thickness (where known)
    "below_grain_size",  # z_max below the smallest grain (where known): the continuum law does not hold
    "below_seed_depth",  # z_max below 2 mm, where the seed's drops were not fitted
    "outside_strength_number",  # Pi', rho_p/rho_g, contact speed, Froude number: more than the model's
    "outside_density_ratio",  # outside_factor beyond the calibration experiments' range
    "outside_contact_speed",
    "outside_froude",
    "outside_domain",  # any of the four
    "extrapolated_froude",  # the Froude number outside the calibrated range at all: the law is extrapolated in Fr
)


def _nan_if_none(value, shape):
    return np.full(shape, np.nan) if value is None else np.broadcast_to(np.asarray(value, float), shape)


#: The scene's values a row evaluation reads, by field name (SI): the probe, gravity and speed (required), the regolith
#: (or the d1 and k overrides), its bulk strength, smallest grain and layer (for the flags).
ROW_FIELDS = ("mass", "diameter", "gravity", "contact_speed", "friction", "bulk_density", "grain_strength",
              "bulk_strength", "d1", "k", "grain_size", "layer_thickness")
_REQUIRED = ROW_FIELDS[:4]


def evaluate_scenes(
    model: ModelConstants,
    scene,
    *,
    constants: dict | None = None,
    stopping_time: bool = True,
    energy: bool = True,
    flags: bool = True,
    cases: bool = False,
) -> dict[str, np.ndarray]:
    """Evaluate scenes: ``scene`` maps field names of :data:`ROW_FIELDS` to SI values or arrays (broadcast together),
    as :meth:`~.scene.Scene.values` gives them; a value that is absent or None is not given.

    The drag parameters come from the regolith (friction, bulk density, grain strength) unless both ``d1`` and
    ``k`` are given; either overrides its own. ``constants`` replaces model constants by name (Monte Carlo draws);
    ``stopping_time=False`` skips t_stop (NaN), ``energy=False`` the energy budget, ``flags=False`` the regimes and
    flags (what a Monte Carlo percentile does not need). ``bulk_strength`` [Pa] is the regolith's bearing pressure
    p_b (NaN where unknown): it acts where the model's law uses it (which then requires it known) and in that
    model case. Returns d1, k, d1s, ks,
    k_over_ks, pi_prime (NaN without a regolith), froude, density_ratio, fracture and quasi_static (bool), z_max,
    t_stop, peak_deceleration, peak_at_contact, stops, every flag of :data:`FLAGS`, and with ``energy`` the budget
    [J] (energy_kinetic, energy_gravity_work, energy_inertial_drag, energy_depth_drag, over the penetration; 0 where
    the probe does not stop) and the share of each in the energy supplied (inertial_drag_share, ...). With ``cases``
    (and a regolith), also z_max, t_stop and peak_deceleration under each law of
    :data:`~touchdown.physics.laws.MODEL_CASES` (``z_max_n0``, ...; NaN in a case where the scene lacks what its law
    needs, the bulk-strength case without p_b; a case is the scene itself when the model is), their
    largest ratio ``model_spread`` and ``model_robustness`` (0 robust, 1 sensitive, 2 limited; see
    :data:`ROBUST_RTOL`). A name outside :data:`ROW_FIELDS`, or a missing probe, gravity or speed, is an
    :class:`InputError`.
    """
    unknown = sorted(set(scene) - set(ROW_FIELDS))
    missing = [name for name in _REQUIRED if scene.get(name) is None]
    if unknown or missing:
        raise InputError("a row evaluation needs " + ", ".join(_REQUIRED) + f" (missing: {', '.join(missing) or 'none'}"
                         f"; not scene fields: {', '.join(unknown) or 'none'})")
    mass, diameter, gravity, contact_speed, friction, bulk_density, grain_strength, bulk_strength, d1, k, grain_size, \
        layer_thickness = (scene.get(name) for name in ROW_FIELDS)
    d1_given, k_given = d1, k
    shape = np.broadcast_shapes(*(np.shape(a) for a in (mass, diameter, gravity, contact_speed)))
    mass, diameter, gravity, contact_speed = (
        np.broadcast_to(np.asarray(a, float), shape) for a in (mass, diameter, gravity, contact_speed)
    )
    if friction is not None and (d1 is None or k is None):
        drag = drag_parameters(
            model, mass, diameter, gravity, contact_speed, friction, bulk_density, grain_strength, **(constants or {})
        )
        d1s, ks, ratio, pi_prime = (np.broadcast_to(a, shape) for a in drag[2:])
        d1 = np.broadcast_to(drag.d1 if d1 is None else d1, shape)
        k = np.broadcast_to(drag.k if k is None else k, shape)
    else:
        if d1 is None or k is None:
            raise InputError("give the regolith (`friction`, `bulk_density`, `grain_strength`) or both `d1` and `k`")
        d1s = ks = ratio = pi_prime = np.full(shape, np.nan)
        d1, k = np.broadcast_to(np.asarray(d1, float), shape), np.broadcast_to(np.asarray(k, float), shape)
    scene = {"mass": mass, "diameter": diameter, "gravity": gravity, "contact_speed": contact_speed}  # broadcast
    if bulk_strength is not None:
        scene["bulk_strength"] = np.broadcast_to(np.asarray(bulk_strength, float), shape)
    terms = model.law.terms(scene)
    result = penetration(mass, d1, k, gravity, contact_speed, stopping_time=stopping_time, **terms)
    stops = result.stops
    energies = {}
    if energy:
        budget = energy_budget(mass, d1, k, gravity, contact_speed, np.where(stops, result.z_max, 0.0), **terms)
        energies = {f"energy_{name}": getattr(budget, name) for name in budget._fields}
        energies |= {f"{name}_share": share for name, share in budget.shares().items()}
    out = {
        "d1": d1,
        "k": k,
        "d1s": d1s,
        "ks": ks,
        "k_over_ks": ratio,
        "pi_prime": pi_prime,
        "z_max": result.z_max,
        "t_stop": result.t_stop,
        "peak_deceleration": result.peak_deceleration,
        "peak_at_contact": result.peak_at_contact,
        "stops": stops,
        **energies,
    }
    if flags:
        out |= _flags(model, out, diameter, gravity, contact_speed, mass, bulk_density, grain_size, layer_thickness)
    if cases and friction is not None and d1_given is None and k_given is None:
        regolith = {"friction": friction, "bulk_density": bulk_density, "grain_strength": grain_strength}
        out |= _model_cases(model, out, scene, regolith, constants or {}, stopping_time)
    return out


def _model_cases(model, out, scene: dict, regolith: dict, constants: dict, stopping_time: bool) -> dict:
    """z_max, t_stop and peak deceleration under each law of :data:`~touchdown.physics.laws.MODEL_CASES`, and how they
    agree: the largest ratio between any two cases that have a value (a case has none where the scene lacks what its
    law needs, the bulk-strength case without p_b)."""
    cases = {}
    shape = out["z_max"].shape
    shared = {name: value for name, value in constants.items() if name not in model.law.constants()}
    for case in MODEL_CASES:
        if same_case(model.law, case):
            cases[case.case] = {q: out[q] for q in _CASE_QUANTITIES}  # the scene's own model
            continue
        known = np.broadcast_to(case.available(scene), shape)
        if not np.any(known):
            cases[case.case] = {q: np.full(shape, np.nan) for q in _CASE_QUANTITIES}
            continue
        drag = drag_parameters(model.with_law(case), **scene_inputs(scene), **regolith, **shared)
        kernel_inputs = (scene["mass"], drag.d1, drag.k, scene["gravity"], scene["contact_speed"])
        result = penetration(*kernel_inputs, stopping_time=stopping_time, **case.terms(scene, partial=True))
        cases[case.case] = {q: np.where(known, getattr(result, q), np.nan) for q in _CASE_QUANTITIES}
    values = {f"{q}_{name}": case[q] for name, case in cases.items() for q in _CASE_QUANTITIES}
    compared = [q for q in _CASE_QUANTITIES if stopping_time or q != "t_stop"]
    names = list(cases)
    ratios = []
    with np.errstate(divide="ignore", invalid="ignore"):
        for i, first in enumerate(names):
            for second in names[i + 1 :]:
                for q in compared:
                    r = cases[first][q] / cases[second][q]
                    ratios.append(np.maximum(r, 1 / r))
    spread = np.nanmax(np.stack([np.ones(shape), *ratios]), axis=0)  # a case that does not move: 1
    robustness = np.where(spread <= 1 + ROBUST_RTOL, 0, np.where(spread <= MODEL_LIMITED_FACTOR, 1, 2))
    return values | {"model_spread": spread, "model_robustness": robustness}


def scene_inputs(scene: dict) -> dict:
    """The probe, gravity and speed of a scene mapping, as :func:`~touchdown.physics.drag.drag_parameters` takes them."""
    return {name: scene[name] for name in ("mass", "diameter", "gravity", "contact_speed")}


def _flags(model, out, diameter, gravity, contact_speed, mass, bulk_density, grain_size, layer_thickness) -> dict:
    """Regimes and :data:`FLAGS` of evaluated scenes ``out``."""
    shape, z_max, stops, pi_prime = out["z_max"].shape, out["z_max"], out["stops"], out["pi_prime"]
    froude = froude_number(contact_speed, gravity, diameter)
    density_ratio = equivalent_density(mass, diameter) / _nan_if_none(bulk_density, shape)
    outside = outside_by_quantity(
        model, strength_number=pi_prime, density_ratio=density_ratio, contact_speed=contact_speed, froude=froude
    )
    strength_outside = outside["strength_number"] & np.isfinite(pi_prime)
    extrapolated = outside_by_quantity(model, factor=1.0, froude=froude)["froude"]
    return {
        "froude": froude,
        "density_ratio": density_ratio,
        "fracture": fractured(model, pi_prime),
        "quasi_static": froude < QUASI_STATIC_FROUDE,
        "never_stops": ~stops,
        "buried": stops & (z_max > diameter),
        "beyond_layer": stops & (z_max > _nan_if_none(layer_thickness, shape)),  # NaN (unknown) compares False
        "below_grain_size": stops & (z_max < _nan_if_none(grain_size, shape)),
        "below_seed_depth": stops & (z_max < SEED_DEPTH_CUT),
        "outside_strength_number": strength_outside,
        "outside_density_ratio": outside["density_ratio"],
        "outside_contact_speed": outside["contact_speed"],
        "outside_froude": outside["froude"],
        "outside_domain": strength_outside | outside["density_ratio"] | outside["contact_speed"] | outside["froude"],
        "extrapolated_froude": extrapolated,
    }
