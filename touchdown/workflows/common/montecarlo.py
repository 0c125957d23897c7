"""Seeded Monte Carlo draws of uncertain inputs and model constants."""

from __future__ import annotations

import numpy as np

from ...exceptions import InputError
from ...physics.validation import check_count
from .resolve import Spread

#: A range wider than this ratio is sampled log-uniformly, a narrower one uniformly.
LOG_UNIFORM_RATIO = 10.0
#: Most Monte Carlo draws of one scene (predict, invert): 1e7 draws of a dozen arrays is about 1 GB.
MAX_DRAWS = 10_000_000


def check_draws(samples: int, seed: int | None = None) -> None:
    """:class:`InputError` unless ``samples`` is a whole number from 0 to ``MAX_DRAWS`` and ``seed`` None or a whole
    number >= 0 (checked before any draw is made)."""
    check_count("samples", samples)
    if seed is not None:
        check_count("seed", seed)
    if not samples <= MAX_DRAWS:
        raise InputError(
            f"samples = {samples} draws: give 0 to {MAX_DRAWS:.0e} (about {samples * 100 / 2**30:.2g} GiB would be "
            "needed); percentiles settle long before"
        )


#: A range must contain its nominal value to this relative tolerance (the rounding of a catalogue's printed values).
RANGE_RTOL = 1e-9


def draw(rng: np.random.Generator, value: float, spread: Spread | None, size: int, positive: bool = True) -> np.ndarray:
    """``size`` draws of one input: normal with its sigma, uniform (or log-uniform) over its range, else constant.

    Normal draws are truncated to positive values by redrawing, so a wide error bar (such as the glass beads' Y_g)
    stays physical. A range that does not contain ``value`` is an :class:`InputError`.
    """
    if spread is None or (spread.sigma is None and spread.low is None and spread.high is None):
        return np.full(size, value)
    if spread.sigma is not None and spread.sigma > 0:
        out = rng.normal(value, spread.sigma, size)
        for _ in range(100):
            bad = out <= 0 if positive else np.zeros(size, bool)
            if not bad.any():
                break
            out[bad] = rng.normal(value, spread.sigma, int(bad.sum()))
        return np.where(out > 0, out, value) if positive else out
    low = value if spread.low is None else spread.low
    high = value if spread.high is None else spread.high
    if not low * (1 - RANGE_RTOL) <= value <= high * (1 + RANGE_RTOL):
        # a scene whose value was replaced but whose range was kept would draw around the old value, silently
        raise InputError(f"the value {value:.6g} lies outside the range {low:.6g} to {high:.6g} it is drawn from")
    if low > 0 and high / low > LOG_UNIFORM_RATIO:
        return np.exp(rng.uniform(np.log(low), np.log(high), size))
    return rng.uniform(low, high, size)


#: The model's constants every drag law shares, in the order every Monte Carlo draws them.
SHARED_CONSTANTS = ("strength_coefficient", "strength_exponent", "rigid_ratio", "d1_factor")


def constant_draws(rng: np.random.Generator, model, size: int, names=SHARED_CONSTANTS) -> dict[str, np.ndarray]:
    """``size`` draws of each of the model's ``names`` (normal with its sigma, positive; a constant without a sigma
    is repeated), in that order."""
    return {name: draw(rng, getattr(model, name).value, Spread(sigma=getattr(model, name).sigma), size)
            for name in names}


def law_draws(rng: np.random.Generator, law, size: int) -> dict[str, np.ndarray]:
    """``size`` draws of each of the drag law's own constants that has a spread (normal with its sigma, held to the
    range where the law is defined; :meth:`~touchdown.physics.laws.DragLaw.clip`), in the order the law lists them.
    A constant without a spread is not drawn (the law takes its value). Every Monte Carlo draws these last, so a law
    with no spread leaves the other draws as they were."""
    return {
        name: law.clip(name, draw(rng, constant.value, Spread(sigma=constant.sigma), size))
        for name, constant in law.constants().items()
        if constant.sigma > 0
    }


def scene_draws(rng: np.random.Generator, nominal, spreads, model, size: int, *, inputs,
                constants=SHARED_CONSTANTS) -> dict[str, np.ndarray]:
    """The one Monte Carlo recipe of every job: ``size`` draws of the scene's ``inputs`` (each about its ``nominal``
    value within its spread, :func:`draw`, in the order given), then of the model's ``constants``
    (:func:`constant_draws`), then of the drag law's own constants that have a spread (:func:`law_draws`).

    predict, the strength inversion and trade all draw in this order from one seeded generator, so a law with no spread
    leaves every other draw as it was, and a job that needs more (a restitution, the law's scatter) draws it after.

    Parameters
    ----------
    rng : numpy.random.Generator
        The seeded generator (each job seeds its own).
    nominal, spreads : mapping
        Each input's nominal value (SI) and its :class:`~.resolve.Spread` (an input without one is repeated).
    model : ModelConstants
        Whose constants and law are drawn.
    size : int
        Draws of each.
    inputs : sequence of str
        The scene inputs to draw, in order.
    constants : sequence of str
        The model's constants to draw, in order (default :data:`SHARED_CONSTANTS`).

    Returns
    -------
    dict of str to numpy.ndarray
        Each name's draws, inputs first, then the constants, then the law's.
    """
    out = {name: draw(rng, nominal[name], spreads.get(name), size) for name in inputs}
    out |= constant_draws(rng, model, size, constants)
    return out | law_draws(rng, model.law, size)


def percentiles(samples: np.ndarray, levels=(5, 50, 95)) -> dict[str, float]:
    """{'p5': ..., 'p50': ..., 'p95': ...} of the finite samples."""
    finite = samples[np.isfinite(samples)]
    if finite.size == 0:
        return {f"p{q}": float("nan") for q in levels}
    return {f"p{q}": float(v) for q, v in zip(levels, np.percentile(finite, levels), strict=True)}
