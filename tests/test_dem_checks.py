"""The discrete-element tier's checks that need no LAMMPS run (issue 22): the time step, the stage lock, the refusal
of a bed that is not ready (a probe not placed, grains still falling or raining), the reading of a trace (an arrival
faster than asked, a grazing first touch) and the engine's driver (its progress, an interrupt), each on a synthetic
bed log, trace or stand-in engine. The end-to-end run on a tiny bed is tests/test_dem.py."""

import re
import stat
import sys
import threading
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.catalogue import load_catalog
from touchdown.exceptions import TouchdownError
from touchdown.workflows import build_scene
from touchdown.workflows.dem import dem_setup
from touchdown.workflows.dem import lammps as engine
from touchdown.workflows.dem.lammps import LATTICE_SPACING, lattice_spacing
from touchdown.workflows.dem.result import read_trace
from touchdown.workflows.dem.run import _check_relaxed, run_once
from touchdown.workflows.dem.setup import collision_time

#: The tiny bed's scene of tests/test_dem.py (an 8 mm, 2.09 g steel ball at 0.5 m/s into the glass beads at 1 g),
#: set up without running it, its box sized from a 5 mm depth and a 20 ms stop.
TINY = dict(mass="2.09 g", diameter="8 mm", body="earth_lab", regolith="glass_beads", contact_speed="0.5 m/s")
SIZES = dict(width_diameters=2.5, depth_penetrations=1.5)


@pytest.fixture(scope="module")
def setup():
    catalog = load_catalog()
    return dem_setup(build_scene(catalog, **TINY), catalog.get("regolith", "glass_beads"), 0.005, 0.02, **SIZES)


def test_the_time_step_follows_the_hertz_collision_time(setup):
    """t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5): doubling E shortens it by 2^(2/5), the speed by 2^(1/5)."""
    base = collision_time(2e-3, 2500.0, 1e7, 0.3, 1.0)
    assert collision_time(2e-3, 2500.0, 2e7, 0.3, 1.0) == pytest.approx(base / 2**0.4)
    assert collision_time(2e-3, 2500.0, 1e7, 0.3, 2.0) == pytest.approx(base / 2**0.2)
    assert setup.time_step < 0.1 * collision_time(setup.grain_diameter, setup.grain_density, 1e7, 0.3, 0.5)


def test_a_stage_asked_for_twice_at_once_runs_once(tmp_path):
    """Issue 22: two processes on one cache once ran one stage together. run_once holds a lock on the stage: the
    second caller waits for the first and reads its product; refresh makes it again."""
    product, lock, made = tmp_path / "result.json", tmp_path / "lock", []

    def make():
        made.append(threading.current_thread().name)
        time.sleep(0.3)  # long enough for the second caller to reach the lock
        product.write_text("{}")

    outcomes = {}
    threads = [threading.Thread(target=lambda n=n: outcomes.__setitem__(n, run_once(lock, product, make)), name=n)
               for n in ("first", "second")]
    threads[0].start()
    time.sleep(0.05)
    threads[1].start()
    for thread in threads:
        thread.join()
    assert made == ["first"] and outcomes == {"first": True, "second": False}
    assert run_once(lock, product, make) is False and run_once(lock, product, make, refresh=True) is True
    assert len(made) == 2


def test_a_bed_whose_probe_was_not_placed_is_refused(tmp_path):
    """A flier left the bed's highest grain above the box, the probe was placed outside it and LAMMPS created none:
    the impact would have run on nothing and reported a depth of 0 with exit 0. The bed stage is refused and its
    restart removed."""
    relaxed = "TOUCHDOWN relaxed chunks 1 energy_per_grain 1e-12 criterion 2e-10 hottest_grain 1e-11 limit 2e-9\n"
    (tmp_path / "bed.restart").write_text("x")
    _check_relaxed(relaxed + "group probe type 2\n1 atoms in group probe\n", tmp_path)
    assert (tmp_path / "bed.restart").exists()
    with pytest.raises(TouchdownError, match="the probe could not be placed above the bed"):
        _check_relaxed(relaxed + "Created 0 atoms\ngroup probe type 2\n0 atoms in group probe\n", tmp_path)
    assert not (tmp_path / "bed.restart").exists()


def test_a_bed_with_grains_still_falling_onto_it_is_refused(tmp_path):
    """A bed of 2-4 mm grains met the mean criterion with 6 % of its grains still falling onto it from up to 50 mm
    above its surface; the probe placed above the highest fell through them at ten times its contact speed. The
    hottest grain is now checked too, and such a bed refused by name."""
    (tmp_path / "bed.restart").write_text("x")
    falling = "TOUCHDOWN relaxed chunks 43 energy_per_grain 8.5e-10 criterion 9.6e-10 hottest_grain 1.1e-7 limit 9.6e-9\n"
    with pytest.raises(TouchdownError, match="hottest grain's 1.1e-7 J .* none may still be falling"):
        _check_relaxed(falling + "1 atoms in group probe\n", tmp_path)
    assert not (tmp_path / "bed.restart").exists()


def test_a_bed_with_small_grains_raining_at_their_terminal_speed_is_refused(tmp_path):
    """A bed of 2-4 mm sand met the mean and the hottest-grain bounds with 52 of its small grains still falling at
    their damped terminal speed (0.03 m/s, which goes as a grain's mass) onto it: the probe, lowered to the first
    grain under it, met that grain 0.1 mm lower than placed and the bed 0.25 mm lower, 8 % faster than asked. The pour
    now also bounds each grain's speed by half its own terminal speed."""
    (tmp_path / "bed.restart").write_text("x")
    line = ("TOUCHDOWN relaxed chunks 64 energy_per_grain 9.0e-11 criterion 9.6e-10 hottest_grain 8.4e-9 limit 9.6e-9 "
            "fastest_fall {} limit 0.5\n1 atoms in group probe\n")
    _check_relaxed(line.format(0.2), tmp_path)
    assert (tmp_path / "bed.restart").exists()
    with pytest.raises(TouchdownError, match="fastest grain moves at 0.98 of its damped terminal speed"):
        _check_relaxed(line.format(0.98), tmp_path)
    assert not (tmp_path / "bed.restart").exists()


def test_a_probe_that_meets_the_bed_faster_than_asked_is_refused(setup, tmp_path):
    """The probe released above the box's highest grain fell 2 mm more to the surface under it and met the bed at
    twice its contact speed (9.81 m/s2, 0.1 m/s). impact.in now lowers it to the first grain it would touch, and a
    trace whose arrival is not the contact speed is refused rather than read."""
    s = setup
    t = np.arange(400) * 1e-4
    fall = 0.002  # free fall before the first touch
    speed = np.sqrt(s.contact_speed**2 + 2 * s.gravity * np.minimum(s.contact_speed * t + 0.5 * s.gravity * t**2, fall))
    touching = s.contact_speed * t + 0.5 * s.gravity * t**2 >= fall
    force = np.where(touching, 5 * s.probe_mass * s.gravity, 0.0) - s.probe_mass * s.gravity
    trace = tmp_path / "trace.txt"
    np.savetxt(trace, np.column_stack([t, 0.05 - np.cumsum(speed) * 1e-4, -speed, force]))
    with pytest.raises(TouchdownError, match=r"met the bed at 0.\d+ m/s, not its contact speed 0.5 m/s"):
        read_trace(trace, s, "test", 0.0, 1)


def test_a_grazing_first_touch_is_the_contact(setup, tmp_path):
    """A grain standing above the surface grazes the probe (here 2e-4 of the peak force; 1.7 mN on the S850C01h sand
    at 9.81 m/s2) and the probe falls on to the bed 9 % faster: the graze, where the probe met the bed at its contact
    speed, is the contact. A share of the peak force (the rule until 2026-12-23) read the graze as free fall and
    took the later, faster arrival for the contact."""
    s = setup
    m, g, v0, dt = s.probe_mass, s.gravity, s.contact_speed, 1e-4
    peak = 5 * m * g
    force = np.zeros(400)  # the grains' force on the probe (upward)
    force[11:13] = 2e-4 * peak  # the graze
    force[60:] = peak  # the bed
    velocity, height = np.empty(400), np.empty(400)
    velocity[0], height[0] = v0 - 10 * g * dt, 0.05  # downward; it meets the grazing grain at sample 10 at v0
    for i in range(1, 400):
        velocity[i] = velocity[i - 1] + (g - force[i - 1] / m) * dt
        height[i] = height[i - 1] - velocity[i - 1] * dt
    trace = tmp_path / "trace.txt"
    np.savetxt(trace, np.column_stack([np.arange(400) * dt, height, -velocity, force - m * g]))
    result = read_trace(trace, s, "test", 0.0, 1)
    contact = int(np.argmax(result.time >= 0))
    assert result.time[contact] == 0.0 and result.velocity[contact] == pytest.approx(v0, rel=1e-12)
    assert velocity[60] > 1.09 * v0  # where the share of the peak force put the contact
    assert result.z_max == pytest.approx(height[10] - height.min(), rel=1e-12)


def test_a_running_stage_reports_its_progress(tmp_path, monkeypatch):
    """Issue 22: a stage tells its last step every few seconds while LAMMPS runs (a stand-in engine writes three
    thermo lines, a pause between each), and an engine's failure is its ERROR line."""
    fake = tmp_path / "lmp"
    fake.write_text(
        f"#!{sys.executable}\nimport sys, time\nlog = open(sys.argv[sys.argv.index('-log') + 1], 'w')\n"
        "log.write('Step Atoms v_z\\n'); log.flush()\n"
        "for step in (0, 100, 200):\n    log.write(f'  {step}   11  0.5\\n'); log.flush(); time.sleep(0.4)\n"
        "if 'fail' in open(sys.argv[sys.argv.index('-in') + 1]).read():\n"
        "    log.write('ERROR: the stand-in failed\\n'); log.flush(); sys.exit(1)\n"
    )
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setattr(engine, "executable", lambda name="lmp": str(fake))
    monkeypatch.setattr(engine, "PROGRESS_SECONDS", 0.1)
    steps = []
    log = engine.run_stage(tmp_path, "run\n", "impact", progress=steps.append)
    assert engine.last_step(log) == 200 and steps and steps == sorted(steps) and set(steps) <= {0, 100, 200}
    with pytest.raises(TouchdownError, match="the stand-in failed"):
        engine.run_stage(tmp_path, "fail\n", "impact", progress=steps.append)


def test_an_interrupted_stage_stops_its_engine(tmp_path, monkeypatch):
    """Ctrl-C (here: a progress callback that raises) stops LAMMPS at once instead of waiting for its run to end."""
    fake = tmp_path / "lmp"
    fake.write_text(
        f"#!{sys.executable}\nimport sys, time\nlog = open(sys.argv[sys.argv.index('-log') + 1], 'w')\n"
        "log.write('  100   11  0.5\\n'); log.flush(); time.sleep(60)\n"
    )
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setattr(engine, "executable", lambda name="lmp": str(fake))
    monkeypatch.setattr(engine, "PROGRESS_SECONDS", 0.2)

    def interrupt(step):
        raise KeyboardInterrupt

    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        engine.run_stage(tmp_path, "run\n", "impact", progress=interrupt)
    assert time.monotonic() - started < 20


def test_a_probe_that_creeps_to_rest_stops_when_its_speed_falls_below_the_rest_speed(setup, tmp_path):
    """Two of the three S850C01h points at 0.001 m/s2 ended still sinking at 2.5e-5 m/s, a quarter of their rest
    speed, with no zero of the speed: t_stop was NaN ('the run ended before the probe stopped') though the run had
    stopped on its own criterion. It is now the time the speed fell for good below the rest speed, and the run says
    so; a trace that ends above the rest speed, or below it for less than the span between the run's two rest
    checks, still has none."""
    s = setup
    m, g, v0, dt = s.probe_mass, s.gravity, s.contact_speed, 1e-4
    time = np.arange(2000) * dt
    velocity = np.where(time < 0.001, v0, v0 * np.exp(-(time - 0.001) / 0.01))  # downward, never reversing
    height = 0.05 - np.concatenate([[0.0], np.cumsum(velocity[:-1]) * dt])
    force = np.where(time < 0.001, 0.0, m * g + m * v0 / 0.01)  # the grains' force (upward), a touch from 1 ms
    trace = tmp_path / "trace.txt"
    np.savetxt(trace, np.column_stack([time, height, -velocity, force - m * g]))
    result = read_trace(trace, s, "test", 0.0, 1)
    crept = 0.001 + 0.01 * np.log(v0 / s.rest_speed)  # when v0 exp(-t / 10 ms) falls below the rest speed
    assert result.t_stop == pytest.approx(crept - 0.0009, abs=2 * dt)  # from the contact at 0.9 ms
    assert result.rebound_speed == 0.0 and any("crept to rest" in note for note in result.notes)
    held = s.extension_steps * s.time_step  # the span between two of the run's rest checks
    for end in (crept - 5 * dt, crept + 0.5 * held):  # still moving; below the rest speed for less than that span
        np.savetxt(trace, np.column_stack([time, height, -velocity, force - m * g])[: int(end / dt)])
        early = read_trace(trace, s, "test", 0.0, 1)
        assert np.isnan(early.t_stop) and any("ended before the probe stopped" in note for note in early.notes)


@settings(max_examples=200, deadline=None)
@given(cells=st.floats(1.0, 60.0), largest=st.floats(1e-4, 0.05))
def test_the_starting_lattice_fits_the_periodic_box(cells, largest):
    """The seed's sphere's 50.8 mm box on 2.51 mm cells left the lattice's last column 0.62 mm (centre to centre)
    from the first across the periodic side, and the stiff contact threw the overlapping grains into a mound
    under the probe. The spacing now divides the width into whole cells, at least LATTICE_SPACING largest grains
    each, so no two grains start closer across the side than inside the lattice."""
    width = cells * LATTICE_SPACING * largest
    spacing = lattice_spacing(width, largest)
    whole = round(width / spacing)
    assert whole >= 1 and width / spacing == pytest.approx(whole, rel=1e-12)
    assert spacing >= LATTICE_SPACING * largest * (1 - 1e-12)
    assert width / (whole + 1) < LATTICE_SPACING * largest * (1 + 1e-12)  # one cell more would be too small


def test_the_laboratory_bed_starts_on_a_lattice_that_fits_its_box():
    """The generated bed.in of the seed's 0.48 m/s drop (its 50.8 mm box): 20 cells of 2.54 mm, not 20.25 of 2.51."""
    catalog = load_catalog()
    scene = build_scene(catalog, probe="okubo2022_sphere", regolith="glass_beads", contact_speed="0.48 m/s")
    setup = dem_setup(scene, catalog.get("regolith", "glass_beads"), 0.0039, 0.025, width_diameters=4.0,
                      youngs_modulus="matched", similar=False)
    spacing = float(re.search(r"^lattice sc (\S+)$", engine.bed_script(setup), re.M).group(1))
    assert setup.width / spacing == pytest.approx(20, rel=1e-7)


def test_a_bed_whose_surface_is_not_level_is_refused(tmp_path):
    """The seed's 0.48 m/s drop's bed (grains started overlapping across the periodic sides) settled into a mound:
    the tops of its 4 x 4 columns spanned 25.8-35.4 mm, 4.4 of its largest grains, and the probe, struck at the
    centre, went twice as deep as the laboratory's. Such a bed is now refused by name; the poured beds' 0.5-0.7
    grains pass."""
    relaxed = ("TOUCHDOWN relaxed chunks 1 energy_per_grain 1e-12 criterion 2e-10 hottest_grain 1e-11 limit 2e-9\n"
               "TOUCHDOWN level high {} low {} limit 0.0043636364\n1 atoms in group probe\n")
    (tmp_path / "bed.restart").write_text("x")
    _check_relaxed(relaxed.format(0.0586614, 0.0566584), tmp_path)  # a sand bed at 1 m/s2: 2.0 mm
    assert (tmp_path / "bed.restart").exists()
    with pytest.raises(TouchdownError, match=r"surface is not level: .* span 9.54 mm \(25.83-35.37 mm\)"):
        _check_relaxed(relaxed.format(0.0353702095, 0.0258334150), tmp_path)
    assert not (tmp_path / "bed.restart").exists()
