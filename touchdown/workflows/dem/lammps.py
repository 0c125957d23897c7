"""LAMMPS as a process: the input files of a :class:`~touchdown.workflows.dem.setup.DemSetup`, the executable, and a
run. LAMMPS's Python module needs the MPI library on the loader path; the ``lmp`` executable does not, so touchdown
writes input files and runs ``lmp`` (under ``mpirun -np N`` for N > 1).

Two stages, each its own input file, so that a killed run resumes after the costly one: ``bed.in`` pours the bed on
a lattice, relaxes it under the scene's gravity with a viscous damping until its kinetic energy per grain falls below
RELAX_ENERGY_SHARE m_grain g d, no grain holds more than RELAX_HOTTEST_SHARE of it and none moves at more than
RELAX_FALLING_SHARE of its damped terminal speed (none is still falling onto the bed), checks that its surface is
level (LEVEL_TOLERANCE), and writes ``bed.restart``;
``impact.in`` reads it, lowers the probe to just above the first grain it would touch under its impact point
(started so that it meets the bed at the contact speed) and records the probe's height, vertical speed and vertical
force (gravity included) in ``trace.txt``.
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

from ...exceptions import InputError, TouchdownError
from .setup import (
    DEFAULT_PACKING,
    LEVEL_COLUMNS,
    LEVEL_TOLERANCE,
    MAX_IMPACT_EXTENSIONS,
    MAX_RELAX_CHUNKS,
    RELAX_ENERGY_SHARE,
    RELAX_FALLING_SHARE,
    RELAX_HOTTEST_SHARE,
    STOP_HELD_CHECKS,
    DemSetup,
)

INSTALL_HINT = "pip install 'touchdown-regolith[dem]' (LAMMPS with its GRANULAR package, and mpich)"
#: The grains start on a cubic lattice of at least this spacing (in largest diameters; :func:`lattice_spacing`), each
#: moved by up to JITTER of it.
LATTICE_SPACING = 1.15
JITTER = 0.05


def lattice_spacing(width: float, largest: float) -> float:
    """The starting lattice's spacing [m]: the smallest at least LATTICE_SPACING ``largest`` grain diameters that
    divides the periodic ``width`` [m] into whole cells. A spacing that does not divide it leaves the last column
    ``width mod spacing`` from the first across the periodic side: the seed's 12.7 mm sphere's 50.8 mm box on
    2.51 mm cells put grains of up to 2.2 mm 0.62 mm apart (centre to centre) there, and their overlap, on a contact
    stiff enough for 0.48 m/s, threw grains off the seam into a mound at the centre, where the probe strikes (the
    tops of the bed's 4 x 4 columns 9.5 mm apart)."""
    return width / max(1, math.floor(width / (LATTICE_SPACING * largest)))

#: Free fall the probe records before contact, in samples of its trace (the inversion places the contact on them).
FREE_FALL_SAMPLES = 12


def executable(name: str = "lmp") -> str:
    """The path of ``lmp`` (or ``mpirun``): on the PATH, or next to this Python (a virtual environment's bin).
    :class:`InputError` saying how to install it when it is missing."""
    found = shutil.which(name) or shutil.which(name, path=str(Path(sys.executable).parent))
    if found is None:
        raise InputError(f"touchdown dem needs LAMMPS's `{name}`, which is not installed: {INSTALL_HINT}")
    return found


def version() -> str:
    """The LAMMPS release, e.g. '22 Jul 2025 - Update 4' (part of a run's cache key and provenance)."""
    text = subprocess.run([executable(), "-h"], capture_output=True, text=True, check=False).stdout
    match = re.search(r"Simulator - (.+)", text)
    if match is None or "GRANULAR" not in text:
        raise InputError(f"this LAMMPS has no GRANULAR package: {INSTALL_HINT}")
    return match.group(1).strip()


def _contact(setup: DemSetup) -> str:
    """The Hertz-Mindlin contact of every pair (and of the floor), with rolling and twisting resistance."""
    s = setup
    return (f"hertz/material {s.youngs_modulus:.8g} {s.restitution:.8g} {s.poisson_ratio:.8g} tangential mindlin NULL "
            f"1.0 {s.friction:.8g} damping tsuji rolling sds {_rolling_stiffness(s):.8g} 0.0 {s.rolling_friction:.8g} "
            "twisting marshall")


def _rolling_stiffness(setup: DemSetup) -> float:
    """A rolling spring stiffness [N/m] of the order of the normal contact's at a 1 % overlap (it sets how fast the
    rolling resistance builds, not its limit, which is the rolling friction times the normal force)."""
    radius = setup.grain_diameter / 4  # of a pair of equal grains
    overlap = 0.01 * setup.grain_diameter
    return 2 * setup.youngs_modulus / (1 - setup.poisson_ratio**2) * math.sqrt(radius * overlap) / 3


def _common(setup: DemSetup, gravity: float | None = None) -> list[str]:
    s = setup
    gravity = s.gravity if gravity is None else gravity
    contact = _contact(s)
    return [
        "pair_style granular",
        f"pair_coeff * * {contact}",
        f"fix floor all wall/gran granular {contact} zplane 0.0 NULL",
        f"neighbor {0.3 * s.grain_diameter:.8g} multi",
        "neigh_modify delay 0 every 1 check yes",
        "comm_modify mode multi vel yes",
        "fix integrate all nve/sphere",
        f"fix gravity all gravity {gravity:.10g} vector 0 0 -1",
        f"timestep {s.time_step:.8g}",
    ]


def bed_script(setup: DemSetup) -> str:
    """``bed.in``: the lattice of grains, their sizes and density, the relaxation, the fliers removed (grains left above
    the lattice's top), the probe at rest above the highest grain (FREE_FALL_SAMPLES of its trace above it at the
    contact speed), ``bed.restart``."""
    s = setup
    smallest, largest = 2 * s.grain_diameter / (1 + s.grain_ratio), 2 * s.grain_diameter * s.grain_ratio / (1 + s.grain_ratio)
    spacing = lattice_spacing(s.width, largest)
    lattice_fraction = math.pi / 6 * s.grain_diameter**3 / spacing**3
    fill = s.depth * DEFAULT_PACKING / lattice_fraction  # the lattice is looser than the bed; it settles to its depth
    box_height = fill + 4 * s.probe_diameter + s.depth
    grain_mass = s.grain_density * math.pi / 6 * s.grain_diameter**3
    gap, _ = approach(s)
    probe_density = s.probe_mass / (math.pi / 6 * s.probe_diameter**3)
    damping = 2 * grain_mass * math.sqrt(s.pour_gravity / s.grain_diameter)  # a grain falls at half sqrt(g d)
    return "\n".join([
        "# touchdown dem: the bed (generated; see touchdown/workflows/dem/lammps.py)",
        "units si", "atom_style sphere", "dimension 3", "boundary p p fm", "newton off",
        f"region box block 0 {s.width:.8g} 0 {s.width:.8g} 0 {box_height:.8g} units box",
        "create_box 2 box",
        f"lattice sc {spacing:.8g}",
        f"region fill block 0 {s.width:.8g} 0 {s.width:.8g} {0.5 * spacing:.8g} {fill:.8g} units box",
        "create_atoms 1 region fill",
        "group bed type 1",
        # a lattice stacks into standing columns: each grain is moved and set falling at random, so the bed that
        # settles is a random packing
        f"displace_atoms bed random {JITTER * largest:.8g} {JITTER * largest:.8g} {JITTER * largest:.8g} {s.seed + 2} "
        "units box",
        *(f"variable v{axis} atom {math.sqrt(s.pour_gravity * s.grain_diameter):.8g}*(2*random(0,1,{s.seed + 3 + i})-1)"
          for i, axis in enumerate("xyz")),
        "velocity bed set v_vx v_vy v_vz units box",
        f"variable diameter atom {smallest:.8g}+{largest - smallest:.8g}*random(0,1,{s.seed + 1})",
        "set group bed diameter v_diameter",
        f"set group bed density {s.grain_density:.8g}",
        *_common(s, s.pour_gravity),
        "compute kinetic bed ke",
        "variable energy_per_grain equal c_kinetic/count(bed)",
        "compute grain_energy bed ke/atom",
        "compute hottest bed reduce max c_grain_energy",
        "variable hottest_grain equal c_hottest",
        # each grain's speed over its damped terminal speed m_i g / gamma at the pour gravity: 1 for one falling
        f"variable falling atom sqrt(vx^2+vy^2+vz^2)*{damping / s.pour_gravity:.8g}/mass",
        "compute fastest_fall bed reduce max v_falling",
        "variable fastest_fall equal c_fastest_fall",
        "thermo_style custom step atoms v_energy_per_grain v_hottest_grain v_fastest_fall",
        f"thermo {s.relax_steps}",
        f"fix damp bed viscous {damping:.8g}",
        *_relaxation(s, grain_mass, s.pour_gravity, "relax", falling=True),
        # a low-gravity bed: settled at the pour gravity, then relaxed (its overlaps eased) at the scene's
        *([f"fix gravity all gravity {s.gravity:.10g} vector 0 0 -1", *_relaxation(s, grain_mass, s.gravity, "ease")]
          if s.pour_gravity != s.gravity else []),
        "unfix damp",
        # a grain still above the lattice's top is a flier, not the bed (a stiff contact can launch one): it is
        # removed, so that the surface is the bed's and the probe is placed inside the box
        f"region above block INF INF INF INF {fill:.8g} INF units box",
        "delete_atoms region above",
        # the surface is level: the highest grain of each column of the box within LEVEL_TOLERANCE grains of the others
        "variable height atom z",
        f"compute columns bed chunk/atom bin/2d x lower {s.width / LEVEL_COLUMNS:.8g} y lower "
        f"{s.width / LEVEL_COLUMNS:.8g} units box",
        "compute tops bed reduce/chunk columns max v_height",
        "variable surface_high equal max(c_tops)",
        "variable surface_low equal min(c_tops)",
        "run 0 post no",
        f'print "TOUCHDOWN level high $(v_surface_high) low $(v_surface_low) limit {LEVEL_TOLERANCE * largest:.8g}"',
        # the probe, at rest above the highest grain (it is given its speed in impact.in)
        "variable top equal bound(bed,zmax)",
        'print "TOUCHDOWN surface ${top}"',
        f"create_atoms 2 single {s.width / 2:.8g} {s.width / 2:.8g} $(v_top+{0.5 * s.probe_diameter + gap:.8g}) "
        "units box",
        "group probe type 2",
        f"set group probe diameter {s.probe_diameter:.8g}",
        f"set group probe density {probe_density:.8g}",
        "write_restart bed.restart",
        "",
    ])


def approach(setup: DemSetup) -> tuple[float, float]:
    """Where the impact starts: the probe's height above the first grain it would touch [m] (FREE_FALL_SAMPLES of its
    trace at the contact speed, at least 0.05 d) and its downward speed there [m/s], sqrt(v_n^2 - 2 g gap), so that it
    meets the bed at the normal speed v_n = v0 cos(theta) (the whole contact speed head-on; the gap is kept below
    v_n^2 / 4g, where the start speed is v_n / sqrt 2)."""
    s = setup
    normal = s.contact_speed * math.cos(s.incidence_angle)
    gap = max(0.05 * s.grain_diameter, FREE_FALL_SAMPLES * s.record_every * s.time_step * normal)
    if s.gravity > 0:
        gap = min(gap, 0.25 * normal**2 / s.gravity)
    return gap, math.sqrt(max(normal**2 - 2.0 * s.gravity * gap, 0.0))


def _fall_time(setup: DemSetup, gap: float, start_speed: float) -> float:
    """[s] the probe takes from its start to the bed over ``gap``, starting down at ``start_speed``."""
    normal = setup.contact_speed * math.cos(setup.incidence_angle)
    return (normal - start_speed) / setup.gravity if setup.gravity > 0 else gap / normal


def _relaxation(setup: DemSetup, grain_mass: float, gravity: float, label: str, falling: bool = False) -> list[str]:
    """Chunks of relaxation under ``gravity`` until the kinetic energy per grain is below RELAX_ENERGY_SHARE m g d and
    the hottest grain's below RELAX_HOTTEST_SHARE m g d (and, with ``falling``, no grain moves at more than
    RELAX_FALLING_SHARE of its damped terminal speed; at most MAX_RELAX_CHUNKS), and the line
    :func:`~touchdown.workflows.dem.run.run_dem` checks."""
    criterion = RELAX_ENERGY_SHARE * grain_mass * gravity * setup.grain_diameter
    hottest = RELAX_HOTTEST_SHARE * grain_mass * gravity * setup.grain_diameter
    condition = f"${{energy_per_grain}} < {criterion:.8g} && ${{hottest_grain}} < {hottest:.8g}"
    printed = (f"TOUCHDOWN relaxed chunks ${{{label}_chunks}} energy_per_grain ${{energy_per_grain}} criterion "
               f"{criterion:.8g} hottest_grain ${{hottest_grain}} limit {hottest:.8g}")
    if falling:
        condition += f" && ${{fastest_fall}} < {RELAX_FALLING_SHARE:.8g}"
        printed += f" fastest_fall ${{fastest_fall}} limit {RELAX_FALLING_SHARE:.8g}"
    # the chunks are counted apart from the loop variable, which LAMMPS deletes when the loop runs out: the line
    # printed after the last chunk then still says how far the bed got (and run.py refuses it)
    return [
        f"variable {label}_chunks equal 0",
        f"variable {label}_chunk loop {MAX_RELAX_CHUNKS}",
        f"label {label}",
        f"run {setup.relax_steps}",
        f"variable {label}_chunks equal $(v_{label}_chunks+1)",
        f'if "{condition}" then "jump SELF {label}_done"',
        f"next {label}_chunk",
        f"jump SELF {label}",
        f"label {label}_done",
        f'print "{printed}"',
    ]


def impact_points(setup: DemSetup, impacts: int) -> list[tuple[float, float]]:
    """Where the probe strikes one bed, (x, y) [m]: the box's centre for one impact; for several, points along its
    diagonal a box width over ``impacts`` apart, each on a fresh copy of the relaxed bed (so the runs are
    independent, and sample different grains under the probe)."""
    w = setup.width
    if impacts == 1:
        return [(w / 2, w / 2)]
    return [(w * (i + 0.5) / impacts, w * (i + 0.5) / impacts) for i in range(impacts)]


def impact_script(setup: DemSetup, point: tuple[float, float] | None = None) -> str:
    """``impact.in``, run in a folder beside ``bed.restart``: the relaxed bed, the probe moved above ``point``
    (default: the centre), lowered to just above the first grain it would touch there and given the speed that meets
    it at the contact speed (:func:`approach`), the impact and its trace.

    The first touch is the highest probe-centre height at which the sphere of radius R meets a grain of radius a at
    horizontal distance r (the periodic image nearest): z + sqrt((R + a)^2 - r^2) over the grains with r < R + a. The
    bed's highest grain anywhere in the box can be a grain diameter or more above the surface under the probe, and a
    probe released above it arrives faster than asked: twice as fast at 9.81 m/s2 and 0.1 m/s on 2 mm grains."""
    s = setup
    x, y = point if point is not None else (s.width / 2, s.width / 2)
    gap, start_speed = approach(s)
    radius, w = 0.5 * s.probe_diameter, s.width
    along = s.contact_speed * math.sin(s.incidence_angle)  # an oblique path: along +x, over the first touch at x
    oblique = along != 0.0
    start_x = (x - along * _fall_time(s, gap, start_speed)) % w
    velocity = f"velocity probe set {along:.10g} 0 {-start_speed:.10g} units box" if oblique else \
        f"velocity probe set 0 0 {-start_speed:.10g} units box"
    trace = (['variable px equal xcm(probe,x)', 'variable pvx equal vcm(probe,x)',
              f'fix trace all print {s.record_every} "${{t}} ${{z}} ${{vz}} ${{fz}} ${{px}} ${{pvx}}" file trace.txt '
              'screen no title "# time z vz fz x vx"'] if oblique else
             [f'fix trace all print {s.record_every} "${{t}} ${{z}} ${{vz}} ${{fz}}" file trace.txt screen no '
              'title "# time z vz fz"'])
    speed = "sqrt(v_pvx^2+v_vz^2)" if oblique else "abs(v_vz)"  # at rest: along the bed too
    return "\n".join([
        "# touchdown dem: the impact (generated; see touchdown/workflows/dem/lammps.py)",
        "read_restart ../bed.restart",
        *_common(s),
        "group probe type 2",
        "group bed type 1",
        f"set group probe x {x:.8g} y {y:.8g}",
        f"variable dx atom (x-{x:.8g})-{w:.8g}*round((x-{x:.8g})/{w:.8g})",
        f"variable dy atom (y-{y:.8g})-{w:.8g}*round((y-{y:.8g})/{w:.8g})",
        f"variable reach atom ({radius:.8g}+radius)^2-(v_dx^2+v_dy^2)",
        "variable touch atom ternary(v_reach>0,z+sqrt(abs(v_reach)),-1)",
        "compute first_touch bed reduce max v_touch",
        "thermo_style custom step c_first_touch",
        "run 0",
        f"variable start equal ternary(c_first_touch>0,c_first_touch,bound(bed,zmax)+{radius:.8g})+{gap:.8g}",
        'print "TOUCHDOWN first touch ${start}"',
        "set group probe z ${start}",
        *([f"set group probe x {start_x:.8g}"] if oblique else []),
        velocity,
        "reset_timestep 0",
        "variable t equal step*dt",
        "variable z equal xcm(probe,z)",
        "variable vz equal vcm(probe,z)",
        "variable fz equal fcm(probe,z)",
        *trace,
        "thermo_style custom step atoms v_z v_vz",
        f"thermo {max(s.impact_steps // 20, 1)}",
        f"run {s.impact_steps}",
        # then on until the probe's speed has stayed low at STOP_HELD_CHECKS checks in a row
        "variable held equal 0",
        f"variable extension loop {MAX_IMPACT_EXTENSIONS}",
        "label extend",
        f'if "$({speed}) < {s.rest_speed:.8g}" then "variable held equal $(v_held+1)" '
        'else "variable held equal 0"',
        f'if "${{held}} >= {STOP_HELD_CHECKS}" then "jump SELF settled"',
        f"run {s.extension_steps}",
        "next extension",
        "jump SELF extend",
        "label settled",
        'print "TOUCHDOWN impact done held ${held}"',
        "",
    ])


#: How often [s] a running stage's log is read for its progress.
PROGRESS_SECONDS = 2.0
_THERMO = re.compile(r"^[ \t]*(\d+)[ \t]+\d+(?:[ \t]+\S+)*[ \t]*$", re.M)  # a thermo line: step, atoms, values


def last_step(log: str) -> int | None:
    """The step of the last thermo line in a LAMMPS log (None before the first)."""
    steps = _THERMO.findall(log)
    return int(steps[-1]) if steps else None


def run_stage(folder: Path, script: str, name: str, processes: int = 1,
              progress: Callable[[int], None] | None = None) -> str:
    """Write ``name``.in into ``folder`` and run it with ``lmp`` (under ``mpirun`` for ``processes`` > 1); returns
    its log. ``progress(step)`` is called every PROGRESS_SECONDS with the last step the log shows. :class:`TouchdownError`
    with LAMMPS's own error line when it fails."""
    (folder / f"{name}.in").write_text(script)
    command = [executable(), "-in", f"{name}.in", "-log", f"{name}.log", "-screen", "none", "-nocite"]
    if processes > 1:
        command = [executable("mpirun"), "-np", str(processes), *command]
    log_path = folder / f"{name}.log"
    with subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as running:
        try:
            while True:
                try:
                    stdout, stderr = running.communicate(timeout=PROGRESS_SECONDS if progress is not None else None)
                    break
                except subprocess.TimeoutExpired:
                    step = last_step(log_path.read_text(errors="replace")) if log_path.exists() else None
                    if step is not None:
                        progress(step)
        except BaseException:  # Ctrl-C, SIGTERM, a failing callback: stop LAMMPS, never wait for it to finish
            running.kill()
            raise
    log = log_path.read_text() if log_path.exists() else ""
    if running.returncode != 0:
        errors = [line for line in (log + stdout + stderr).splitlines() if "ERROR" in line]
        raise TouchdownError(f"LAMMPS failed in {folder / (name + '.in')}: {errors[-1] if errors else stderr[-300:]}")
    return log
