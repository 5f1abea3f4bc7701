import numpy as np
import pytest

from drake_carry.systems.held_pose_path import HeldPosePath


def test_the_measured_pose_is_held_from_now_for_its_duration():
    system = HeldPosePath(duration_s=1.6)
    context = system.CreateDefaultContext()
    context.SetTime(3.0)
    system.GetInputPort("table_pose").FixValue(context, [1.0, -0.5, 0.3])
    path = system.GetOutputPort("table_path").Eval(context)
    assert (path.start_time, path.end_time) == pytest.approx((3.0, 4.6))
    np.testing.assert_allclose(path.poses(np.array([3.0, 4.0, 9.0])),
                               np.tile([1.0, -0.5, 0.3], (3, 1)))
    np.testing.assert_allclose(path.velocity(3.5), 0.0)


def test_a_duration_that_is_not_positive_is_refused():
    with pytest.raises(ValueError, match="duration_s"):
        HeldPosePath(0.0)
