import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from drake_carry.geometry import GRAVITY, point_motion, yaw_of
from drake_carry.partner.human import PartnerGains, grip_force, yaw_torque
from drake_carry.robot.table import TABLE_LENGTH_M, TABLE_MASS_KG, add_table
from drake_carry.systems.human_partner import HumanPartner

GRIP = np.array([-TABLE_LENGTH_M / 2, 0.05, 0.01])
HEIGHT = 0.78


@pytest.fixture(scope="module")
def setup():
    plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 1e-3)
    add_table(plant)
    plant.Finalize()
    return plant, HumanPartner(plant, "table", GRIP, HEIGHT, TABLE_MASS_KG, PartnerGains())


def test_the_ports_by_name_and_size(setup):
    _, partner = setup
    inputs = {partner.get_input_port(i).get_name(): partner.get_input_port(i)
              for i in range(partner.num_input_ports())}
    outputs = {partner.get_output_port(i).get_name(): partner.get_output_port(i)
               for i in range(partner.num_output_ports())}
    assert set(inputs) == {"body_poses", "body_spatial_velocities", "table_target"}
    assert set(outputs) == {"applied_force", "force", "grip_position"}
    assert inputs["table_target"].size() == 3
    assert outputs["force"].size() == 3 and outputs["grip_position"].size() == 3


@pytest.mark.parametrize("seed", range(4))
def test_the_outputs_are_the_force_law_at_the_grip(setup, seed):
    plant, partner = setup
    rng = np.random.default_rng(seed)
    body = plant.GetBodyByName("table").index()
    X_WT = RigidTransform(RollPitchYaw(*rng.normal(scale=[0.05, 0.05, 2.0])),
                          [*rng.normal(size=2), HEIGHT + rng.normal(scale=0.02)])
    V_WT = SpatialVelocity(rng.normal(scale=0.3, size=6))
    target = rng.normal(scale=[0.5, 0.5, 2.0])
    poses = [RigidTransform()] * plant.num_bodies()
    velocities = [SpatialVelocity(np.zeros(6))] * plant.num_bodies()
    poses[body], velocities[body] = X_WT, V_WT
    context = partner.CreateDefaultContext()
    partner.GetInputPort("body_poses").FixValue(context, poses)
    partner.GetInputPort("body_spatial_velocities").FixValue(context, velocities)
    partner.GetInputPort("table_target").FixValue(context, target)

    position, velocity = point_motion(X_WT, V_WT, GRIP)
    force = grip_force(position, velocity, target, GRIP, HEIGHT, TABLE_MASS_KG * GRAVITY,
                       PartnerGains())
    torque = yaw_torque(yaw_of(X_WT.rotation()), V_WT.rotational()[2], target[2], PartnerGains())
    np.testing.assert_array_equal(partner.GetOutputPort("force").Eval(context), force)
    np.testing.assert_array_equal(partner.GetOutputPort("grip_position").Eval(context), position)
    applied = partner.GetOutputPort("applied_force").Eval(context)
    assert len(applied) == 1 and applied[0].body_index == body
    np.testing.assert_array_equal(applied[0].p_BoBq_B, GRIP)
    np.testing.assert_array_equal(applied[0].F_Bq_W.translational(), force)
    np.testing.assert_array_equal(applied[0].F_Bq_W.rotational(), [0.0, 0.0, torque])
