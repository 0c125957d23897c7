"""The discrete-element tier end to end on a tiny bed (issue 22; CI runs it, about a minute): input generation, the
LAMMPS run, the trace read back, the cache, the resume after a killed impact, the command line, and the refusals
(no LAMMPS, a run over its budget, a regolith without a grain size). The checks that need no run (synthetic bed logs
and traces, a stand-in engine) are tests/test_dem_checks.py; the heavy runs are benchmarks, not tests."""

import json
import math
import shutil
import warnings

import numpy as np
import pytest

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.physics import load_model
from touchdown.workflows import build_scene
from touchdown.workflows.dem import dem
from touchdown.workflows.dem import lammps as engine

#: A steel ball (8 mm, 2.09 g) at 0.5 m/s into the seed's glass beads at 1 g, in a box 2.5 diameters wide and 1.5
#: predicted depths deep: about 900 grains, a run of half a minute.
TINY = dict(mass="2.09 g", diameter="8 mm", body="earth_lab", regolith="glass_beads", contact_speed="0.5 m/s")
SIZES = dict(width_diameters=2.5, depth_penetrations=1.5)


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    catalog, model = load_catalog(), load_model()
    scene = build_scene(catalog, **TINY)
    cache = tmp_path_factory.mktemp("dem_cache")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = dem(scene, catalog, model, cache=cache, budget=600, **SIZES)
    return scene, catalog, model, cache, result


def test_the_tiny_bed_runs_and_gives_a_physical_trace(tiny):
    _, _, _, _, result = tiny
    assert 500 < result.grains < 3000 and not result.cached
    assert 0 < result.z_max < result.setup.depth and math.isfinite(result.t_stop) and result.t_stop > 0
    assert result.peak_deceleration > 0 and result.rebound_speed >= 0 and 0 <= result.energy_left < 1
    # the probe falls freely before contact, at its speed, and enters the bed after
    before = result.time < 0
    assert before.sum() >= 5 and abs(result.velocity[0] - 0.5) < 0.01 and result.depth[-1] > 0
    # lowered to the first grain under it, the probe meets the bed at its contact speed (the arrival check's case)
    assert result.velocity[np.argmax(result.time >= 0)] == pytest.approx(result.setup.contact_speed, rel=0.01)
    # within a factor of a few of the law (a narrow box and a shallow bed: the tiny bed checks the pipe, not the law)
    assert 0.2 < result.z_max / result.setup.predicted_depth < 5
    text = result.report()
    assert "assumed: Young's modulus" in text and "the box is 2.5 probe diameters wide" in text
    assert json.dumps(result.to_dict())


def test_the_trace_is_a_record_the_inversion_reads(tiny):
    scene, _, _, _, result = tiny
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        inversion = touchdown.invert(result.record(), mass="2.09 g", diameter="8 mm", body="earth_lab",
                                     regolith="glass_beads", seed=1)
    assert inversion.strength.regime in ("fracture", "rigid", "unidentifiable")
    assert inversion.fit is not None and inversion.fit.k > 0


def test_a_second_run_comes_from_the_cache_and_a_killed_impact_resumes_on_the_relaxed_bed(tiny):
    scene, catalog, model, cache, first = tiny
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        again = dem(scene, catalog, model, cache=cache, budget=600, **SIZES)
        assert again.cached and again.z_max == first.z_max
        folder = next(cache.iterdir())
        impact = next(folder.glob("impact-*"))
        bed_log = (folder / "bed.log").stat().st_mtime_ns
        for name in ("result.json", "trace.txt"):  # as if the impact had been killed
            (impact / name).unlink()
        resumed = dem(scene, catalog, model, cache=cache, budget=600, **SIZES)
        assert not resumed.cached and (folder / "bed.log").stat().st_mtime_ns == bed_log  # the bed was not rebuilt
        assert resumed.z_max == pytest.approx(first.z_max, rel=1e-9)
        # two impact points (off the centre) on the same bed, which comes from the cache
        two = dem(scene, catalog, model, cache=cache, budget=600, impacts=2, **SIZES)
    assert (folder / "bed.log").stat().st_mtime_ns == bed_log and len(list(folder.glob("impact-*"))) == 3
    assert len(two.points) == 2 and all(p[2] > 0 for p in two.points) and "impact points      2 on one bed" in two.report()


def test_the_command_line(tiny, tmp_path, capsys):
    *_, cache, first = tiny
    trace = tmp_path / "trace.csv"
    argv = ["dem", "--mass", "2.09 g", "--diameter", "8 mm", "--body", "earth_lab", "--regolith", "glass_beads",
            "--speed", "0.5 m/s", "--width", "2.5", "--depth", "1.5", "--cache", str(cache), "--trace", str(trace),
            "--json"]
    assert main(argv) == 0, capsys.readouterr().err
    out = json.loads(capsys.readouterr().out)
    assert out["z_max"]["value"] == pytest.approx(first.z_max) and out["cached"]
    assert trace.read_text().startswith("time [s],depth [m]\n")
    assert main(["invert", str(trace), "--mass", "2.09 g", "--diameter", "8 mm", "--body", "earth_lab",
                 "--regolith", "glass_beads"]) == 0, capsys.readouterr().err


def test_the_python_api(tiny):
    *_, cache, first = tiny
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = touchdown.dem(mass="2.09 g", diameter="8 mm", body="earth_lab", regolith="glass_beads", speed="0.5 m/s",
                               width=2.5, depth=1.5, cache=cache)
    assert result.cached and result.z_max == first.z_max


def test_refusals_are_one_clear_line(tiny, monkeypatch, capsys):
    scene, catalog, model, cache, _ = tiny
    with pytest.raises(InputError, match="estimated at .* the budget is 1 s"):
        dem(scene, catalog, model, cache=cache, budget=1.0, refresh=True, **SIZES)
    with pytest.raises(InputError, match="`seed` must be >= 0"):
        dem(scene, catalog, model, cache=cache, seed=-1, **SIZES)
    lander = build_scene(catalog, probe="mascot", regolith="glass_beads")
    with pytest.raises(InputError, match="the bed holds 6.64e\\+08 grains .* 162 grains across; a similar, smaller"):
        dem(lander, catalog, model, cache=cache, similar=False)
    # by default the lander runs as a similar scene, whose cost the budget then refuses
    with pytest.raises(InputError, match="estimated at .* the budget is 900 s"):
        dem(lander, catalog, model, cache=cache)
    ryugu = build_scene(catalog, probe="mascot")
    with pytest.raises(InputError, match="regolith ryugu has no grain size"):
        dem(ryugu, catalog, model, cache=cache)
    monkeypatch.setattr(shutil, "which", lambda *args, **kwargs: None)
    with pytest.raises(InputError, match=r"pip install 'touchdown-regolith\[dem\]'"):
        engine.version()
    assert main(["dem", "--probe", "mascot", "--regolith", "glass_beads", "--cache", str(cache)]) == 1
    assert "pip install 'touchdown-regolith[dem]'" in capsys.readouterr().err


def _bounced(tiny, up_speed):
    """The tiny run's result with its trace replaced: in at 0.2 m/s to 4 mm, stopped, back out through the surface
    at ``up_speed`` (0: it stays at the bottom)."""
    from dataclasses import replace

    _, _, _, _, result = tiny
    time = np.linspace(0.0, 0.2, 201)
    depth = np.where(time < 0.04, 0.2 * time - 2.5 * time**2, 0.004)
    velocity = np.where(time < 0.04, 0.2 - 5.0 * time, 0.0)
    if up_speed:
        out = time >= 0.1
        depth = np.where(out, 0.004 - up_speed * (time - 0.1), depth)
        velocity = np.where(out, -up_speed, velocity)
    return replace(result, time=time, depth=depth, velocity=velocity, t_stop=0.04)


def test_the_tiers_own_rebound_is_its_exit_speed_over_the_contact_speed(tiny, monkeypatch):
    """Issue 24, item 1: restitution 'dem' is the run's speed back through the surface over the contact speed; a
    probe that stays at the bottom of its crater has none (the crater rule)."""
    import touchdown
    import touchdown.workflows.dem as tier
    from touchdown.workflows.dem.rebound import dem_restitution, exit_speed

    assert exit_speed(_bounced(tiny, 0.05)) == pytest.approx(0.05, rel=1e-9)
    assert exit_speed(_bounced(tiny, 0.0)) == 0.0
    e = dem_restitution(_bounced(tiny, 0.05), 0.2)
    assert e.value == pytest.approx(0.25) and e.sigma == 0.0 and "one impact point" in e.source
    from touchdown.exceptions import TouchdownError

    with pytest.raises(TouchdownError, match="not a rebound"):  # out faster than in: refused, never capped
        dem_restitution(_bounced(tiny, 0.05), 0.04)
    monkeypatch.setattr(tier, "dem", lambda *args, **kwargs: _bounced(tiny, 0.05))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = touchdown.predict(**{k: v for k, v in TINY.items() if k != "contact_speed"}, speed="0.2 m/s",
                                   restitution="dem")
    assert result.hops is not None and result.hops.restitution.value == pytest.approx(0.25)


def test_a_probe_that_felt_the_floor_is_flagged(tiny):
    """The 1.33 m/s laboratory drop went 5x deeper than the law sized its bed for and stopped a grain above the floor:
    its depth is the bed's. Such a run says so (within a probe diameter of the floor, the series' margin), in its
    result and its report, and gives no rebound."""
    from dataclasses import replace

    _, _, _, _, result = tiny
    assert not result.floor_limited and result.floor_clearance > 0
    setup = result.setup
    felt = replace(result, z_max=setup.depth * setup.length_scale - 0.5 * setup.grain_diameter * setup.length_scale)
    assert felt.floor_limited and felt.to_dict()["floor_limited"] is True
    from touchdown.exceptions import TouchdownError
    from touchdown.workflows.dem.rebound import dem_restitution

    with pytest.raises(TouchdownError, match="felt its box's floor"):  # no rebound is taken from such a run
        dem_restitution(felt, 0.5)


def test_a_bed_that_does_not_relax_is_refused_with_its_energy(tmp_path, monkeypatch):
    """Issue 22: the 2.4 m/s laboratory bed ran out of relaxation chunks, and LAMMPS stopped on the loop variable it
    had deleted ('Substitution for illegal variable'). The chunks are counted apart from the loop now: a bed that
    does not relax within the chunks allowed is refused by name, with its energy per grain."""
    from touchdown.exceptions import TouchdownError

    monkeypatch.setattr(engine, "MAX_RELAX_CHUNKS", 1)
    monkeypatch.setattr(engine, "RELAX_ENERGY_SHARE", 1e-30)  # a criterion no bed meets
    catalog, model = load_catalog(), load_model()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(TouchdownError, match="the bed did not relax: its kinetic energy per grain is"):
            dem(build_scene(catalog, **TINY), catalog, model, cache=tmp_path, budget=600, **SIZES)


def test_an_oblique_impact_strikes_the_level_bed_at_its_angle(tiny):
    """Issue 22, item 1: the scene's incidence angle in the tier. The probe meets the bed at the normal speed
    v0 cos(theta) (the arrival check), slides along it the way it came, slower than it arrived, and the law beside it
    (which sizes the bed: the normal part's shallower depth) is the normal part's; a slope is refused."""
    from touchdown.workflows.common.oblique import Incidence

    scene, catalog, model, cache, head_on = tiny
    angle = math.radians(30.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = dem(scene, catalog, model, cache=cache, budget=600, incidence=Incidence(angle, 0.0), **SIZES)
        normal = touchdown.predict(**{k: v for k, v in TINY.items() if k != "contact_speed"}, speed="0.5 m/s",
                                   incidence_angle="30 deg")
    before = result.time < 0
    assert abs(result.velocity[before][-1] / (0.5 * math.cos(angle)) - 1) < 0.05
    assert result.setup.predicted_depth == pytest.approx(float(normal.z_max.to_value("m")), rel=1e-12)
    assert 0 < result.slide and abs(result.along_speed_at_stop) < 0.5 * math.sin(angle)  # it may rock back a little
    assert "along the bed" in result.report() and result.to_dict()["slide"]["unit"] == "m"
    assert math.isnan(head_on.slide) and "slide" not in head_on.to_dict()
    with pytest.raises(InputError, match="level bed"):
        dem(scene, catalog, model, cache=cache, incidence=Incidence(angle, math.radians(10.0)), **SIZES)


def test_a_cache_whose_impacts_are_done_is_read_without_its_bed(tiny, tmp_path, monkeypatch):
    """A cache carried elsewhere without its bed restart files (the large part) is read as it is: every impact done,
    the bed is not relaxed again and LAMMPS is not started; an impact still to run rebuilds the bed it needs."""
    import touchdown.workflows.dem.run as run_module

    scene, catalog, model, cache, first = tiny
    carried = tmp_path / "carried"
    shutil.copytree(cache, carried)
    for restart in carried.rglob("bed.restart"):
        restart.unlink()

    def no_engine(*args, **kwargs):
        raise AssertionError("LAMMPS was started for a cached result")

    monkeypatch.setattr(run_module, "run_stage", no_engine)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        again = dem(scene, catalog, model, cache=carried, budget=600, **SIZES)
        assert again.cached and again.z_max == first.z_max and again.grains == first.grains
        with pytest.raises(AssertionError, match="LAMMPS was started"):  # a new point needs the bed
            dem(scene, catalog, model, cache=carried, budget=600, impacts=4, **SIZES)
