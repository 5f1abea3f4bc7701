import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from drake_carry.control.config import TaskGains
from drake_carry.control.contacts import FootContact
from drake_carry.control.model import RobotModel
from drake_carry.control.tasks import FrameTask, PostureTask, least_squares
from drake_carry.robot import talos

EPS = 1e-6


@pytest.fixture(scope="module")
def model():
    return RobotModel(talos.build_control_plant())


def perturbed_state(model, seed=1):
    rng = np.random.default_rng(seed)
    q = model.plant.GetPositions(model.plant.CreateDefaultContext())
    q[model.joint_q] += 0.1 * rng.standard_normal(len(model.joint_q))
    return q, rng.standard_normal(model.nv)


def position_after(model, frame, q, v, point, dt):
    """World position of `point` (in frame) after integrating v for dt from q."""
    plant, context = model.plant, model.context
    plant.SetPositions(context, q)
    qdot = plant.MapVelocityToQDot(context, v)
    plant.SetPositions(context, q + dt * qdot)
    p = frame.CalcPoseInWorld(context).multiply(point)
    plant.SetPositions(context, q)
    return p


def test_frame_jacobian_matches_finite_differences(model):
    q, v = perturbed_state(model)
    frame = model.plant.GetFrameByName("left_sole_link")
    task = FrameTask(frame, TaskGains())
    model.update(q, v)
    J, _ = task.compute_jacobian(model)
    numeric = (position_after(model, frame, q, v, np.zeros(3), EPS)
               - position_after(model, frame, q, v, np.zeros(3), -EPS)) / (2 * EPS)
    np.testing.assert_allclose(J[3:] @ v, numeric, atol=1e-6)


def test_corner_jacobian_matches_finite_differences(model):
    q, v = perturbed_state(model, seed=2)
    config = talos.load_model_config()
    frame = model.plant.GetFrameByName(config.right_sole_frame)
    contact = FootContact(frame, config.sole_corners(), friction=0.7, damping=0.0)
    model.update(q, v)
    contact.update(model)
    for i, corner in enumerate(config.sole_corners()):
        numeric = (position_after(model, frame, q, v, corner, EPS)
                   - position_after(model, frame, q, v, corner, -EPS)) / (2 * EPS)
        np.testing.assert_allclose(contact.corner_jacobian[3 * i : 3 * i + 3] @ v, numeric,
                                   atol=1e-6)


def test_frame_error_is_the_world_rotation_and_translation_to_the_reference(model):
    q, _ = perturbed_state(model)
    model.update(q, np.zeros(model.nv))
    frame = model.plant.GetFrameByName("torso_2_link")
    X = frame.CalcPoseInWorld(model.context)
    task = FrameTask(frame, TaskGains())
    task.set_reference(RigidTransform(RollPitchYaw(0, 0, 0.05).ToRotationMatrix() @ X.rotation(),
                                      X.translation() + [0.01, 0, 0]))
    task.compute_jacobian(model)
    np.testing.assert_allclose(task.compute_error(model), [0, 0, 0.05, 0.01, 0, 0], atol=1e-9)
    orientation = FrameTask(frame, TaskGains(), orientation_only=True)
    orientation.set_reference(task.pose)
    J, bias = orientation.compute_jacobian(model)
    assert J.shape == (3, model.nv) and bias.shape == (3,)


def test_posture_objective_pulls_joints_towards_the_reference(model):
    q, _ = perturbed_state(model)
    model.update(q, np.zeros(model.nv))
    reference = model.plant.GetPositions(model.plant.CreateDefaultContext())
    task = PostureTask(model, reference, TaskGains(weight=1.0, kp=10.0, kd=0.0))
    H, c = least_squares([task.residual(model)])
    # Unconstrained minimiser on the joints: vdot = kp (q_ref - q).
    joints = model.joint_v
    vdot = np.linalg.solve(H[np.ix_(joints, joints)], -c[joints])
    np.testing.assert_allclose(vdot, 10.0 * (reference - q)[model.joint_q], atol=1e-9)
