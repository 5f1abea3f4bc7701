import numpy as np
import pytest

from drake_carry.systems.replay_future_path import ReplayFuturePath
from tests.conftest import synthetic_trajectory


def _path(system, now_s: float, replay_s: float):
    context = system.CreateDefaultContext()
    context.SetTime(now_s)
    system.GetInputPort("replay_time").FixValue(context, [replay_s])
    return system.GetOutputPort("table_path").Eval(context)


def test_the_future_is_the_replay_shifted_to_the_simulation_clock():
    trajectory = synthetic_trajectory()
    system = ReplayFuturePath(trajectory, horizon_s=0.5)
    tau = trajectory.t[30]
    path = _path(system, 10.0, tau)
    assert (path.start_time, path.end_time) == pytest.approx((10.0, 10.5))
    for k in (30, 35, 40):  # the replay's sample k, reached at 10 + (t_k - tau)
        np.testing.assert_allclose(path.pose(10.0 + trajectory.t[k] - tau),
                                   trajectory.table[k], atol=1e-9)


def test_the_start_is_held_until_the_carry_starts_and_the_end_after_it():
    trajectory = synthetic_trajectory()
    system = ReplayFuturePath(trajectory, horizon_s=0.5)
    before, after = _path(system, 4.0, 0.0), _path(system, 20.0, 99.0)
    np.testing.assert_allclose(before.poses(np.array([4.0, 4.4])),
                               np.tile(trajectory.table[0], (2, 1)), atol=1e-12)
    np.testing.assert_allclose(after.pose(20.3), trajectory.table[-1], atol=1e-12)
    assert before.end_time == pytest.approx(4.5)


def test_near_the_end_the_future_stops_at_the_last_pose():
    trajectory = synthetic_trajectory()
    system = ReplayFuturePath(trajectory, horizon_s=0.5)
    tau = trajectory.t[-1] - 0.1
    path = _path(system, 1.0, tau)
    assert path.end_time == pytest.approx(1.1)
    np.testing.assert_allclose(path.pose(1.1), trajectory.table[-1], atol=1e-12)
