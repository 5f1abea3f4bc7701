"""TALOS's grasp springs against Drake: Drake's own linear bushing on the same grasp (the
hand not turning: the bushing damps roll-pitch-yaw rates, the springs the angular
velocity), the plant's kinematics of the moving hands, and the plant's Jacobians of the
wrenches' generalized force."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.tree import FixedOffsetFrame, JacobianWrtVariable, LinearBushingRollPitchYaw
from pydrake.systems.framework import DiagramBuilder

from drake_carry.robot.table import GraspCompliance, HandAttachment, add_table
from drake_carry.robot.talos import add_talos_world, load_model_config
from drake_carry.systems.grasp_springs import GraspSprings

X_TH = RigidTransform(RollPitchYaw(0.2, -0.4, 0.1), [0.56, 0.38, -0.06])  # the hold
X_BH = RigidTransform([0.0, 0.0, 0.05])   # the hand frame on the hand body
COMPLIANCE = GraspCompliance()
# Damping only, of 1: the wrench is the hold's velocity relative to the hand frame's.
VELOCITY_ONLY = GraspCompliance(0.0, 1.0, 0.0, 1.0)


@pytest.fixture(scope="module")
def grasp():
    """TALOS and the table in one plant, Drake's bushing from TALOS's left hand frame to
    the hold on the table (the plant's kinematics are the reference)."""
    plant, _, talos = add_talos_world(DiagramBuilder())
    table = add_table(plant)
    hand = plant.GetFrameByName(load_model_config().left_hand_frame, talos).body()
    frame_a = plant.AddFrame(FixedOffsetFrame("test_hand_frame", hand.body_frame(), X_BH))
    frame_c = plant.AddFrame(FixedOffsetFrame("test_hold", table.body_frame(), X_TH))
    c = COMPLIANCE
    bushing = plant.AddForceElement(LinearBushingRollPitchYaw(
        frame_a, frame_c, np.full(3, c.torque_stiffness_n_m_per_rad),
        np.full(3, c.torque_damping_n_m_s_per_rad), np.full(3, c.force_stiffness_n_per_m),
        np.full(3, c.force_damping_n_s_per_m)))
    plant.Finalize()
    return plant, talos, table, hand, bushing


def _springs(grasp, compliance=COMPLIANCE):
    plant, talos, table, hand, _ = grasp
    return GraspSprings(plant, talos, table.index(), [HandAttachment(hand.index(), X_BH, X_TH)],
                        compliance)


def _context(grasp, springs, offset, table_velocity, grip, robot_velocities=None):
    """The hold `offset` from the hand frame (in the hand frame), TALOS at half-sitting
    moving at `robot_velocities` (default at rest) and the table at `table_velocity`."""
    plant, talos, table, _, bushing = grasp
    plant_context = plant.CreateDefaultContext()
    X_WA = bushing.frameA().CalcPoseInWorld(plant_context)
    X_WC = X_WA @ RigidTransform(RollPitchYaw(0.004, -0.003, 0.002), offset)
    plant.SetFreeBodyPose(plant_context, table, X_WC @ X_TH.inverse())
    plant.SetFreeBodySpatialVelocity(plant_context, table,
                                     SpatialVelocity(np.asarray(table_velocity, float)))
    if robot_velocities is not None:
        plant.SetVelocities(plant_context, talos, robot_velocities)
    context = springs.CreateDefaultContext()
    for name, instance in (("robot_state", talos), ("table_state", table.model_instance())):
        springs.GetInputPort(name).FixValue(
            context, plant.get_state_output_port(instance).Eval(plant_context))
    springs.GetInputPort("grip").FixValue(context, [grip])
    return plant_context, context


def test_the_ports_by_name_and_size(grasp):
    plant, talos = grasp[:2]
    springs = _springs(grasp)
    inputs = {springs.get_input_port(i).get_name(): springs.get_input_port(i).size()
              for i in range(springs.num_input_ports())}
    outputs = {springs.get_output_port(i).get_name(): springs.get_output_port(i).size()
               for i in range(springs.num_output_ports())}
    assert inputs == {"robot_state": plant.num_multibody_states(talos), "table_state": 13,
                      "grip": 1}
    assert outputs == {"generalized_force": plant.num_velocities(), "hand_wrench": 6,
                       "hold_error": 1, "hold_positions": 3}


@pytest.mark.parametrize("offset, table_velocity", [
    ([0.004, -0.002, 0.003], np.zeros(6)),
    ([0.0, 0.0, -0.005], [0, 0, 0, 0.1, -0.05, 0.02]),
])
def test_a_closed_grip_is_the_bushing(grasp, offset, table_velocity):
    bushing = grasp[4]
    springs = _springs(grasp)
    plant_context, context = _context(grasp, springs, offset, table_velocity, 1.0)
    R_WA = bushing.frameA().CalcRotationMatrixInWorld(plant_context)
    F_A = bushing.CalcBushingSpatialForceOnFrameA(plant_context)  # expressed in frame A
    wrench = springs.GetOutputPort("hand_wrench").Eval(context)
    np.testing.assert_allclose(wrench[3:], R_WA @ F_A.translational(), rtol=0.02, atol=0.05)
    # Drake applies the bushing force half-way between the frames: remove its moment about A.
    p_A = bushing.frameA().CalcPoseInWorld(plant_context).translation()
    p_C = bushing.frameC().CalcPoseInWorld(plant_context).translation()
    torque = R_WA @ F_A.rotational() - np.cross((p_C - p_A) / 2, R_WA @ F_A.translational())
    np.testing.assert_allclose(wrench[:3], torque, rtol=0.05, atol=2e-3)
    assert np.linalg.norm(wrench[3:]) > 10.0  # millimetres at 2e4 N/m: tens of newtons
    assert springs.GetOutputPort("hold_error").Eval(context)[0] == pytest.approx(
        np.linalg.norm(offset), rel=1e-6)
    np.testing.assert_allclose(springs.GetOutputPort("hold_positions").Eval(context), p_C,
                               atol=1e-12)


@pytest.mark.parametrize("seed", [0, 1])
def test_the_moving_hand_is_the_plants_and_its_wrench_the_plants_generalized_force(grasp,
                                                                                    seed):
    """TALOS moving at random velocities (base and joints): with damping 1 and no
    stiffness the wrench is (w_C - w_A, v_C - v_A) of the hand frame A and the hold C from
    the plant's kinematics, and the
    generalized force is J_A^T W - J_C^T W from the plant's Jacobians at the hand frame's
    origin (of the hand, then of the table's point there)."""
    plant, talos, table, hand, bushing = grasp
    springs = _springs(grasp, VELOCITY_ONLY)
    rng = np.random.default_rng(seed)
    plant_context, context = _context(grasp, springs, [0.003, 0.001, -0.002],
                                      rng.normal(scale=0.2, size=6), 0.7,
                                      rng.normal(scale=0.3, size=plant.num_velocities(talos)))
    V_A = bushing.frameA().CalcSpatialVelocityInWorld(plant_context)
    V_C = bushing.frameC().CalcSpatialVelocityInWorld(plant_context)
    wrench = springs.GetOutputPort("hand_wrench").Eval(context)
    np.testing.assert_allclose(wrench, 0.7 * (V_C.get_coeffs() - V_A.get_coeffs()), atol=1e-10)
    world = plant.world_frame()
    p_A = bushing.frameA().CalcPoseInWorld(plant_context).translation()
    jacobians = [plant.CalcJacobianSpatialVelocity(
        plant_context, JacobianWrtVariable.kV, body.body_frame(),
        plant.EvalBodyPoseInWorld(plant_context, body).inverse() @ p_A, world, world)
        for body in (hand, table)]
    expected = (jacobians[0] - jacobians[1]).T @ wrench
    np.testing.assert_allclose(springs.GetOutputPort("generalized_force").Eval(context), expected,
                               rtol=1e-10, atol=1e-10)


def test_the_grip_scales_the_wrench(grasp):
    springs = _springs(grasp)
    _, closed = _context(grasp, springs, [0.003, 0.0, 0.0], np.zeros(6), 1.0)
    _, half = _context(grasp, springs, [0.003, 0.0, 0.0], np.zeros(6), 0.5)
    _, open_ = _context(grasp, springs, [0.003, 0.0, 0.0], np.zeros(6), 0.0)
    full = springs.GetOutputPort("hand_wrench").Eval(closed)
    assert springs.GetOutputPort("hand_wrench").Eval(half) == pytest.approx(0.5 * full)
    assert springs.GetOutputPort("hand_wrench").Eval(open_) == pytest.approx(np.zeros(6))
    assert not springs.GetOutputPort("generalized_force").Eval(open_).any()


def test_a_negative_gain_is_refused_naming_it(grasp):
    with pytest.raises(ValueError, match="grasp.force_damping_n_s_per_m"):
        _springs(grasp, GraspCompliance(force_damping_n_s_per_m=-1.0))
