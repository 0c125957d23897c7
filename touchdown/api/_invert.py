"""touchdown invert (one record or several) as functions: records read and fitted for the grain strength."""

from __future__ import annotations

from pathlib import Path

import astropy.units as u
import numpy as np

from ..catalogue import load_catalog
from ..physics import ModelConstants
from ..physics.constants import load_model_with
from ..physics.quantities import as_quantity
from ..workflows.common.scene import build_scene
from ..workflows.invert import Inversion, Record, read_telemetry
from ..workflows.invert import invert as _invert
from ..workflows.invert.joint import JointInversion
from ..workflows.invert.joint import invert_joint as _invert_joint
from ._common import scene_request, warns_at_caller

__all__ = ["invert", "invert_joint"]


@warns_at_caller
def invert(
    record: str | Path | Record,
    *,
    probe: str | None = None,
    mass=None,
    diameter=None,
    body: str | None = None,
    gravity=None,
    regolith: str | None = None,
    friction=None,
    bulk_density=None,
    bulk_strength=None,
    impact_speed=None,
    impact_time=None,
    impact_speed_error=None,
    impact_time_error=None,
    accelerometer: bool | None = None,
    method: str = "auto",
    samples: int = 4000,
    seed: int | None = None,
    bootstrap: int = 0,
    model: str | Path | ModelConstants | None = None,
    gravity_model: str | None = None,
    gravity_exponent: float | None = None,
    catalogs=(),
) -> Inversion:
    """Fit a recorded touchdown for d1 and k and infer the grain strength: ``touchdown invert`` as a function.

    Parameters
    ----------
    record : str, Path or Record
        A telemetry file (CSV with 'name [unit]' headers: time and one of depth, velocity, acceleration, or the axes
        ax/ay/az; or ECSV) or a :class:`~touchdown.workflows.invert.Record` (``simulate(...).record()``).
    probe : str, optional
        Catalogue probe; required, or ``mass`` and ``diameter`` (an assumed probe gives a confident, wrong strength).
    mass, diameter : str or Quantity, optional
        The probe's mass [kg] and contact diameter [m].
    body : str, optional
        Catalogue body; required, or ``gravity`` [m/s2].
    regolith : str, optional
        Catalogue regolith (default: the body's analogue); its friction and bulk density enter k_s.
    friction, bulk_density, bulk_strength : str or Quantity, optional
        Replace the regolith's mu, rho_g [kg/m3] and p_b [Pa] (p_b implies the bulk-strength model).
    impact_speed, impact_time : str or Quantity, optional
        The contact's speed [m/s] and time [s, the record's clock]; by default fitted with d1 and k (an
        acceleration record needs the speed). Held exactly unless ``impact_speed_error`` or ``impact_time_error``
        (one sigma) make them constraints.
    accelerometer : bool, optional
        Acceleration values are accelerometer readings (a - g) or kinematic; None tells them from the record's free
        fall and rest (an error when it cannot).
    method : {"auto", "linear", "vz", "trajectory"}, default "auto"
        The fit (docs/model.md, The inversion); "auto" chooses by the record.
    samples : int, default 4000
        Monte Carlo draws for the strength interval (at least 100).
    seed : int, optional
        Seed of the draws.
    bootstrap : int, default 0
        Residual-bootstrap refits for the standard errors (0, or at least 20).
    model, gravity_model, gravity_exponent, catalogs
        As for :func:`predict`.

    Returns
    -------
    Inversion
        The fit (d1, k, the contact, residuals, its method and checks), the grain strength (median and 68/95 %
        intervals, or a lower bound when the grains stay rigid), a rebound found after the stop, and warnings.

    Raises
    ------
    InputError
        A record that cannot be read or fitted (too few samples, no contact found, a clipped sensor it cannot work
        around), an input naming its parameter.
    ConvergenceError
        A fit that does not converge within its tolerances.

    Warns
    -----
    DomainWarning
        A scene outside the calibrated domain, a fit whose residuals or contact are doubtful; kept in the result.

    See Also
    --------
    invert_joint : several records of one regolith.
    simulate : a synthetic record to check an inversion against the truth.
    requirement : whether a sensor can tell the strength at all.

    Examples
    --------
    >>> import touchdown
    >>> truth = touchdown.predict(probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")
    >>> telemetry = touchdown.simulate(truth, rate="12 kHz", noise="3 um", pre_contact="3 ms", seed=1)
    >>> result = touchdown.invert(telemetry.record(), probe="okubo2022_sphere", body="earth_lab", regolith="wet",
    ...                           seed=1)
    >>> result.strength.regime, 2e3 < result.strength.median < 2e4  # Table 1: 5.5 +- 1.5 kPa
    ('fracture', True)
    """
    if not isinstance(record, Record):
        record = read_telemetry(record)
    speed = as_quantity(impact_speed, u.m / u.s, "`impact_speed`")
    request = scene_request(locals(), contact_speed=speed if speed is not None else 0.0)  # the record's wins
    scene = build_scene(load_catalog(catalogs), request, strength_known=False, defaults=False)
    time = as_quantity(impact_time, u.s, "`impact_time`")
    speed_error = as_quantity(impact_speed_error, u.m / u.s, "`impact_speed_error`")
    time_error = as_quantity(impact_time_error, u.s, "`impact_time_error`")
    return _invert(
        record,
        scene,
        load_model_with(model, gravity_model, gravity_exponent, bulk_strength),
        method=method,
        accelerometer=accelerometer,
        impact_time=None if time is None else float(time.to_value(u.s)),
        impact_speed=None if speed is None else float(speed.to_value(u.m / u.s)),
        samples=samples,
        seed=seed,
        bootstrap=bootstrap,
        impact_time_error=0.0 if time_error is None else float(time_error.to_value(u.s)),
        impact_speed_error=0.0 if speed_error is None else float(speed_error.to_value(u.m / u.s)),
    )


@warns_at_caller
def invert_joint(
    records,
    *,
    probe: str | None = None,
    mass=None,
    diameter=None,
    body: str | None = None,
    gravity=None,
    regolith: str | None = None,
    friction=None,
    bulk_density=None,
    bulk_strength=None,
    impact_speeds=None,
    accelerometer: bool | None = None,
    method: str = "auto",
    samples: int = 4000,
    seed: int | None = None,
    model: str | Path | ModelConstants | None = None,
    gravity_model: str | None = None,
    gravity_exponent: float | None = None,
    catalogs=(),
) -> JointInversion:
    """Several records of one probe, body and regolith combined into one grain strength: ``touchdown invert A B C
    --joint`` as a function.

    Each record is fitted as :func:`invert` fits one (its own contact, stop and method); the strengths they imply are
    then combined, with the scatter between records kept in the interval (docs/model.md, Joint inversion).

    Parameters
    ----------
    records : sequence of str, Path or Record
        Telemetry files (the formats :func:`invert` reads) or :class:`~touchdown.workflows.invert.Record` objects;
        at least two.
    probe, body, regolith : str, optional
        Catalogue probe, body and regolith, as for :func:`predict`.
    mass, diameter, gravity, friction, bulk_density : str or Quantity, optional
        Overrides of the catalogue's values, with the units and ranges of :func:`predict`.
    bulk_strength : str or Quantity, optional
        Bearing pressure p_b [Pa], >= 0; implies the bulk-strength gravity model.
    impact_speeds : str, Quantity or sequence of them, optional
        The contact speed of each record ("0.5 m/s"; one value serves all), or None (the default) to detect each
        (depth records only).
    accelerometer : bool, optional
        Whether acceleration records are accelerometer readings (a - g); None takes it from each record's header.
    method : {"auto", "closed", "ode"}, default "auto"
        The fit of each record, as for :func:`invert`.
    samples : int, default 4000
        Draws over the regolith's and the model's uncertainties for the combined interval.
    seed : int, optional
        Seed of the draws.
    model, gravity_model, gravity_exponent : optional
        The model constants and gravity option, as for :func:`predict`.
    catalogs : sequence of str or Path, default ()
        Extra ECSV catalogues.

    Returns
    -------
    JointInversion
        ``inversions`` (each record's :class:`~touchdown.workflows.invert.Inversion`) and ``strength`` (the combined
        Y_g with its interval).

    Raises
    ------
    InputError
        Fewer than two records, a number of ``impact_speeds`` other than one or one per record, a record without a
        contact, or a scene input out of range.

    Warns
    -----
    DomainWarning
        A record or the combined strength outside the law's calibrated domain.

    See Also
    --------
    invert : one record.
    simulate : records of a known scene, to check the combination against the truth.

    Examples
    --------
    >>> import touchdown
    >>> truth = touchdown.predict(probe="mascot", speed="0.2 m/s")
    >>> records = [touchdown.simulate(truth, noise="20 um", seed=s).record() for s in (1, 2)]
    >>> joint = touchdown.invert_joint(records, probe="mascot", body="ryugu", impact_speeds="0.2 m/s", seed=0)
    >>> len(joint.inversions)
    2
    """
    loaded = [record if isinstance(record, Record) else read_telemetry(record) for record in records]
    speeds = None
    if impact_speeds is not None:
        given = [impact_speeds] if np.ndim(impact_speeds) == 0 else list(impact_speeds)  # one for all, or one each
        speeds = [float(as_quantity(s, u.m / u.s, "`impact_speeds`").to_value(u.m / u.s)) for s in given]
        if len(speeds) == 1:
            speeds = speeds * len(loaded)
    request = scene_request(locals(), contact_speed=0.0)  # each record's own
    scene = build_scene(load_catalog(catalogs), request, strength_known=False, defaults=False)
    return _invert_joint(loaded, scene, load_model_with(model, gravity_model, gravity_exponent, bulk_strength),
                         impact_speeds=speeds, samples=samples, seed=seed, method=method, accelerometer=accelerometer)
