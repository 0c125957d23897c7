"""touchdown calibrate and reproduce as functions."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..catalogue import load_catalog
from ..files import check_distinct, check_folder_target, check_target, write_figure, write_text_atomically
from ..physics import ModelConstants
from ..physics.constants import load_model_with
from ..workflows.calibrate.calibration import Calibration
from ..workflows.calibrate.calibration import calibrate as _calibrate
from ..workflows.calibrate.experiments import load_experiments
from ..workflows.calibrate.froude import FroudeFit
from ..workflows.calibrate.low_gravity import OPTIONS, LowGravityValidation
from ..workflows.calibrate.reproduce import Reproduction as TableReproduction
from ..workflows.common.reporting import Reported
from ._common import warns_at_caller


@warns_at_caller
def calibrate(
    data: str | Path | None = None,
    *,
    bootstrap: int = 1000,
    seed: int = 0,
    fracture_below: float = 1.0,
    out: str | Path | None = None,
    force: bool = False,
    model: str | Path | ModelConstants | None = None,
    catalogs=(),
) -> Calibration:
    """Refit the model's constants on a drop table, with bootstrap intervals and a leave-one-material-out score:
    ``touchdown calibrate`` as a function.

    The constants refitted are C and alpha of the fracture branch, the rigid plateau R and the d1 factor (docs/model.md,
    Calibration).

    Parameters
    ----------
    data : str or Path, optional
        A drop table (ECSV or CSV with the columns of catalogs/experiments/okubo2022_table2.ecsv); None (the default)
        uses the seed's Table 2.
    bootstrap : int, default 1000
        Bootstrap resamples of the drops for the constants' intervals (>= 1).
    seed : int, default 0
        Seed of the resampling.
    fracture_below : float, default 1.0
        Drops with a dimensionless strength Pi' below this are fitted to the fracture branch, the others to the plateau.
    out : str or Path, optional
        Write the refitted model-constants TOML here (``predict(model=out)`` then uses it). Checked before the fit.
    force : bool, default False
        Overwrite ``out`` if it exists.
    model : str, Path or ModelConstants, optional
        The model whose reference pressure p_ref and domain factor the fit keeps (default: the shipped okubo2022).
    catalogs : sequence of str or Path, default ()
        Extra catalogues supplying the targets' grain properties.

    Returns
    -------
    Calibration
        ``constants`` (the refitted values by name), ``sigmas`` and ``intervals`` (bootstrap), ``in_sample_rms`` and
    ``cross_validated_rms`` (log10), ``warnings``, and ``to_toml()``.

    Raises
    ------
    InputError
        ``out`` exists without ``force``, or names the same file as ``data`` or ``model``; a malformed drop table.

    See Also
    --------
    reproduce : the seed's figures and Table 2 comparison, and the low-gravity validation.

    Examples
    --------
    >>> import touchdown
    >>> fit = touchdown.calibrate(bootstrap=20)
    >>> fit.constants.name
    'okubo2022-refit'
    """
    check_distinct(data=data, out=out, model=model if not isinstance(model, ModelConstants) else None)
    if out is not None:
        check_target(out, force)  # before the fit, which takes seconds
    result = _calibrate(load_experiments(load_catalog(catalogs), data), load_model_with(model), bootstrap=bootstrap,
                        seed=seed, fracture_below=fracture_below)
    if out is not None:
        write_text_atomically(out, result.to_toml(), force)
    return result


@dataclass(frozen=True, repr=False)
class Reproduction(Reported):
    """What :func:`reproduce` regenerated: the seed's Table 2 comparison and refit (``table``), the low-gravity
    validation (``low_gravity``), the Froude-aware law's fit (``froude``) and the series' depths under each model
    case (``depths``, a DataFrame), the same for the S850C01h sand's series, which the law was not fitted on
    (``sand_depths``, and ``sand_fit``: the fit that series alone gives), and the files written."""

    out: Path  #: the folder written
    table: TableReproduction  #: the seed's Table 2 comparison and refit
    low_gravity: LowGravityValidation  #: each low-gravity study's trends and each real touchdown under each gravity option
    froude: FroudeFit  #: the Froude-aware law's fit on the discrete-element series
    depths: object  #: the series' depths under each model case (a DataFrame)
    sand_depths: object  #: the S850C01h series' depths under each model case, the law fitted on the glass beads
    sand_fit: FroudeFit  #: the Froude-aware law's fit on the S850C01h series alone (a check, not the law's)
    files: tuple[Path, ...]  #: the files written

    def summary(self) -> dict:
        """The headline numbers (the Table 2 comparison's, as ``table.summary()``)."""
        return self.table.summary()

    def to_dict(self) -> dict:
        return {"summary": self.summary(), "calibration": self.table.calibration.to_dict(),
                "files": [str(p) for p in self.files]}

    def report(self) -> str:
        """A summary a reader takes in at a glance, with the files to read for the details."""
        summary, froude, depths, sand = self.summary(), self.froude, self.depths, self.sand_depths
        trends = self.low_gravity.trends
        verdicts = trends[trends["option"] != ""].groupby("option")["verdict"]
        agrees = {option: int((v == "agrees").sum()) for option, v in verdicts}
        total = {option: int(v.size) for option, v in verdicts}
        return "\n".join([
            f"touchdown reproduce: {len(self.files)} files in {self.out}",
            f"  Table 2            z_max from the printed d1, k: median ratio {summary['printed_median_ratio']:.3f} "
            f"({summary['printed_min_ratio']:.2f}-{summary['printed_max_ratio']:.2f}); from the grain table: rms "
            f"{summary['catalogue_rms_log10_all_rows']:.2f} in log10 (fitted rows "
            f"{summary['catalogue_rms_log10_fitted_rows']:.2f})",
            f"  refit              cross-validated rms {summary['cross_validated_rms_log10']:.2f} in log10 (calibrate)",
            "  low gravity        trends met: "
            + ", ".join(f"{option} {agrees[option]} of {total[option]}" for option in OPTIONS if option in total),
            f"  Froude-aware law   a = {froude.d1_rise.value:.3g} +- {froude.d1_rise.sigma:.2g}, beta = "
            f"{froude.k_exponent.value:.3g} +- {froude.k_exponent.sigma:.2g} on {len(froude.scenes)} series scenes; the "
            f"nominal bracket holds the mean of {int(depths['bracket_holds_mean'].sum())} of {len(depths)}, the cases' "
            f"5-95 % every point of {int(depths['interval_holds'].sum())}",
            f"  S850C01h sand      the cases' 5-95 % holds every point of {int(sand['interval_holds'].sum())} of "
            f"{len(sand)} scenes; fitted alone a = {self.sand_fit.d1_rise.value:.3g} +- "
            f"{self.sand_fit.d1_rise.sigma:.2g}, beta = {self.sand_fit.k_exponent.value:.3g} +- "
            f"{self.sand_fit.k_exponent.sigma:.2g}",
            "  (details: table.md, lowg_trends.md, lowg_touchdowns.md, rebound_cases.md, froude_series.md, "
            "froude_series_s850c01h.md; --json for the numbers)",
        ])


#: The tables :func:`reproduce` writes, in the order it lists them.
TABLES = ("table.md", "table.csv", "lowg_trends.md", "lowg_trends.csv", "lowg_touchdowns.md", "lowg_touchdowns.csv",
          "rebound_cases.md", "rebound_cases.csv", "froude_series.md", "froude_series.csv",
          "froude_series_s850c01h.md", "froude_series_s850c01h.csv")


@warns_at_caller
def reproduce(
    out: str | Path = "reproduce",
    *,
    bootstrap: int = 1000,
    seed: int = 0,
    force: bool = False,
    model: str | Path | ModelConstants | None = None,
) -> Reproduction:
    """Regenerate the project's validation figures and tables: ``touchdown reproduce`` as a function.

    They are the seed's Figures 5, 7 and 8 and its Table 2 comparison; the low-gravity validation (each study's trends
    and each real touchdown under each gravity option); each real rebound under each restitution option; and the
    Froude-aware law's fit on the discrete-element series, with the series' depths under each model case.

    Parameters
    ----------
    out : str or Path, default "reproduce"
        Folder for the figures and tables (created).
    bootstrap : int, default 1000
        Bootstrap resamples of the Table 2 refit.
    seed : int, default 0
        Seed of the resampling.
    force : bool, default False
        Overwrite the files of an earlier run; without it they are refused before any work.
    model : str, Path or ModelConstants, optional
        Model constants (default: the shipped okubo2022).

    Returns
    -------
    Reproduction
        ``table`` (the Table 2 comparison and refit), ``low_gravity``, ``froude`` and ``depths``, and ``files``.

    Raises
    ------
    InputError
        Files of an earlier run in ``out`` without ``force``.

    See Also
    --------
    calibrate : the refit alone, on any drop table.

    Examples
    --------
    >>> import touchdown
    >>> result = touchdown.reproduce("reproduce", bootstrap=200)  # doctest: +SKIP
    >>> print(result.report())  # doctest: +SKIP
    """
    from ..catalogue.evidence import read_reference
    from ..plots.froude import FROUDE_FIGURES, plot_froude
    from ..plots.low_gravity import LOW_GRAVITY_FIGURES, plot_low_gravity
    from ..plots.reproduce import FIGURES, plot_reproduction
    from ..workflows.calibrate.froude import fit_froude_law, froude_markdown, series_depths
    from ..workflows.calibrate.low_gravity import low_gravity_validation
    from ..workflows.calibrate.rebound_cases import rebound_markdown, rebound_validation
    from ..workflows.calibrate.reproduce import reproduce as reproduce_table

    out = Path(out)
    check_folder_target(out, (*FIGURES, *LOW_GRAVITY_FIGURES, *FROUDE_FIGURES, *TABLES), force)
    catalog, constants = load_catalog(), load_model_with(model)
    table = reproduce_table(catalog, constants, bootstrap=bootstrap, seed=seed)
    low_gravity = low_gravity_validation(catalog, constants)
    rebounds = rebound_validation(catalog, constants)
    froude, depths = fit_froude_law(), series_depths(catalog, constants)
    sand = read_reference("dem_series_s850c01h")
    sand_fit, sand_depths = fit_froude_law(sand), series_depths(catalog, constants, table=sand)
    out.mkdir(exist_ok=True)
    figures = plot_reproduction(table) | plot_low_gravity(low_gravity) | plot_froude(froude, depths)
    paths = [write_figure(figure, out / name, force) for name, figure in figures.items()]
    texts = {
        "table.md": table.markdown() + "\n", "table.csv": table.table.to_csv(index=False),
        "lowg_trends.md": low_gravity.trends_markdown() + "\n", "lowg_trends.csv": low_gravity.trends.to_csv(index=False),
        "lowg_touchdowns.md": low_gravity.touchdowns_markdown() + "\n",
        "lowg_touchdowns.csv": low_gravity.touchdowns.to_csv(index=False),
        "rebound_cases.md": rebound_markdown(rebounds) + "\n", "rebound_cases.csv": rebounds.to_csv(index=False),
        "froude_series.md": froude_markdown(froude, depths) + "\n", "froude_series.csv": depths.to_csv(index=False),
        "froude_series_s850c01h.md": froude_markdown(froude, sand_depths, own_fit=sand_fit) + "\n",
        "froude_series_s850c01h.csv": sand_depths.to_csv(index=False),
    }
    for name in TABLES:
        write_text_atomically(out / name, texts[name], force)
    files = (*paths, *(out / name for name in TABLES[2:]), *(out / name for name in TABLES[:2]))
    return Reproduction(out, table, low_gravity, froude, depths, sand_depths, sand_fit, files)
