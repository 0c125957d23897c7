"""The forward benchmark runs and its figures are consistent (the timing itself is not a test)."""

from touchdown.workflows.bench.throughput import forward_speed


def test_forward_benchmark_small():
    result = forward_speed(scenes=2000, ivp_scenes=5, seed=1)
    assert result.scenes == 2000 and result.ivp_scenes == 5
    assert result.max_depth_difference < 1e-6  # kernel and solve_ivp agree
    assert "ratio to solve_ivp" in result.markdown()


def test_stability_map_scores_every_method_against_mpmath():
    from touchdown.workflows.bench.suite import MAPPED, stability

    maps = stability((2, 3), quick=True)
    assert set(maps) == {"axes", *MAPPED}
    assert all(maps[name].shape == (2, 3) for name in MAPPED)
    assert not maps["kernel"].any()  # the kernel is within 1e-6 of mpmath everywhere, the shallow corner included
    # shallow corner: g d1/v0^2 = 1e-12, k d1^2/(2 m v0^2) = 1e12 (z_max << d1): the naive closed form loses it
    assert maps["naive lambertw"][0, -1]


def test_forward_scores_each_quantity_against_mpmath():
    from touchdown.workflows.bench.suite import BenchResult, forward

    scores = {m.name: m for m in forward(scenes=3, seed=5, quick=True)}
    kernel = scores["kernel"]
    assert kernel.failed_share == 0 and max(kernel.max_errors) <= 1e-12 and kernel.max_error == max(kernel.max_errors)
    assert {"naive lambertw", "naive brentq", "solve_ivp RK45 rtol 1e-06", "solve_ivp Radau rtol 1e-09"} <= set(scores)
    table = BenchResult(list(scores.values()), "solve_ivp DOP853 rtol 1e-09").markdown()
    assert "max error t_stop" in table and table.count("| solve_ivp") == 8


def test_low_gravity_records_give_estimates():
    """Issue 13, item 5: the bench once reported 0 of 12 low-gravity records with an estimate ("nan"). The scenes
    kept the laboratory's gravity range (9.78-9.83 m/s2) while their gravity was 1e-3 of it, so the Monte Carlo drew
    k_s 1000 times too large and every draw read as rigid. Built with the gravity given, the trajectory fit estimates
    every record and its 95 % intervals cover the truth, though the depth drag takes under 1 % of the energy."""
    from touchdown.workflows.bench.suite import inverse

    rows = {(r["condition"], r["method"]): r for r in inverse(records=3, seed=0)}
    low = rows[("low gravity (1e-3 g)", "trajectory")]
    assert low["unidentifiable"] == 0 and low["coverage"] == 1.0 and low["log_error"] < 0.1
    assert low["depth_drag_share"] < 0.01 < rows[("1 g", "trajectory")]["depth_drag_share"]


def test_a_range_that_excludes_its_value_is_refused():
    """The mechanism of that bug, closed: a value replaced while its range was kept is an error, not a silent draw."""
    import numpy as np
    import pytest

    from touchdown.exceptions import InputError
    from touchdown.workflows.common.montecarlo import draw
    from touchdown.workflows.common.scene import Spread

    rng = np.random.default_rng(0)
    assert np.all(draw(rng, 9.8, Spread(low=9.78, high=9.83), 100) >= 9.78)
    with pytest.raises(InputError, match="outside the range"):
        draw(rng, 9.8e-3, Spread(low=9.78, high=9.83), 100)
