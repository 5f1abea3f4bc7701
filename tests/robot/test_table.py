import pytest
from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    CoulombFriction,
    DiscreteContactApproximation,
)
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_carry.geometry import GRAVITY
from drake_carry.robot.table import (
    GRASP_HEIGHT_ON_FLOOR_M,
    LEG_X_M,
    TABLE_HEIGHT_M,
    TABLE_MASS_KG,
    add_table,
    grasp_spots,
    leg_centres,
    leg_geometries,
)
from drake_carry.robot.talos import add_floor
from drake_carry.systems.table_leg_forces import TableLegForces


def _table_on_the_floor(drop_m: float = 0.0, told_its_contact_force: bool = False):
    """The table on the floor, and a 10 kg box on the floor beside it (its contact is not a
    leg's); the leg forces told the table's contact force if asked."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 1e-3)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    table = add_table(plant)
    box = plant.AddRigidBody("box", plant.AddModelInstance("box"),
                             SpatialInertia.SolidBoxWithMass(10.0, 0.2, 0.2, 0.2))
    plant.RegisterCollisionGeometry(box, RigidTransform(), Box(0.2, 0.2, 0.2), "box",
                                    CoulombFriction(1.0, 1.0))
    add_floor(plant)
    plant.Finalize()
    plant.SetDefaultFloatingBaseBodyPose(
        table, RigidTransform([0.3, -0.2, TABLE_HEIGHT_M + drop_m]))
    plant.SetDefaultFloatingBaseBodyPose(box, RigidTransform([2.0, 0.0, 0.1]))
    legs = builder.AddSystem(TableLegForces(leg_geometries(plant, table), table.index()))
    builder.Connect(plant.get_contact_results_output_port(), legs.GetInputPort("contact_results"))
    if told_its_contact_force:
        builder.Connect(plant.get_generalized_contact_forces_output_port(table.model_instance()),
                        legs.GetInputPort("table_contact_force"))
    return builder.Build(), plant, table, legs, scene_graph


def test_the_mass_is_spread_over_the_top_and_legs():
    _, plant, table, _, _ = _table_on_the_floor()
    context = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(context, [table.model_instance()]) == pytest.approx(TABLE_MASS_KG)
    com = table.CalcCenterOfMassInBodyFrame(context)
    assert com[:2] == pytest.approx([0, 0], abs=1e-12)
    assert -0.25 < com[2] < -0.05  # lower than a solid top's: the legs weigh


def test_the_legs_are_registered_in_order():
    _, plant, table, _, scene_graph = _table_on_the_floor()
    inspector = scene_graph.model_inspector()
    names = [inspector.GetName(g) for g in leg_geometries(plant, table)]
    assert names == [f"table::leg_{i}" for i in range(4)] or names == [f"leg_{i}" for i in
                                                                         range(4)]
    assert leg_centres()[0] == pytest.approx([-LEG_X_M, -0.35])


@pytest.mark.parametrize("told_its_contact_force", [False, True])
def test_the_table_stands_on_its_four_legs_and_only_its_legs_count(told_its_contact_force):
    diagram, plant, table, legs, _ = _table_on_the_floor(0.002, told_its_contact_force)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.5)
    context = simulator.get_context()
    forces = legs.get_output_port().Eval(legs.GetMyContextFromRoot(context))
    assert forces.sum() == pytest.approx(TABLE_MASS_KG * GRAVITY, rel=0.02)  # not the box's
    results = plant.get_contact_results_output_port().Eval(plant.GetMyContextFromRoot(context))
    assert results.num_point_pair_contacts() > 4  # the box's contacts are there too
    assert all(0.15 < f / forces.sum() < 0.35 for f in forces)  # each leg its part
    z = plant.EvalBodyPoseInWorld(plant.GetMyContextFromRoot(context), table).translation()[2]
    assert z == pytest.approx(TABLE_HEIGHT_M, abs=2e-3)


def test_a_falling_table_s_legs_carry_nothing_whether_told_its_contact_force_or_not():
    """0.3 m above the floor, 0.1 s into its fall (the box on the floor beside it)."""
    forces = []
    for told in (False, True):
        diagram, plant, table, legs, _ = _table_on_the_floor(0.3, told)
        simulator = Simulator(diagram)
        simulator.AdvanceTo(0.1)
        forces.append(legs.get_output_port().Eval(legs.GetMyContextFromRoot(
            simulator.get_context())))
    assert not forces[0].any() and not forces[1].any()


def test_the_grasp_spots_are_on_the_legs_under_the_top():
    for end in (1, -1):
        spots = grasp_spots(end)
        assert spots[:, 0] == pytest.approx([end * LEG_X_M] * 2)
        assert spots[:, 2] + TABLE_HEIGHT_M == pytest.approx([GRASP_HEIGHT_ON_FLOOR_M] * 2)
        # left then right for a carrier at that end facing the table (facing -end * x)
        assert spots[0, 1] * end < 0 < spots[1, 1] * end
