import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from drake_carry.errors import BadInput
from drake_carry.geometry import GRAVITY
from drake_carry.partner.human import PartnerGains
from drake_carry.robot.table import TABLE_LENGTH_M, TABLE_MASS_KG, add_table
from drake_carry.scenarios import runner
from drake_carry.scenarios.carry import CarryScenario, build_carry_diagram, carry_report, grasp
from drake_carry.systems.human_partner import HumanPartner


def _partner(gains=PartnerGains()):
    plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 1e-3)
    add_table(plant)
    plant.Finalize()
    grip = [-TABLE_LENGTH_M / 2, 0.0, 0.0]
    return plant, HumanPartner(plant, "table", grip, 0.78, TABLE_MASS_KG, gains)


def _force(plant, partner, X_WT, target, velocity=np.zeros(6)):
    context = partner.CreateDefaultContext()
    poses = [RigidTransform()] * plant.num_bodies()
    velocities = [SpatialVelocity(np.zeros(6))] * plant.num_bodies()
    body = plant.GetBodyByName("table").index()
    poses[body], velocities[body] = X_WT, SpatialVelocity(velocity)
    partner.GetInputPort("body_poses").FixValue(context, poses)
    partner.GetInputPort("body_spatial_velocities").FixValue(context, velocities)
    partner.GetInputPort("table_target").FixValue(context, target)
    applied = partner.GetOutputPort("applied_force").Eval(context)
    return partner.GetOutputPort("force").Eval(context), applied, context


def test_the_partner_carries_its_share_at_rest_on_target():
    plant, partner = _partner()
    X_WT = RigidTransform([1.0, 2.0, 0.78])
    force, applied, context = _force(plant, partner, X_WT, [1.0, 2.0, 0.0])
    assert force == pytest.approx([0, 0, 0.5 * TABLE_MASS_KG * GRAVITY])
    assert len(applied) == 1 and applied[0].p_BoBq_B == pytest.approx([-TABLE_LENGTH_M / 2, 0, 0])
    grip = partner.GetOutputPort("grip_position").Eval(context)
    assert grip == pytest.approx([1.0 - TABLE_LENGTH_M / 2, 2.0, 0.78])


def test_the_partner_pulls_toward_the_target_within_its_limit():
    plant, partner = _partner(PartnerGains(max_force_n=30.0))
    X_WT = RigidTransform(RotationMatrix.MakeZRotation(np.pi / 2), [0.0, 0.0, 0.78])
    force, _, _ = _force(plant, partner, X_WT, [0.0, 1.0, np.pi / 2])  # 1 m ahead along +y
    assert np.linalg.norm(force[:2]) == pytest.approx(30.0)
    assert force[:2] / 30.0 == pytest.approx([0, 1], abs=1e-9)
    near, _, _ = _force(plant, partner, X_WT, [0.0, 0.1, np.pi / 2])  # inside the spring range
    assert near[:2] == pytest.approx([0, 150.0 * 0.1])
    sinking, _, _ = _force(plant, partner, X_WT, [0, 0, np.pi / 2],
                           velocity=[0, 0, 0, 0, 0, -0.1])
    assert sinking[2] == pytest.approx(0.5 * TABLE_MASS_KG * GRAVITY + 200.0 * 0.1)


def test_the_grasp_puts_the_table_edge_in_the_hands():
    for side in (1, 2):
        hold = grasp(side)
        for X_TH in hold.hands_in_table:  # hands at the near edge, left and right of centre
            assert abs(abs(X_TH.translation()[0]) - TABLE_LENGTH_M / 2) < 1e-9
            assert abs(X_TH.translation()[2]) < 1e-9
        assert np.sign(hold.human_grip[0]) == -np.sign(hold.hands_in_table[0].translation()[0])
        assert hold.height == pytest.approx(0.78, abs=0.01)


@pytest.mark.parametrize("changes", [{"robot_side": 0}, {"n0": 10, "n_oc": 5},
                                     {"partner": PartnerGains(load_share=1.5)},
                                     {"partner": PartnerGains(max_force_n=-1.0)}])
def test_bad_carry_scenarios_are_rejected(changes):
    with pytest.raises(BadInput):
        CarryScenario(**changes).validate()


def _carry(study_data, **changes) -> dict:
    scenario = CarryScenario(trajectory="d2_p7_jaune_1", **changes)
    sim, replayed, _ = build_carry_diagram(scenario, study_data)
    result = runner.run(sim, sim.duration_s)
    return carry_report(scenario, sim, result, replayed)


@pytest.mark.slow
@pytest.mark.parametrize("robot_side", [1, 2])  # TALOS walking backward, then forward
def test_talos_carries_the_table_with_its_partner_at_human_speed(study_data, robot_side):
    report = _carry(study_data, robot_side=robot_side)
    assert not report["fell"] and report["qp_failures"] == 0
    assert report["table_height_mean_m"] == pytest.approx(0.78, abs=0.03)  # carried, not dropped
    weight = TABLE_MASS_KG * GRAVITY  # TALOS's hands carry about the other half
    assert report["hand_vertical_force_mean_n"] == pytest.approx(weight / 2, rel=0.1)
    assert report["table_speed_mean_mps"] > 0.35  # the humans: 4.5 m in 8.9 s, 0.5 m/s
    assert report["table_goal_error_m"] < 0.5


@pytest.mark.slow
def test_without_yielding_to_the_force_the_pair_lags_far_behind(study_data):
    """The paper's prediction-only robot: the table moves only as fast as the 40 N
    human can drag TALOS, so the prediction extrapolates a slow motion."""
    report = _carry(study_data, yield_to_force=False, settle_s=0.0)
    assert report["table_speed_mean_mps"] < 0.25 and report["table_goal_error_m"] > 1.5


def test_the_partner_turns_the_table_toward_the_target_heading():
    plant, partner = _partner(PartnerGains(max_torque_n_m=30.0))
    X_WT = RigidTransform([0.0, 0.0, 0.78])
    context = _force(plant, partner, X_WT, [0.0, 0.0, 0.1])[2]
    assert partner.torque(context) == pytest.approx(100.0 * 0.1)
    context = _force(plant, partner, X_WT, [0.0, 0.0, -2.0])[2]
    assert partner.torque(context) == pytest.approx(-30.0)  # saturated
    applied = partner.GetOutputPort("applied_force").Eval(context)[0]
    assert applied.F_Bq_W.rotational() == pytest.approx([0, 0, -30.0])


def test_a_generated_carriage_ends_at_its_goal():
    from drake_carry.scenarios.carry import generated_carriage
    from drake_carry.table_model.weights import PAPER_WEIGHTS

    carriage = generated_carriage([0.7, 0.0, np.pi], [-2.0, 1.0, np.pi / 2], PAPER_WEIGHTS)
    assert len(carriage.table) == 500 and carriage.duration_s > 3.0
    assert carriage.table[0] == pytest.approx([0.7, 0.0, np.pi], abs=1e-9)
    assert carriage.table[-1] == pytest.approx([-2.0, 1.0, np.pi / 2], abs=0.05)
    assert np.all(np.diff(carriage.t) > 0)


@pytest.mark.parametrize("goal", [[1.0, 2.0], [1.0, float("nan"), 0.0]])
def test_a_bad_goal_is_rejected(goal):
    with pytest.raises(BadInput, match="goal"):
        CarryScenario(goal=goal).validate()
