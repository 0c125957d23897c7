"""The forward benchmark runs and its figures are consistent (the timing itself is not a test)."""

from touchdown.workflows.benchmark import forward_speed


def test_forward_benchmark_small():
    result = forward_speed(scenes=2000, ivp_scenes=5, seed=1)
    assert result.scenes == 2000 and result.ivp_scenes == 5
    assert result.max_depth_difference < 1e-6  # kernel and solve_ivp agree
    assert "ratio to solve_ivp" in result.markdown()


def test_stability_map_scores_every_method_against_mpmath():
    from touchdown.workflows.bench import MAPPED, stability

    maps = stability((2, 3), quick=True)
    assert set(maps) == {"axes", *MAPPED}
    assert all(maps[name].shape == (2, 3) for name in MAPPED)
    assert not maps["kernel"].any()  # the kernel is within 1e-6 of mpmath everywhere, the shallow corner included
    # shallow corner: g d1/v0^2 = 1e-12, k d1^2/(2 m v0^2) = 1e12 (z_max << d1): the naive closed form loses it
    assert maps["naive lambertw"][0, -1]
