"""The carry scenario: TALOS and a simulated human handle the study's table.

The table (20.7 kg, `robot.table`) stands on the floor in front of TALOS. A
`HandlingSupervisor` runs the task: reach, grasp, lift, carry, settle, stop, set down,
release, stand (`handling.phases`). TALOS's hands hold the near legs through `GraspSprings`
(grips whose stiffness ramps up once each hand is at its hold); the `HumanPartner`
holds the far legs with two hands and leads along a replayed human-human carriage
(moved rigidly to start at the table), or along the OC model's path to a `goal`.
TALOS sees the table and feels its hands:
TablePoseSensor (or the replay) -> TablePredictor -> PredictedPathReference ->
RobotPathAdapter -> WalkingPatternGenerator -> HandlingReferences -> WholeBodyController
(told the table's weight on its hands by `HandLoadModel`), and GraspSprings' wrist
wrenches -> ForceAdmittance -> the adapter's lead twist, about the human's grip, and the
smoothed pull -> `HandLoadModel`. `lead` (LEADS) swaps what the adapter follows:
prediction-only (the paper's robot: no lead twist, the pull still fed forward), reactive
(HeldPosePath: the measured table, no prediction), oracle (ReplayFuturePath).
`faults` (`handling.faults`) add a `FaultInjector` on the supervisor's clocks
(`carry_faults`): what the human does, forces on the table and TALOS, a degraded pose
measurement for everything of TALOS's, failed solves.
"""

import dataclasses
import math

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Adder

from drake_carry.errors import BadInput
from drake_carry.handling.faults import Fault, FaultSizes, parse_fault
from drake_carry.handling.phases import HandlingSchedule
from drake_carry.handling.pose_filter import PoseFilterSettings
from drake_carry.partner.admittance import AdmittanceGains
from drake_carry.partner.human import PartnerGains
from drake_carry.robot.table import (
    GRASP_HEIGHT_ON_FLOOR_M,
    LEG_X_M,
    TABLE_HEIGHT_M,
    TABLE_MASS_KG,
    GraspCompliance,
    HandAttachment,
    add_table,
    grasp_spots,
    leg_geometries,
)
from drake_carry.robot.talos import (
    build_control_plant,
    load_model_config,
    talos_mass,
    wrist_axis_in_hand,
)
from drake_carry.scenarios.carry_faults import add_fault_injector, measured_pose
from drake_carry.scenarios.carry_metrics import carry_metrics
from drake_carry.scenarios.replayed_role import (
    ReplayedRole,
    add_path_lead,
    add_predictor_lead,
    moved_rigidly,
    slowed_to,
)
from drake_carry.scenarios.runner import RunResult, run
from drake_carry.scenarios.wiring import (
    Simulation,
    build_simulation,
    initial_feet_and_com,
    log_port,
    robot_walking_config,
)
from drake_carry.study.data import N_SAMPLES, Dataset, MeanTrajectory
from drake_carry.systems.center_of_mass_sensor import CenterOfMassSensor
from drake_carry.systems.force_admittance import ForceAdmittance
from drake_carry.systems.grasp_springs import GraspSprings
from drake_carry.systems.hand_load_model import HandLoadModel
from drake_carry.systems.handling_references import HandlingReferences
from drake_carry.systems.handling_supervisor import HandlingSupervisor
from drake_carry.systems.held_pose_path import HeldPosePath
from drake_carry.systems.human_partner import HumanPartner
from drake_carry.systems.replay_future_path import ReplayFuturePath
from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.systems.snapshot_recorder import SnapshotRecorder
from drake_carry.systems.table_leg_forces import TableLegForces
from drake_carry.systems.table_pose_sensor import TablePoseSensor
from drake_carry.systems.table_predictor import TablePredictor, empty_path
from drake_carry.systems.trajectory_replay import TrajectoryReplay
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.weights import CostWeights, load_weights
from drake_carry.viz.carry_overlays import CarryOverlay, draw_carry_overlays
from drake_carry.viz.plots import plot_carry
from drake_carry.walking.reference_paths import relative_pose

REPLAY_SAMPLES = N_SAMPLES  # as the dataset's time-normalised trajectories
SNAPSHOT_PERIOD_S = 0.25  # predictions and footstep plans kept for the replay
PREDICT_FROM = ("simulated", "replay")
# What TALOS's reference path follows: its predictor's path moved by the lead twist the
# felt force asks for (predictor); the measured table moved by that twist only (reactive);
# the predictor's path alone (prediction-only, the paper's robot); the replayed
# carriage's own future moved by the twist (oracle: anticipation's upper bound).
LEADS = ("predictor", "reactive", "prediction-only", "oracle")
PREDICTING = ("predictor", "prediction-only")


@dataclasses.dataclass
class CarryScenario(ReplayedRole):
    """`ReplayedRole` plus the human partner, the task's schedule and TALOS's grasp. With a
    `goal` (x, y of the table's centre in the world frame, TALOS starting at the origin
    facing +x, and its heading change from the start) the human leads along the OC
    model's path there instead of the replayed `trajectory`."""

    partner: PartnerGains = dataclasses.field(default_factory=PartnerGains)
    goal: list[float] = dataclasses.field(default_factory=list)
    grasp: GraspCompliance = dataclasses.field(default_factory=GraspCompliance)
    admittance: AdmittanceGains = dataclasses.field(default_factory=AdmittanceGains)
    handling: HandlingSchedule = dataclasses.field(default_factory=HandlingSchedule)
    lead: str = "predictor"  # what TALOS walks toward: one of LEADS
    predict_from: str = "simulated"  # or "replay": the predictor reads the measured table
    hold_forward_m: float = 0.26  # TALOS's hands ahead of its feet, holding the table
    hold_wrist_pitch_rad: float = 0.0  # TALOS's grasp turned about its wrists' pitch axes
    hand_turn_max_rad: float = 0.0  # the hands turn with the table by this much at most
    walk_with_load: bool = True  # the walking plan leans against the load on the hands
    walk_feedback: bool = False  # each NMPC update starts from TALOS's measured CoM
    max_heading_ahead_rad: float = 0.3  # the led reference's heading kept this far ahead
    replay_max_speed_mps: float = 0.0  # > 0: the carriage slowed to this peak table speed
    faults: list[str] = dataclasses.field(default_factory=list)  # NAME@T (handling.faults)
    fault_sizes: FaultSizes = dataclasses.field(default_factory=FaultSizes)
    pose_filter: PoseFilterSettings = dataclasses.field(default_factory=PoseFilterSettings)

    def parsed_faults(self) -> list[Fault]:
        """`faults` as `Fault`s, in order; `BadInput` naming the bad entry."""
        try:
            return [parse_fault(text) for text in self.faults]
        except ValueError as error:
            raise BadInput(str(error)) from None

    def validate(self) -> "CarryScenario":
        super().validate()
        if self.goal and (len(self.goal) != 3 or not all(math.isfinite(v) for v in self.goal)):
            raise BadInput(f"the goal must be 3 finite numbers (x, y, theta), got {self.goal}")
        if self.lead not in LEADS:
            raise BadInput(f"lead must be one of {LEADS}, got {self.lead!r}")
        if self.predict_from not in PREDICT_FROM:
            raise BadInput(f"predict_from must be one of {PREDICT_FROM}, got "
                           f"{self.predict_from!r}")
        if not 0 <= self.hand_turn_max_rad <= 1.0:
            raise BadInput(f"hand_turn_max_rad must be in [0, 1] rad, got "
                           f"{self.hand_turn_max_rad}")
        if not 0 <= self.max_heading_ahead_rad <= 1.0:
            raise BadInput(f"max_heading_ahead_rad must be in [0, 1] rad, got "
                           f"{self.max_heading_ahead_rad}")
        if not (math.isfinite(self.replay_max_speed_mps) and self.replay_max_speed_mps >= 0):
            raise BadInput(f"replay_max_speed_mps must be a finite speed >= 0 m/s (0: the "
                           f"humans' own pace), got {self.replay_max_speed_mps}")
        if not 0.15 <= self.hold_forward_m <= 0.5:
            raise BadInput(f"hold_forward_m must be in [0.15, 0.5] m, got {self.hold_forward_m}")
        if not abs(self.hold_wrist_pitch_rad) <= 0.5:
            raise BadInput(f"hold_wrist_pitch_rad must be in [-0.5, 0.5] rad, got "
                           f"{self.hold_wrist_pitch_rad}")
        self.parsed_faults()  # the sections' own checks ran in super().validate()
        return self


@dataclasses.dataclass(frozen=True)
class Layout:
    """Where the table stands at the start and where each partner holds it."""

    X_WT: RigidTransform                 # the table frame (top centre) at the start
    robot_holds: list[RigidTransform]    # each TALOS hand frame's hold, table frame
    hands_in_robot: list[RigidTransform]  # the same hand frames in TALOS's walking frame
    human_holds: np.ndarray              # (2, 3) the human's hands' holds, table frame
    start_hand_height_m: float           # TALOS's hands in half-sitting

    @property
    def planar(self) -> np.ndarray:
        """(x, y, theta) of the table at the start."""
        p = self.X_WT.translation()
        return np.array([p[0], p[1], math.atan2(self.X_WT.rotation().matrix()[1, 0],
                                                self.X_WT.rotation().matrix()[0, 0])])


def layout(robot_side: int, hold_forward_m: float, wrist_pitch_rad: float = 0.0) -> Layout:
    """The table standing on the floor `hold_forward_m` ahead of TALOS's feet, its near legs
    at TALOS's hands. Its x axis points toward subject 1's end, as in the data: toward
    TALOS if it replaces subject 1. Each hand holds its leg in its half-sitting
    orientation turned by `wrist_pitch_rad` about its wrist's pitch axis
    (`wrist_axis_in_hand`): R_WH = R_WH0 R(axis_H, pitch)."""
    model = load_model_config()
    plant = build_control_plant(model)
    context = plant.CreateDefaultContext()
    frames = [plant.GetFrameByName(f) for f in (model.left_hand_frame, model.right_hand_frame)]
    hands = [frame.CalcPoseInWorld(context) for frame in frames]
    grips = [hand.rotation() @ RotationMatrix(AngleAxis(
        wrist_pitch_rad, wrist_axis_in_hand(plant, context, frame)))
        for hand, frame in zip(hands, frames)]
    feet_xy, _, _ = initial_feet_and_com()
    X_WF = RigidTransform([*feet_xy.mean(axis=0), 0.0])  # the walking frame at the start
    end = 1 if robot_side == 1 else -1  # the table end TALOS holds
    near_legs_x = X_WF.translation()[0] + hold_forward_m
    X_WT = RigidTransform(RotationMatrix.MakeZRotation(0.0 if end < 0 else math.pi),
                          [near_legs_x + LEG_X_M, 0.0, TABLE_HEIGHT_M])
    holds_W = [RigidTransform(grip, X_WT @ spot) for grip, spot in zip(grips, grasp_spots(end))]
    return Layout(X_WT, [X_WT.inverse() @ X for X in holds_W],
                  [X_WF.inverse() @ X for X in holds_W], grasp_spots(-end),
                  float(hands[0].translation()[2]))


def world_goal(goal, start: np.ndarray) -> np.ndarray:
    """A user's goal (x, y, heading change) as the table's world pose (x, y, theta)."""
    return np.array([goal[0], goal[1], start[2] + goal[2]])


def generated_carriage(start, goal, weights: CostWeights,
                       samples: int = REPLAY_SAMPLES) -> MeanTrajectory:
    """The OC model's table path from `start` to `goal` (x, y, theta, world) as a
    trajectory the human can lead along: `samples` poses evenly timed, the model's rests
    included (its subjects stand at the table)."""
    generated = TrajectoryGenerator(weights).generate(start, goal)
    if not generated.success:
        raise BadInput(f"the OC model found no path to the goal {list(goal)}: "
                       f"{generated.message}")
    poses = generated.timed_poses(samples)
    return MeanTrajectory(name="generated", leader="all", orientation_group="generated",
                          n_trials=0, table=poses, subject1=poses, subject2=poses,
                          duration_s=generated.duration_s)


def carriage(scenario: CarryScenario, data: Dataset, start: np.ndarray,
             weights: CostWeights) -> MeanTrajectory:
    """The carriage the human leads along, starting at the table's `start` pose, slowed
    to the scenario's replay_max_speed_mps."""
    if scenario.goal:
        led = generated_carriage(start, world_goal(scenario.goal, start), weights)
    else:
        measured = data.trajectory(scenario.trajectory)
        led = moved_rigidly(measured, measured.table[0], start)
    return slowed_to(led, scenario.replay_max_speed_mps) if scenario.replay_max_speed_mps else led


def build_carry_diagram(scenario: CarryScenario, data: Dataset, html: bool = False
                        ) -> tuple[Simulation, MeanTrajectory, Layout]:
    """The carry Diagram, the carriage the human follows and the layout."""
    scenario.validate()
    place = layout(scenario.robot_side, scenario.hold_forward_m, scenario.hold_wrist_pitch_rad)
    weights = load_weights(scenario.weights)
    replay_trajectory = carriage(scenario, data, place.planar, weights)
    feet_xy, _, _ = initial_feet_and_com()
    robot_in_table = relative_pose([*feet_xy.mean(axis=0), 0.0], place.planar)
    settings = scenario.prediction_settings(replay_trajectory)
    model = load_model_config()
    schedule = scenario.handling
    attachments: list[HandAttachment] = []
    legs: list = []
    made: dict[str, LeafSystem] = {}  # systems the run's readers need
    robot: list[ModelInstanceIndex] = []  # TALOS's model instance, once added

    def add_models(plant: MultibodyPlant, talos: ModelInstanceIndex) -> None:
        robot.append(talos)
        table = add_table(plant)
        legs.extend(leg_geometries(plant, table))
        for name, X_TH in zip((model.left_hand_frame, model.right_hand_frame),
                              place.robot_holds):
            hand = plant.GetFrameByName(name, talos)
            attachments.append(HandAttachment(hand.body().index(), hand.GetFixedPoseInBodyFrame(),
                                              X_TH))
        plant.SetDefaultFloatingBaseBodyPose(table, place.X_WT)

    carry_s = float(replay_trajectory.t[-1]) + scenario.settle_s

    def feed(builder: DiagramBuilder, generator: LeafSystem, plant: MultibodyPlant,
             controller: LeafSystem) -> dict:
        table_state = plant.get_state_output_port(plant.GetModelInstanceByName("table"))
        supervisor = builder.AddSystem(HandlingSupervisor(
            schedule, len(attachments), float(replay_trajectory.t[-1]), scenario.settle_s,
            replay_trajectory.table[-1], place.start_hand_height_m, GRASP_HEIGHT_ON_FLOOR_M))
        faults = scenario.parsed_faults()
        injector = (add_fault_injector(builder, faults, scenario.fault_sizes, plant, supervisor)
                    if faults else None)
        # The clock the human follows its carriage by (a fault's, stopped or reversed).
        human_clock = (supervisor if injector is None else injector).GetOutputPort("replay_time")
        table = plant.GetBodyByName("table").index()
        grasps = builder.AddSystem(GraspSprings(plant, robot[0], table, attachments,
                                                scenario.grasp, model))
        leg_forces = builder.AddSystem(TableLegForces(legs, table))
        replay = builder.AddSystem(TrajectoryReplay(replay_trajectory))
        human = builder.AddSystem(HumanPartner(plant, "table", place.human_holds,
                                               TABLE_MASS_KG, scenario.partner))
        references = builder.AddSystem(HandlingReferences(
            place.hands_in_robot, place.planar[2], scenario.hand_turn_max_rad))
        builder.Connect(plant.get_state_output_port(robot[0]), grasps.GetInputPort("robot_state"))
        for system in (grasps, human):
            builder.Connect(table_state, system.GetInputPort("table_state"))
        for system in (grasps, human):
            builder.Connect(supervisor.GetOutputPort("grip"), system.GetInputPort("grip"))
        builder.Connect(plant.get_contact_results_output_port(),
                        leg_forces.GetInputPort("contact_results"))
        builder.Connect(plant.get_generalized_contact_forces_output_port(
            plant.GetModelInstanceByName("table")), leg_forces.GetInputPort("table_contact_force"))
        builder.Connect(grasps.GetOutputPort("hold_error"), supervisor.GetInputPort("hold_error"))
        builder.Connect(leg_forces.get_output_port(), supervisor.GetInputPort("leg_forces"))
        builder.Connect(generator.GetOutputPort("walking"), supervisor.GetInputPort("walking"))
        builder.Connect(supervisor.GetOutputPort("stop_walking"),
                        generator.GetInputPort("stop_walking"))
        builder.Connect(human_clock, replay.GetInputPort("replay_time"))
        builder.Connect(replay.GetOutputPort("table_pose"), human.GetInputPort("table_target"))
        subject = 2 if scenario.robot_side == 1 else 1  # the one the human plays
        builder.Connect(replay.GetOutputPort(f"subject{subject}_pose"),
                        human.GetInputPort("subject_target"))
        builder.Connect(supervisor.GetOutputPort("hold_height"), human.GetInputPort("hold_height"))
        forces = builder.AddSystem(Adder(2, plant.num_velocities()))  # the grasp's, the human's
        for k, system in enumerate((grasps, human)):
            builder.Connect(system.GetOutputPort("generalized_force"), forces.get_input_port(k))
        builder.Connect(forces.get_output_port(), plant.get_applied_generalized_force_input_port())
        if injector is not None:
            builder.Connect(injector.GetOutputPort("applied_force"),
                            plant.get_applied_spatial_force_input_port())
            builder.Connect(injector.GetOutputPort("human_holding"),
                            human.GetInputPort("hands_holding"))
            builder.Connect(injector.GetOutputPort("qp_failure"),
                            controller.GetInputPort("inject_failure"))
        for name in ("com_reference", "left_foot_reference", "right_foot_reference"):
            builder.Connect(generator.GetOutputPort(name), references.GetInputPort(name))
        for name in ("hold_height", "crouch"):
            builder.Connect(supervisor.GetOutputPort(name), references.GetInputPort(name))
        for name in ("com_reference", "hand_poses", "hand_velocities"):
            builder.Connect(references.GetOutputPort(name), controller.GetInputPort(name))
        load = builder.AddSystem(HandLoadModel(
            TABLE_MASS_KG, len(attachments),
            talos_mass() if scenario.walk_with_load else None))
        builder.Connect(leg_forces.get_output_port(), load.GetInputPort("leg_forces"))
        builder.Connect(supervisor.GetOutputPort("grip"), load.GetInputPort("grip"))
        builder.Connect(load.GetOutputPort("hand_wrench"), controller.GetInputPort("hand_wrench"))
        if scenario.walk_with_load:  # the NMPC plans the ZMP the load moves
            builder.Connect(grasps.GetOutputPort("hold_positions"),
                            load.GetInputPort("hand_positions"))
            builder.Connect(generator.GetOutputPort("com_reference"),
                            load.GetInputPort("com_reference"))
            builder.Connect(load.GetOutputPort("zmp_shift"), generator.GetInputPort("zmp_shift"))
        if scenario.walk_feedback:  # the NMPC restarts from the measured CoM
            com = builder.AddSystem(CenterOfMassSensor(build_control_plant(model)))
            builder.Connect(plant.get_state_output_port(robot[0]), com.get_input_port())
            builder.Connect(com.get_output_port(), generator.GetInputPort("com_state_measured"))
        sensor = builder.AddSystem(TablePoseSensor())
        builder.Connect(table_state, sensor.get_input_port(0))
        measured = measured_pose(builder, sensor.get_output_port(0), injector,
                                 scenario.pose_filter)  # TALOS's
        builder.Connect(measured, supervisor.GetInputPort("table_pose"))
        builder.Connect(measured, references.GetInputPort("table_pose"))
        table_pose = (measured if scenario.predict_from == "simulated"
                      else replay.GetOutputPort("table_pose"))
        human_grip = tuple(place.human_holds[:, :2].mean(0))  # where the lead turns about
        adapter = RobotPathAdapter(  # the human's full turn overrides the predicted one
            tuple(robot_in_table), full_lead_turn_rad_s=scenario.admittance.max_turn_rate_rad_s,
            max_speed_mps=scenario.max_walk_speed_mps,
            max_heading_ahead_rad=scenario.max_heading_ahead_rad, pivot=human_grip,
            period_s=config.period_s, lead_ahead_s=scenario.admittance.lead_ahead_s)
        logs = {}
        if scenario.lead in PREDICTING:
            predictor = add_predictor_lead(builder, table_pose, generator,
                                           TablePredictor(settings, weights, place.planar),
                                           adapter)
            logs["predictor_status"] = log_port(builder, predictor.GetOutputPort("status"))
            if injector is not None:
                builder.Connect(injector.GetOutputPort("predictor_failure"),
                                predictor.GetInputPort("inject_failure"))
            made["predictions"] = builder.AddSystem(
                SnapshotRecorder(AbstractValue.Make(empty_path()), SNAPSHOT_PERIOD_S))
            builder.Connect(predictor.GetOutputPort("predicted_path"),
                            made["predictions"].get_input_port())
        elif scenario.lead == "reactive":
            held = builder.AddSystem(HeldPosePath(config.horizon * config.period_s))
            builder.Connect(measured, held.GetInputPort("table_pose"))
            add_path_lead(builder, held.GetOutputPort("table_path"), generator, adapter)
        else:  # the oracle
            future = builder.AddSystem(ReplayFuturePath(replay_trajectory,
                                                        settings.n_future * settings.step))
            builder.Connect(human_clock, future.GetInputPort("replay_time"))
            add_path_lead(builder, future.GetOutputPort("table_path"), generator, adapter)
        builder.Connect(supervisor.GetOutputPort("hold_path"), adapter.GetInputPort("hold"))
        admittance = builder.AddSystem(ForceAdmittance(  # turning about the human's grip
            len(attachments), scenario.admittance, human_grip))
        builder.Connect(grasps.GetOutputPort("hand_wrench"), admittance.GetInputPort("hand_wrench"))
        builder.Connect(grasps.GetOutputPort("hold_positions"),
                        admittance.GetInputPort("hand_positions"))
        builder.Connect(measured, admittance.GetInputPort("table_pose"))
        builder.Connect(admittance.GetOutputPort("smoothed_force"), load.GetInputPort("pull"))
        if injector is not None:
            logs["fault_active"] = log_port(builder, injector.GetOutputPort("active"))
        if scenario.lead != "prediction-only":
            builder.Connect(admittance.GetOutputPort("lead_velocity"),
                            adapter.GetInputPort("lead_velocity"))
            logs["lead_velocity"] = log_port(builder, admittance.GetOutputPort("lead_velocity"))
        made["footsteps"] = builder.AddSystem(SnapshotRecorder(AbstractValue.Make([]),
                                                               SNAPSHOT_PERIOD_S))
        builder.Connect(generator.GetOutputPort("footsteps"), made["footsteps"].get_input_port())
        logged = {"hand_wrench": grasps.GetOutputPort("hand_wrench"),
                  "robot_holds": grasps.GetOutputPort("hold_positions"),
                  "table_pose": sensor.get_output_port(0),
                  "table_target": replay.GetOutputPort("table_pose"),
                  "human_forces": human.GetOutputPort("hand_forces"),
                  "human_hands": human.GetOutputPort("hand_positions"),
                  "leg_forces": leg_forces.get_output_port(),
                  "phase": supervisor.GetOutputPort("phase"),
                  "table_state": table_state,
                  "com_reference": references.GetOutputPort("com_reference")}
        return {**logs, **{name: log_port(builder, port) for name, port in logged.items()}}

    config = robot_walking_config(scenario.walking_config)
    config.standing_s = schedule.carry_start_s()
    generator = WalkingPatternGenerator(config)
    # At most: the schedule, the carry, stopping, a slow set-down, then standing.
    h = schedule
    duration = (h.carry_start_s() + h.gate_timeout_s + carry_s + 3 * config.step_duration_s
                + h.set_down_s + 2 * h.gate_timeout_s + h.release_s + h.stand_s)

    # No `finished` monitor: `HandlingSupervisor` ends the simulation itself once the task is
    # over (a Python monitor, called after every 1 ms step, cost 8 % of the carry's time).
    sim = build_simulation(generator, duration, config.double_support_s, html, False,
                           feed, add_models=add_models)
    sim.snapshots = {name: made[name] for name in ("predictions", "footsteps") if name in made}
    return sim, replay_trajectory, place


def draw_overlays(sim: Simulation, result: RunResult) -> None:
    """The human, the hands' forces on the table, the predicted table path and the
    planned footsteps, into the run's replay recording (`viz.carry_overlays`)."""
    r = result.signals
    on_table = -r["hand_wrench"].reshape(2, 6, -1)[:, 3:].reshape(6, -1)
    predictions = [(t, path.poses) for t, path in result.snapshots.get("predictions", [])
                   if len(path.poses)]
    footsteps = [(t, np.array([[f.x, f.y, f.yaw] for f in steps]))
                 for t, steps in result.snapshots["footsteps"] if steps]
    draw_carry_overlays(sim.meshcat, CarryOverlay(
        t=result.t, human_hands=r["human_hands"], human_forces=r["human_forces"],
        robot_hands=r["robot_holds"], robot_forces=on_table, predictions=predictions,
        footsteps=footsteps, path_height_m=TABLE_HEIGHT_M))


def carry_report(scenario: CarryScenario, sim: Simulation, result: RunResult,
                 replayed: MeanTrajectory, place: Layout) -> dict:
    """The DESIGN's `carry` keys (`carry_metrics`), with the run's settings, where the
    table started and was to go, and what its faults did (`fault_metrics.fault_entries`)."""
    return {"robot_side": scenario.robot_side, "lead": scenario.lead,
            "predict_from": scenario.predict_from, "partner": scenario.partner.pull_toward,
            "table_start": place.planar.tolist(), "table_goal": replayed.table[-1].tolist(),
            **carry_metrics(sim, result, replayed, scenario.partner.max_force_n,
                            scenario.parsed_faults())}


def run_carry(scenario: CarryScenario, data: Dataset) -> tuple[dict, RunResult]:
    """The carry simulated headless to its end: its report (`carry_report`) and logs."""
    sim, replayed, place = build_carry_diagram(scenario, data)
    result = run(sim, sim.duration_s)
    return carry_report(scenario, sim, result, replayed, place), result


def save_carry_plot(path, scenario: CarryScenario, report: dict, result: RunResult):
    """The run's table path and the human's force (`plots.plot_carry`), with the task's
    phases, as a PNG at `path`."""
    r = result.signals
    human = r["human_forces"].reshape(2, 3, -1).sum(axis=0)
    phases = [(p["name"], p["start_s"], p["end_s"]) for p in report["phases"]]
    return plot_carry(path, f"{report['trajectory']}, TALOS at subject {scenario.robot_side}'s "
                            f"end: table {report['table_goal_error_m']:.2f} m from its goal",
                      result.t, r["table_pose"].T, r["table_target"].T, human.T, phases=phases)
