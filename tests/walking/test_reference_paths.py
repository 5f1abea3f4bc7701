import math

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.walking import ReferencePath, path_from_csv, standard_path
from drake_carry.walking.reference_paths import (
    led_poses,
    planar_transform,
    relative_pose,
    retime_at_speed,
    sampled_path,
)


def test_standard_paths_have_their_length_and_speed():
    cases = (("straight", 3.0, (3, 0, 0)), ("turn", math.pi / 2, (1, 1, math.pi / 2)),
             ("sideways", 1.5, (0, 1.5, 0)), ("backward", 1.5, (-1.5, 0, 0)))
    for name, length, end in cases:
        path = standard_path(name, 0.25, start_time=1.0)
        assert path.length() == pytest.approx(length, rel=1e-3)
        assert path.end_time - path.start_time == pytest.approx(length / 0.25)
        assert path.pose(100.0) == pytest.approx(end, abs=1e-9)
        assert path.velocity(100.0) == pytest.approx(np.zeros(3))


def test_standard_paths_take_a_length_and_an_origin():
    turn = standard_path("turn", 0.5, length=math.pi, origin=(1.0, -2.0))
    assert turn.length() == pytest.approx(math.pi, rel=1e-3)
    assert turn.pose(0.0) == pytest.approx([1.0, -2.0, 0.0])
    assert turn.pose(100.0) == pytest.approx([1.0, 0.0, math.pi], abs=1e-9)
    with pytest.raises(BadInput, match="length"):
        standard_path("straight", 0.5, length=0.0)


@pytest.mark.parametrize("name,speed", [("zigzag", 0.2), ("straight", 0.0), ("straight", math.nan)])
def test_bad_standard_path_arguments(name, speed):
    with pytest.raises(BadInput):
        standard_path(name, speed)


def test_csv_paths_are_validated(tmp_path):
    good = tmp_path / "good.csv"
    good.write_text("t,x,y,theta\n0,0,0,0\n1,0.5,0,0\n2,1,0.2,0.3\n")
    assert path_from_csv(good).pose(2.0) == pytest.approx([1, 0.2, 0.3])
    for text in ("t,x,y\n0,0,0\n1,1,1\n", "t,x,y,theta\n0,0,0,0\n0,1,0,0\n",
                 "t,x,y,theta\n0,0,0,0\n1,nan,0,0\n", "t,x,y,theta\n0,a,0,0\n1,1,0,0\n"):
        bad = tmp_path / "bad.csv"
        bad.write_text(text)
        with pytest.raises(BadInput):
            path_from_csv(bad)


def test_retiming_travels_the_same_poses_at_the_given_speed():
    path = ReferencePath.from_samples([0, 10], [[0, 0, 0], [2, 0, 0]])
    fast = retime_at_speed(path, 0.5, start_time=3.0)
    assert fast.end_time == pytest.approx(7.0)
    assert fast.pose(5.0) == pytest.approx([1.0, 0, 0], abs=1e-6)


def test_a_partners_full_turn_overrides_the_turn_the_path_foresaw():
    elapsed = np.array([0.0, 1.0, 2.0])
    poses = np.array([[0.0, 0.0, 1.0], [0.5, 0.0, 0.8], [1.0, 0.0, 0.6]])  # turning right
    ahead = led_poses(elapsed, poses, np.array([0.1, 0.0, 0.0]), 0.3)
    np.testing.assert_allclose(ahead, poses + [[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0]])
    half = led_poses(elapsed, poses, np.array([0.0, 0.0, 0.15]), 0.3)  # left at half rate
    np.testing.assert_allclose(half[:, 2], [1.0, 1.0 - 0.1 + 0.15, 1.0 - 0.2 + 0.3])
    full = led_poses(elapsed, poses, np.array([0.0, 0.0, -0.3]), 0.3)
    np.testing.assert_allclose(full[:, 2], [1.0, 0.7, 0.4])
    np.testing.assert_allclose(full[:, :2], poses[:, :2])
    never = led_poses(elapsed, poses, np.array([0.0, 0.0, 0.0]), 0.0)  # no lead turn at all
    np.testing.assert_allclose(never, poses)


def test_turned_toward_travel_limits_and_scales_the_turn():
    from drake_carry.walking.reference_paths import turned_toward_travel

    t = np.linspace(0, 2, 21)
    sideways = np.column_stack([0 * t, 0.5 * t, 0 * t])  # 0.5 m/s to the left, facing +x
    assert turned_toward_travel(t, sideways, 1.0)[:, 2] == pytest.approx(1.0)
    assert turned_toward_travel(t, sideways, 2.0)[:, 2] == pytest.approx(math.pi / 2)
    backward = np.column_stack([-0.5 * t, 0.02 * t, 0 * t])  # nearly straight back: keep facing
    assert np.abs(turned_toward_travel(t, backward, 1.0)[:, 2]).max() < 0.05
    slow = np.column_stack([0 * t, 0.05 * t, 0 * t])  # 0.05 m/s: a quarter of the full turn
    assert turned_toward_travel(t, slow, 1.0)[:, 2] == pytest.approx(0.25)
    assert turned_toward_travel(t, sideways, 0.0) == pytest.approx(sideways)


def test_relative_pose_inverts_planar_transform():
    frame = (1.0, -2.0, 0.7)
    poses = np.array([[0.3, 0.4, 0.1], [-1.0, 2.0, -3.0]])
    world = planar_transform(poses, frame)
    back = np.array([relative_pose(p, frame) for p in world])
    assert back == pytest.approx(poses)
    assert planar_transform([[1.0, 0.0, 0.0]], (0, 0, math.pi / 2))[0] == pytest.approx(
        [0, 1, math.pi / 2])


def test_turned_about_keeps_the_pivot_where_it_was():
    from drake_carry.walking.reference_paths import turned_about

    turned = turned_about(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, math.pi]]), (1.0, 0.0),
                          math.pi / 2)
    assert turned[0] == pytest.approx([1.0, -1.0, math.pi / 2], abs=1e-12)
    assert turned[1] == pytest.approx([0.0, 1.0, 3 * math.pi / 2], abs=1e-12)  # pivot (0, 0)


def test_samples_stay_strictly_increasing_when_the_span_is_a_multiple_of_the_step():
    path = ReferencePath.holding([1.0, 0.0, 0.0], t=0.47, duration_s=1.6)  # 32 x 0.05 s
    times, poses = sampled_path(path, t_from=0.47)  # arange gives 2.07 before the end, 2.07
    assert np.all(np.diff(times) > 0) and times[-1] == path.end_time
    assert len(times) == 33 and poses.shape == (33, 3)
