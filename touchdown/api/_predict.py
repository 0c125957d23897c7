"""touchdown predict (one scene, or a batch of scenarios) as functions."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import astropy.units as u

from ..catalogue import load_catalog
from ..exceptions import InputError
from ..physics import ModelConstants
from ..physics.constants import load_model_with
from ..physics.quantities import as_quantity
from ..workflows.common.hops import choose_restitution
from ..workflows.common.oblique import incidence_of
from ..workflows.common.scene import build_scene
from ..workflows.predict import Prediction
from ..workflows.predict import predict as _predict
from ._common import scene_request, warns_at_caller

if TYPE_CHECKING:  # the batch needs pandas, which a prediction does not load
    from ..workflows.predict.batch import BatchResult


@warns_at_caller
def predict(
    probe: str | None = None,
    *,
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
    samples: int = 0,
    seed: int | None = None,
    until=None,
    restitution=None,
    incidence_angle=None,
    slope=None,
    fidelity: str = "law",
    model: str | Path | ModelConstants | None = None,
    gravity_model: str | None = None,
    gravity_exponent: float | None = None,
    catalogs=(),
) -> Prediction:
    """Predict how a probe penetrates a body's surface: ``touchdown predict`` as a function.

    Every option of the command is a keyword. Quantities are unit strings ("0.2 m/s"), astropy Quantities, or bare
    numbers in SI; unset ones take the command's defaults.

    Parameters
    ----------
    probe : str, optional
        Catalogue probe (``touchdown catalog list probes``; default ``"mascot"`` unless ``mass`` and ``diameter``).
    speed : str or Quantity, optional
        Contact speed [m/s], 0 to 1e4 (default: the probe's nominal).
    mass, diameter : str or Quantity, optional
        The probe's mass [kg] (1e-6 to 1e7) and contact diameter [m] (1e-5 to 1e3), replacing the catalogue's.
    body : str, optional
        Catalogue body (default: the probe's home body); names the regolith analogue.
    gravity : str or Quantity, optional
        Surface gravity [m/s2], 1e-8 to 1e3 ("0.38 g0"), replacing the body's.
    regolith : str, optional
        Catalogue regolith (default: the body's analogue).
    friction, bulk_density, grain_strength : str or Quantity, optional
        The regolith's mu (1e-3 to 100), rho_g [kg/m3] and Y_g [Pa], replacing the catalogue's.
    bulk_strength : str or Quantity, optional
        Bearing pressure p_b [Pa], >= 0; implies the bulk-strength gravity model.
    d1, k : str or Quantity, optional
        Override the law's d1 [m] (inf: no inertial drag) and k [kg/s2] (0: no depth drag).
    samples : int, default 0
        Monte Carlo draws over the catalogue's uncertainties and the model's constants (0 to 1e7; 0: none), for
        the 5/50/95 % percentiles in ``result.percentiles`` (Quantities: ``result.percentiles["z_max"]["p95"]``).
    seed : int, optional
        Seed of the draws (None: not repeatable).
    until : str or Quantity, optional
        A time since contact, >= 0 ("6 s"): the state then, as ``result.until`` (where a contact was cut).
    restitution : float or str, optional
        The rebound after the stop: e_n (0 to below 1; "0.33 +- 0.05" with a spread), a case of ``touchdown catalog
        list restitution``, or "dem" (the scene's discrete-element run's exit speed over its contact speed: runs
        LAMMPS as :func:`dem` does, cached). Adds ``result.hops`` (default: none, the seed's law).
    incidence_angle, slope : str or Quantity, optional
        An oblique contact: the velocity's angle from the surface normal (above -90 to below 90 deg; positive moving
        down the slope) and the slope from the horizontal (0 to below 90 deg); bare numbers in degrees, a slope alone
        met by a vertical descent. The law takes the normal part; ``result.contact`` is the part along the surface.
    fidelity : {"law", "auto", "dem"}, default "law"
        Which model answers: the law; the law and, where it is not trusted, the discrete-element run that would
        settle it with its cost; or that run made (``result.fidelity``).
    model : str, Path or ModelConstants, optional
        Model-constants TOML file, or constants (e.g. under a law of your own: ``load_model().with_law(law)``).
    gravity_model : {"lithostatic", "exponent", "bulk-strength", "froude"}, optional
        How the drag depends on gravity (default: lithostatic, the seed's); ``gravity_exponent`` is n of "exponent".
    catalogs : sequence of path, optional
        Extra ECSV catalogues adding or overriding entries.

    Returns
    -------
    Prediction
        z_max, t_stop, the peak deceleration (Quantities), d1 and k, the regimes, the energy budget, the model cases
        and their robustness, warnings, and what was asked for (percentiles, the state at ``until``, the hops, the
        oblique contact, the fidelity). ``report()`` is the command's output, ``to_dict()`` its JSON.

    Raises
    ------
    InputError
        An unphysical or unrepresentable input, naming the parameter; a name not in the catalogue
        (:class:`~touchdown.exceptions.UnknownNameError`, with the names that are).
    astropy.units.UnitConversionError
        A quantity in the wrong unit.
    TouchdownError
        A result the numerics cannot give finite (reported, never returned).

    Warns
    -----
    DomainWarning
        The scene leaves the law's calibrated domain (its Froude number, Pi', the density ratio), the model cases
        differ by more than a factor 2 (model-limited), a hop rises high against the body, a contact is grazing.
    AssumedValueWarning
        A catalogue value is an assumption or a placeholder. Each is kept in ``result.warnings`` too.

    See Also
    --------
    predict_batch : a CSV of scenarios.
    simulate : a record of a prediction, for :func:`invert`.
    trade : a trade table over bodies, probes, regoliths and speeds.

    Examples
    --------
    >>> import warnings
    >>> import touchdown
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     result = touchdown.predict(probe="mascot", speed="0.2 m/s")
    >>> print(f"{result.z_max:.3f}, {result.regime}")
    0.169 m, fracture, inertial
    >>> result.to_dict()["t_stop"]["unit"]
    's'
    """
    catalog = load_catalog(catalogs)
    scene = build_scene(catalog, scene_request(locals(), contact_speed=speed))
    constants = load_model_with(model, gravity_model, gravity_exponent, bulk_strength)
    cut = as_quantity(until, u.s, "`until`")
    if fidelity != "law":  # the discrete-element tier only when asked; checked before any work
        from ..workflows.dem.fidelity import FIDELITIES, choose_fidelity

        if fidelity not in FIDELITIES:
            raise InputError(f"`fidelity` '{fidelity}' is not one of {', '.join(FIDELITIES)}")
    incidence = incidence_of(incidence_angle, slope)
    if isinstance(restitution, str) and restitution.strip().lower() == "dem":  # the tier's own rebound (runs LAMMPS)
        from ..workflows.dem import dem as run_dem
        from ..workflows.dem.rebound import dem_restitution

        normal = incidence.normal_scene(scene)  # e_n is the normal part's
        bounce = dem_restitution(run_dem(normal, catalog, constants), normal.contact_speed)
    else:
        bounce = choose_restitution(restitution)
    result = _predict(scene, constants, samples=samples, seed=seed,
                      until=None if cut is None else float(cut.to_value(u.s)), restitution=bounce, incidence=incidence)
    if fidelity == "law":
        return result
    return replace(result, fidelity=choose_fidelity(result, catalog, constants, fidelity))


def predict_batch(
    scenarios: str | Path,
    *,
    model: str | Path | ModelConstants | None = None,
    gravity_model: str | None = None,
    gravity_exponent: float | None = None,
    bulk_strength=None,
    catalogs=(),
) -> BatchResult:
    """Predict every scene of a CSV file: ``touchdown predict --scenarios FILE`` as a function.

    The file has 'name [unit]' headers and one row per scene (docs/usage.md, Batch); a cell may name a catalogue
    probe, body or regolith as on the command line. A bad cell is reported and its row flagged; the other rows are
    computed.

    Parameters
    ----------
    scenarios : str or Path
        The CSV file.
    model : str, Path or ModelConstants, optional
        Model constants (default: the shipped okubo2022).
    gravity_model : str, optional
        The gravity option, as for :func:`predict`.
    gravity_exponent : float, optional
        The exponent n of the power-law gravity option.
    bulk_strength : str or Quantity, optional
        Bearing pressure p_b [Pa] for every row; implies the bulk-strength model.
    catalogs : sequence of str or Path, default ()
        Extra ECSV catalogues for the rows that name a probe, body or regolith.

    Returns
    -------
    BatchResult
        ``table`` (a DataFrame of the inputs and outputs), ``problems`` (row, column and message of each bad cell),
        and ``to_csv()``, the file the command writes.

    Raises
    ------
    InputError
        An unreadable file, an unknown column, or no rows.

    See Also
    --------
    predict : one scene.

    Examples
    --------
    >>> import touchdown, pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "scenes.csv"
    >>> _ = path.write_text("probe,speed [m/s]\\nmascot,0.1\\nphilae,1.0\\n")
    >>> batch = touchdown.predict_batch(path)
    >>> len(batch.table), batch.problems
    (2, ())
    """
    from ..workflows.predict.batch import predict_scenarios, read_scenarios

    constants = load_model_with(model, gravity_model, gravity_exponent, bulk_strength)
    return predict_scenarios(read_scenarios(scenarios), constants, source=str(scenarios), catalog=load_catalog(catalogs))
