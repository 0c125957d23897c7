"""Model no more than a scene needs (issue 23): which model answers a prediction, the drag law or the discrete-element
tier, and why.

- ``law``: the law answers (today's behaviour);
- ``auto``: the law answers where the scene is inside its calibrated domain and robust over the gravity options; where
  it is not, the report says why and names the discrete-element run that would settle it, with its cost (grains and
  the estimated wall time of :class:`~touchdown.workflows.dem.setup.DemSetup`), or why none can be set up here;
- ``dem``: that run is made (LAMMPS, ``pip install 'touchdown-regolith[dem]'``), and its numbers stand beside the law's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ...exceptions import InputError
from ..common.scene import build_scene
from .result import DemResult
from .run import DEFAULT_BUDGET, dem
from .setup import dem_setup

FIDELITIES = ("law", "auto", "dem")
#: The prediction's flags, as the report names them.
_REASONS = {
    "outside_strength_number": "Pi' far outside the calibrated range",
    "outside_density_ratio": "rho_p/rho_g far outside the calibrated range",
    "outside_contact_speed": "the contact speed far outside the calibrated range",
    "outside_froude": "the Froude number far outside the calibrated range",
    "extrapolated_froude": "the Froude number outside the calibrated range",
}


@dataclass(frozen=True)
class Fidelity:
    """Which model answered a scene (``answered_by``: 'law' or 'dem') for the fidelity asked, why the law is not
    trusted there (``reasons``; empty: it is), and the discrete-element run: its grain count and estimated wall time
    [s] (None where none can be set up, ``blocked`` saying why), and its result when it was made."""

    asked: str  #: the fidelity asked for ('law', 'auto' or 'dem')
    answered_by: str  #: the model that answered ('law' or 'dem')
    reasons: tuple[str, ...]  #: why the law is not trusted here (empty: it is)
    grains: int | None = None  #: grains of the discrete-element run that would settle it (None: none can be set up)
    estimated_seconds: float | None = None  #: [s] its estimated wall time
    blocked: str = ""  #: why no run can be set up (empty: one can)
    result: DemResult | None = None  #: the run, when it was made

    def report_lines(self) -> list[str]:
        """The report's lines: which model answered and why."""
        if not self.reasons:
            return [f"  fidelity           {self.asked}: the law answers (inside its calibrated domain, robust)"]
        why = "; ".join(self.reasons)
        if self.result is not None:
            r = self.result
            return [
                f"  fidelity           dem: the discrete-element run answers ({why})",
                f"    dem              z_max {r.z_max:.4g} m, t_stop "
                + (f"{r.t_stop:.4g} s" if r.stopped else "not reached")
                + f", peak {r.peak_deceleration:.4g} m/s2, rebound {r.rebound_speed:.3g} m/s ({r.grains} grains)",
            ]
        run = (f"a discrete-element run would settle it: {self.grains} grains, about "
               f"{self.estimated_seconds:.3g} s on one core (--fidelity dem, or touchdown dem)"
               if self.grains is not None else f"no discrete-element run can be set up here: {self.blocked}")
        return [f"  fidelity           {self.asked}: the law answers, but is not trusted here ({why}); {run}"]

    def to_dict(self) -> dict:
        return {
            "asked": self.asked,
            "answered_by": self.answered_by,
            "reasons": list(self.reasons),
            "dem_grains": self.grains,
            "dem_estimated_seconds": self.estimated_seconds,
            "dem_blocked": self.blocked or None,
            "dem": None if self.result is None else self.result.to_dict(),
        }


def law_reasons(prediction) -> tuple[str, ...]:
    """Why the law is not trusted for ``prediction`` (a :class:`~touchdown.workflows.predict.Prediction`): the
    calibrated-domain flags it raised, and its gravity options' disagreement; empty where it is trusted."""
    reasons = [_REASONS[name] for name in prediction.outside if name in _REASONS]
    if "the Froude number far outside the calibrated range" in reasons:
        reasons.remove("the Froude number outside the calibrated range")
    if prediction.model_robustness not in (None, "robust"):
        reasons.append(f"{prediction.model_robustness} over the gravity options")
    return tuple(reasons)


def choose_fidelity(prediction, catalog, model, fidelity: str = "law", *, seed: int = 0, processes: int = 1,
                    budget: float = DEFAULT_BUDGET, cache=None) -> Fidelity:
    """The :class:`Fidelity` of ``prediction`` at ``fidelity`` (one of :data:`FIDELITIES`): under ``auto`` the run
    is costed, under ``dem`` it is made (``seed``, ``processes``, ``budget`` and ``cache`` as for
    :func:`~touchdown.workflows.dem.run.dem`) where the law is not trusted. :class:`InputError` for another
    fidelity, and under ``dem`` when the run cannot be set up or made."""
    if fidelity not in FIDELITIES:
        raise InputError(f"`fidelity` '{fidelity}' is not one of {', '.join(FIDELITIES)}")
    reasons = law_reasons(prediction) if fidelity != "law" else ()
    if fidelity == "law" or not reasons:
        return Fidelity(fidelity, "law", reasons)
    scene, contact = prediction.scene, prediction.contact
    incidence = None if contact is None else contact.incidence  # an oblique contact: the tier runs it at its angle
    if contact is not None:
        scene = replace(scene, contact_speed=contact.speed, gravity=contact.gravity)  # the scene asked, not its part
    name = scene.labels.get("regolith")
    try:
        if incidence is not None and incidence.slope != 0.0:
            raise InputError("the tier strikes a level bed: a contact on a slope is not run")
        if name is None:
            raise InputError("the scene has no catalogue regolith (its grain size makes the bed)")
        if not (math.isfinite(prediction.z_max.value) and math.isfinite(prediction.t_stop.value)):
            raise InputError("the law's probe never stops, so it cannot size the box")
        setup = dem_setup(scene, catalog.get("regolith", name), float(prediction.z_max.to_value("m")),
                          float(prediction.t_stop.to_value("s")), seed=seed,
                          incidence_angle=0.0 if incidence is None else incidence.incidence_angle)
    except InputError as error:
        if fidelity == "dem":
            raise
        return Fidelity(fidelity, "law", reasons, blocked=str(error))
    seconds = setup.estimated_seconds(processes)
    if fidelity == "auto":
        return Fidelity(fidelity, "law", reasons, setup.grains, seconds)
    result = dem(scene, catalog, model, seed=seed, processes=processes, budget=budget, cache=cache, incidence=incidence)
    return Fidelity(fidelity, "dem", reasons, result.grains, seconds, result=result)


#: The columns of a trade that name a row's scene, and the reasons a trade row's flags give.
TRADE_KEYS = ("body", "gravity_case", "probe", "regolith", "contact_speed [m/s]", "gravity [m/s2]")
_TRADE_REASONS = {"outside_domain": "outside the calibrated domain (x10)",
                  "extrapolated_froude": "the Froude number outside the calibrated range"}


def trade_fidelity(result, catalog, model, *, seed: int = 0):
    """``result`` (a :class:`~touchdown.workflows.trade.result.TradeResult`) with its ``fidelity`` table: each row
    the law is not trusted on (a calibrated-domain flag, or not robust over the gravity options), why, and the
    discrete-element run that would settle it (grains and estimated wall time on one core) or why none can be set
    up. A trade does not make the runs (``touchdown dem`` or ``predict --fidelity dem`` makes one).
    :class:`InputError` for a streamed trade, whose rows are not in memory."""
    import pandas as pd

    if result.streamed:
        raise InputError("`fidelity` auto needs the trade's rows in memory: it cannot be given with `out`")
    rows, costed = [], {}  # a scene's run is costed once, however many rows (gravity cases, bodies) share it
    for _, row in result.table.iterrows():
        reasons = [text for flag, text in _TRADE_REASONS.items() if bool(row.get(flag, False))]
        if row.get("model_robustness") not in (None, "robust"):
            reasons.append(f"{row['model_robustness']} over the gravity options")
        if not reasons:
            continue
        out = {key: row[key] for key in TRADE_KEYS if key in row} | {"reasons": "; ".join(reasons)}
        key = tuple(row.get(name) for name in ("probe", "regolith", "contact_speed [m/s]", "gravity [m/s2]"))
        if key not in costed:
            costed[key] = _row_cost(row, catalog, seed)
        grains, seconds, blocked = costed[key]
        rows.append(out | {"dem_grains": grains, "dem_estimated_seconds": seconds, "dem_blocked": blocked})
    return replace(result, fidelity=pd.DataFrame(rows))


def _row_cost(row, catalog, seed: int) -> tuple[int | None, float | None, str]:
    """The grains and estimated wall time [s] of the run that would settle a trade row, or why none can be set up."""
    grains, seconds, blocked = None, None, ""
    try:
        if not isinstance(row.get("probe"), str) or not isinstance(row.get("regolith"), str):
            raise InputError("the row's probe or regolith is not a catalogue name")
        scene = build_scene(catalog, probe=row["probe"], regolith=row["regolith"],
                            contact_speed=f"{row['contact_speed [m/s]']!r} m/s", gravity=f"{row['gravity [m/s2]']!r} m/s2")
        z_max, t_stop = float(row["z_max [m]"]), float(row["t_stop [s]"])
        if not (math.isfinite(z_max) and math.isfinite(t_stop)):
            raise InputError("the law's probe never stops, so it cannot size the box")
        setup = dem_setup(scene, catalog.get("regolith", row["regolith"]), z_max, t_stop, seed=seed)
        grains, seconds = setup.grains, setup.estimated_seconds(1)
    except InputError as error:
        blocked = str(error)
    return grains, seconds, blocked
