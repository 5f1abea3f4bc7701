import numpy as np
import pytest

from drake_carry.robot.talos import build_control_plant, load_model_config
from drake_carry.systems.center_of_mass_sensor import CenterOfMassSensor


@pytest.fixture(scope="module")
def plant():
    return build_control_plant(load_model_config())


def test_the_ports_by_name_and_size(plant):
    sensor = CenterOfMassSensor(plant)
    assert sensor.GetInputPort("robot_state").size() == plant.num_positions() + \
        plant.num_velocities()
    assert sensor.GetOutputPort("com_state").size() == 6


def test_a_translating_robot_has_its_com_where_the_plant_puts_it_moving_with_its_base(plant):
    sensor = CenterOfMassSensor(plant)
    robot = plant.CreateDefaultContext()
    q = plant.GetPositions(robot)
    q[4:7] += [0.3, -0.2, 0.05]  # the floating base moved (quaternion first)
    v = np.zeros(plant.num_velocities())
    v[3:6] = [0.5, -0.1, 0.0]  # the base's translational velocity, world
    plant.SetPositions(robot, q)
    plant.SetVelocities(robot, v)
    context = sensor.CreateDefaultContext()
    sensor.GetInputPort("robot_state").FixValue(context, np.concatenate([q, v]))
    com = sensor.GetOutputPort("com_state").Eval(context)
    np.testing.assert_allclose(com[:3], plant.CalcCenterOfMassPositionInWorld(robot), atol=1e-12)
    np.testing.assert_allclose(com[3:], [0.5, -0.1, 0.0], atol=1e-12)  # every body translates
