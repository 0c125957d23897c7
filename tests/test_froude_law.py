"""The Froude-aware law (issue 23): the seed's own inside its Froude range (to the last bit), continuous at the knee,
its finite microgravity limit, its fit recovering the constants of a series it made, and the refusals."""

import math

import numpy as np
import pytest
from astropy.table import Table
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.exceptions import CatalogError, InputError
from touchdown.physics.constant import Constant
from touchdown.physics.laws import SEED_FROUDE_MAX, SEED_FROUDE_MIN, DragLaw, FroudeAware, froude_factors
from touchdown.workflows.calibrate.froude import fit_froude_law

#: The bootstrap's spread of a series made without scatter is zero to rounding.
EXACT_SERIES_ATOL = 1e-9
#: Two fits of one constant agree when they differ by less than this many standard errors of their difference (the
#: two-sided 95 % level of a normal difference).
AGREEMENT_SIGMAS = 2.0
LAW = FroudeAware(Constant(3.0, 0.5, "test"), Constant(0.4, 0.05, "test"))


def test_inside_the_seed_range_it_is_the_seed_law_to_the_last_bit():
    d1s, ks = np.array([0.01, 0.02, 0.03]), np.array([1.0, 2.0, 3.0])
    # Fr = v^2 / (g D): 1, 10, 50.2 (the knee itself)
    scene = {"contact_speed": np.sqrt(np.array([1.0, 10.0, SEED_FROUDE_MAX]) * 9.8 * 0.01), "gravity": 9.8,
             "diameter": 0.01}
    d1, k = LAW.rigid_drag(d1s, ks, scene)
    seed_d1, seed_k = DragLaw().rigid_drag(d1s, ks, scene)
    assert np.array_equal(d1, seed_d1) and np.array_equal(k, seed_k)


@settings(max_examples=200, deadline=None)
@given(st.floats(0.0, 100.0), st.floats(0.0, 3.0), st.floats(1e-3, 1e8))
def test_the_factors_are_monotone_bounded_and_continuous_at_the_knee(a, beta, froude):
    phi_d, phi_k = froude_factors(froude, a, beta)
    assert 1.0 <= phi_d <= 1 + a + 1e-12 and 0.0 <= phi_k <= 1.0
    more_d, more_k = froude_factors(froude * 2, a, beta)
    assert more_d >= phi_d - 1e-12 and more_k <= phi_k + 1e-12
    at_knee = froude_factors(SEED_FROUDE_MAX * (1 + 1e-12), a, beta)
    assert at_knee[0] == pytest.approx(1.0, abs=1e-9) and at_knee[1] == pytest.approx(1.0, abs=1e-9)


def test_the_microgravity_limit_is_finite_for_d1_and_zero_for_k():
    phi_d, phi_k = froude_factors(math.inf, 3.0, 0.4)
    assert phi_d == pytest.approx(4.0) and phi_k == 0.0
    assert froude_factors(0.0, 3.0, 0.4) == (1.0, 1.0)


def test_the_law_names_its_constants_and_clips_its_draws():
    assert set(LAW.constants()) == {"froude_d1_rise", "froude_k_exponent"}
    assert np.all(LAW.clip("froude_k_exponent", np.array([-0.1, 0.2])) == np.array([0.0, 0.2]))
    # a Monte Carlo draw replaces a constant by name
    scene = {"contact_speed": math.sqrt(4000 * 9.8 * 0.01), "gravity": 9.8, "diameter": 0.01}
    d1, _ = LAW.rigid_drag(1.0, 1.0, scene, {"froude_d1_rise": 0.0})
    assert d1 == 1.0
    with pytest.raises(InputError, match="`froude_d1_rise` must be >= 0"):
        FroudeAware(Constant(-1.0, 0.0, "bad"), Constant(0.4, 0.0, "x"))
    with pytest.raises(InputError, match="`froude_k_exponent` must be >= 0"):
        FroudeAware(Constant(1.0, 0.0, "x"), Constant(math.nan, 0.0, "bad"))


def _series(a: float, beta: float, scatter: float = 0.0, seed: int = 0) -> Table:
    """A series table made by the Froude-aware law itself (levels 0.7 on 1/d1 and 1.3 on k over the lithostatic
    law, the same at every Froude number), three points a scene, with a log-normal point scatter."""
    rng = np.random.default_rng(seed)
    rows = []
    for gravity in (9.81, 1.0, 0.1, 0.01, 0.001):
        for speed in (0.1, 0.2):
            froude = speed**2 / (gravity * 0.01)
            phi_d, phi_k = froude_factors(froude, a, beta)
            for point in range(3):
                noise = np.exp(scatter * rng.standard_normal(2))
                rows.append({"regolith": "glass_beads", "gravity": gravity, "contact_speed": speed, "froude": froude,
                             "point": point, "probe_mass": 4.08e-3, "probe_diameter": 0.01, "z_max": 0.01, "t_stop": 0.1,
                             "law_d1": 0.02, "law_k": 0.5 * gravity,
                             "inverse_d1": 0.7 / (0.02 * phi_d) * noise[0], "k": 1.3 * 0.5 * gravity * phi_k * noise[1]})
    return Table(rows=rows)


def test_the_fit_recovers_the_constants_of_a_series_the_law_made():
    fit = fit_froude_law(_series(3.0, 0.4), samples=50)
    assert fit.d1_rise.value == pytest.approx(3.0, rel=1e-6) and fit.k_exponent.value == pytest.approx(0.4, rel=1e-9)
    assert fit.d1_rise.sigma < EXACT_SERIES_ATOL and fit.k_exponent.sigma < EXACT_SERIES_ATOL
    assert fit.reference_scenes == 4 and len(fit.scenes) == 10  # Fr 1, 4, 10, 40 set the level
    assert isinstance(fit.law(), FroudeAware) and "froude_d1_rise" in fit.report()


def test_the_bootstrap_spread_covers_the_truth_of_a_scattered_series():
    """With a 20 % point scatter, the fitted constants lie within 3 bootstrap sigmas of the truth."""
    fit = fit_froude_law(_series(3.0, 0.4, scatter=0.2, seed=3), samples=400, seed=1)
    assert abs(fit.d1_rise.value - 3.0) < 3 * fit.d1_rise.sigma + 1e-9 and fit.d1_rise.sigma > 0
    assert abs(fit.k_exponent.value - 0.4) < 3 * fit.k_exponent.sigma and fit.k_exponent.sigma > 0


def test_a_series_without_scenes_on_both_sides_of_the_knee_is_refused():
    table = _series(3.0, 0.4)
    with pytest.raises(CatalogError, match="inside the seed's Froude range .* and beyond it; it has 4 and 0"):
        fit_froude_law(table[table["froude"] <= SEED_FROUDE_MAX], samples=10)
    with pytest.raises(InputError, match="`samples` must be a whole number >= 1, got 0"):
        fit_froude_law(table, samples=0)


def test_the_shipped_constants_are_the_fit_of_the_shipped_series():
    """The law's defaults are fit_froude_law on catalogs/experiments/dem_gravity_series.ecsv (to the digits they are
    written with), and its calibrated Froude range ends at the series' largest Froude number."""
    from touchdown.catalogue.evidence import read_reference
    from touchdown.physics.laws import SERIES_FROUDE_MAX

    fit = fit_froude_law()
    law = FroudeAware()
    for fitted, shipped in ((fit.d1_rise, law.d1_rise), (fit.k_exponent, law.k_exponent)):
        assert shipped.value == pytest.approx(fitted.value, rel=1e-3, abs=1e-6)
        assert shipped.sigma == pytest.approx(fitted.sigma, rel=1e-2, abs=1e-6)
    assert float(np.max(read_reference("dem_series")["froude"])) == pytest.approx(SERIES_FROUDE_MAX)


def test_each_case_interval_holds_its_nominal_and_the_bracket_of_intervals_holds_the_series():
    """Issue 23, item 2: each case's 5-95 % over the model's constants holds its nominal z_max; the bracket of the
    cases' intervals holds every impact point of every series scene from the seed's lowest Froude number up (the
    nominal bracket, of zero width where the cases coincide, cannot). Below it, at 9.81 m/s2 (Fr 0.41), the series
    regenerated on settled beds goes shallower than every case's 5 % (docs/validation.md says so): a known failure of
    the law, kept visible here. The draws are seeded (the same table twice), and an interval of fewer than 2 draws
    is refused."""
    from touchdown.catalogue import load_catalog
    from touchdown.physics.constants import load_model
    from touchdown.workflows.calibrate.froude import series_depths

    catalog, model = load_catalog(), load_model()
    depths = series_depths(catalog, model, samples=500)
    for case in ("lithostatic", "n0", "froude"):
        assert (depths[f"z_low_{case}"] <= depths[f"z_max_{case}"]).all()
        assert (depths[f"z_max_{case}"] <= depths[f"z_high_{case}"]).all()
    calibrated = depths["froude"] >= SEED_FROUDE_MIN
    assert depths.loc[calibrated, "interval_holds"].all()
    assert not depths.loc[~calibrated & (depths["contact_speed"] > 0.15), "interval_holds"].any()  # the law too deep
    assert not depths["bracket_holds"].all()
    assert depths.equals(series_depths(catalog, model, samples=500))
    with pytest.raises(InputError, match="at least 2 draws"):
        series_depths(catalog, model, samples=1)


def test_the_law_fitted_on_glass_beads_holds_the_sand_series_only_through_its_interval():
    """The S850C01h sand's series, which no constant was fitted on (docs/validation.md): the cases' 5-95 % over the
    model's constants holds the series' mean at every scene, while the cases' nominal z_max hold it at none (at
    9.81 m/s2 every option is 1.23-1.38 times too deep; from Fr 2.7 on every option is shallower than the sand, down
    to 0.72 of it). The Froude-aware law is the deepest case beyond the seed's range, closest to the sand there. The
    sand alone fits a k exponent (0.40 +- 0.08) that agrees with the glass beads' (0.51 +- 0.04): 1.2 standard
    errors of their difference apart. It was within one sigma of the sand's own fit until the 0.001 m/s2 scene came
    in and narrowed that fit from +- 0.21."""
    from touchdown.catalogue import load_catalog
    from touchdown.catalogue.evidence import read_reference
    from touchdown.physics.constants import load_model
    from touchdown.workflows.calibrate.froude import series_depths

    sand = read_reference("dem_series_s850c01h")
    depths = series_depths(load_catalog(), load_model(), table=sand, samples=500)
    assert depths["interval_holds_mean"].all() and not depths["bracket_holds_mean"].any()
    beyond = depths["froude"] > SEED_FROUDE_MAX
    assert (depths.loc[beyond, "ratio_froude"] > depths.loc[beyond, "ratio_lithostatic"]).all()
    assert (depths.loc[depths["froude"] > 2, "ratio_lithostatic"] < 1).all()
    glass, alone = fit_froude_law(), fit_froude_law(sand, samples=200)
    difference = abs(alone.k_exponent.value - glass.k_exponent.value)
    assert difference < AGREEMENT_SIGMAS * math.hypot(alone.k_exponent.sigma, glass.k_exponent.sigma)
    assert "series of S850C01h (catalogs/experiments/dem_gravity_series_S850C01h.ecsv" in alone.k_exponent.source
    assert "series of glass_beads (catalogs/experiments/dem_gravity_series.ecsv" in glass.k_exponent.source
