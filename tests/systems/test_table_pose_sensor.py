import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia

from drake_carry.systems.table_pose_sensor import TablePoseSensor


def test_pose_sensor_reads_a_free_box():
    plant = MultibodyPlant(0.0)
    plant.AddRigidBody("table", SpatialInertia.SolidBoxWithMass(20.7, 1.22, 0.8, 0.05))
    plant.Finalize()
    sensor = TablePoseSensor(plant, "table")
    context = plant.CreateDefaultContext()
    X_WB = RigidTransform(RollPitchYaw(0.0, 0.0, 2.5), [1.0, -2.0, 0.75])
    plant.SetFreeBodyPose(context, plant.GetBodyByName("table"), X_WB)
    sensor_context = sensor.CreateDefaultContext()
    sensor.GetInputPort("body_poses").FixValue(
        sensor_context, AbstractValue.Make(plant.get_body_poses_output_port().Eval(context)))
    np.testing.assert_allclose(sensor.GetOutputPort("table_pose").Eval(sensor_context),
                               [1.0, -2.0, 2.5], atol=1e-12)
