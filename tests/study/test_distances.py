import numpy as np
import pytest

from drake_carry.study.distances import (
    d_pred,
    d_theta,
    d_xy,
    d_xy_time,
    path_distances,
    resample_by_length,
    travel_overlap,
)


def curve(n: int = 300) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack([3.0 * s, np.sin(2.0 * s), 0.5 * s])


def test_identical_trajectories_are_at_zero_distance():
    poses = curve()
    distances = path_distances(poses, poses)
    assert distances.d_xy == pytest.approx(0.0, abs=1e-9)
    assert distances.d_theta == pytest.approx(0.0, abs=1e-12)
    assert distances.d_xy_time == pytest.approx(0.0, abs=1e-12)


def test_a_shifted_copy_is_at_the_shift():
    poses = curve()
    shifted = poses + np.array([0.3, -0.4, 0.2])
    assert d_xy(poses, shifted) == pytest.approx(0.5, rel=1e-6)
    assert d_xy_time(poses, shifted) == pytest.approx(0.5, rel=1e-9)
    assert d_theta(poses[:, 2], shifted[:, 2]) == pytest.approx(0.2, rel=1e-9)


def test_two_pi_wraps_cost_nothing():
    theta = np.linspace(-3.0, 3.0, 200)
    wrapped = np.angle(np.exp(1j * (theta + 0.5)))  # jumps by 2 pi where it crosses pi
    assert d_theta(theta + 0.5, wrapped) == pytest.approx(0.0, abs=1e-9)
    assert d_theta(theta, theta + 2 * np.pi) == pytest.approx(0.0, abs=1e-9)


def test_resampling_along_the_length_ignores_timing():
    s = np.linspace(0.0, 1.0, 400)
    uniform = np.column_stack([s, np.zeros_like(s)])
    accelerating = np.column_stack([s ** 2, np.zeros_like(s)])
    assert d_xy(uniform, accelerating) < 1e-3
    assert d_xy_time(uniform, accelerating) > 0.1


def test_resampled_points_are_evenly_spaced_even_with_a_pause():
    s = np.linspace(0.0, 1.0, 100)
    path = np.column_stack([np.concatenate([np.zeros(50), s]), np.zeros(150)])
    points = resample_by_length(path, 50)
    np.testing.assert_allclose(np.diff(points[:, 0]), 1.0 / 49, rtol=1e-3)


def test_d_pred_is_the_distance_between_the_ends():
    assert d_pred(np.array([[0.0, 0.0, 1.0], [5.0, 5.0, 0.0], [3.0, 4.0, 2.0]])) == 5.0


def test_travel_overlap_cuts_the_path_that_goes_farther():
    s = np.linspace(0.0, 1.0, 101)
    far = np.column_stack([2.0 * s, 0.1 * s])       # reaches x = 2
    near = np.column_stack([s, np.zeros_like(s)])   # reaches x = 1
    assert travel_overlap(far, near) == (51, 101)   # far passes x = 1 at its 51st sample
    assert travel_overlap(near, far) == (101, 51)
    backwards = -far
    assert travel_overlap(backwards, -near) == (51, 101)
