import numpy as np
import pytest

from drake_carry.control.model import RobotModel
from drake_carry.robot import talos


@pytest.fixture(scope="module")
def model():
    return RobotModel(talos.build_control_plant())


def test_frame_quantities_are_those_of_the_latest_state(model):
    plant, frame = model.plant, model.plant.GetFrameByName("left_sole_link")
    q0 = plant.GetPositions(plant.CreateDefaultContext())
    rng = np.random.default_rng(3)
    for _ in range(2):  # two states: the second must not see the first's
        q = q0.copy()
        q[model.joint_q] += 0.2 * rng.standard_normal(len(model.joint_q))
        v = rng.standard_normal(model.nv)
        model.update(q, v)
        J, _ = model.frame_jacobian(frame)
        X = model.frame_pose(frame)
        fresh = RobotModel(plant)
        fresh.update(q, v)
        assert np.array_equal(J, fresh.frame_jacobian(frame)[0])
        assert np.array_equal(X.GetAsMatrix4(), fresh.frame_pose(frame).GetAsMatrix4())


def test_actuator_rows_select_what_the_actuation_matrix_does(model):
    B = model.plant.MakeActuationMatrix()
    y = np.random.default_rng(0).standard_normal(model.nv)
    assert np.array_equal(B.T @ y, y[model.actuator_rows])
    assert set(model.unactuated) == set(range(6))  # the floating base
