"""The wrist sensor against Drake's own bushing force on the same grasp."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import DiagramBuilder

from drake_carry.robot.table import GraspCompliance, HandAttachment, add_compliant_grasps, add_table
from drake_carry.systems.wrist_force_sensor import WristForceSensor

X_TH = RigidTransform([0.6, 0.25, 0.0])   # the hold on the table
X_BH = RigidTransform([0.0, 0.0, 0.05])   # the hand frame on the hand body


def _grasp():
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 1e-3)
    table = add_table(plant)
    hand = plant.AddRigidBody("hand", plant.AddModelInstance("hand"),
                              SpatialInertia.SolidSphereWithMass(0.6, 0.05))
    attachment = HandAttachment(hand.index(), X_BH, X_TH)
    compliance = GraspCompliance()
    bushing, = add_compliant_grasps(plant, table, [attachment], compliance)
    plant.Finalize()
    diagram = builder.Build()
    sensor = WristForceSensor(table.index(), [attachment], compliance)
    return diagram, plant, table, hand, bushing, sensor


@pytest.mark.parametrize("offset, hand_velocity", [
    ([0.004, -0.002, 0.003], np.zeros(6)),
    ([0.0, 0.0, -0.005], [0, 0, 0, 0.1, -0.05, 0.02]),
])
def test_the_sensor_reads_the_bushing_force_on_the_hand(offset, hand_velocity):
    diagram, plant, table, hand, bushing, sensor = _grasp()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    X_WT = RigidTransform(RollPitchYaw(0, 0, 0.7), [1.0, -0.5, 0.78])
    X_WH = X_WT @ X_TH @ RigidTransform(offset)  # the hand frame off its hold by `offset`
    plant.SetFreeBodyPose(plant_context, table, X_WT)
    plant.SetFreeBodyPose(plant_context, hand, X_WH @ X_BH.inverse())
    plant.SetFreeBodySpatialVelocity(plant_context, hand,
                                     SpatialVelocity(np.asarray(hand_velocity, float)))
    R_WA = bushing.frameA().CalcRotationMatrixInWorld(plant_context)
    expected = R_WA @ bushing.CalcBushingSpatialForceOnFrameA(plant_context).translational()
    sensor_context = sensor.CreateDefaultContext()
    sensor.GetInputPort("body_poses").FixValue(
        sensor_context, plant.get_body_poses_output_port().Eval(plant_context))
    sensor.GetInputPort("body_spatial_velocities").FixValue(
        sensor_context, plant.get_body_spatial_velocities_output_port().Eval(plant_context))
    wrench = sensor.GetOutputPort("hand_wrench").Eval(sensor_context)
    assert wrench[:3] == pytest.approx([0, 0, 0])
    np.testing.assert_allclose(wrench[3:], expected, rtol=0.02, atol=0.05)
    assert np.linalg.norm(wrench[3:]) > 10.0  # millimetres at 2e4 N/m: tens of newtons
