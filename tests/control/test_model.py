import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable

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
        kinematics = model.frame_kinematics(frame)
        fresh = RobotModel(plant)
        fresh.update(q, v)
        for mine, theirs in zip(kinematics, fresh.frame_kinematics(frame)):
            assert np.array_equal(mine, theirs)
        X = fresh.frame_pose(frame)
        assert np.array_equal(kinematics.R, X.rotation().matrix())
        assert np.array_equal(kinematics.p, X.translation())


def test_h_gathers_coriolis_gravity_and_joint_damping(model):
    plant = model.plant
    damping = np.zeros(model.nv)
    for i in plant.GetJointIndices():
        joint = plant.get_joint(i)
        start, size = joint.velocity_start(), joint.num_velocities()
        damping[start : start + size] = joint.default_damping_vector()
    assert damping.max() > 0  # TALOS's URDF damps its joints
    q = plant.GetPositions(plant.CreateDefaultContext())
    rng = np.random.default_rng(4)
    q[model.joint_q] += 0.2 * rng.standard_normal(len(model.joint_q))
    v = rng.standard_normal(model.nv)
    model.update(q, v)
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, np.concatenate([q, v]))
    expected = (plant.CalcBiasTerm(context) - plant.CalcGravityGeneralizedForces(context)
                + damping * v)
    np.testing.assert_allclose(model.h, expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV,
                                          plant.GetFrameByName("left_sole_link"), np.zeros(3),
                                          plant.world_frame(), plant.world_frame())
    assert np.array_equal(model.frame_kinematics(plant.GetFrameByName("left_sole_link")).J, J)


def test_actuator_rows_select_what_the_actuation_matrix_does(model):
    B = model.plant.MakeActuationMatrix()
    y = np.random.default_rng(0).standard_normal(model.nv)
    assert np.array_equal(B.T @ y, y[model.actuator_rows])
    assert set(model.unactuated) == set(range(6))  # the floating base
