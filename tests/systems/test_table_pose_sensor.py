import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia

from drake_carry.systems.table_pose_sensor import TablePoseSensor


def test_the_ports_by_name_and_size():
    sensor = TablePoseSensor()
    assert [(sensor.get_input_port(i).get_name(), sensor.get_input_port(i).size())
            for i in range(sensor.num_input_ports())] == [("table_state", 13)]
    assert sensor.GetOutputPort("table_pose").size() == 3


def test_pose_sensor_reads_a_free_box_from_its_state():
    plant = MultibodyPlant(0.0)
    table = plant.AddRigidBody("table", SpatialInertia.SolidBoxWithMass(20.7, 1.22, 0.8, 0.05))
    plant.Finalize()
    sensor = TablePoseSensor()
    context = plant.CreateDefaultContext()
    X_WB = RigidTransform(RollPitchYaw(0.1, -0.05, 2.5), [1.0, -2.0, 0.75])
    plant.SetFreeBodyPose(context, table, X_WB)
    sensor_context = sensor.CreateDefaultContext()
    sensor.GetInputPort("table_state").FixValue(
        sensor_context, plant.get_state_output_port(table.model_instance()).Eval(context))
    yaw = np.arctan2(X_WB.rotation().matrix()[1, 0], X_WB.rotation().matrix()[0, 0])
    np.testing.assert_allclose(sensor.GetOutputPort("table_pose").Eval(sensor_context),
                               [1.0, -2.0, yaw], atol=1e-12)
