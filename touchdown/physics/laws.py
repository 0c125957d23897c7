r"""The drag law's gravity scaling and extra terms as objects: one small frozen class per law.

A law says what it changes in the seed's equation of motion :math:`m\ddot z = mg - m\dot z^2/d_1 - kz` at a scene's
gravity (docs/model.md, Gravity scaling and Bulk strength):

- :meth:`DragLaw.rigid_drag` scales the rigid-grain :math:`d_{1s}` and :math:`k_s` of the seed's scaling to the
  scene (the lithostatic law leaves them, the exponent law multiplies :math:`k_s` by :math:`(g/g_{lab})^{n-1}`);
- :meth:`DragLaw.terms` gives the kernel's extra terms by keyword (the bulk resistance ``bulk=Bulk(p_b, D)``), with
  the one check of what the scene must supply and its one message;
- :meth:`DragLaw.constants` lists its own uncertain constants, which every Monte Carlo draws by name;
- ``name`` is its ``--gravity-model``, :attr:`DragLaw.case` its key among the model cases (column suffixes such as
  ``z_max_n0``), :attr:`DragLaw.case_label` the words a report uses.

A new law is one subclass (and, if it adds a force, its kernel term); nothing in the jobs names a law. The jobs ask the
model's law, and :data:`MODEL_CASES` lists the laws a prediction is compared under.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..exceptions import InputError
from ..kernels.scaling import Bulk, froude_number
from .constant import Constant

#: The gravity of the seed's drops [m/s2] (Table 2), at which the depth drag is calibrated.
LAB_GRAVITY = 9.8


def check_gravity_exponent(exponent: float, sigma: float, where: str) -> None:
    """:class:`InputError` unless 0 <= exponent <= 1 and sigma >= 0 (both finite)."""
    if not (0.0 <= exponent <= 1.0) or not (0.0 <= sigma < float("inf")):
        raise InputError(f"{where}: the gravity exponent must be between 0 and 1 with sigma >= 0, got {exponent} +- {sigma}")


@dataclass(frozen=True)
class DragLaw:
    """The seed's law, k proportional to g (lithostatic), and the base of every other law: a law overrides only what
    it changes."""

    #: The law's name in a model file and in ``--gravity-model``.
    name: ClassVar[str] = "lithostatic"
    #: Scene fields the law's extra terms read (a batch file must have these columns; those not in
    #: :data:`SEED_FIELDS` are the law's own, which no other law takes).
    needs: ClassVar[tuple[str, ...]] = ()
    #: How the kernel solves the law (a report's "method" line, where the probe stops and d1 is finite).
    method: ClassVar[str] = "closed form (Lambert W)"
    #: The forces whose work the energy budget reports (:class:`~touchdown.kernels.energy.EnergyBudget` fields).
    resisting: ClassVar[tuple[str, ...]] = ("inertial_drag", "depth_drag")

    @property
    def case(self) -> str:
        """Its key among the model cases (and the suffix of their columns, e.g. ``z_max_lithostatic``)."""
        return self.name

    @property
    def case_label(self) -> str:
        """What the law assumes, in a report's words."""
        return "k ~ g"

    def describe(self, model_name: str) -> str:
        """The model's label under this law (the model's name alone for the seed's)."""
        return model_name

    def constants(self) -> dict[str, Constant]:
        """The law's own uncertain constants by name (each Monte Carlo draws those with a sigma, last of all)."""
        return {}

    def clip(self, name: str, draws: np.ndarray) -> np.ndarray:
        """Monte Carlo draws of the constant ``name`` held to the range where the law is defined."""
        return draws

    def rigid_drag(self, d1s, ks, scene: Mapping[str, object], values: Mapping[str, object] | None = None):
        """(d1s, ks) of the seed's rigid-grain scaling (k_s proportional to the scene's gravity) as this law has
        them in ``scene`` (SI floats or arrays by field name: ``gravity``, ``contact_speed``, ``diameter``, ...);
        ``values`` may replace the law's constants by name (e.g. Monte Carlo draws). The seed's law returns them
        unchanged, to the last bit."""
        return d1s, ks

    def terms(self, scene: Mapping[str, object], partial: bool = False) -> dict[str, object]:
        """The kernel's extra terms for ``scene`` (SI floats or arrays by field name), as keyword arguments of
        :func:`touchdown.kernels.penetration` and the other kernels: {} for the seed's law. ``partial`` fills what
        the scene lacks with a neutral value (mask the result with :meth:`available`) instead of raising."""
        return {}

    def available(self, scene: Mapping[str, object]):
        """True where the scene supplies what the law needs (bool, or an array of bool)."""
        return True

    def check(self, scene: Mapping[str, object]) -> None:
        """:class:`InputError` naming what the scene lacks for this law; nothing for the seed's."""

    #: The experiments the law's calibrated domain comes from, as a warning names them.
    calibrated_on: ClassVar[str] = "Okubo & Katsuragi 2022"

    def domain(self, domain: Mapping[str, object]) -> dict[str, object]:
        """The calibrated domain under this law, from the model file's ``[domain]`` (the seed's experiments): the
        ranges a scene is warned outside of. The seed's law: the file's, unchanged."""
        return dict(domain)


Lithostatic = DragLaw


@dataclass(frozen=True)
class GravityExponent(DragLaw):
    r""":math:`k \propto g^n` with :math:`0 \le n \le 1`: :math:`k_s(g) = k_s(g_{lab})\,(g/g_{lab})^n`, that is the
    seed's :math:`k_s` times :math:`(g/g_{lab})^{n-1}` (g_lab = 9.8 m/s2, the seed's drops). n = 0 makes the depth
    drag independent of g; n = 1 is the seed's law. docs/model.md, Gravity scaling."""

    exponent: Constant = Constant(0.0, 0.0, "k independent of g")
    name: ClassVar[str] = "exponent"

    def __post_init__(self):
        check_gravity_exponent(self.exponent.value, self.exponent.sigma, "`gravity_exponent`")

    @property
    def case(self) -> str:
        return f"n{self.exponent.value:g}"

    @property
    def case_label(self) -> str:
        n = self.exponent.value
        return "k independent of g" if n == 0 else f"k ~ g^{n:g}"

    def describe(self, model_name: str) -> str:
        n = self.exponent
        return f"{model_name}, k ~ g^{n.value:g}" + (f" (+- {n.sigma:g})" if n.sigma else "")

    def constants(self) -> dict[str, Constant]:
        return {"gravity_exponent": self.exponent}

    def clip(self, name: str, draws: np.ndarray) -> np.ndarray:
        return np.clip(draws, 0.0, 1.0)

    def rigid_drag(self, d1s, ks, scene: Mapping[str, object], values: Mapping[str, object] | None = None):
        n = (values or {}).get("gravity_exponent", self.exponent.value)
        if np.all(np.asarray(n) == 1.0):
            return d1s, ks
        return d1s, ks * (np.asarray(scene["gravity"], float) / LAB_GRAVITY) ** (np.asarray(n, float) - 1.0)


@dataclass(frozen=True)
class BulkStrength(DragLaw):
    r"""The lithostatic law plus the force of the regolith's bulk (bearing) pressure :math:`p_b` on the probe's
    contact section, :math:`F_b = p_b \pi (D z - z^2)` to :math:`z = D/2` and :math:`p_b \pi D^2/4` beyond, which
    does not scale with g (docs/model.md, Bulk strength)."""

    name: ClassVar[str] = "bulk-strength"
    needs: ClassVar[tuple[str, ...]] = ("bulk_strength", "diameter")
    method: ClassVar[str] = "closed form in two phases (bulk strength)"
    resisting: ClassVar[tuple[str, ...]] = ("inertial_drag", "depth_drag", "bulk_resistance")

    @property
    def case(self) -> str:
        return "bulk_strength"

    @property
    def case_label(self) -> str:
        return "k ~ g plus bulk strength"

    def describe(self, model_name: str) -> str:
        return f"{model_name} + bulk strength"

    def available(self, scene: Mapping[str, object]):
        p_b = scene.get("bulk_strength")
        return False if p_b is None else ~np.isnan(np.asarray(p_b, float))

    def check(self, scene: Mapping[str, object]) -> None:
        if not np.all(self.available(scene)):
            raise InputError(
                "the bulk-strength gravity model needs the regolith's `bulk_strength` (p_b): the catalogue has none "
                "for this regolith; give it"
            )

    def terms(self, scene: Mapping[str, object], partial: bool = False) -> dict[str, object]:
        if partial:
            known = self.available(scene)
            p_b = np.where(known, np.asarray(scene.get("bulk_strength", np.nan), float), 0.0) if np.any(known) else 0.0
        else:
            self.check(scene)
            p_b = scene["bulk_strength"]
        return {"bulk": Bulk(p_b, scene["diameter"])}


#: The upper edge of the Froude numbers the seed's law was calibrated on (its drops at 9.8 m/s2 with the 12.7 mm
#: sphere, Table 2: 0.98-50.2); the Froude-aware law is the seed's below it.
SEED_FROUDE_MAX = 50.2
SEED_FROUDE_MIN = 0.984
#: The largest Froude number of touchdown's discrete-element gravity series (catalogs/experiments/
#: dem_gravity_series.ecsv; tests/test_froude_law.py holds the two the same): the Froude-aware law's calibrated range.
SERIES_FROUDE_MAX = 1000.0


def froude_factors(froude, d1_rise, k_exponent, knee=SEED_FROUDE_MAX):
    r"""The factors by which the Froude-aware law multiplies the seed's d1 and k at Froude number ``froude``.

    .. math::

        \Phi_d = \frac{1 + a}{1 + a \sqrt{Fr_c / Fr}}, \qquad \Phi_k = (Fr / Fr_c)^{-\beta}
        \qquad (Fr > Fr_c;\ \text{both 1 for } Fr \le Fr_c)

    Parameters
    ----------
    froude : float or ndarray
        Fr = v0^2 / (g D_p), >= 0 (inf: the microgravity limit, Phi_d = 1 + a, Phi_k = 0).
    d1_rise : float or ndarray
        a >= 0: d1 grows to (1 + a) times the seed's as Fr -> inf (the inertial drag coefficient falls to a finite
        microgravity value, the gravity part of it fading as Fr^-1/2; Pongo et al. 2026).
    k_exponent : float or ndarray
        beta >= 0: the depth drag's fall beyond the seed's range, k / k_seed = (Fr / Fr_c)^-beta.
    knee : float
        Fr_c, the seed's largest Froude number (50.2).

    Returns
    -------
    (Phi_d, Phi_k) : float or ndarray
        Both 1 inside the seed's range, continuous at Fr_c. Fitted on touchdown's discrete-element gravity series
        (docs/model.md, The Froude-aware law; docs/validation.md).
    """
    fr = np.asarray(froude, float)
    above = fr > knee
    ratio = np.where(above, knee / np.where(above, fr, knee), 1.0)  # Fr_c / Fr, 1 at and below the knee
    a, beta = np.asarray(d1_rise, float), np.asarray(k_exponent, float)
    return (1 + a) / (1 + a * np.sqrt(ratio)), ratio**beta


#: Where the Froude-aware law's constants come from (tests/test_froude_law.py holds them to the fit).
SERIES_FIT = ("fit_froude_law on touchdown's discrete-element gravity series (catalogs/experiments/"
              "dem_gravity_series.ecsv): the larger of the fit's standard error and a bootstrap over its impact points")


@dataclass(frozen=True)
class FroudeAware(DragLaw):
    r"""The seed's law with d1 and k carried beyond its Froude range on touchdown's discrete-element gravity
    series: :math:`d_1 = \Phi_d(Fr)\, d_1^{seed}` and :math:`k = \Phi_k(Fr)\, k^{seed}` (:func:`froude_factors`),
    the seed's own below Fr_c = 50.2. Within a scene it is still the seed's equation with its own d1 and k (the exact
    kernel serves). docs/model.md, The Froude-aware law."""

    d1_rise: Constant = Constant(0.0174681, 0.0988481, SERIES_FIT)
    k_exponent: Constant = Constant(0.508429, 0.043236, SERIES_FIT)
    name: ClassVar[str] = "froude"
    calibrated_on: ClassVar[str] = "Okubo & Katsuragi 2022, and touchdown's discrete-element series beyond Fr 50"

    def domain(self, domain: Mapping[str, object]) -> dict[str, object]:
        """The seed's domain with its Froude range carried to the series' largest Froude number."""
        low, high = domain.get("froude", (SEED_FROUDE_MIN, SEED_FROUDE_MAX))
        return dict(domain) | {"froude": (low, max(float(high), SERIES_FROUDE_MAX))}

    def __post_init__(self):
        for name in ("d1_rise", "k_exponent"):
            constant = getattr(self, name)
            if not (0.0 <= constant.value < float("inf") and 0.0 <= constant.sigma < float("inf")):
                raise InputError(f"`froude_{name}` must be >= 0 and finite with sigma >= 0, got {constant.value} +- "
                                 f"{constant.sigma}")

    @property
    def case_label(self) -> str:
        return "Froude-aware (DEM series)"

    def describe(self, model_name: str) -> str:
        return f"{model_name}, Froude-aware d1 and k"

    def constants(self) -> dict[str, Constant]:
        return {"froude_d1_rise": self.d1_rise, "froude_k_exponent": self.k_exponent}

    def clip(self, name: str, draws: np.ndarray) -> np.ndarray:
        return np.clip(draws, 0.0, None)

    def rigid_drag(self, d1s, ks, scene: Mapping[str, object], values: Mapping[str, object] | None = None):
        values = values or {}
        froude = froude_number(scene["contact_speed"], scene["gravity"], scene["diameter"])
        phi_d, phi_k = froude_factors(froude, values.get("froude_d1_rise", self.d1_rise.value),
                                      values.get("froude_k_exponent", self.k_exponent.value))
        if np.ndim(phi_d) == 0 and np.ndim(d1s) == 0:
            return float(d1s * phi_d), float(ks * phi_k)
        return d1s * phi_d, ks * phi_k


#: The laws each prediction is compared under (its model cases), in the order the reports list them.
MODEL_CASES: tuple[DragLaw, ...] = (DragLaw(), GravityExponent(), BulkStrength(), FroudeAware())

#: The laws a model file or ``--gravity-model`` names.
GRAVITY_MODELS: dict[str, type[DragLaw]] = {
    law.name: law for law in (DragLaw, GravityExponent, BulkStrength, FroudeAware)
}

#: The scene fields of the seed's law (probe, gravity, speed and regolith).
SEED_FIELDS = ("mass", "diameter", "gravity", "contact_speed", "friction", "bulk_density", "grain_strength")


def own_fields(law: type[DragLaw] | DragLaw) -> tuple[str, ...]:
    """The scene fields only ``law`` reads (its ``needs`` beyond :data:`SEED_FIELDS`), e.g. ('bulk_strength',)."""
    return tuple(name for name in law.needs if name not in SEED_FIELDS)


def laws_reading(field: str) -> list[str]:
    """The names of the laws of :data:`GRAVITY_MODELS` whose extra terms read the scene field ``field``."""
    return [name for name, law in GRAVITY_MODELS.items() if field in own_fields(law)]


def same_case(law: DragLaw, case: DragLaw) -> bool:
    """Whether ``law`` is the model case ``case`` exactly (the same case key, and no spread of its constants), so a
    prediction under it is that case's."""
    return law.case == case.case and not any(c.sigma for c in law.constants().values())


def gravity_law(exponent: float, sigma: float = 0.0, source: str = "") -> DragLaw:
    """The law of k proportional to g^exponent: the seed's (:class:`DragLaw`) at exponent 1 without a spread, else
    :class:`GravityExponent`."""
    check_gravity_exponent(exponent, sigma, "`gravity_exponent`")
    if exponent == 1.0 and sigma == 0.0:
        return DragLaw()
    source = source or f"k proportional to g^{exponent:g} (chosen)"
    return GravityExponent(Constant(float(exponent), float(sigma), source))
