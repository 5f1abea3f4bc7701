"""The grasp springs against Drake's own linear bushing on the same grasp (the hand not
turning: the bushing damps roll-pitch-yaw rates, the springs the angular velocity)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import FixedOffsetFrame, LinearBushingRollPitchYaw, SpatialInertia
from pydrake.systems.framework import DiagramBuilder

from drake_carry.robot.table import GraspCompliance, HandAttachment, add_table
from drake_carry.systems.grasp_springs import GraspSprings

X_TH = RigidTransform(RollPitchYaw(0.2, -0.4, 0.1), [0.56, 0.38, -0.06])  # the hold
X_BH = RigidTransform([0.0, 0.0, 0.05])   # the hand frame on the hand body
COMPLIANCE = GraspCompliance()


def _grasp():
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 1e-3)
    table = add_table(plant)
    hand = plant.AddRigidBody("hand", plant.AddModelInstance("hand"),
                              SpatialInertia.SolidSphereWithMass(0.6, 0.05))
    frame_a = plant.AddFrame(FixedOffsetFrame("hand_frame", hand.body_frame(), X_BH))
    frame_c = plant.AddFrame(FixedOffsetFrame("hold", table.body_frame(), X_TH))
    c = COMPLIANCE
    bushing = plant.AddForceElement(LinearBushingRollPitchYaw(
        frame_a, frame_c, np.full(3, c.torque_stiffness_n_m_per_rad),
        np.full(3, c.torque_damping_n_m_s_per_rad), np.full(3, c.force_stiffness_n_per_m),
        np.full(3, c.force_damping_n_s_per_m)))
    plant.Finalize()
    builder.Build()
    springs = GraspSprings(plant, table.index(), [HandAttachment(hand.index(), X_BH, X_TH)],
                           COMPLIANCE)
    return plant, table, hand, bushing, springs


def _context(plant, table, hand, springs, offset, hand_velocity, grip):
    plant_context = plant.CreateDefaultContext()
    X_WT = RigidTransform(RollPitchYaw(0, 0, 0.7), [1.0, -0.5, 0.9])
    X_WH = X_WT @ X_TH @ RigidTransform(RollPitchYaw(0.004, -0.003, 0.002), offset)
    plant.SetFreeBodyPose(plant_context, table, X_WT)
    plant.SetFreeBodyPose(plant_context, hand, X_WH @ X_BH.inverse())
    plant.SetFreeBodySpatialVelocity(plant_context, hand,
                                     SpatialVelocity(np.asarray(hand_velocity, float)))
    context = springs.CreateDefaultContext()
    springs.GetInputPort("plant_state").FixValue(
        context, plant.get_state_output_port().Eval(plant_context))
    springs.GetInputPort("grip").FixValue(context, [grip])
    return plant_context, context


@pytest.mark.parametrize("offset, hand_velocity", [
    ([0.004, -0.002, 0.003], np.zeros(6)),
    ([0.0, 0.0, -0.005], [0, 0, 0, 0.1, -0.05, 0.02]),
])
def test_a_closed_grip_is_the_bushing(offset, hand_velocity):
    plant, table, hand, bushing, springs = _grasp()
    plant_context, context = _context(plant, table, hand, springs, offset, hand_velocity, 1.0)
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


def test_the_grip_scales_the_wrench_and_the_table_feels_the_opposite():
    plant, table, hand, _, springs = _grasp()
    plant_context, closed = _context(plant, table, hand, springs, [0.003, 0.0, 0.0],
                                     np.zeros(6), 1.0)
    _, half = _context(plant, table, hand, springs, [0.003, 0.0, 0.0], np.zeros(6), 0.5)
    _, open_ = _context(plant, table, hand, springs, [0.003, 0.0, 0.0], np.zeros(6), 0.0)
    full = springs.GetOutputPort("hand_wrench").Eval(closed)
    assert springs.GetOutputPort("hand_wrench").Eval(half) == pytest.approx(0.5 * full)
    assert springs.GetOutputPort("hand_wrench").Eval(open_) == pytest.approx(np.zeros(6))
    on_hand, on_table = springs.GetOutputPort("applied_force").Eval(closed)
    assert on_hand.body_index == hand.index() and on_table.body_index == table.index()
    np.testing.assert_allclose(on_table.F_Bq_W.get_coeffs(), -on_hand.F_Bq_W.get_coeffs())
    np.testing.assert_allclose(on_hand.F_Bq_W.translational(), full[3:])
    poses = plant.get_body_poses_output_port().Eval(plant_context)
    same_point = [poses[f.body_index] @ f.p_BoBq_B for f in (on_hand, on_table)]
    np.testing.assert_allclose(*same_point, atol=1e-12)


def test_a_negative_gain_is_refused_naming_it():
    plant, table, hand, _, _ = _grasp()
    with pytest.raises(ValueError, match="grasp.force_damping_n_s_per_m"):
        GraspSprings(plant, table.index(), [HandAttachment(hand.index(), X_BH, X_TH)],
                     GraspCompliance(force_damping_n_s_per_m=-1.0))
