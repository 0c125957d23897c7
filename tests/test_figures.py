"""Every figure the project draws labels its axes with their quantity and unit (issue 16), built as a user's command
would build it."""

import re
import warnings

import pytest

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.physics import load_model

#: An axis label carries its unit in brackets: '[m]', '[m/s$^2$]', '[dimensionless]'.
UNIT = re.compile(r"\[[^\]]+\]")


def _labels(figure):
    """(axes title, axis, label) of every visible axis label of ``figure`` (colorbars included)."""
    out = []
    for ax in figure.axes:
        if not ax.axison:
            continue
        for axis, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
            if label:
                out.append((ax.get_title(), axis, label))
    return out


def _check(figure, needs_both=True):
    labels = _labels(figure)
    assert labels, "no labelled axes"
    for title, axis, label in labels:
        assert UNIT.search(label), f"{title!r} {axis} axis label {label!r} has no unit"
    if needs_both:
        for ax in figure.axes:
            if ax.axison and ax.get_images() == [] and ax.get_label() != "<colorbar>":
                assert ax.get_xlabel() and ax.get_ylabel(), f"{ax.get_title()!r} lacks an axis label"


@pytest.fixture(scope="module")
def prediction():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return touchdown.predict(probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")


def test_predict_figure(prediction):
    from touchdown.plots import plot_prediction

    figure = plot_prediction(prediction)
    _check(figure)
    title = figure._suptitle.get_text()
    assert "okubo2022_sphere on earth_lab" in title and "regolith wet" in title and "1.77 m/s" in title


def test_invert_figure(prediction):
    from touchdown.plots.invert import plot_inversion

    telemetry = touchdown.simulate(prediction, rate="12 kHz", noise="30 um", pre_contact="3 ms", seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        inversion = touchdown.invert(telemetry.record(), probe="okubo2022_sphere", body="earth_lab", regolith="wet", seed=1)
    figure = plot_inversion(inversion)
    _check(figure)
    assert all("[SI]" not in label for _, _, label in _labels(figure))


@pytest.mark.parametrize("speeds", ["0.05, 0.1, 0.2 m/s", "0.1 m/s"])
def test_trade_figures(speeds):
    from touchdown.plots.trade import plot_trade

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = touchdown.trade("mascot,philae", "home", "home", speed=speeds, max_depth="15 cm")
    figure = plot_trade(result, max_depth=0.15)
    _check(figure, needs_both=False)
    if "," in speeds:  # line plots: the limit line is labelled, and the regoliths' colours differ
        legend = figure.axes[0].get_legend().get_texts()
        assert any("depth limit 0.15 m" in text.get_text() for text in legend)
        colours = {tuple(line.get_color()) for line in figure.axes[0].get_lines() if line.get_label()[0] != "_"}
        assert len(colours) >= 2
    else:  # a heatmap says the speed it shows
        assert "0.1 m/s" in figure._suptitle.get_text()


def test_reproduce_and_low_gravity_figures():
    from touchdown.plots.low_gravity import plot_low_gravity
    from touchdown.plots.reproduce import plot_reproduction
    from touchdown.workflows.calibrate.low_gravity import low_gravity_validation
    from touchdown.workflows.calibrate.reproduce import reproduce

    catalog, model = load_catalog(), load_model()
    for figure in plot_reproduction(reproduce(catalog, model, bootstrap=20)).values():
        _check(figure, needs_both=False)
    for figure in plot_low_gravity(low_gravity_validation(catalog, model)).values():
        _check(figure, needs_both=False)


def test_requirement_figure():
    from touchdown.plots.requirement import plot_requirement
    from touchdown.workflows.common.scene import build_scene
    from touchdown.workflows.invert.identifiability import Sensor
    from touchdown.workflows.invert.requirement import requirement

    scene = build_scene(load_catalog(), probe="philae")
    result = requirement(scene, load_model(), Sensor("accelerometer", 1e3, 0.01), target=20)
    _check(plot_requirement(result), needs_both=False)


def test_bench_figures():
    from touchdown.plots.bench import plot_bench
    from touchdown.workflows.bench.suite import BenchResult, forward, stability

    rows = [{"method": m, "seconds": 0.1, "log_error": 0.1} for m in ("linear", "vz", "trajectory")]
    result = BenchResult(forward(scenes=3, seed=5, quick=True), "solve_ivp DOP853 rtol 1e-09", stability((2, 3), quick=True), rows)
    figures = plot_bench(result)
    for figure in figures.values():
        _check(figure, needs_both=False)
    legend = [t.get_text() for t in figures["bench_pareto.png"].axes[0].get_legend().get_texts()]
    assert "median error" in legend and "worst error" in legend
