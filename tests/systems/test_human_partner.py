import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_carry.geometry import GRAVITY, point_motion
from drake_carry.partner.human import PartnerGains, hand_forces, hand_goals
from drake_carry.robot.table import TABLE_MASS_KG, add_table, grasp_spots
from drake_carry.systems.human_partner import HumanPartner
from tests.conftest import motion_of

HOLDS = grasp_spots(-1)
HEIGHT = 0.9


@pytest.fixture(scope="module")
def setup():
    plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 1e-3)
    add_table(plant)
    plant.Finalize()
    return plant, HumanPartner(plant, "table", HOLDS, TABLE_MASS_KG, PartnerGains())


def _context(plant, partner, X_WT, V_WT, table_target, subject_target, grip):
    """The partner's context with the table at X_WT moving at V_WT, read as the plant's
    state output for the table's model instance."""
    table = plant.GetBodyByName("table")
    plant_context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(plant_context, table, X_WT)
    plant.SetFreeBodySpatialVelocity(plant_context, table, V_WT)
    context = partner.CreateDefaultContext()
    partner.GetInputPort("table_state").FixValue(
        context, plant.get_state_output_port(table.model_instance()).Eval(plant_context))
    partner.GetInputPort("table_target").FixValue(context, table_target)
    partner.GetInputPort("subject_target").FixValue(context, subject_target)
    partner.GetInputPort("hold_height").FixValue(context, [HEIGHT])
    partner.GetInputPort("grip").FixValue(context, [grip])
    return context, table.index()


def test_the_ports_by_name_and_size(setup):
    plant, partner = setup
    inputs = {partner.get_input_port(i).get_name(): partner.get_input_port(i).size()
              for i in range(partner.num_input_ports())
              if partner.get_input_port(i).get_name() != "hands_holding"}
    outputs = [partner.get_output_port(i).get_name() for i in range(partner.num_output_ports())]
    assert inputs == {"table_state": 13, "table_target": 3, "subject_target": 3,
                      "hold_height": 1, "grip": 1}
    assert outputs == ["generalized_force", "hand_forces", "hand_positions"]
    assert partner.GetOutputPort("hand_forces").size() == 6
    assert partner.GetOutputPort("generalized_force").size() == plant.num_velocities()


@pytest.mark.parametrize("seed, grip", [(0, 1.0), (1, 0.5), (2, 1.0)])
def test_each_hand_applies_the_force_law_at_its_hold(setup, seed, grip):
    plant, partner = setup
    plant_context = plant.CreateDefaultContext()
    rng = np.random.default_rng(seed)
    X_WT = RigidTransform(RollPitchYaw(*rng.normal(scale=[0.05, 0.05, 2.0])),
                          [*rng.normal(size=2), HEIGHT + 0.06 + rng.normal(scale=0.02)])
    V_WT = SpatialVelocity(rng.normal(scale=0.3, size=6))
    target, subject = rng.normal(scale=[0.5, 0.5, 2.0]), rng.normal(size=3)
    context, body = _context(plant, partner, X_WT, V_WT, target, subject, grip)
    goals = hand_goals(target, subject, HOLDS, partner.gains)
    forces = partner.GetOutputPort("hand_forces").Eval(context).reshape(2, 3)
    positions = partner.GetOutputPort("hand_positions").Eval(context).reshape(2, 3)
    applied = partner.GetOutputPort("generalized_force").Eval(context)
    share = 0.5 * TABLE_MASS_KG * GRAVITY / 2
    motion = [point_motion(*motion_of(X_WT, V_WT), hold) for hold in HOLDS]
    expected = grip * hand_forces(np.array([m[0] for m in motion]),
                                  np.array([m[1] for m in motion]), goals, HEIGHT, share,
                                  partner.gains)
    np.testing.assert_allclose(forces, expected, rtol=1e-12)
    table = plant.get_body(body)
    plant.SetFreeBodyPose(plant_context, table, X_WT)
    generalized = np.zeros(plant.num_velocities())
    for k, hold in enumerate(HOLDS):
        np.testing.assert_allclose(positions[k], motion[k][0], rtol=1e-12)
        J = plant.CalcJacobianTranslationalVelocity(  # of the hold, in Drake's own terms
            plant_context, JacobianWrtVariable.kV, table.body_frame(), hold,
            plant.world_frame(), plant.world_frame())
        generalized += J.T @ forces[k]
    np.testing.assert_allclose(applied, generalized, rtol=1e-12, atol=1e-12)


def test_an_open_hand_applies_nothing(setup):
    plant, partner = setup
    context, _ = _context(plant, partner, RigidTransform([0, 0, 0.5]),
                          SpatialVelocity(np.ones(6)), np.ones(3), np.ones(3), 0.0)
    assert partner.GetOutputPort("hand_forces").Eval(context) == pytest.approx(np.zeros(6))


def test_a_hand_that_lets_go_applies_nothing_and_the_other_holds_on(setup):
    plant, partner = setup
    context, _ = _context(plant, partner, RigidTransform([0, 0, 0.8]),
                          SpatialVelocity(np.ones(6)), np.ones(3), np.ones(3), 1.0)
    both = partner.GetOutputPort("hand_forces").Eval(context).reshape(2, 3).copy()
    assert partner.GetInputPort("hands_holding").size() == 2
    partner.GetInputPort("hands_holding").FixValue(context, [0.0, 1.0])
    one = partner.GetOutputPort("hand_forces").Eval(context).reshape(2, 3)
    np.testing.assert_array_equal(one[0], np.zeros(3))
    np.testing.assert_array_equal(one[1], both[1])
    partner.GetInputPort("hands_holding").FixValue(context, [0.0, 0.0])
    assert not partner.GetOutputPort("generalized_force").Eval(context).any()


def test_the_two_hands_turn_the_table_by_a_couple(setup):
    """Holding the table at rest on its target but for a heading 0.1 rad short, the two
    hands pull opposite ways along the table: a torque about the vertical."""
    plant, partner = setup
    X_WT = RigidTransform(RollPitchYaw(0, 0, -0.1), [0.0, 0.0, HEIGHT + 0.06])
    context, _ = _context(plant, partner, X_WT, SpatialVelocity(np.zeros(6)),
                          np.zeros(3), np.zeros(3), 1.0)
    forces = partner.GetOutputPort("hand_forces").Eval(context).reshape(2, 3)
    positions = partner.GetOutputPort("hand_positions").Eval(context).reshape(2, 3)
    assert forces[0, 0] == pytest.approx(-forces[1, 0], rel=0.2) and abs(forces[0, 0]) > 1.0
    torque = sum(p[0] * f[1] - p[1] * f[0] for p, f in zip(positions, forces))
    assert torque > 1.0  # turns it toward +0.1 rad


def test_each_hand_holds_its_height_by_integral_action_and_lets_go_of_it(setup):
    """A hand 2 cm under z_ref holds up K_i x 0.02 m more each second (the table rolled:
    the other hand, 2 cm over, less), and what it holds fades once the grip opens."""
    plant, _ = setup
    gains = PartnerGains(height_integral_n_per_m_s=1000.0)
    partner = HumanPartner(plant, "table", HOLDS, TABLE_MASS_KG, gains)
    lateral = HOLDS[0, 1] - HOLDS[1, 1]
    X_WT = RigidTransform(RollPitchYaw(-0.04 / lateral, 0, 0), [0.0, 0.0, HEIGHT - HOLDS[0, 2]])
    context, _ = _context(plant, partner, X_WT, SpatialVelocity(np.zeros(6)),
                          np.zeros(3), np.zeros(3), 1.0)
    forces = partner.GetOutputPort("hand_forces")
    heights = partner.GetOutputPort("hand_positions").Eval(context).reshape(2, 3)[:, 2]
    assert heights - HEIGHT == pytest.approx([-0.02, 0.02], abs=1e-3)
    at_first = forces.Eval(context).reshape(2, 3)[:, 2]
    simulator = Simulator(partner, context)
    simulator.AdvanceTo(0.5)
    held = forces.Eval(context).reshape(2, 3)[:, 2] - at_first
    np.testing.assert_allclose(held, 1000.0 * (HEIGHT - heights) * 0.5, rtol=0.05)
    partner.GetInputPort("grip").FixValue(context, [0.99])
    simulator.AdvanceTo(1.5)  # five fading time constants
    assert np.all(np.abs(context.get_discrete_state(0).value()) < 0.01 * np.abs(held))
