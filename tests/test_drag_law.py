"""The drag law as one object: a new law is one class, and every job takes it without being touched.

The toy law below scales the seed's rigid-grain d1 by 2 and k_s by an uncertain factor; nothing in predict, the
Monte Carlo, trade, the batch, simulate, invert or the strength inversion names it, so each must reach it through
the model's law alone.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

import touchdown
from touchdown.catalogue import load_catalog
from touchdown.exceptions import InputError
from touchdown.physics import MODEL_CASES, BulkStrength, Constant, DragLaw, GravityExponent, load_model
from touchdown.physics.drag import drag_parameters
from touchdown.physics.laws import GRAVITY_MODELS, laws_reading, own_fields, same_case
from touchdown.workflows.common.scene import SceneRequest, build_scene
from touchdown.workflows.invert.strength import invert_strength

#: The toy law's factors: d1 doubled, k_s halved (with a 20 % spread).
D1_FACTOR, KS_FACTOR = 2.0, Constant(0.5, 0.1, "a toy")
#: Least widening of k's 5-95 % ratio the toy law's spread must give (its expected ~1.2x less the sampling noise).
WIDENING = 1.1


@dataclass(frozen=True)
class ToyLaw(DragLaw):
    """d1 = 2 d1s and k = factor x k_s: a law no job knows."""

    factor: Constant = KS_FACTOR
    name: ClassVar[str] = "toy"

    @property
    def case_label(self) -> str:
        return "toy"

    def describe(self, model_name):
        return f"{model_name}, toy"

    def constants(self):
        return {"toy_factor": self.factor}

    def clip(self, name, draws):
        return np.clip(draws, 0.01, None)

    def rigid_drag(self, d1s, ks, scene, values=None):
        return D1_FACTOR * d1s, (values or {}).get("toy_factor", self.factor.value) * ks


@pytest.fixture(scope="module")
def models():
    seed = load_model()
    return seed, seed.with_law(ToyLaw()), seed.with_law(ToyLaw(Constant(0.5, 0.0, "a toy without spread")))


def _quiet(function, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return function(*args, **kwargs)


def test_a_new_law_reaches_predict_through_the_model_alone(models):
    seed, toy, _ = models
    plain = _quiet(touchdown.predict, probe="mascot", model=seed)
    result = _quiet(touchdown.predict, probe="mascot", model=toy)
    assert result.model == "okubo2022, toy"
    assert result.d1.value == pytest.approx(D1_FACTOR * plain.d1.value, rel=1e-14)
    assert result.ks.value == pytest.approx(KS_FACTOR.value * plain.ks.value, rel=1e-14)
    assert result.k_over_ks.value == plain.k_over_ks.value  # Pi' and the strength law are the seed's
    assert result.z_max != plain.z_max
    # the model cases are the standard laws (Ryugu's regolith has no p_b: no bulk-strength case); the lithostatic
    # case is the seed's own prediction
    assert set(result.model_cases) == {case.case for case in MODEL_CASES} - {"bulk_strength"}
    assert result.model_cases["lithostatic"]["z_max"] == plain.z_max
    assert result.law == ToyLaw()


def test_the_monte_carlo_draws_a_new_laws_constants(models):
    seed, toy, fixed = models
    spread = _quiet(touchdown.predict, probe="mascot", model=toy, samples=4000, seed=2).percentiles["k"]
    narrow = _quiet(touchdown.predict, probe="mascot", model=fixed, samples=4000, seed=2).percentiles["k"]
    # without a spread nothing more is drawn, so the other draws (and the median) match to the last bit
    lithostatic = _quiet(touchdown.predict, probe="mascot", model=seed, samples=4000, seed=2).percentiles["k"]
    assert narrow["p50"].value == pytest.approx(KS_FACTOR.value * lithostatic["p50"].value, rel=1e-12)
    # The toy's 20 % sigma (ln-sd ~0.2) adds in quadrature to the scene's own spread of k (a 5-95 % ratio of ~3, ln-sd
    # ~0.33), widening that ratio about 1.2x (1.21-1.24 over seeds 0-3 at 4000 draws); 1.1 leaves the sampling noise.
    assert spread["p95"] / spread["p5"] > WIDENING * narrow["p95"] / narrow["p5"]


def test_trade_and_batch_take_a_new_law(models, tmp_path):
    seed, _, fixed = models
    plain = touchdown.trade("mascot", "ryugu", "ryugu", speed="0.05, 0.2 m/s", model=seed).table
    toy = touchdown.trade("mascot", "ryugu", "ryugu", speed="0.05, 0.2 m/s", model=fixed).table
    assert np.allclose(toy["k [kg/s2]"], KS_FACTOR.value * plain["k [kg/s2]"], rtol=1e-14)
    assert np.allclose(toy["d1 [m]"], D1_FACTOR * plain["d1 [m]"], rtol=1e-14)
    assert np.array_equal(toy["z_max_lithostatic [m]"], plain["z_max [m]"])
    from touchdown.workflows.predict.batch import predict_scenarios, read_scenarios

    path = tmp_path / "scenes.csv"
    path.write_text("mass [kg],gravity [m/s2],speed [m/s],diameter [m],friction,bulk_density [kg/m3],"
                    "grain_strength [Pa]\n10,1e-4,0.1,0.3,0.7,1200,1e5\n")
    rows = predict_scenarios(read_scenarios(path), fixed).table
    single = drag_parameters(fixed, 10.0, 0.3, 1e-4, 0.1, 0.7, 1200.0, 1e5)
    assert float(rows["k [kg/s2]"][0]) == pytest.approx(float(single.k), rel=1e-14)


def test_the_strength_inversion_reads_a_new_laws_k(models):
    seed, toy, fixed = models
    scene = build_scene(load_catalog(), SceneRequest(probe="okubo2022_sphere", regolith="wet", body="earth_lab",
                                                     contact_speed="1.77 m/s"))
    kwargs = dict(probe="okubo2022_sphere", regolith="wet", body="earth_lab", speed="1.77 m/s")
    truth, plain = _quiet(touchdown.predict, **kwargs, model=fixed), _quiet(touchdown.predict, **kwargs, model=seed)
    estimate = invert_strength(scene, fixed, truth.k.value, 1e-3 * truth.k.value, seed=1)
    reference = invert_strength(scene, seed, plain.k.value, 1e-3 * plain.k.value, seed=1)
    assert estimate.regime == reference.regime == "fracture"
    # the toy's k over the toy's k_s is the seed's k/k_s: the same strength, from the same draws
    assert estimate.median == pytest.approx(reference.median, rel=1e-9)
    misread = invert_strength(scene, seed, truth.k.value, 1e-3 * truth.k.value, seed=1)
    assert misread.median > 2 * estimate.median  # read under the wrong law, half the k is a much stronger grain
    wider = invert_strength(scene, toy, truth.k.value, 1e-3 * truth.k.value, seed=1)
    assert (wider.high95 / wider.low95) > (estimate.high95 / estimate.low95)  # the toy's spread widens it


def test_a_simulated_record_of_a_new_law_inverts_under_it(models):
    _, _, fixed = models
    truth = _quiet(touchdown.predict, probe="okubo2022_sphere", regolith="wet", body="earth_lab", speed="1.77 m/s",
                   model=fixed)
    telemetry = touchdown.simulate(truth, rate="12 kHz", noise="3 um", pre_contact="3 ms", seed=1)
    result = _quiet(touchdown.invert, telemetry.record(), probe="okubo2022_sphere", body="earth_lab",
                    regolith="wet", model=fixed, seed=1)
    assert result.fit.k == pytest.approx(truth.k.value, rel=0.05)
    assert result.model == "okubo2022, toy"


def test_the_shipped_laws_say_what_they_need_once():
    assert own_fields(BulkStrength) == ("bulk_strength",) and own_fields(DragLaw) == ()
    assert laws_reading("bulk_strength") == ["bulk-strength"] and laws_reading("diameter") == []
    assert set(GRAVITY_MODELS) == {"lithostatic", "exponent", "bulk-strength", "froude"}
    with pytest.raises(InputError, match="needs the regolith's `bulk_strength`"):
        BulkStrength().terms({"diameter": 0.3})
    with pytest.raises(InputError, match="needs the regolith's `bulk_strength`"):
        BulkStrength().terms({"diameter": np.ones(2), "bulk_strength": np.array([1.0, np.nan])})
    partial = BulkStrength().terms({"diameter": np.ones(2), "bulk_strength": np.array([1.0, np.nan])}, partial=True)
    assert np.array_equal(partial["bulk"].strength, [1.0, 0.0])
    with pytest.raises(InputError, match="between 0 and 1"):
        GravityExponent(Constant(1.5))
    assert same_case(GravityExponent(Constant(0.0, 0.0, "any source")), MODEL_CASES[1])
    assert not same_case(GravityExponent(Constant(0.0, 0.2)), MODEL_CASES[1])  # a spread is not the case
    assert load_model().with_gravity_exponent(1.0).law == DragLaw()  # n = 1 without a spread is the seed's law


def test_a_constant_no_law_has_is_refused(models):
    seed, toy, _ = models
    with pytest.raises(TypeError, match="toy_factor"):
        drag_parameters(seed, 10.0, 0.3, 1e-4, 0.1, 0.7, 1200.0, 1e5, toy_factor=0.5)
    drag_parameters(toy, 10.0, 0.3, 1e-4, 0.1, 0.7, 1200.0, 1e5, toy_factor=0.5)


def test_the_seed_law_leaves_the_rigid_values_untouched():
    d1s, ks = np.array([0.01, 0.02]), np.array([3.0, 4.0])
    out = DragLaw().rigid_drag(d1s, ks, {"gravity": np.array([1e-4, 9.8])})
    assert out[0] is d1s and out[1] is ks
    same = GravityExponent(Constant(1.0, 0.1)).rigid_drag(d1s, ks, {"gravity": 1e-4}, {"gravity_exponent": 1.0})
    assert same[1] is ks


def test_the_scene_fields_are_declared_once():
    """Issue 21, item 2: the request's fields are the field table's names and quantities; the units, ranges, options
    and batch columns are derived from it."""
    from dataclasses import fields

    from touchdown.cli.scene_options import SCENE_OPTIONS
    from touchdown.physics.scene_fields import SCENE_NAMES, SCENE_QUANTITIES
    from touchdown.physics.validation import REPRESENTABLE
    from touchdown.workflows.common.scene import REQUEST_UNITS, SceneRequest
    from touchdown.workflows.predict.batch import COLUMNS

    assert {f.name for f in fields(SceneRequest)} == set(SCENE_NAMES) | set(SCENE_QUANTITIES)
    assert set(REQUEST_UNITS) == set(SCENE_QUANTITIES) <= set(REPRESENTABLE)
    assert set(SCENE_OPTIONS) == {f.name for f in fields(SceneRequest)}
    assert set(COLUMNS) == {q.column for q in SCENE_QUANTITIES.values()}


def test_the_api_documents_the_declared_ranges():
    """Issue 21, item 2: the Python API spells its scene keywords out (for completion and the type checker), and
    predict's docstring states the ranges of five of them; each stated range is the field table's, so that a range
    changed in the table cannot leave the documentation behind."""
    import inspect
    import re

    from touchdown.physics.scene_fields import SCENE_QUANTITIES

    doc = inspect.getdoc(touchdown.predict)
    stated = {(float(low), float(high)) for low, high in re.findall(r"\b([\d.e+-]+) to ([\d.e+-]+)\b", doc)}
    for name in ("mass", "diameter", "gravity", "friction", "contact_speed"):
        quantity = SCENE_QUANTITIES[name]
        assert (quantity.low, quantity.high) in stated, name
