"""Model constants of the hierarchical drag law, loaded from a TOML file with their spreads and provenance."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, fields, replace
from pathlib import Path

from .._resources import catalog_dir
from ..exceptions import InputError
from .validation import read_text

DEFAULT_MODEL = "okubo2022.toml"


@dataclass(frozen=True)
class Constant:
    """One model constant: value, one-sigma spread, and where it comes from."""

    value: float
    sigma: float = 0.0
    source: str = ""


@dataclass(frozen=True)
class ModelConstants:
    r"""Constants of :math:`k/k_s = \max(R, C\,\Pi'^{-\alpha})` and :math:`d_1 = f\,d_{1s}` (see docs/model.md).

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
    gravity_exponent: Constant = Constant(1.0, 0.0, "the seed's law: k proportional to g (lithostatic)")
    bulk_resistance: bool = False
    #: sigma of ln k of one record about the law, beyond its measurement (docs/model.md, The law's scatter); its own
    #: sigma is the standard error of that estimate. 0: a model file without it (the law taken as exact).
    depth_drag_scatter: Constant = Constant(0.0, 0.0, "not given: the law taken as exact at a real bed")

    @property
    def gravity_model(self) -> str:
        """'lithostatic' (k proportional to g, the seed's), 'exponent' (k proportional to g^n, n < 1) or
        'bulk-strength' (the lithostatic k plus the scene's bulk pressure on the contact section)."""
        if self.bulk_resistance:
            return "bulk-strength"
        return "lithostatic" if self.gravity_exponent.value == 1.0 and self.gravity_exponent.sigma == 0 else "exponent"

    @property
    def label(self) -> str:
        """The model's name, with its gravity scaling when it is not the seed's (e.g. 'okubo2022, k ~ g^0')."""
        n = self.gravity_exponent
        if self.gravity_model == "lithostatic":
            return self.name
        if self.gravity_model == "bulk-strength":
            return f"{self.name} + bulk strength"
        return f"{self.name}, k ~ g^{n.value:g}" + (f" (+- {n.sigma:g})" if n.sigma else "")

    def with_bulk_resistance(self) -> ModelConstants:
        """A copy with the bulk-strength gravity model: the lithostatic k (n = 1) plus the force of the scene's bulk
        pressure p_b on the probe's contact section (docs/model.md, Bulk strength)."""
        return replace(self.with_gravity_exponent(1.0), bulk_resistance=True)

    def with_gravity_exponent(self, exponent: float, sigma: float = 0.0) -> ModelConstants:
        """A copy whose depth drag scales as g^exponent (0 <= exponent <= 1; see docs/model.md, Gravity scaling),
        without a bulk resistance."""
        check_gravity_exponent(exponent, sigma, "`gravity_exponent`")
        source = "k proportional to g" if exponent == 1 and sigma == 0 else f"k proportional to g^{exponent:g}"
        exponent = Constant(float(exponent), float(sigma), source + " (chosen)")
        return replace(self, gravity_exponent=exponent, bulk_resistance=False)

    def with_values(self, **values: float) -> ModelConstants:
        """A copy with some constants' values replaced (spreads and sources kept), e.g. for Monte Carlo draws."""
        return replace(self, **{key: replace(getattr(self, key), value=float(v)) for key, v in values.items()})

    def values(self) -> dict[str, float]:
        """Constant name -> value."""
        return {
            f.name: getattr(self, f.name).value for f in fields(self) if isinstance(getattr(self, f.name), Constant)
        }


#: The gravity scalings of the depth drag a model can take (docs/model.md, Gravity scaling).
GRAVITY_MODELS = ("lithostatic", "exponent", "bulk-strength")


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
        gravity_model = "bulk-strength"
    if bulk_strength and gravity_model != "bulk-strength":
        raise InputError(f"`bulk_strength` applies to the bulk-strength gravity model only, not to {gravity_model}")
    if gravity_exponent is not None and gravity_model not in (None, "exponent"):
        raise InputError(f"`gravity_exponent` applies to the exponent gravity model only, not to {gravity_model}")
    if gravity_model == "lithostatic":
        return constants.with_gravity_exponent(1.0)
    if gravity_model == "bulk-strength":
        return constants.with_bulk_resistance()
    if gravity_model == "exponent" and gravity_exponent is None:
        raise InputError("the exponent gravity model needs `gravity_exponent` (0 to 1)")
    if gravity_exponent is not None:
        return constants.with_gravity_exponent(float(gravity_exponent))
    return constants


def load_model_with(path: str | Path | None = None, gravity_model: str | None = None, gravity_exponent=None,
                    bulk_strength=None) -> ModelConstants:
    """The model file's constants (:func:`load_model`; None: the shipped one) with the gravity scaling chosen
    (:func:`choose_gravity_model`); ``bulk_strength`` is the scene's explicit p_b if one was given (any value: only
    whether it was given matters here). The one loader of the command line and the Python API."""
    return choose_gravity_model(load_model(path), gravity_model, gravity_exponent, bulk_strength is not None)


def check_gravity_exponent(exponent: float, sigma: float, where: str) -> None:
    """:class:`InputError` unless 0 <= exponent <= 1 and sigma >= 0 (both finite)."""
    if not (0.0 <= exponent <= 1.0) or not (0.0 <= sigma < float("inf")):
        raise InputError(f"{where}: the gravity exponent must be between 0 and 1 with sigma >= 0, got {exponent} +- {sigma}")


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
    entry = table.get("gravity_exponent")
    if entry is not None:  # optional: the lithostatic law (n = 1) without it
        try:
            exponent, sigma = float(entry["value"]), float(entry.get("sigma", 0.0))
        except (KeyError, TypeError, ValueError):
            raise InputError(f"model file {source}: constants.gravity_exponent needs a numeric 'value'") from None
        check_gravity_exponent(exponent, sigma, f"model file {source}: constants.gravity_exponent")
        constants["gravity_exponent"] = Constant(exponent, sigma, str(entry.get("source", "")))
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
    gravity_model = data.get("model", {}).get("gravity_model", "lithostatic" if entry is None else "exponent")
    if gravity_model not in ("lithostatic", "exponent", "bulk-strength"):
        raise InputError(
            f"model file {source}: model.gravity_model must be lithostatic, exponent or bulk-strength, got {gravity_model!r}"
        )
    bulk = gravity_model == "bulk-strength"
    exponent = constants.get("gravity_exponent")
    if gravity_model == "exponent" and exponent is None:
        raise InputError(f"model file {source}: the exponent gravity model needs constants.gravity_exponent (0 to 1)")
    if gravity_model == "lithostatic" and exponent is not None and (exponent.value != 1.0 or exponent.sigma != 0.0):
        raise InputError(
            f"model file {source}: constants.gravity_exponent = {exponent.value} applies to the exponent gravity model, "
            "not to lithostatic (k ~ g): drop one of them"
        )
    if bulk and exponent is not None and (exponent.value != 1.0 or exponent.sigma != 0.0):
        raise InputError(f"model file {source}: the bulk-strength gravity model takes the lithostatic k (gravity exponent 1)")
    return ModelConstants(
        **constants,
        domain=domain,
        name=str(data.get("model", {}).get("name", source.stem)),
        path=str(source),
        bulk_resistance=bulk,
    )
