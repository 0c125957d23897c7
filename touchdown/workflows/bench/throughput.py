"""Throughput: the vectorized kernel against a per-scene scipy solve_ivp loop, the inversion of a record, and the
trade-table and streaming benchmarks, each measured in one run (``touchdown bench --throughput [--trade]``).

Times vary between machines, so the figures that matter are the ratios measured in the same run.
"""

from __future__ import annotations

import os
import platform
import time
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ...kernels import Bulk, penetration
from ...physics import load_model
from ...physics.drag import drag_parameters


@dataclass(frozen=True)
class ForwardSpeed:
    scenes: int
    kernel_seconds: float  # the best of ``repeats`` timings of the kernel on all scenes
    ivp_scenes: int
    ivp_seconds: float
    max_depth_difference: float  # largest relative z_max difference kernel vs solve_ivp on the ivp sample
    kernel_runs: tuple[float, ...] = ()  # every kernel timing, in order

    @property
    def kernel_per_scene(self) -> float:
        return self.kernel_seconds / self.scenes

    @property
    def ivp_per_scene(self) -> float:
        return self.ivp_seconds / self.ivp_scenes

    @property
    def speedup(self) -> float:
        return self.ivp_per_scene / self.kernel_per_scene

    def markdown(self) -> str:
        return "\n".join(
            [
                "| method | scenes | time [s] | per scene [us] | ratio to solve_ivp |",
                "|---|---|---|---|---|",
                f"| touchdown.kernels.penetration (vectorized; best of {len(self.kernel_runs) or 1}) | {self.scenes} | "
                f"{self.kernel_seconds:.3f} | "
                f"{1e6 * self.kernel_per_scene:.3g} | {self.speedup:.0f}x faster |",
                f"| scipy solve_ivp DOP853 loop (rtol 1e-10, terminal event) | {self.ivp_scenes} | {self.ivp_seconds:.3f} | "
                f"{1e6 * self.ivp_per_scene:.3g} | 1 |",
                "",
                f"Largest relative z_max difference between the two on the solve_ivp sample: {self.max_depth_difference:.1e}.",
                "Kernel timings in this run [s]: " + ", ".join(f"{t:.3f}" for t in self.kernel_runs) + ".",
                f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
                f"{platform.platform()}; one process (the kernel is single-threaded).",
            ]
        )


def mission_like_scenes(n: int, seed: int = 0, with_diameter: bool = False):
    """Random scenes drawn like catalogue ones (default model constants): probes 1 g-1 t, 1 cm-1 m; regolith mu
    0.4-0.9, rho_g 500-1700 kg/m3, Y_g 10 Pa-100 MPa; gravity 1e-5-10 m/s2; contact speed 1 cm/s-3 m/s (seeded).
    Returns (m, d1, k, g, v0), and D_p after them ``with_diameter``."""
    rng = np.random.default_rng(seed)
    mass = 10 ** rng.uniform(-3, 3, n)
    diameter = 10 ** rng.uniform(-2, 0, n)
    gravity = 10 ** rng.uniform(-5, 1, n)
    speed = 10 ** rng.uniform(-2, 0.5, n)
    friction, bulk_density, grain_strength = (
        rng.uniform(0.4, 0.9, n),
        rng.uniform(500, 1700, n),
        10 ** rng.uniform(1, 8, n),
    )
    drag = drag_parameters(load_model(), mass, diameter, gravity, speed, friction, bulk_density, grain_strength)
    d1, k = drag.d1, drag.k
    return (mass, d1, k, gravity, speed, diameter) if with_diameter else (mass, d1, k, gravity, speed)


def bulk_strength_speed(scenes: int = 10**6, seed: int = 0, repeats: int = 3) -> str:
    """The bulk-strength kernel on the mission-like scenes with p_b log-uniform over 0.01 Pa-100 kPa, timed (best of
    ``repeats``) with and without the stopping time beside the seed's kernel in the same run, as Markdown."""
    *args, diameter = mission_like_scenes(scenes, seed, with_diameter=True)
    pressure = 10 ** np.random.default_rng(seed + 1).uniform(-2, 5, scenes)

    def best(function) -> float:
        function()  # compile outside the timing (numba)
        runs = []
        for _ in range(repeats):
            start = time.perf_counter()
            function()
            runs.append(time.perf_counter() - start)
        return min(runs)

    seed_law = best(lambda: penetration(*args))
    bulk = best(lambda: penetration(*args, bulk=Bulk(pressure, diameter)))
    depth_only = best(lambda: penetration(*args, bulk=Bulk(pressure, diameter), stopping_time=False))
    before = float(np.mean(penetration(*args, bulk=Bulk(pressure, diameter), stopping_time=False).z_max < diameter / 2))
    return "\n".join(
        [
            f"| kernel ({scenes} mission-like scenes, p_b 0.01 Pa-100 kPa; best of {repeats}) | time [s] | ratio to the seed's law |",
            "|---|---|---|",
            f"| seed's law | {seed_law:.3f} | 1 |",
            f"| bulk strength | {bulk:.3f} | {bulk / seed_law:.2f} |",
            f"| bulk strength, depth and deceleration only (stopping_time=False) | {depth_only:.3f} | {depth_only / seed_law:.2f} |",
            "",
            f"{before:.0%} of these probes stop before D_p/2.",
        ]
    )


def _ivp_depth(m, d1, k, g, v0):
    def rhs(t, y):
        return (y[1], g - y[1] * y[1] / d1 - k / m * y[0])

    def stopped(t, y):
        return y[1]

    stopped.terminal, stopped.direction = True, -1
    horizon = 1e3 * np.sqrt(m / k) + 1e3 * d1 / max(v0, 1e-12)
    sol = solve_ivp(rhs, (0.0, horizon), (0.0, v0), method="DOP853", rtol=1e-10, atol=1e-14 * d1, events=stopped)
    return sol.y_events[0][0][0] if sol.t_events[0].size else np.nan


def forward_speed(scenes: int = 10**6, ivp_scenes: int = 200, seed: int = 0, repeats: int = 3) -> ForwardSpeed:
    """Time the kernel on ``scenes`` mission-like scenes (the best of ``repeats`` runs: other processes only ever add
    time) and solve_ivp on the first ``ivp_scenes`` of them, in the same run."""
    args = mission_like_scenes(scenes, seed)
    penetration(*(a[:10] for a in args))  # compile (numba) outside the timing
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = penetration(*args)
        runs.append(time.perf_counter() - start)
    kernel = min(runs)
    start = time.perf_counter()
    depths = np.array([_ivp_depth(*(float(a[i]) for a in args)) for i in range(ivp_scenes)])
    ivp = time.perf_counter() - start
    diff = float(np.nanmax(np.abs(depths / result.z_max[:ivp_scenes] - 1)))
    return ForwardSpeed(scenes, kernel, ivp_scenes, ivp, diff, tuple(runs))


def inversion_speed(rate: float = 600.0, seed: int = 0) -> tuple[int, float]:
    """Seconds for `invert` (method auto, covariance errors, strength Monte Carlo) on a MASCOT depth record of about
    10^4 samples (600 Hz over the 15 s penetration and 1 s of fall); returns (samples, seconds), after a warm-up."""
    from dataclasses import replace

    from ...catalogue import load_catalog
    from ..common.scene import build_scene
    from ..invert.inversion import invert
    from ..invert.simulate import simulate
    from ..invert.telemetry import Record
    from ..predict.prediction import predict

    scene = build_scene(load_catalog())
    model = load_model()
    truth = predict(scene, model)
    table = simulate(truth, "depth", rate=rate, noise=1e-4, pre_contact=1.0, seed=seed).table
    record = Record("benchmark", "depth", table.iloc[:, 0].to_numpy(), table.iloc[:, 1].to_numpy(), 0)
    invert(record, replace(scene, grain_strength=None), model, seed=seed)
    start = time.perf_counter()
    invert(record, replace(scene, grain_strength=None), model, seed=seed)
    return record.time.size, time.perf_counter() - start


#: The trade grid of the benchmarks: 12 probes x 5 bodies x 15 regoliths = 900 groups.
_TRADE_GRID = ["--probe", "all", "--body", "ryugu,bennu,itokawa,phobos,moon", "--regolith", "all"]
#: The trade benchmarks of the trade-table issue: (label, command arguments, goal in seconds).
TRADE_CASES = (
    ("10^6 scenes, no Monte Carlo, to CSV", [*_TRADE_GRID, "--speed", "log:0.01:3:1112 m/s"], 10.0),
    (
        "10^5 scenes x 200 Monte Carlo draws, to CSV",
        [*_TRADE_GRID, "--speed", "log:0.01:3:111 m/s", "--samples", "200"],
        60.0,
    ),
)


#: Streaming: one group (MASCOT on Ryugu) at 10^6 and 10^7 speeds, to CSV and to Parquet.
STREAM_CASES = tuple(
    (fmt, rows, ["--probe", "mascot", "--body", "ryugu", "--speed", f"0.01:1:{rows} m/s"])
    for fmt in ("csv", "parquet")
    for rows in (10**6, 10**7)
)
#: Runs `touchdown ARGS` in this process and reports its own peak resident memory on stderr.
_PEAK_OF_ONE_RUN = (
    "import resource, sys\n"
    "from touchdown.cli import main\n"
    "code = main(sys.argv[1:])\n"
    "print('peak_kb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)\n"
    "sys.exit(code)\n"
)


def _run_measured(args: list[str]) -> tuple[float, float]:
    """(seconds, peak MB) of `touchdown ARGS` in a fresh process of its own."""
    import subprocess
    import sys

    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", _PEAK_OF_ONE_RUN, *args], check=True, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    peak = next(int(line.split()[1]) for line in done.stderr.splitlines() if line.startswith("peak_kb"))
    return seconds, peak / 1024


def stream_memory(folder) -> list[tuple[str, int, float, float]]:
    """Each of :data:`STREAM_CASES` end to end in a fresh process: (format, rows, seconds, peak MB)."""
    from pathlib import Path

    results = []
    for fmt, rows, args in STREAM_CASES:
        out = Path(folder) / f"stream.{fmt}"
        seconds, peak = _run_measured(["trade", *args, "--out", str(out), "--force"])
        out.unlink()
        results.append((fmt, rows, seconds, peak))
    return results


def stream_markdown(results) -> str:
    """The streaming benchmark as a table, with the ratio of the peak memory at 10^7 rows to that at 10^6."""
    lines = ["| streamed to | rows | time [s] | peak memory [MB] (goal 2048) | peak / peak at 10^6 rows (goal 1.5) |"]
    lines.append("|---|---|---|---|---|")
    first = {fmt: peak for fmt, rows, _, peak in results if rows == 10**6}
    for fmt, rows, seconds, peak in results:
        lines.append(f"| {fmt} | {rows:.0e} | {seconds:.1f} | {peak:.0f} | {peak / first[fmt]:.2f} |")
    lines.append(
        "\nOne group (MASCOT on Ryugu) at evenly spaced speeds, `touchdown trade ... --out FILE`, fresh process."
    )
    return "\n".join(lines)


def trade_speed(folder, workers: int | None = None) -> list[tuple[str, int, float, float, float]]:
    """Run each of :data:`TRADE_CASES` end to end as ``touchdown trade ... --out FILE.csv`` in a fresh process
    (start-up, catalogue, evaluation and writing included); returns (label, rows, seconds, peak MB, goal)."""
    from pathlib import Path

    workers = workers or os.cpu_count() or 1
    results = []
    for i, (label, args, goal) in enumerate(TRADE_CASES):
        out = Path(folder) / f"trade_{i}.csv"
        seconds, peak = _run_measured(["trade", *args, "--out", str(out), "--force", "--workers", str(workers)])
        with open(out) as handle:
            rows = sum(1 for _ in handle) - 1
        out.unlink()
        results.append((label, rows, seconds, peak, goal))
    return results


def trade_markdown(results, kernel_per_scene: float) -> str:
    """The trade benchmarks as a table, each also as a ratio to the bare kernel (one thread) on as many scene
    evaluations, measured in the same run."""
    lines = [
        "| trade benchmark | rows | time [s] | goal [s] | ratio to the bare kernel | peak memory [MB] (goal 2048) |",
        "|---|---|---|---|---|---|",
    ]
    for (label, rows, seconds, peak, goal), (_, args, _) in zip(results, TRADE_CASES, strict=True):
        draws = int(args[args.index("--samples") + 1]) if "--samples" in args else 1
        ratio = seconds / (rows * draws * kernel_per_scene)
        lines.append(f"| {label} | {rows} | {seconds:.1f} | {goal:.0f} | {ratio:.2f} | {peak:.0f} |")
    lines.append(f"\nEnd to end (`touchdown trade ... --out FILE.csv` in a fresh process), {os.cpu_count()} workers.")
    return "\n".join(lines)


#: Start-up: command lines timed in fresh processes, with the goal of each [s] (the CLI start-up issue).
STARTUP_CASES = (
    ("touchdown --help", ["--help"], 1.0),
    ("touchdown --version", ["--version"], 1.0),
    ("touchdown predict (warm)", ["predict"], 1.5),
)


def startup(repeats: int = 3) -> str:
    """Start-up of the CLI as Markdown: each of :data:`STARTUP_CASES` in a fresh process, best of ``repeats`` (the
    compiled kernels are on disk: a first call warms them)."""
    _run_measured(["predict"])  # the first run after an edit compiles; this one is not timed
    lines = ["| command | best of 3 [s] | every run [s] | goal [s] |", "|---|---|---|---|"]
    for label, args, goal in STARTUP_CASES:
        runs = [_run_measured(args)[0] for _ in range(repeats)]
        lines.append(f"| `{label}` | {min(runs):.2f} | {', '.join(f'{t:.2f}' for t in runs)} | {goal:g} |")
    lines.append("\nWall time of a fresh Python process running the command (imports, catalogues, kernels, output).")
    return "\n".join(lines)


def throughput(trade: bool = False, scenes: int = 10**6, ivp_scenes: int = 200) -> str:
    """The throughput benchmarks as Markdown, measured in this run: the kernel on ``scenes`` mission-like scenes
    against a solve_ivp loop, the inversion of a camera record, and with ``trade`` the trade-table and streaming
    benchmarks (each a fresh ``touchdown trade`` process; about four minutes)."""
    import tempfile
    import warnings

    speed = forward_speed(scenes, ivp_scenes)
    parts = [speed.markdown(), bulk_strength_speed(scenes), startup()]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        samples, seconds = inversion_speed()
    parts.append(
        f"Inversion (`invert`, method auto, with its uncertainty) of a {samples}-sample depth record: {seconds:.3f} s."
    )
    if trade:
        with tempfile.TemporaryDirectory() as folder:
            parts.append(trade_markdown(trade_speed(folder), speed.kernel_per_scene))
            parts.append(stream_markdown(stream_memory(folder)))
    return "\n\n".join(parts)
