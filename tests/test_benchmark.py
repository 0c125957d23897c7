"""The forward benchmark runs and its figures are consistent (the timing itself is not a test)."""

from touchdown.workflows.benchmark import forward_speed


def test_forward_benchmark_small():
    result = forward_speed(scenes=2000, ivp_scenes=5, seed=1)
    assert result.scenes == 2000 and result.ivp_scenes == 5
    assert result.max_depth_difference < 1e-6  # kernel and solve_ivp agree
    assert "ratio to solve_ivp" in result.markdown()
