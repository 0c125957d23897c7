"""touchdown simulate and requirement as functions: records made from a prediction, and the sensor a scene needs."""

from __future__ import annotations

from pathlib import Path

import astropy.units as u

from ..catalogue import load_catalog
from ..exceptions import InputError
from ..physics import ModelConstants
from ..physics.constants import load_model_with
from ..physics.quantities import as_quantity
from ..workflows.common.scene import build_scene
from ..workflows.invert import Telemetry
from ..workflows.invert import simulate as _simulate
from ..workflows.invert.identifiability import NOISE_UNITS, SENSORS, Sensor
from ..workflows.invert.requirement import Requirement
from ..workflows.invert.requirement import requirement as _requirement
from ..workflows.invert.simulate import QUANTITIES
from ..workflows.predict import Prediction
from ._common import scene_request, warns_at_caller

__all__ = ["NOISE_UNITS", "QUANTITIES", "SENSORS", "requirement", "simulate"]


@warns_at_caller
def requirement(
    probe: str | None = None,
    *,
    sensor: str = "camera",
    rate="1000 Hz",
    noise=None,
    bias: bool = False,
    duration=None,
    pre_contact=None,
    target: float = 2.0,
    seed: int = 0,
    speed=None,
    mass=None,
    diameter=None,
    body: str | None = None,
    gravity=None,
    regolith: str | None = None,
    friction=None,
    bulk_density=None,
    grain_strength=None,
    bulk_strength=None,
    d1=None,
    k=None,
    model: str | Path | ModelConstants | None = None,
    gravity_model: str | None = None,
    gravity_exponent: float | None = None,
    catalogs=(),
) -> Requirement:
    """Can this sensor tell the regolith's grain strength, and what sensor would: ``touchdown requirement`` as a
    function.

    The scene's record is simulated with the sensor's rate and noise and inverted many times; the 95 % factor on Y_g
    that results is set against ``target``, and the rate and noise that would reach it are found (docs/model.md,
    Sensor requirements).

    Parameters
    ----------
    probe : str, optional
        Catalogue probe; the scene (``speed``, ``mass``, ``diameter``, ``body``, ``gravity``, ``regolith``,
        ``friction``, ``bulk_density``, ``grain_strength``, ``bulk_strength``, ``d1``, ``k``) as for :func:`predict`.
    sensor : {"camera", "accelerometer"}, default "camera"
        What records the touchdown: depth, or acceleration.
    rate : str or Quantity, default "1000 Hz"
        Sampling rate [Hz], > 0.
    noise : str or Quantity
        One-sigma white noise, required: a length for a camera ("30 um"), an acceleration for an accelerometer
        ("0.5 m/s2").
    bias : bool, default False
        Fit an unknown constant offset along with d1 and k.
    duration, pre_contact : str or Quantity, optional
        Record after contact (default: to the stop and beyond) and before it [s].
    target : float, default 2.0
        The 95 % factor on Y_g to reach (> 1).
    seed : int, default 0
        Seed of the simulated noise.
    model, gravity_model, gravity_exponent : optional
        The model constants and gravity option, as for :func:`predict`.
    catalogs : sequence of str or Path, default ()
        Extra ECSV catalogues.

    Returns
    -------
    Requirement
        ``factor`` (the 95 % factor reached, with ``sensor_factor`` and ``model_factor`` its parts), ``verdict``,
        ``rate_needed`` and ``noise_allowed``, ``regime`` and ``notes``.

    Raises
    ------
    InputError
        An unknown ``sensor``, no ``noise``, a noise in the wrong kind of unit, or a scene input out of range.

    See Also
    --------
    simulate, invert : one record of the scene, and its inversion.

    Examples
    --------
    >>> import touchdown
    >>> need = touchdown.requirement("philae", sensor="camera", noise="30 um")
    >>> need.regime, need.factor > need.target  # Philae's grains fracture; the model, not the camera, limits Y_g
    ('fracture', True)
    """
    if sensor not in SENSORS:
        raise InputError(f"`sensor` must be one of {', '.join(SENSORS)}, got '{sensor}'")
    if noise is None:
        raise InputError("give the sensor's one-sigma `noise`, e.g. '30 um' (camera) or '0.5 m/s2' (accelerometer)")
    unit = u.Unit(NOISE_UNITS[sensor])

    def si(value, unit, name):
        q = as_quantity(value, unit, name)
        return None if q is None else float(q.to_value(unit))

    design = Sensor(sensor, si(rate, u.Hz, "`rate`"), si(noise, unit, "`noise`"), bias, si(duration, u.s, "`duration`"),
                    si(pre_contact, u.s, "`pre_contact`"))
    scene = build_scene(load_catalog(catalogs), scene_request(locals(), contact_speed=speed))
    constants = load_model_with(model, gravity_model, gravity_exponent, bulk_strength)
    return _requirement(scene, constants, design, target, seed=seed)


@warns_at_caller
def simulate(
    prediction: Prediction,
    quantity: str = "depth",
    *,
    rate="1000 Hz",
    noise=None,
    bias=None,
    pre_contact="0 s",
    accelerometer: bool = False,
    seed: int | None = None,
) -> Telemetry:
    """Synthetic telemetry of a prediction, as a camera (depth) or an accelerometer records it: ``touchdown
    simulate`` as a function.

    Parameters
    ----------
    prediction : Prediction
        What :func:`predict` returned (with a restitution, the record carries the whole rebound sequence).
    quantity : {"depth", "velocity", "acceleration"}, default "depth"
        The recorded quantity.
    rate : str or Quantity, default "1000 Hz"
        Sampling rate [Hz], > 0.
    noise, bias : str or Quantity, optional
        One-sigma white noise (>= 0) and a constant offset, in the quantity's unit ("30 um", "0.5 m/s2").
    pre_contact : str or Quantity, default "0 s"
        Free fall recorded before contact [s], >= 0.
    accelerometer : bool, default False
        Acceleration as an accelerometer reads it (a - g); only with ``quantity`` "acceleration".
    seed : int, optional
        Seed of the noise.

    Returns
    -------
    Telemetry
        ``table`` (a DataFrame with 'name [unit]' headers, what the command writes) and ``record()``, the
        :class:`~touchdown.workflows.invert.Record` :func:`invert` reads.

    Raises
    ------
    InputError
        A rate, noise or duration out of range, a record longer than the sample limit, a probe that never stops.

    See Also
    --------
    invert : the inverse, to check against the truth.

    Examples
    --------
    >>> import touchdown
    >>> telemetry = touchdown.simulate(touchdown.predict(), rate="100 Hz")
    >>> list(telemetry.table.columns)
    ['time [s]', 'depth [m]']
    """
    unit = {"depth": u.m, "velocity": u.m / u.s, "acceleration": u.m / u.s**2}.get(quantity, u.one)

    def si(value, unit, name, default=0.0):
        q = as_quantity(value, unit, name)
        return default if q is None else float(q.to_value(unit))

    return _simulate(
        prediction,
        quantity=quantity,
        rate=si(rate, u.Hz, "`rate`"),
        noise=si(noise, unit, "`noise`"),
        bias=si(bias, unit, "`bias`"),
        pre_contact=si(pre_contact, u.s, "`pre_contact`"),
        accelerometer=accelerometer,
        seed=seed,
    )
