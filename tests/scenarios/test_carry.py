import dataclasses
import math

import numpy as np
import pytest
from pydrake.common.yaml import yaml_dump_typed
from pydrake.math import RotationMatrix

from drake_carry.errors import BadInput
from drake_carry.handling.phases import HandlingSchedule
from drake_carry.handling.pose_filter import PoseFilterSettings
from drake_carry.partner.admittance import AdmittanceGains
from drake_carry.partner.human import PartnerGains
from drake_carry.robot.table import GRASP_HEIGHT_ON_FLOOR_M, TABLE_HEIGHT_M, grasp_spots
from drake_carry.robot.talos import build_control_plant, load_model_config, wrist_axis_in_hand
from drake_carry.scenarios import runner
from drake_carry.scenarios.carry import (
    CarryScenario,
    build_carry_diagram,
    carry_report,
    generated_carriage,
    layout,
    run_carry,
    world_goal,
)
from drake_carry.scenarios.settings import load_scenario
from drake_carry.study.data import MeanTrajectory
from drake_carry.table_model.weights import PAPER_WEIGHTS
from drake_carry.walking import load_walking_config


@pytest.mark.parametrize("side", [1, 2])
def test_the_table_stands_before_talos_with_its_near_legs_at_the_hands(side):
    place = layout(side, 0.26)
    assert place.X_WT.translation()[2] == TABLE_HEIGHT_M  # on the floor
    end = 1 if side == 1 else -1  # subject 1's end is the table's +x end
    for X_TH, spot in zip(place.robot_holds, grasp_spots(end)):
        np.testing.assert_allclose(X_TH.translation(), spot, atol=1e-12)
    for X_FH in place.hands_in_robot:  # 0.26 m ahead of the feet, at the legs' grasp height
        assert X_FH.translation()[0] == pytest.approx(0.26)
        assert X_FH.translation()[2] == pytest.approx(GRASP_HEIGHT_ON_FLOOR_M)
    assert place.hands_in_robot[0].translation()[1] > 0 > place.hands_in_robot[1].translation()[1]
    np.testing.assert_allclose(place.human_holds, grasp_spots(-end))


def test_the_grasp_turns_each_hand_about_its_wrist_pitch_axis():
    straight, pitched = layout(1, 0.26), layout(1, 0.26, wrist_pitch_rad=0.2)
    model = load_model_config()
    plant = build_control_plant(model)
    context = plant.CreateDefaultContext()
    for k, name in enumerate((model.left_hand_frame, model.right_hand_frame)):
        turn = RotationMatrix(straight.robot_holds[k].rotation().inverse()
                              @ pitched.robot_holds[k].rotation()).ToAngleAxis()
        assert turn.angle() == pytest.approx(0.2)
        axis = wrist_axis_in_hand(plant, context, plant.GetFrameByName(name))
        np.testing.assert_allclose(turn.axis(), axis, atol=1e-9)
        np.testing.assert_allclose(pitched.robot_holds[k].translation(),
                                   straight.robot_holds[k].translation())


def test_the_help_states_the_table_start():
    from drake_carry.commands.carry import TABLE_START_TEXT

    x = layout(1, CarryScenario().hold_forward_m).planar[0]
    assert TABLE_START_TEXT == f"x = {x:.2f} m, y = 0"


def test_a_goal_turns_the_table_from_its_start_heading():
    start = np.array([0.81, 0.0, np.pi])
    np.testing.assert_allclose(world_goal([3.0, 0.0, 0.0], start), [3.0, 0.0, np.pi])
    np.testing.assert_allclose(world_goal([3.0, 1.0, 1.57], start), [3.0, 1.0, np.pi + 1.57])


def test_a_generated_carriage_ends_at_its_goal():
    carriage = generated_carriage([0.7, 0.0, np.pi], [-2.0, 1.0, np.pi / 2], PAPER_WEIGHTS)
    assert len(carriage.table) == 500 and carriage.duration_s > 3.0
    assert carriage.table[0] == pytest.approx([0.7, 0.0, np.pi], abs=1e-9)
    assert carriage.table[-1] == pytest.approx([-2.0, 1.0, np.pi / 2], abs=0.05)
    assert np.all(np.diff(carriage.t) > 0)


def test_a_generated_carriage_holds_the_models_rests():
    rested = dataclasses.replace(PAPER_WEIGHTS, rest_s=(0.5, 1.0))
    plain = generated_carriage([0.0, 0.0, 0.0], [2.0, 0.5, 0.3], PAPER_WEIGHTS)
    carriage = generated_carriage([0.0, 0.0, 0.0], [2.0, 0.5, 0.3], rested)
    assert carriage.duration_s == pytest.approx(plain.duration_s + 1.5, abs=1e-6)
    still_before, still_after = carriage.t < 0.5, carriage.t > carriage.duration_s - 1.0
    np.testing.assert_allclose(carriage.table[still_before], [[0.0, 0.0, 0.0]] * still_before.sum())
    np.testing.assert_allclose(carriage.table[still_after] - carriage.table[-1], 0.0)


@pytest.mark.parametrize("changes, named", [
    ({"robot_side": 0}, "robot_side"), ({"n0": 10, "n_oc": 5}, "n0"),
    ({"partner": PartnerGains(load_share=1.5)}, "partner.load_share"),
    ({"partner": PartnerGains(max_force_n=-1.0)}, "partner.max_force_n"),
    ({"handling": HandlingSchedule(lift_s=0.0)}, "handling.lift_s"),
    ({"admittance": AdmittanceGains(turn_radius_m=0.0)}, "admittance.turn_radius_m"),
    ({"predict_from": "nowhere"}, "predict_from"), ({"goal": [1.0, 2.0]}, "goal"),
    ({"goal": [1.0, float("nan"), 0.0]}, "goal"), ({"hold_forward_m": 0.9}, "hold_forward"),
    ({"hold_wrist_pitch_rad": 0.8}, "hold_wrist_pitch_rad"),
    ({"max_walk_speed_mps": 0.0}, "max_walk_speed_mps"),
    ({"max_heading_ahead_rad": -0.1}, "max_heading_ahead_rad"),
    ({"replay_max_speed_mps": float("nan")}, "replay_max_speed_mps"),
    ({"lead": "telepathy"}, "lead")])
def test_bad_carry_scenarios_are_rejected_by_name(changes, named):
    with pytest.raises(BadInput, match=named):
        CarryScenario(**changes).validate()


class StillCarriage:
    """A dataset of one 'carriage' whose table does not move (for a short lift)."""

    def trajectory(self, name: str) -> MeanTrajectory:
        poses = np.tile([0.0, 0.0, np.pi], (50, 1))
        return MeanTrajectory(name=name, leader="all", orientation_group="still", n_trials=0,
                              table=poses, subject1=poses, subject2=poses, duration_s=0.5)


def test_walking_with_the_load_feeds_the_generator_the_zmp_shift_of_the_hands_load():
    sim, _, _ = build_carry_diagram(CarryScenario(trajectory="still"), StillCarriage())
    context = sim.diagram.CreateDefaultContext()
    port = sim.generator.GetInputPort("zmp_shift")
    assert port.HasValue(sim.generator.GetMyContextFromRoot(context))
    # Before the grasp nothing is held: no shift.
    assert port.Eval(sim.generator.GetMyContextFromRoot(context)) == pytest.approx([0.0, 0.0])
    unloaded, _, _ = build_carry_diagram(CarryScenario(trajectory="still", walk_with_load=False),
                                         StillCarriage())
    assert not unloaded.generator.GetInputPort("zmp_shift").HasValue(
        unloaded.generator.GetMyContextFromRoot(unloaded.diagram.CreateDefaultContext()))


def test_talos_reads_a_noisy_pose_stream_through_its_filter_unless_it_is_disabled():
    def system_names(**changes) -> set[str]:
        scenario = CarryScenario(trajectory="still", faults=["noisy-pose@0"], **changes)
        sim, _, _ = build_carry_diagram(scenario, StillCarriage())
        return {type(s).__name__ for s in sim.diagram.GetSystems()}

    assert {"DegradedPoseSensor", "TablePoseFilter"} <= system_names()
    unfiltered = system_names(pose_filter=PoseFilterSettings(enabled=False))
    assert "DegradedPoseSensor" in unfiltered and "TablePoseFilter" not in unfiltered


@pytest.mark.slow
def test_a_short_lift_leaves_the_floor_and_comes_back_down():
    schedule = HandlingSchedule(lift_s=1.0, set_down_s=1.0, stand_s=0.3)
    scenario = CarryScenario(trajectory="still", settle_s=0.5, handling=schedule)
    sim, replayed, place = build_carry_diagram(scenario, StillCarriage())
    result = runner.run(sim, sim.duration_s)
    report = carry_report(scenario, sim, result, replayed, place)
    names = [p["name"] for p in report["phases"]]
    assert names == ["reach", "grasp", "lift", "carry", "settle", "stop", "set_down", "release",
                     "stand"]
    assert not report["fell"] and report["lifted"] and report["released"]
    assert report["table_clearance_min_m"] > 0.10
    assert report["table_height_mean_m"] == pytest.approx(0.90, abs=0.05)
    on_floor = result.signals["leg_forces"][:, -1]
    assert np.all(on_floor > 5.0)  # back on its four legs, let go
    assert report["set_down_error_m"] <= 0.20 and report["set_down_error_rad"] <= 0.25  # the bar


def _carry(study_data, **changes) -> dict:
    """A carry with the shipped settings (diagrams/carry.yaml: the dataclass's own
    `settle_s`, 2 s, sets the table down before the human has led it to its goal)."""
    return run_carry(dataclasses.replace(load_scenario(CarryScenario, "carry"), **changes),
                     study_data)[0]


def _assert_the_task_done(report: dict) -> None:
    assert not report["fell"] and report["lifted"] and report["released"], report["phases"]
    assert report["table_clearance_min_m"] >= 0.10
    assert report["table_height_mean_m"] == pytest.approx(0.90, abs=0.05)
    assert report["table_tilt_max_rad"] <= 0.1
    assert report["set_down_error_m"] <= 0.20 and report["set_down_error_rad"] <= 0.25
    assert 60.0 <= report["hand_vertical_force_mean_n"] <= 110.0


@pytest.mark.slow
@pytest.mark.parametrize("lead", ["reactive", "oracle"])
def test_the_baseline_leads_carry_a_short_goal(study_data, lead):
    report = _carry(study_data, goal=[2.0, 0.0, 0.0], lead=lead)
    _assert_the_task_done(report)
    assert report["lead"] == lead and report["predictor_failures"] == 0
    # Of the 1.19 m from x = 0.81 m to 2 m, most is carried before the settle (reactive,
    # with the load-aware walking plan: 0.81 m; the settle brings it the rest of the way).
    assert report["table_travel_m"] > 0.6
    assert report["human_work_per_m_j"] > 0


@pytest.mark.slow
@pytest.mark.long
def test_the_oracle_keeps_talos_up_where_a_joint_outran_its_limit(study_data, tmp_path):
    # Dragged backward fast at subject 1's end with the `carry` gait's reach box uncut,
    # TALOS once held its last torques through 1,805 infeasible ticks and fell; the
    # relaxed solve (`control.qp`) carries it through. (With the corners cut, as shipped,
    # no tick of this carry is infeasible.) The grasp as it was then, in half-sitting: with
    # the shipped 0.1 rad turn this uncut carry falls in its set-down (README, Handling).
    uncut = dataclasses.replace(load_walking_config("carry"), reach_diagonal_m=math.inf)
    gait = tmp_path / "carry_uncut.yaml"
    gait.write_text(yaml_dump_typed(uncut))
    report = _carry(study_data, trajectory="d1_p6_jaune_2", robot_side=1, lead="oracle",
                    walking_config=str(gait), hold_wrist_pitch_rad=0.0)
    assert not report["fell"] and report["released"], report["phases"]
    assert report["qp_failures"] == 0 and report["qp_relaxed_ticks"] > 0


@pytest.mark.slow
@pytest.mark.long
def test_the_oracle_walks_a_turning_carriage_where_diagonal_steps_felled_it(study_data):
    # At subject 1's end of d1_p6_gris_2 the oracle asks TALOS to walk backward and
    # sideways: with the reach box uncut it stepped 0.3 m back and 0.24 m out at once,
    # step after step, and fell (1,144 failed ticks); `carry` cuts the box's corners.
    report = _carry(study_data, trajectory="d1_p6_gris_2", robot_side=1, lead="oracle")
    assert not report["fell"] and report["released"], report["phases"]
    assert report["qp_failures"] == 0
    assert report["table_goal_error_rad"] <= 0.25 and report["set_down_error_m"] <= 0.20


@pytest.mark.slow
@pytest.mark.long
@pytest.mark.parametrize("robot_side", [1, 2])  # TALOS at either end
@pytest.mark.parametrize("trajectory", ["d2_p7_jaune_1", "d2_p7_jaune_2"])  # and its return
def test_talos_handles_the_table_with_its_partner(study_data, trajectory, robot_side):
    report = _carry(study_data, trajectory=trajectory, robot_side=robot_side)
    _assert_the_task_done(report)
    assert report["table_speed_mean_mps"] > 0.3  # the humans: 4.5 m in 7-9 s


@pytest.mark.slow
@pytest.mark.long
def test_a_turning_goal(study_data):
    _assert_the_task_done(_carry(study_data, goal=[3.0, 1.0, 1.57]))


@pytest.mark.slow
@pytest.mark.long
def test_a_turning_carriage_at_subject_1s_end(study_data):
    # the humans turn the table a quarter turn while carrying it sideways to TALOS
    _assert_the_task_done(_carry(study_data, trajectory="d1_p4_gris_1", robot_side=1))


def test_walking_with_feedback_feeds_the_generator_talos_s_measured_com():
    sim, _, _ = build_carry_diagram(CarryScenario(trajectory="still", walk_feedback=True),
                                    StillCarriage())
    context = sim.diagram.CreateDefaultContext()
    port = sim.generator.GetInputPort("com_state_measured")
    com = port.Eval(sim.generator.GetMyContextFromRoot(context))
    plant_context = sim.plant.GetMyContextFromRoot(context)
    talos = sim.plant.GetModelInstanceByName("talos::talos")
    np.testing.assert_allclose(com[:3], sim.plant.CalcCenterOfMassPositionInWorld(
        plant_context, [talos]), atol=1e-9)  # TALOS's own, not the table's
    np.testing.assert_allclose(com[3:], 0.0, atol=1e-12)  # standing still
    open_loop, _, _ = build_carry_diagram(CarryScenario(trajectory="still"), StillCarriage())
    assert not open_loop.generator.GetInputPort("com_state_measured").HasValue(
        open_loop.generator.GetMyContextFromRoot(open_loop.diagram.CreateDefaultContext()))
