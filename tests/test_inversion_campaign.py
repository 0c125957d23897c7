"""The coverage campaign of issue 20, item 7: seeded records over the shapes instruments write, each made by a
generator that shares no code with the inversion (its own law, its own ODE solution by scipy's solve_ivp, its own
noise, bias, drift, clipping, dropouts and cuts), with the truth drawn from the spreads the inversion assumes (the
model constants, the regolith's friction and bulk density, and the law's own scatter at a real bed).

Per shape, the 95 % interval (or the rigid lower bound, a one-sided 95 % bound) must cover the true grain strength as
often as a 95 % interval should (within its binomial band), and no record may be confidently wrong: the truth outside
its interval by more than a factor 2 and by more than WRONG_SIGMAS of the interval's own log-sigma beyond its edge.

The second condition is needed because the first alone cannot hold for intervals that are right: with the law's own
scatter, ln Y_g is uncertain by about 1.7 (sigma), and a calibrated interval of that width misses the truth by more
than a factor 2 (0.41 sigma beyond its 1.96-sigma edge) in 1.8 % of records, about 5 of this campaign's 320. A miss
beyond 1.5 sigma of the edge (|z| > 3.46) happens in 5e-4 of records: 0.17 expected here, so one would flag a
confidently wrong interval, not chance.
"""

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.stats import binom

from touchdown.catalogue import load_catalog
from touchdown.physics import load_model
from touchdown.workflows import build_scene
from touchdown.workflows.invert.inversion import invert
from touchdown.workflows.invert.telemetry import Record

#: Records per shape, and the two-sided binomial band (a perfect 95 % interval leaves it in one reseed in 500).
PER_SHAPE = 40
INTERVAL_LEVEL = 0.95
INTERVAL_BAND = 0.001
#: Confidently wrong: the truth beyond the 95 % interval by more than this factor, and by more than this many of the
#: interval's own log-sigma (its ln-width over 2 x 1.96; for a one-sided bound, the 68-95 % gap) beyond the edge.
WRONG_FACTOR = 2.0
WRONG_SIGMAS = 1.5
Z95 = 1.96
#: Normal quantiles of the rigid regime's one-sided bounds (5th and 16th percentiles).
Z95_ONE_SIDED, Z84_ONE_SIDED = 1.645, 0.994
LAB_TARGETS = ("wet", "dry", "S650C02h", "S650C64h", "S750C01h", "S850C01h", "glass_beads")


def _within(rng, value, spread):
    """A draw of a catalogue value within its spread: normal (kept positive) with a sigma, else uniform over its range."""
    if spread is None:
        return value
    if spread.sigma:
        return abs(rng.normal(value, spread.sigma))
    if spread.low is not None and spread.high is not None:
        return rng.uniform(spread.low, spread.high)
    return value


def _law(rng, model, scene, speed, gravity):
    """(d1, k) of a truth drawn from the inversion's spreads: the seed's Eqs. 3, 4 and 7 written out again."""
    def spread(constant):
        return max(rng.normal(constant.value, constant.sigma), 1e-3 * constant.value)

    c, alpha, plateau, factor = (spread(getattr(model, n)) for n in
                                 ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor"))
    friction = _within(rng, scene.friction, scene.spreads.get("friction"))
    density = _within(rng, scene.bulk_density, scene.spreads.get("bulk_density"))
    rho_p = scene.mass / (math.pi / 6 * scene.diameter**3)
    d1 = factor * 0.25 / friction * rho_p / density * scene.diameter
    ks = 12 * friction * math.sqrt(density / rho_p) * scene.mass * gravity / scene.diameter
    pi_prime = (scene.grain_strength / 1e3) / (rho_p * speed**2)
    scatter = abs(rng.normal(model.depth_drag_scatter.value, model.depth_drag_scatter.sigma))
    return d1, max(plateau, c * pi_prime ** (-alpha)) * ks * math.exp(scatter * rng.standard_normal())


def _motion(mass, d1, k, gravity, speed, times):
    """Depth, velocity and kinematic acceleration at ``times`` (contact at 0), by solve_ivp to the stop, then rest."""
    def rhs(_, y):
        return [y[1], gravity - y[1] ** 2 / d1 - k * y[0] / mass]

    def stop(_, y):
        return y[1]

    stop.terminal, stop.direction = True, -1
    horizon = 50 * math.sqrt(mass / k) + 50 * d1 / speed
    solution = solve_ivp(rhs, (0.0, horizon), [0.0, speed], rtol=1e-11, atol=1e-14, dense_output=True, events=stop)
    t_stop = float(solution.t[-1])
    z = np.empty_like(times)
    v, a = np.empty_like(times), np.empty_like(times)
    before, during, after = times < 0, (times >= 0) & (times <= t_stop), times > t_stop
    z[before], v[before], a[before] = speed * times[before] + 0.5 * gravity * times[before] ** 2, (
        speed + gravity * times[before]), gravity
    z[during], v[during] = solution.sol(times[during])
    a[during] = gravity - v[during] ** 2 / d1 - k * z[during] / mass
    z[after], v[after], a[after] = solution.y[0, -1], 0.0, 0.0
    return z, v, a, t_stop


def _record(rng, shape, catalog, model):
    """One record of ``shape`` and the truth: (record, scene for the inversion, options, true Y_g)."""
    small = shape in ("lander_accelerometer", "lander_camera")
    if small:
        scene = build_scene(catalog, mass=100.0, diameter=1.0, body="comet_67p", regolith="comet_67p",
                            grain_strength=10 ** rng.uniform(1, 3.5), contact_speed=rng.uniform(0.5, 1.5))
    else:
        scene = build_scene(catalog, probe="okubo2022_sphere", regolith=LAB_TARGETS[rng.integers(7)],
                            contact_speed=rng.uniform(0.8, 2.5))
    speed, gravity = scene.contact_speed, scene.gravity
    d1, k = _law(rng, model, scene, speed, gravity)
    probe_t_stop = _motion(scene.mass, d1, k, gravity, speed, np.zeros(1))[3]
    rate = {"camera": 12e3, "lander_camera": 100.0, "lander_accelerometer": 1e3}.get(shape, 20e3)
    phase = rng.uniform()
    pre = rng.integers(20, 60)
    n = int(probe_t_stop * rate * rng.uniform(1.3, 2.0))
    times = (np.arange(-pre, n) + phase) / rate
    z, _, a, t_stop = _motion(scene.mass, d1, k, gravity, speed, times)
    options = {}
    if shape in ("camera", "lander_camera"):
        noise = rng.uniform(1e-5, 5e-5) if shape == "camera" else rng.uniform(1e-4, 1e-3)
        values, quantity = z + rng.normal(0.0, noise, times.size), "depth"
    else:
        quantity = "acceleration"
        peak = speed**2 / d1
        noise = peak * rng.uniform(3e-4, 3e-3)
        accelerometer = shape in ("accelerometer_drift", "lander_accelerometer")
        values = a - (gravity if accelerometer else 0.0) + rng.normal(0.0, noise, times.size)
        options.update(impact_speed=speed, accelerometer=accelerometer)
        if shape == "accelerometer_drift":
            values = values + noise * rng.uniform(5, 20) + noise * rng.uniform(-50, 50) * times / times[-1]
        if shape == "clipped":
            limit = peak * rng.uniform(0.6, 0.9)
            values = np.clip(values, -limit, limit)
        if shape == "dropouts":
            keep = rng.uniform(size=times.size) > 0.03
            keep[: pre + 2] = True
            times, values = times[keep], values[keep]
        if shape == "cut":
            keep = times <= t_stop * rng.uniform(0.6, 0.9)
            times, values = times[keep], values[keep]
    return Record(shape, quantity, times, values, 0), scene, options


SHAPES = ("camera", "accelerometer", "accelerometer_drift", "clipped", "dropouts", "cut", "lander_camera",
          "lander_accelerometer")


# What the campaign found on its first run (2026-12-18, issue 20): the acceleration shapes were refused where the
# deceleration's tail sinks into the noise before the stop, the accelerometer's contact time stalled where a sample
# crossed the modelled stop (the cost jumps there), a biased accelerometer's contact was put on its first sample, and
# the dropouts shape gave an interval 14x below the truth. Mended since (docs/model.md); every shape passes.


@pytest.mark.slow
@pytest.mark.parametrize("shape", SHAPES)
def test_campaign_coverage_per_shape(shape):
    catalog, model = load_catalog(), load_model()
    rng = np.random.default_rng(2000 + SHAPES.index(shape))
    covered = counted = wrong = 0
    misses = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(PER_SHAPE):
            record, scene, options = _record(rng, shape, catalog, model)
            truth = scene.grain_strength
            result = invert(record, replace(scene, grain_strength=None), model, seed=i, samples=2000, **options)
            s = result.strength
            if s.regime == "unidentifiable":
                continue
            counted += 1
            low95 = s.low95 if s.regime == "fracture" else s.lower_bound
            high95 = math.inf if s.regime == "rigid" or s.high95 is None else s.high95
            covered += low95 <= truth <= high95
            if s.regime == "fracture" and s.high95 is not None:
                sigma = math.log(high95 / low95) / (2 * Z95)
            elif s.regime == "fracture":
                sigma = math.log(s.median / low95) / Z95
            else:  # a rigid bound: its log-sigma from the gap between its one-sided 84 % and 95 % bounds
                sigma = math.log(s.low68 / s.lower_bound) / (Z95_ONE_SIDED - Z84_ONE_SIDED)
            beyond = max(math.log(low95 / truth), math.log(truth / high95) if high95 < math.inf else 0.0, 0.0)
            wrong += beyond > math.log(WRONG_FACTOR) and beyond > WRONG_SIGMAS * sigma
            if not low95 <= truth <= high95:
                misses.append((i, s.regime, f"truth {truth:.3g}", f"{low95:.3g}-{high95:.3g}", result.warnings[-1:]))
    assert counted >= PER_SHAPE // 2, (shape, counted)
    low = binom.ppf(INTERVAL_BAND, counted, INTERVAL_LEVEL)
    high = binom.ppf(1 - INTERVAL_BAND, counted, INTERVAL_LEVEL)
    assert wrong == 0, (shape, misses)
    assert low <= covered <= high, (shape, covered, counted, low, high, misses)
