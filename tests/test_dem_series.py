"""The discrete-element gravity series (issue 22, item 2): the drag fit on traces the law itself makes (no LAMMPS),
the similar scene's stiffness and low-gravity bed, the plan's refusals, and a one-scene series on a tiny bed end to
end (LAMMPS, about a minute): the table with its units and provenance, the cache, the command line."""

import json
import math
import warnings

import numpy as np
import pytest
from astropy.table import Table

from touchdown.catalogue import load_catalog
from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.kernels.trajectory import sample_motion
from touchdown.physics import load_model
from touchdown.workflows import build_scene
from touchdown.workflows.dem import dem_setup
from touchdown.workflows.dem.drag_fit import fit_drag
from touchdown.workflows.dem.lammps import bed_script
from touchdown.workflows.dem.result import DemResult
from touchdown.workflows.dem.series import COLUMNS, SeriesPlan, run_series, series_setups, series_table, traces_table
from touchdown.workflows.dem.setup import POUR_GRAVITY, STIFFNESS_NUMBER, matched_youngs_modulus

#: A fit to a trace the law made recovers its d1 and k to the fit's tolerance (1e-10 in the log), loosened by the
#: spline interpolation of sample_motion between its 2,000 exact samples.
RECOVERY_RTOL = 1e-5

SCENE = dict(mass="4.08 g", diameter="10 mm", regolith="glass_beads", contact_speed="0.2 m/s")


def _law_trace(gravity: float, d1: float, k: float) -> DemResult:
    """A DemResult whose trace is the seed's law (d1 [m], k [N/m]) with 400 samples to twice its stop."""
    catalog = load_catalog()
    scene = build_scene(catalog, gravity=f"{gravity} m/s2", **SCENE)
    setup = dem_setup(scene, catalog.get("regolith", "glass_beads"), 0.01, 0.05)
    stop = 0.5 if math.isinf(d1) else 0.05
    times = np.linspace(-0.005, 2 * stop, 400)
    probe = sample_motion(setup.probe_mass, d1, k, gravity, setup.contact_speed, np.linspace(0, 1, 2))  # warm
    del probe
    depth, velocity, _ = sample_motion(setup.probe_mass, d1, k, gravity, setup.contact_speed, times)
    return DemResult(setup, times, depth, velocity, np.zeros_like(times), float(depth.max()), math.nan, 0.0, 0.0,
                     0.0, 1, "test", 0.0)


def test_the_drag_fit_recovers_the_law_that_made_the_trace():
    truth_d1, truth_k = 0.012, 2.5
    result = _law_trace(9.81, truth_d1, truth_k)
    fit = fit_drag(result, 2 * truth_d1, 0.4 * truth_k)
    assert fit.d1 == pytest.approx(truth_d1, rel=RECOVERY_RTOL) and fit.k == pytest.approx(truth_k, rel=RECOVERY_RTOL)
    assert fit.rms < 1e-6 * result.z_max and fit.samples == int((result.time >= 0).sum())
    assert json.dumps(fit.to_dict())


def test_a_trace_without_inertial_drag_fits_d1_infinite():
    """A slow drop feels no inertial drag the fit can find: 1/d1 goes to its bound 0, d1 is reported infinite."""
    result = _law_trace(9.81, math.inf, 2.5)
    fit = fit_drag(result, 0.01, 1.0)
    assert fit.inverse_d1 < 1e-3 and fit.k == pytest.approx(2.5, rel=1e-4)
    assert fit.d1 > 1e3 or math.isinf(fit.d1)
    with pytest.raises(ValueError, match="positive finite start"):
        fit_drag(result, -1.0, 1.0)


def test_a_similar_scene_keeps_the_checked_stiffness_number_and_pours_its_bed_at_1_g():
    catalog = load_catalog()
    low = build_scene(catalog, gravity="0.01 m/s2", **SCENE)
    setup = dem_setup(low, catalog.get("regolith", "glass_beads"), 0.02, 1.0, youngs_modulus="matched")
    assert setup.youngs_modulus == pytest.approx(STIFFNESS_NUMBER * setup.grain_density * 0.2**2)
    assert setup.youngs_modulus == pytest.approx(matched_youngs_modulus(setup.grain_density, 0.2, 0.01, 0.01))
    assert setup.pour_gravity == POUR_GRAVITY and any("poured and settled at 9.81" in a for a in setup.assumptions)
    script = bed_script(setup)
    # settled at the pour gravity, then relaxed at the scene's, each stage checked
    assert script.index("gravity 9.81 vector") < script.index("gravity 0.01 vector")
    assert script.count("TOUCHDOWN relaxed chunks") == 2
    one_g = dem_setup(build_scene(catalog, gravity="9.81 m/s2", **SCENE), catalog.get("regolith", "glass_beads"),
                      0.02, 0.05)
    assert one_g.pour_gravity == 9.81 and bed_script(one_g).count("TOUCHDOWN relaxed chunks") == 1
    with pytest.raises(InputError, match="`youngs_modulus` must be a number of Pa or 'matched'"):
        dem_setup(low, catalog.get("regolith", "glass_beads"), 0.02, 1.0, youngs_modulus="soft")
    with pytest.raises(InputError, match="`impact_stops` must be a positive"):
        dem_setup(low, catalog.get("regolith", "glass_beads"), 0.02, 1.0, impact_stops=math.nan)


@pytest.mark.parametrize("bad, match", [
    (dict(gravities=()), "`gravities` of a series"), (dict(gravities=(9.81, -1.0)), "`gravities` of a series"),
    (dict(speeds=(math.nan,)), "`speeds` of a series"), (dict(impacts=0), "`impacts` must be"),
    (dict(grains_across=0.0), "`grains_across`"), (dict(width_diameters=math.inf), "`width_diameters`"),
])
def test_a_series_plan_refuses_what_cannot_be_run(bad, match):
    with pytest.raises(InputError, match=match):
        SeriesPlan(**bad)


def test_the_series_probe_is_five_grains_across_and_the_ladder_spans_the_mission_froude_numbers():
    catalog, model = load_catalog(), load_model()
    plan = SeriesPlan()
    mass, diameter = plan.probe(catalog)
    assert diameter == pytest.approx(5 * 2e-3) and mass == pytest.approx(7800 * math.pi / 6 * 0.01**3)
    setups = series_setups(plan, catalog, model)
    froude = sorted(s.contact_speed**2 / (s.gravity * s.probe_diameter) for s, _, _ in setups)
    # nine ladder scenes to the mission range (MASCOT ~250), and the collapse scene at the Fr = 10 of another gravity
    assert len(setups) == 10 and froude[0] < 1 and froude[-1] == pytest.approx(1000)
    matched = [s for s, _, _ in setups if math.isclose(s.contact_speed**2 / (s.gravity * s.probe_diameter), 10.0)]
    assert sorted(s.gravity for s in matched) == [0.1, 1.0]
    assert len(series_setups(SeriesPlan(max_froude=math.inf), catalog, model)) == 11  # Fr 4,000 left out by default
    assert len(series_setups(SeriesPlan(gravities=(9.81,)), catalog, model)) == 2  # no match: no collapse scene
    with pytest.raises(InputError, match="regolith ryugu has no grain size"):
        SeriesPlan(regolith="ryugu").probe(catalog)


TINY_PLAN = dict(gravities=(9.81,), speeds=(0.3,), impacts=2, width_diameters=2.0, depth_penetrations=1.5,
                 grains_across=4.0, impact_stops=1.0)


@pytest.fixture(scope="module")
def tiny_series(tmp_path_factory):
    cache = tmp_path_factory.mktemp("series_cache")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        series = run_series(SeriesPlan(**TINY_PLAN), load_catalog(), load_model(), cache=cache, budget=600)
    return cache, series


def test_a_tiny_series_runs_fits_and_writes_its_table(tiny_series, tmp_path):
    cache, series = tiny_series
    rows = series.rows
    assert len(rows) == 2 and [r["point"] for r in rows] == [0, 1]
    for row in rows:
        assert 0 < row["z_max"] < row["bed_depth"] and row["k"] > 0 and row["inverse_d1"] >= 0
        # the fit follows the trace to a share of the depth (a DEM trace is not the law's exactly)
        assert row["fit_rms"] < 0.2 * row["z_max"]
        assert row["froude"] == pytest.approx(0.3**2 / (9.81 * row["probe_diameter"]))
    table = series_table(series)
    path = tmp_path / "series.ecsv"
    table.write(path, format="ascii.ecsv")
    back = Table.read(path, format="ascii.ecsv")
    assert set(back.colnames) == set(COLUMNS) and str(back["z_max"].unit) == "m" and str(back["k"].unit) == "N / m"
    assert back.meta["provenance"]["lammps"].startswith("22 Jul 2025") and "touchdown dem series" in back.meta["regenerate"]
    traces = traces_table(series)
    assert set(np.unique(traces["point"])) == {0, 1} and str(traces["depth"].unit) == "m"
    assert "impacts" in series.report() and json.dumps(series.to_dict(), default=str)


def test_the_series_command_reuses_the_cache_and_refuses_over_budget(tiny_series, tmp_path, capsys):
    cache, series = tiny_series
    out = tmp_path / "s.ecsv"
    argv = ["dem", "series", "--gravities", "9.81", "--speeds", "0.3", "--impacts", "2", "--cache", str(cache),
            "--out", str(out)]
    # the command's plan is the shipped one (box, probe), so this series is not the tiny one: it is refused on budget
    assert main([*argv, "--budget", "1"]) == 1
    assert "the series is estimated at" in capsys.readouterr().err and not out.exists()
    assert main(["dem", "series", "--gravities", "9.81,x"]) == 2


def test_a_similar_scene_keeps_the_froude_number_and_its_trace_scales_back_to_the_scene_asked(tmp_path):
    """A 24 mm steel ball at 1 m/s on 2 mm beads runs as a 12 mm ball (6 grains) at 1/sqrt(2) m/s; a trace that is
    the law's in the similar scene reads back as the law's in the scene asked (the law is exactly Froude-similar)."""
    from touchdown.physics.drag import drag_parameters
    from touchdown.workflows.dem.result import read_trace

    catalog = load_catalog()
    mass = 7800 * math.pi / 6 * 0.024**3
    scene = build_scene(catalog, mass=f"{mass!r} kg", diameter="24 mm", gravity="9.81 m/s2", regolith="glass_beads",
                        contact_speed="1 m/s")
    regolith = catalog.get("regolith", "glass_beads")
    setup = dem_setup(scene, regolith, 0.02, 0.05, similar=True)
    assert setup.length_scale == pytest.approx(2.0) and setup.probe_diameter == pytest.approx(0.012)
    assert setup.contact_speed**2 / (9.81 * setup.probe_diameter) == pytest.approx(1.0 / (9.81 * 0.024))
    assert setup.probe_mass == pytest.approx(mass / 8) and any("a similar scene" in n for n in setup.notes)
    assert dem_setup(scene, regolith, 0.02, 0.05).length_scale == 1.0  # small enough to run as it is

    def law(m, d, v):
        drag = drag_parameters(load_model(), m, d, 9.81, v, 0.45, 1500.0, 1.5e8)
        return float(drag.d1), float(drag.k)

    m_s, d_s, v_s = setup.probe_mass, setup.probe_diameter, setup.contact_speed
    d1_s, k_s = law(m_s, d_s, v_s)
    times = np.concatenate([np.linspace(-0.002, 0, 11)[:-1], np.linspace(0, 0.06, 290)])  # a sample at contact
    depth, velocity, accel = sample_motion(m_s, d1_s, k_s, 9.81, v_s, times)
    force = np.where(times <= 0, 0.0, m_s * (9.81 - accel)) - m_s * 9.81  # the law's drag on the probe, and gravity
    trace = tmp_path / "trace.txt"
    np.savetxt(trace, np.column_stack([times - times[0], 0.1 - depth, -velocity, force]), header="time z vz fz")
    result = read_trace(trace, setup, "test", 0.0, 0)
    d1, k = law(mass, 0.024, 1.0)
    full_depth, full_velocity, _ = sample_motion(mass, d1, k, 9.81, 1.0, result.time)
    inside = result.time >= 0
    assert np.allclose(result.depth[inside], full_depth[inside], rtol=1e-6, atol=1e-9)
    assert np.allclose(result.velocity[inside], full_velocity[inside], rtol=1e-6, atol=1e-9)


def test_the_laboratory_comparison_runs_each_glass_bead_drop_at_1_g(monkeypatch):
    """laboratory_drops with the engine faked (the real runs are docs/validation.md's): one row per glass-bead drop
    of Table 2, the measured depth and its error beside the tier's and the law's."""
    from touchdown.workflows.dem import laboratory
    from touchdown.workflows.dem.setup import dem_setup as real_setup

    calls = []

    def fake_dem(scene, catalog, model, **options):
        calls.append((scene.contact_speed, options))
        setup = real_setup(scene, catalog.get("regolith", "glass_beads"), 0.005, 0.02,
                           width_diameters=options["width_diameters"], youngs_modulus=options["youngs_modulus"],
                           similar=options["similar"])
        return DemResult(setup, np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), 0.004, 0.02, 100.0, 0.0, 0.0,
                         1000, "fake", 1.0, points=((0, 0, 0.004, 0.02, 100.0, 0.0), (0, 0, 0.005, 0.02, 100.0, 0.0)))

    monkeypatch.setattr(laboratory, "dem", fake_dem)
    table = laboratory.laboratory_drops(load_catalog(), load_model(), speeds=[0.48, 2.4])
    assert list(table["contact_speed"]) == [0.48, 2.4] and all(o["similar"] is False for _, o in calls)
    assert all(o["youngs_modulus"] == "matched" and o["width_diameters"] == 4.0 for _, o in calls)
    assert table["measured_z_max"].iloc[0] == pytest.approx(0.00264) and table["measured_z_max_err"].iloc[0] > 0
    assert table["dem_z_max"].iloc[0] == pytest.approx(0.0045) and table["dem_z_spread"].iloc[0] > 0


#: The shipped series: the glass beads' (the Froude-aware law's calibration set) and the S850C01h sand's.
SHIPPED_SERIES = (("dem_series", "glass_beads"), ("dem_series_s850c01h", "S850C01h"))
#: Two scenes at one Froude number agree when their mean z/D differ by less than this many standard errors of the
#: difference (each scene's error: the standard deviation of its impact points over the square root of their count).
COLLAPSE_ERRORS = 2.0


@pytest.mark.parametrize(("name", "regolith"), SHIPPED_SERIES)
def test_a_shipped_series_collapses_on_the_froude_number(name, regolith):
    """Issue 22, item 3: the depth over the probe diameter is the same at the same Froude number, reached at two
    gravities (0.1 m/s2 at 0.1 m/s and 1 m/s2 at 0.316 m/s: Fr 10 for the glass beads' 10 mm probe, 6.7 for the
    sand's 15 mm), within the scatter between impact points (3 % apart on the glass beads, 8 % on the sand). The
    shipped series is one regolith's, with its provenance, and its traces are in the catalogue beside it."""
    from touchdown.catalogue.evidence import read_reference

    table = read_reference(name)
    assert set(table["regolith"]) == {regolith} and f"--regolith {regolith}" in table.meta["regenerate"]
    assert {"lammps", "date", "impact_wall_time"} <= set(table.meta["provenance"])
    froude, gravity = np.asarray(table["froude"]), np.asarray(table["gravity"])
    depth = np.asarray(table["z_max"]) / np.asarray(table["probe_diameter"])
    shared = {round(float(f), 6) for f in froude if np.unique(gravity[np.isclose(froude, f, rtol=1e-3)]).size > 1}
    assert len(shared) == 1  # the collapse scene's Froude number, reached at two gravities
    matched = np.isclose(froude, shared.pop(), rtol=1e-3)
    scenes = [depth[matched & (gravity == g)] for g in np.unique(gravity[matched])]
    assert len(scenes) == 2 and all(s.size >= 3 for s in scenes)
    (a, b) = scenes
    error = math.sqrt(a.var(ddof=1) / a.size + b.var(ddof=1) / b.size)
    assert abs(a.mean() - b.mean()) < COLLAPSE_ERRORS * error, (a.mean(), b.mean(), error)
    traces = read_reference(name.replace("series", "traces"))
    assert {(float(g), float(v)) for g, v in zip(traces["gravity"], traces["contact_speed"], strict=True)} == {
        (float(g), float(v)) for g, v in zip(table["gravity"], table["contact_speed"], strict=True)}
