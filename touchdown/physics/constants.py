"""Model constants of the hierarchical drag law, loaded from a TOML file with their spreads and provenance."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, fields, replace
from pathlib import Path

from .._resources import catalog_dir
from ..exceptions import InputError
from .constant import Constant
from .laws import (
    GRAVITY_MODELS,
    BulkStrength,
    DragLaw,
    FroudeAware,
    GravityExponent,
    check_gravity_exponent,
    gravity_law,
    own_fields,
)
from .validation import read_text

__all__ = ["Constant", "ModelConstants", "choose_gravity_model", "load_model", "load_model_with", "read_toml"]

DEFAULT_MODEL = "okubo2022.toml"


@dataclass(frozen=True)
class ModelConstants:
    r"""Constants of :math:`k/k_s = \max(R, C\,\Pi'^{-\alpha})` and :math:`d_1 = f\,d_{1s}` (see docs/model.md), and
    the drag law's gravity scaling and extra terms (``law``, a :class:`~touchdown.physics.laws.DragLaw`).

    ``reference_pressure`` :math:`p_{ref}` defines :math:`\Pi' = (Y_g/p_{ref})/(\rho_p v_0^2/\mathrm{1\,Pa})`.
    ``domain`` holds the ranges of the calibration experiments: ``strength_number``, ``density_ratio``
    (:math:`\rho_p/\rho_g`), ``contact_speed`` [m/s], and ``outside_factor`` (how far outside before a warning).
    """

    strength_coefficient: Constant
    strength_exponent: Constant
    rigid_ratio: Constant
    d1_factor: Constant
    reference_pressure: Constant
    domain: dict
    name: str = ""
    path: str = ""
    law: DragLaw = DragLaw()
    #: sigma of ln k of one record about the law, beyond its measurement (docs/model.md, The law's scatter); its own
    #: sigma is the standard error of that estimate. 0: a model file without it (the law taken as exact).
    depth_drag_scatter: Constant = Constant(0.0, 0.0, "not given: the law taken as exact at a real bed")

    @property
    def gravity_model(self) -> str:
        """The law's name: 'lithostatic' (k proportional to g, the seed's), 'exponent' (k proportional to g^n,
        n < 1), 'bulk-strength' (the lithostatic k plus the scene's bulk pressure on the contact section), or a
        new law's."""
        return self.law.name

    @property
    def label(self) -> str:
        """The model's name, with its gravity scaling when it is not the seed's (e.g. 'okubo2022, k ~ g^0')."""
        return self.law.describe(self.name)

    def with_law(self, law: DragLaw) -> ModelConstants:
        """A copy under another drag law (its gravity scaling and extra terms)."""
        return replace(self, law=law)

    def with_bulk_resistance(self) -> ModelConstants:
        """A copy with the bulk-strength gravity model: the lithostatic k (n = 1) plus the force of the scene's bulk
        pressure p_b on the probe's contact section (docs/model.md, Bulk strength)."""
        return self.with_law(BulkStrength())

    def with_gravity_exponent(self, exponent: float, sigma: float = 0.0) -> ModelConstants:
        """A copy whose depth drag scales as g^exponent (0 <= exponent <= 1; see docs/model.md, Gravity scaling),
        without a bulk resistance."""
        return self.with_law(gravity_law(exponent, sigma))

    def with_values(self, **values: float) -> ModelConstants:
        """A copy with some constants' values replaced (spreads and sources kept), e.g. for Monte Carlo draws."""
        return replace(self, **{key: replace(getattr(self, key), value=float(v)) for key, v in values.items()})

    def values(self) -> dict[str, float]:
        """Constant name -> value (the law's own constants included)."""
        own = {f.name: getattr(self, f.name).value for f in fields(self) if isinstance(getattr(self, f.name), Constant)}
        return own | {name: c.value for name, c in self.law.constants().items()}


def choose_gravity_model(
    constants: ModelConstants, gravity_model: str | None = None, gravity_exponent=None, bulk_strength: bool = False
) -> ModelConstants:
    """``constants`` with the gravity scaling a user chose: by name (one of :data:`GRAVITY_MODELS`), by an exponent
    (``exponent``, or an exponent alone), or by giving a bulk strength (``bulk_strength`` True: the scene has an
    explicit p_b, which only the bulk-strength model uses). None keeps the model file's. An option that the chosen
    model would ignore is an :class:`InputError` naming it."""
    if gravity_model is not None and gravity_model not in GRAVITY_MODELS:
        raise InputError(f"`gravity_model` '{gravity_model}' is not one of {', '.join(GRAVITY_MODELS)}")
    if gravity_model is None and bulk_strength:
        gravity_model = BulkStrength.name
    if bulk_strength and "bulk_strength" not in own_fields(GRAVITY_MODELS[gravity_model]):
        raise InputError(f"`bulk_strength` applies to the bulk-strength gravity model only, not to {gravity_model}")
    if gravity_exponent is not None and gravity_model not in (None, GravityExponent.name):
        raise InputError(f"`gravity_exponent` applies to the exponent gravity model only, not to {gravity_model}")
    if gravity_model == GravityExponent.name and gravity_exponent is None:
        raise InputError("the exponent gravity model needs `gravity_exponent` (0 to 1)")
    if gravity_exponent is not None:
        return constants.with_gravity_exponent(float(gravity_exponent))
    if gravity_model is not None:
        return constants.with_law(GRAVITY_MODELS[gravity_model]())
    return constants


def load_model_with(path: str | Path | ModelConstants | None = None, gravity_model: str | None = None,
                    gravity_exponent=None, bulk_strength=None) -> ModelConstants:
    """The model file's constants (:func:`load_model`; None: the shipped one; or a :class:`ModelConstants` already
    made, e.g. with a drag law of one's own) with the gravity scaling chosen (:func:`choose_gravity_model`);
    ``bulk_strength`` is the scene's explicit p_b if one was given (any value: only whether it was given matters
    here). The one loader of the command line and the Python API."""
    model = path if isinstance(path, ModelConstants) else load_model(path)
    return choose_gravity_model(model, gravity_model, gravity_exponent, bulk_strength is not None)


def read_toml(path: str | Path, what: str) -> dict:
    """The TOML document at ``path``; :class:`InputError` names ``what`` (e.g. 'model file') if it is missing or
    malformed."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{what} {path} does not exist")
    text = read_text(path, what)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{what} {path} is not valid TOML: {exc}") from None


_REQUIRED = ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor", "reference_pressure")


def load_model(path: str | Path | None = None) -> ModelConstants:
    """Read model constants from ``path`` (default: the shipped ``catalogs/models/okubo2022.toml``).

    Raises
    ------
    InputError
        If the file is missing, not TOML, or lacks a constant, or a constant is not a finite positive number.
    """
    source = Path(path) if path is not None else catalog_dir() / "models" / DEFAULT_MODEL
    data = read_toml(source, "model file")
    table = data.get("constants", {})
    constants = {}
    for key in _REQUIRED:
        entry = table.get(key)
        if not isinstance(entry, dict) or "value" not in entry:
            raise InputError(f"model file {source}: constants.{key} is missing (needs a 'value')")
        try:
            value, sigma = float(entry["value"]), float(entry.get("sigma", 0.0))
        except (TypeError, ValueError):
            raise InputError(f"model file {source}: constants.{key} value and sigma must be numbers") from None
        if not (value > 0 and value != float("inf")) or not sigma >= 0:
            raise InputError(f"model file {source}: constants.{key} must be positive and finite, with sigma >= 0")
        if key == "reference_pressure" and entry.get("unit", "Pa") != "Pa":
            raise InputError(f"model file {source}: constants.reference_pressure must be given in Pa")
        constants[key] = Constant(value, sigma, str(entry.get("source", "")))
    domain = dict(data.get("domain", {}))
    domain.setdefault("outside_factor", 10.0)
    entry_scatter = table.get("depth_drag_scatter")
    if entry_scatter is not None:  # optional: without it the law is taken as exact at a real bed
        try:
            value, sigma = float(entry_scatter["value"]), float(entry_scatter.get("sigma", 0.0))
        except (KeyError, TypeError, ValueError):
            raise InputError(f"model file {source}: constants.depth_drag_scatter needs a numeric 'value'") from None
        if not (0.0 <= value < 10.0 and 0.0 <= sigma < 10.0):
            raise InputError(
                f"model file {source}: constants.depth_drag_scatter (sigma of ln k, dimensionless) must be between 0 "
                f"and 10 with sigma >= 0, got {value} +- {sigma}"
            )
        constants["depth_drag_scatter"] = Constant(value, sigma, str(entry_scatter.get("source", "")))
    entry, exponent = table.get("gravity_exponent"), None
    if entry is not None:  # optional: the lithostatic law (n = 1) without it
        try:
            exponent, sigma = float(entry["value"]), float(entry.get("sigma", 0.0))
        except (KeyError, TypeError, ValueError):
            raise InputError(f"model file {source}: constants.gravity_exponent needs a numeric 'value'") from None
        check_gravity_exponent(exponent, sigma, f"model file {source}: constants.gravity_exponent")
        exponent = Constant(exponent, sigma, str(entry.get("source", "")))
    law = _law(source, data.get("model", {}).get("gravity_model"), exponent, table)
    return ModelConstants(
        **constants,
        domain=domain,
        name=str(data.get("model", {}).get("name", source.stem)),
        path=str(source),
        law=law,
    )


def _law(source: Path, gravity_model: str | None, exponent: Constant | None, table: dict) -> DragLaw:
    """The model file's law: its ``model.gravity_model`` (default: lithostatic, or exponent when the file gives
    constants.gravity_exponent), with the gravity exponent only where the law takes one."""
    if gravity_model is None:
        gravity_model = DragLaw.name if exponent is None else GravityExponent.name
    if gravity_model not in GRAVITY_MODELS:
        names = list(GRAVITY_MODELS)
        raise InputError(
            f"model file {source}: model.gravity_model must be {', '.join(names[:-1])} or {names[-1]}, got {gravity_model!r}"
        )
    scaled = exponent is not None and (exponent.value != 1.0 or exponent.sigma != 0.0)
    if gravity_model == GravityExponent.name:
        if exponent is None:
            raise InputError(f"model file {source}: the exponent gravity model needs constants.gravity_exponent (0 to 1)")
        return gravity_law(exponent.value, exponent.sigma, exponent.source)
    if gravity_model == DragLaw.name and scaled:
        raise InputError(
            f"model file {source}: constants.gravity_exponent = {exponent.value} applies to the exponent gravity model, "
            "not to lithostatic (k ~ g): drop one of them"
        )
    if gravity_model == BulkStrength.name and scaled:
        raise InputError(f"model file {source}: the bulk-strength gravity model takes the lithostatic k (gravity exponent 1)")
    if gravity_model == FroudeAware.name:
        if scaled:
            raise InputError(f"model file {source}: the froude gravity model sets k itself (gravity exponent 1)")
        return _froude_law(source, table)
    return GRAVITY_MODELS[gravity_model]()


def _froude_law(source: Path, table: dict) -> FroudeAware:
    """The Froude-aware law, with the model file's constants.froude_d1_rise and froude_k_exponent where it gives
    them (else the law's own, fitted on the discrete-element series)."""
    default = FroudeAware()
    given = {}
    for name, constant in default.constants().items():
        entry = table.get(name)
        if entry is None:
            given[name] = constant
            continue
        try:
            given[name] = Constant(float(entry["value"]), float(entry.get("sigma", 0.0)), str(entry.get("source", "")))
        except (KeyError, TypeError, ValueError):
            raise InputError(f"model file {source}: constants.{name} needs a numeric 'value'") from None
    return FroudeAware(given["froude_d1_rise"], given["froude_k_exponent"])
