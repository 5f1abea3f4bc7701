import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from drake_carry.control.config import TaskGains
from drake_carry.control.contacts import FootContact
from drake_carry.control.model import RobotModel
from drake_carry.control.tasks import (
    ComTask,
    FrameTasks,
    PostureTask,
    add_weighted_rows,
    frame_task_target,
)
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
    model.update(q, v)
    J = model.frame_kinematics(frame).J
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
    R, p, J, bias = model.frame_kinematics(model.plant.GetFrameByName("torso_2_link"))
    R_ref = RollPitchYaw(0, 0, 0.05).ToRotationMatrix().matrix() @ R
    V_ref, A_ref = np.arange(6.0), np.arange(6.0, 12.0)
    target = frame_task_target(J, bias, R, p, v, R_ref, p + [0.01, 0, 0], V_ref, A_ref, 10.0,
                               2.0, 6)
    error = np.array([0, 0, 0.05, 0.01, 0, 0])
    np.testing.assert_allclose(target, A_ref + 2.0 * (V_ref - J @ v) + 10.0 * error - bias,
                               atol=1e-9)
    orientation = frame_task_target(J, bias, R, p, v, R_ref, p, V_ref, A_ref, 10.0, 2.0, 3)
    np.testing.assert_allclose(orientation, target[:3], atol=1e-12)


def test_frame_tasks_add_their_active_rows_weighted(model):
    q, v = perturbed_state(model)
    model.update(q, v)
    plant, n = model.plant, model.nv + 12
    frames = [plant.GetFrameByName(name) for name in ("torso_2_link", "left_sole_link",
                                                       "gripper_right_base_link")]
    gains = [TaskGains(weight=2.0, kp=10.0, kd=2.0),
             TaskGains(weight=3.0, kp=5.0, kd=1.0, rotation_weight=0.5),
             TaskGains(weight=7.0)]
    tasks = FrameTasks(frames, gains, [True, False, False])
    rng = np.random.default_rng(8)
    for i in range(3):
        turn = RollPitchYaw(*(0.1 * rng.standard_normal(3)))
        tasks.rotation[i] = turn.ToRotationMatrix().matrix()
        tasks.position[i], tasks.velocity[i] = rng.standard_normal(3), rng.standard_normal(6)
    tasks.active[:] = [True, True, False]  # the hand's task is off
    H, c = np.zeros((n, n)), np.zeros(n)
    tasks.add_cost(model, H, c)
    rows, targets, weights = [], [], []
    for i, (frame, g, count) in enumerate(zip(frames[:2], gains, (3, 6))):
        R, p, J, bias = model.frame_kinematics(frame)
        rows.append(J[:count])
        targets.append(frame_task_target(J, bias, R, p, v, tasks.rotation[i], tasks.position[i],
                                         tasks.velocity[i], np.zeros(6), g.kp, g.kd, count))
        weights.append(tasks.weights[i, :count])
    assert list(weights[1]) == [0.5] * 3 + [3.0] * 3
    stacked, W = np.vstack(rows), np.diag(np.concatenate(weights))
    np.testing.assert_allclose(H[: model.nv, : model.nv], stacked.T @ W @ stacked, atol=1e-9)
    np.testing.assert_allclose(c[: model.nv], -stacked.T @ W @ np.concatenate(targets),
                               atol=1e-9)
    assert not H[model.nv :].any() and not c[model.nv :].any()  # nothing on the forces


def test_com_task_rows_are_newtons_law_over_the_stance_forces(model):
    model.update(*perturbed_state(model))
    task = ComTask(TaskGains(weight=2.0), mass=90.0)
    task.set_reference(np.arange(9.0))
    task.external_force = np.array([0.0, 0.0, -90.0])
    n = model.nv + 24
    H, c = np.zeros((n, n)), np.zeros(n)
    task.add_cost(model, H, c)
    S = np.tile(np.eye(3), 8) / 90.0  # the eight corners' forces summed, over the mass
    np.testing.assert_allclose(H[model.nv :, model.nv :], 2.0 * S.T @ S, atol=1e-15)
    np.testing.assert_allclose(c[model.nv :], -2.0 * S.T @ task.target(model), atol=1e-12)
    assert not H[: model.nv].any() and not c[: model.nv].any()
    p, velocity = model.com()
    g = TaskGains()
    expected = (np.arange(6.0, 9.0) + g.kd * (np.arange(3.0, 6.0) - velocity)
                + g.kp * (np.arange(3.0) - p) - [0, 0, -9.81] - [0, 0, -1.0])
    np.testing.assert_allclose(task.target(model), expected, atol=1e-9)


def test_posture_objective_pulls_joints_towards_the_reference(model):
    q, _ = perturbed_state(model)
    model.update(q, np.zeros(model.nv))
    reference = model.plant.GetPositions(model.plant.CreateDefaultContext())
    task = PostureTask(model, reference, TaskGains(weight=1.0, kp=10.0, kd=0.0))
    H, c = np.zeros((model.nv, model.nv)), np.zeros(model.nv)
    task.add_cost(model, H, c)
    # Unconstrained minimiser on the joints: vdot = kp (q_ref - q).
    joints = model.joint_v
    vdot = np.linalg.solve(H[np.ix_(joints, joints)], -c[joints])
    np.testing.assert_allclose(vdot, 10.0 * (reference - q)[model.joint_q], atol=1e-9)


def test_weighted_rows_are_the_stacked_rows_normal_equations():
    rng = np.random.default_rng(5)
    J = rng.standard_normal((7, 5))
    J[2, [0, 3]] = 0.0  # zeros skipped, not lost
    target, weights = rng.standard_normal(7), rng.uniform(0.5, 2.0, 7)
    posture, posture_target = np.eye(5)[[1, 4]], rng.standard_normal(2)
    H, c = np.zeros((5, 5)), np.zeros(5)
    add_weighted_rows(H, c, J, target, weights)
    add_weighted_rows(H, c, posture, posture_target, np.array([3.0, 4.0]))
    stacked = np.vstack([J, posture])
    W = np.diag(np.concatenate([weights, [3.0, 4.0]]))
    np.testing.assert_allclose(H, stacked.T @ W @ stacked, atol=1e-12)
    np.testing.assert_allclose(c, -stacked.T @ W @ np.concatenate([target, posture_target]),
                               atol=1e-12)


@pytest.mark.parametrize("fresh", [False, True])  # True: a model asked for no frame yet
def test_a_frame_tasks_frame_is_computed_once_its_task_is_first_on(model, fresh):
    plant = model.plant
    model = RobotModel(plant) if fresh else model
    tasks = FrameTasks([plant.GetFrameByName("arm_left_7_link")], [TaskGains()], [False])
    n = model.nv
    H, c = np.zeros((n, n)), np.zeros(n)
    before = len(model.frame_buffers()[0])
    tasks.add_cost(model, H, c)  # off: nothing added, the frame not asked for
    assert len(model.frame_buffers()[0]) == before and not H.any()
    tasks.active[0] = True
    tasks.add_cost(model, H, c)
    assert len(model.frame_buffers()[0]) == before + 1 and H.any()
