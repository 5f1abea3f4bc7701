import numpy as np

from drake_carry.systems.trajectory_replay import TrajectoryReplay
from tests.conftest import synthetic_trajectory


def test_replay_plays_samples_on_the_real_time_axis():
    trajectory = synthetic_trajectory()
    replay = TrajectoryReplay(trajectory)
    context = replay.CreateDefaultContext()
    for k in (0, 7, 119):
        context.SetTime(trajectory.t[k])
        np.testing.assert_allclose(replay.GetOutputPort("table_pose").Eval(context),
                                   trajectory.table[k], atol=1e-12)
        np.testing.assert_allclose(replay.GetOutputPort("subject2_pose").Eval(context),
                                   trajectory.subject2[k], atol=1e-12)
    context.SetTime(10.0)  # held after the end
    np.testing.assert_allclose(replay.GetOutputPort("table_pose").Eval(context),
                               trajectory.table[-1])
