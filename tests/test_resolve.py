"""One reading of the catalogue (workflows/common/resolve.py): predict's scene, trade's groups and calibrate's
touchdown table take the same numbers, spreads and caveats from an entry (issue 21)."""

import math

import numpy as np
import pytest

from touchdown.catalogue import load_catalog
from touchdown.workflows.common.resolve import GRAVITY_CASES, body_part, probe_part, regolith_part
from touchdown.workflows.common.scene import build_scene
from touchdown.workflows.trade.study import TradeStudy, build_grid


@pytest.fixture(scope="module")
def catalog():
    return load_catalog()


@pytest.mark.parametrize("probe", ["mascot", "philae", "hayabusa2_horn"])
def test_predict_and_trade_read_one_entry_alike(catalog, probe):
    if probe not in catalog.probes:
        pytest.skip(f"{probe} is not in the shipped catalogue")
    scene = build_scene(catalog, probe=probe, contact_speed="0.1 m/s")
    grid = build_grid(catalog, TradeStudy(probes=(probe,), speeds=np.array([0.1])))
    (group,) = grid.groups
    for name in ("mass", "diameter", "gravity", "friction", "bulk_density", "grain_strength", "grain_size",
                 "layer_thickness", "escape_speed"):
        ours, theirs = getattr(scene, name), getattr(group, name)
        if ours is None:  # the scene leaves out what the entry does not give; the group has NaN (inf: no escape)
            assert math.isnan(theirs) or math.isinf(theirs), name
        else:
            assert ours == theirs, name  # the same float, not a near one
    assert set(group.spreads) <= set(scene.spreads)  # trade draws the regolith and gravity (not p_b)
    assert all(scene.spreads[k] == v for k, v in group.spreads.items())
    assert set(n for n in scene.notes if "is an assumption" not in n) <= set(grid.notes)


def test_gravity_cases(catalog):
    ryugu = catalog.get("bodies", "ryugu")
    cases = {case: body_part(ryugu, case) for case in GRAVITY_CASES}
    assert cases["min"].values["gravity"] < cases["nominal"].values["gravity"] < cases["max"].values["gravity"]
    assert set(cases["nominal"].spreads) == {"gravity"} and not cases["min"].spreads
    with pytest.raises(ValueError, match="gravity case"):
        body_part(ryugu, "typical")


def test_a_body_without_a_range_says_so(catalog):
    bare = next((b for b in catalog.bodies.values() if b.gravity_min is None or b.gravity_max is None), None)
    if bare is None:
        pytest.skip("every shipped body has a gravity range")
    part = body_part(bare, "max")
    assert part.values["gravity"] == body_part(bare).values["gravity"]
    assert any("no gravity range" in note for note in part.notes)


def test_parts_leave_out_what_an_entry_lacks(catalog):
    for probe in catalog.probes.values():
        speed = probe_part(probe).values.get("contact_speed")
        assert speed is None or (math.isfinite(speed) and speed >= 0)
    for regolith in catalog.regolith.values():
        part = regolith_part(regolith)
        assert all(math.isfinite(v) for v in part.values.values())
        assert ("bulk_strength" in part.values) == (regolith.bulk_strength is not None)
        assert set(part.assumed) == set(regolith.assumed_inputs)
