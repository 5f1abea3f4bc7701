import numpy as np
import pytest

from drake_carry.control.config import load_controller_config
from drake_carry.control.controller import WholeBodyController
from drake_carry.robot import talos

G = 9.81


@pytest.fixture(scope="module")
def core():
    model = talos.load_model_config()
    return WholeBodyController(talos.build_control_plant(model), model, load_controller_config())


def standing_references(core, contact=(True, True)):
    return core.standing_references(contact)


def inside_sole(core, k, cop):
    m, config = core.model, talos.load_model_config()
    X = m.frame_pose(core.soles[k])
    local = X.inverse().multiply(np.array([*cop, 0.0]))
    return (abs(local[0]) <= config.sole_length / 2 + 1e-9
            and abs(local[1]) <= config.sole_width / 2 + 1e-9)


def test_standing_forces_balance_gravity_with_cop_inside_soles(core):
    ref = standing_references(core)
    solution = core.step(core.default_posture, np.zeros(core.model.nv), ref)
    assert solution.ok
    mass = core.model.mass
    assert solution.forces[:, :, 2].sum() == pytest.approx(mass * G, rel=0.02)
    for k, contact in enumerate(core.contacts):
        assert inside_sole(core, k, contact.centre_of_pressure(solution.forces[k], core.model))
    assert np.all(np.abs(solution.torques) <= core.model.effort_limits + 1e-6)
    assert np.all(np.isfinite(solution.torques))


def test_single_support_loads_only_the_stance_foot(core):
    ref = standing_references(core, contact=(True, False))
    solution = core.step(core.default_posture, np.zeros(core.model.nv), ref)
    assert solution.ok
    np.testing.assert_allclose(solution.forces[1], 0.0, atol=1e-6)
    mass = core.model.mass
    # The CoM is accelerated towards the left sole, so the vertical force is only near m g.
    assert solution.forces[0, :, 2].sum() == pytest.approx(mass * G, rel=0.05)
    assert inside_sole(core, 0, core.contacts[0].centre_of_pressure(solution.forces[0], core.model))
    friction = load_controller_config().friction
    tangential = np.linalg.norm(solution.forces[0, :, :2], axis=1)
    assert np.all(tangential <= friction * solution.forces[0, :, 2] * np.sqrt(2) + 1e-6)


def test_hand_wrench_feed_forward_is_carried_by_the_feet(core):
    ref = standing_references(core)
    ref.hand_wrench = np.array([0, 0, 0, 0, 0, -50.0, 0, 0, 0, 0, 0, -50.0])
    solution = core.step(core.default_posture, np.zeros(core.model.nv), ref)
    assert solution.ok
    mass = core.model.mass
    assert solution.forces[:, :, 2].sum() == pytest.approx(mass * G + 100.0, rel=0.02)


def test_com_task_on_forces_matches_the_kinematic_com_acceleration(core):
    """Newton's law (the CoM task's model) agrees with J_com vdot + Jdot_com v of the QP's vdot."""
    from pydrake.multibody.tree import JacobianWrtVariable

    rng = np.random.default_rng(0)
    m = core.model
    v = 0.3 * rng.standard_normal(m.nv)
    ref = standing_references(core)
    solution = core.step(core.default_posture, v, ref)
    assert solution.ok
    plant, world, wrt = m.plant, m.plant.world_frame(), JacobianWrtVariable.kV
    context = plant.CreateDefaultContext()  # the plant's own kinematics at the same state
    plant.SetPositionsAndVelocities(context, np.concatenate([core.default_posture, v]))
    J = plant.CalcJacobianCenterOfMassTranslationalVelocity(context, wrt, world, world)
    bias = plant.CalcBiasCenterOfMassTranslationalAcceleration(context, wrt, world, world)
    kinematic = J @ solution.vdot + bias
    mass = plant.CalcTotalMass(context)
    newton = solution.forces.reshape(-1, 3).sum(axis=0) / mass + np.array([0, 0, -G])
    np.testing.assert_allclose(kinematic, newton, atol=1e-6)


def test_stance_soles_accelerate_so_as_to_damp_their_velocity(core):
    m = core.model
    v = 0.3 * np.random.default_rng(1).standard_normal(m.nv)
    solution = core.step(core.default_posture, v, standing_references(core))
    assert solution.ok
    for contact in core.contacts:
        _, _, J, bias = m.frame_kinematics(contact.frame)
        assert contact.damping > 0
        np.testing.assert_allclose(J @ solution.vdot + bias, -contact.damping * (J @ v),
                                   atol=1e-6)


def test_infeasible_problem_is_reported_without_torques(core):
    ref = standing_references(core)
    effort, limit = core.qp.effort, core.qp.acceleration_limit.max_acceleration
    # No torque and rigid joints with both feet fixed: gravity cannot be held.
    core.qp.effort = np.zeros_like(effort)
    core.qp.acceleration_limit.max_acceleration = 0.0
    try:
        solution = core.step(core.default_posture, np.zeros(core.model.nv), ref)
    finally:
        core.qp.effort, core.qp.acceleration_limit.max_acceleration = effort, limit
    assert not solution.ok and solution.torques is None


def test_non_finite_state_is_a_failure_not_a_crash(core):
    v = np.zeros(core.model.nv)
    v[3] = np.nan
    solution = core.step(core.default_posture, v, standing_references(core))
    assert not solution.ok and solution.torques is None


def test_joint_accelerations_stop_joints_before_their_limits(core):
    m = core.model
    limit = core.qp.acceleration_limit
    q = core.default_posture.copy()
    v = np.zeros(m.nv)
    i = list(m.joint_q).index(m.plant.GetJointByName("leg_left_4_joint").position_start())
    q[m.joint_q[i]] = limit.q_upper[i] - 0.01  # knee 1 cm below its upper limit, moving up
    v[m.joint_v[i]] = 1.0
    m.update(q, v)
    lower, upper = np.zeros(m.nv + 3), np.zeros(m.nv + 3)
    limit.bounds(m, lower, upper)
    assert not lower[m.nv:].any() and not upper[m.nv:].any()  # the rest of x untouched
    T = limit.horizon
    assert upper[m.joint_v[i]] == pytest.approx(2 * (0.01 - T) / T**2)
    assert lower[m.joint_v[i]] <= upper[m.joint_v[i]]
    assert lower[0] < -1e10 and upper[0] > 1e10  # the floating base is free


def test_hand_pose_task_moves_the_hand_towards_its_reference(core):
    ref = standing_references(core)
    m = core.model
    poses = []
    for frame in core.hands:
        X = m.frame_pose(frame)
        poses.append(np.concatenate([X.translation() + [0.0, 0.0, 0.05],
                                     X.rotation().ToQuaternion().wxyz()]))
    ref.hand_poses = np.concatenate(poses)
    solution = core.step(core.default_posture, np.zeros(m.nv), ref)
    assert solution.ok
    for frame in core.hands:
        _, _, J, bias = m.frame_kinematics(frame)
        assert (J @ solution.vdot + bias)[5] > 1.0  # the hand accelerates up, m/s^2


def test_the_dynamics_rows_are_the_base_newton_euler_and_the_torques_within_effort():
    from drake_carry.control.qp import fill_dynamics_rows

    rng = np.random.default_rng(6)
    nv, nf, first_torque = 8, 6, 9
    M, h, contact_map = (rng.standard_normal((nv, nv)), rng.standard_normal(nv),
                         rng.standard_normal((nv, nf)))
    base, actuated, effort = np.arange(6), np.array([6, 7]), np.array([3.0, 4.0])
    A = np.full((first_torque + 2, nv + nf), 9.0)  # rows 6..8 (friction, soles) untouched
    lower, upper = np.full(nv + nf + len(A), 7.0), np.full(nv + nf + len(A), 7.0)
    fill_dynamics_rows(A, lower, upper, M, h, contact_map.T.copy(), base, actuated, effort,
                       first_torque)
    full = np.hstack([M, -contact_map])
    np.testing.assert_array_equal(A[:6], full[base])
    np.testing.assert_array_equal(A[first_torque:], full[actuated])
    assert (A[6:first_torque] == 9.0).all()
    n = nv + nf
    np.testing.assert_array_equal(lower[n : n + 6], -h[base])
    np.testing.assert_array_equal(upper[n : n + 6], -h[base])
    np.testing.assert_array_equal(lower[n + first_torque :], -effort - h[actuated])
    np.testing.assert_array_equal(upper[n + first_torque :], effort - h[actuated])
    assert (lower[: n] == 7.0).all() and (lower[n + 6 : n + first_torque] == 7.0).all()


def joint_at_its_upper_limit(core, name: str, speed: float):
    """The default posture with joint `name` at its upper limit, moving into it at `speed`."""
    joint = core.model.plant.GetJointByName(name)
    q, v = core.default_posture.copy(), np.zeros(core.model.nv)
    q[joint.position_start()] = joint.position_upper_limits()[0]
    v[joint.velocity_start()] = speed
    return q, v, joint.velocity_start()


def test_a_joint_that_cannot_stop_before_its_limit_is_decelerated_within_the_torques(core):
    max_acceleration = load_controller_config().max_joint_acceleration
    # 5 rad/s stops within the bounds' horizon at 200 rad/s^2: solved with them.
    q, v, i = joint_at_its_upper_limit(core, "torso_2_joint", 5.0)
    solution = core.step(q, v, standing_references(core))
    assert solution.ok and not solution.relaxed
    assert solution.vdot[i] == pytest.approx(-max_acceleration)
    # 20 rad/s would need 1600 rad/s^2: no torque gives it, so the position limit's bound
    # is dropped and the torso decelerates as hard as its torque limit allows.
    q, v, i = joint_at_its_upper_limit(core, "torso_2_joint", 20.0)
    solution = core.step(q, v, standing_references(core))
    assert solution.ok and solution.relaxed
    assert -max_acceleration <= solution.vdot[i] < -0.5 * max_acceleration
    assert np.all(np.abs(solution.torques) <= core.model.effort_limits + 1e-6)
