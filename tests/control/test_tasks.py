import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from drake_carry.control.config import TaskGains
from drake_carry.control.contacts import FootContact
from drake_carry.control.model import RobotModel
from drake_carry.control.tasks import FrameTask, PostureTask, Residual, least_squares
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
    plant = model.plant
    context = plant.CreateDefaultContext()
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
    J = task.residual(model).J
    numeric = (position_after(model, frame, q, v, np.zeros(3), EPS)
               - position_after(model, frame, q, v, np.zeros(3), -EPS)) / (2 * EPS)
    np.testing.assert_allclose(J[3:] @ v, numeric, atol=1e-6)


def test_corner_jacobian_matches_finite_differences(model):
    q, v = perturbed_state(model, seed=2)
    config = talos.load_model_config()
    frame = model.plant.GetFrameByName(config.right_sole_frame)
    contact = FootContact(frame, config.sole_corners(), friction=0.7, damping=0.0)
    model.update(q, v)
    contact.update(model, np.zeros((12, model.nv)))
    for i, corner in enumerate(config.sole_corners()):
        numeric = (position_after(model, frame, q, v, corner, EPS)
                   - position_after(model, frame, q, v, corner, -EPS)) / (2 * EPS)
        np.testing.assert_allclose(contact.corner_jacobian[3 * i : 3 * i + 3] @ v, numeric,
                                   atol=1e-6)


def test_frame_target_is_the_gains_on_the_world_rotation_and_translation_errors(model):
    q, v = perturbed_state(model)
    model.update(q, v)
    frame = model.plant.GetFrameByName("torso_2_link")
    X = model.frame_pose(frame)
    R_ref = RollPitchYaw(0, 0, 0.05).ToRotationMatrix() @ X.rotation()
    V_ref, A_ref = np.arange(6.0), np.arange(6.0, 12.0)
    task = FrameTask(frame, TaskGains(kp=10.0, kd=2.0))
    task.set_reference(R_ref.matrix(), X.translation() + [0.01, 0, 0], V_ref, A_ref)
    residual = task.residual(model)
    J, bias = model.frame_kinematics(frame).J, model.frame_kinematics(frame).bias
    error = np.array([0, 0, 0.05, 0.01, 0, 0])
    np.testing.assert_allclose(residual.target, A_ref + 2.0 * (V_ref - J @ v) + 10.0 * error
                               - bias, atol=1e-9)
    orientation = FrameTask(frame, TaskGains(kp=10.0, kd=2.0), orientation_only=True)
    orientation.set_reference(R_ref.matrix(), X.translation(), V_ref, A_ref)
    rows = orientation.residual(model)
    assert rows.J.shape == (3, model.nv)
    np.testing.assert_allclose(rows.target, residual.target[:3], atol=1e-12)


def test_posture_objective_pulls_joints_towards_the_reference(model):
    q, _ = perturbed_state(model)
    model.update(q, np.zeros(model.nv))
    reference = model.plant.GetPositions(model.plant.CreateDefaultContext())
    task = PostureTask(model, reference, TaskGains(weight=1.0, kp=10.0, kd=0.0))
    H, c = least_squares([task.residual(model)], model.nv)
    # Unconstrained minimiser on the joints: vdot = kp (q_ref - q).
    joints = model.joint_v
    vdot = np.linalg.solve(H[np.ix_(joints, joints)], -c[joints])
    np.testing.assert_allclose(vdot, 10.0 * (reference - q)[model.joint_q], atol=1e-9)


def test_least_squares_is_the_stacked_rows_normal_equations(model):
    rng = np.random.default_rng(5)
    J = rng.standard_normal((7, 5))
    J[2, [0, 3]] = 0.0  # zeros skipped, not lost
    residual = Residual(J, rng.standard_normal(7), rng.uniform(0.5, 2.0, 7))
    posture = Residual(np.eye(5)[[1, 4]], rng.standard_normal(2), np.array([3.0, 4.0]))
    H, c = least_squares([residual, posture], 5)
    stacked = np.vstack([J, posture.J])
    W = np.diag(np.concatenate([residual.weights, posture.weights]))
    np.testing.assert_allclose(H, stacked.T @ W @ stacked, atol=1e-12)
    np.testing.assert_allclose(c, -stacked.T @ W @ np.concatenate([residual.target,
                                                                   posture.target]), atol=1e-12)
