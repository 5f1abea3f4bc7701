"""The carry scenario: TALOS and a simulated human carry the study's table.

The table (20.7 kg) is a free body; TALOS's hands hold its near corners, where they are
in half-sitting (their height, 0.78 m, is the table's), through compliant grasps (one
stiff bushing per hand, `robots.add_compliant_grasps`). The `HumanPartner` holds the far
edge: it carries `load_share` of the weight and pulls, with a limited force, toward
where a replayed human-human carriage had the table (moved rigidly to start at the
simulated table). TALOS sees the table and feels its hands:
TablePoseSensor -> TablePredictor -> PredictedPathReference -> RobotPathAdapter ->
WalkingPatternGenerator -> WholeBodyController (told the hands' share of the weight),
and WristForceSensor -> ForceAdmittance -> the adapter's lead velocity: TALOS yields to
the pull at once instead of waiting until the table's motion shows in the prediction
(`yield_to_force=False` gives the paper's prediction-only robot).
"""

import dataclasses
import math

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource

from drake_carry.errors import BadInput
from drake_carry.geometry import GRAVITY, wrap_angle, yaw_of
from drake_carry.partner.admittance import AdmittanceGains
from drake_carry.partner.human import PartnerGains
from drake_carry.robot.table import (
    TABLE_LENGTH_M,
    TABLE_MASS_KG,
    GraspCompliance,
    HandAttachment,
    add_compliant_grasps,
    add_table,
)
from drake_carry.robot.talos import build_control_plant, load_model_config
from drake_carry.scenarios import walk_metrics
from drake_carry.scenarios.replayed_role import ReplayedRole, add_predictor_lead, moved_rigidly
from drake_carry.scenarios.runner import RunResult
from drake_carry.scenarios.walk_metrics import walking_metrics
from drake_carry.scenarios.wiring import (
    Simulation,
    build_simulation,
    initial_feet_and_com,
    log_port,
    robot_walking_config,
)
from drake_carry.study.data import N_SAMPLES, Dataset, MeanTrajectory
from drake_carry.systems.force_admittance import ForceAdmittance
from drake_carry.systems.human_partner import HumanPartner
from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.systems.table_pose_sensor import TablePoseSensor
from drake_carry.systems.table_predictor import TablePredictor
from drake_carry.systems.trajectory_replay import TrajectoryReplay
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.systems.wrist_force_sensor import WristForceSensor
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.weights import CostWeights, load_weights
from drake_carry.viz.plots import plot_carry
from drake_carry.walking.reference_paths import relative_pose

REPLAY_SAMPLES = N_SAMPLES  # as the dataset's time-normalised trajectories


@dataclasses.dataclass
class CarryScenario(ReplayedRole):
    """`ReplayedRole` plus the human partner's gains. With a `goal` (x, y, theta of the
    table, world frame) the human leads along the OC model's path from the table's start
    to that goal instead of the replayed `trajectory`."""

    partner: PartnerGains = dataclasses.field(default_factory=PartnerGains)
    goal: list[float] = dataclasses.field(default_factory=list)
    grasp: GraspCompliance = dataclasses.field(default_factory=GraspCompliance)
    admittance: AdmittanceGains = dataclasses.field(default_factory=AdmittanceGains)
    yield_to_force: bool = True   # False: TALOS follows the table's motion only (paper)

    def validate(self) -> "CarryScenario":
        super().validate()
        if self.goal and (len(self.goal) != 3 or not all(math.isfinite(v) for v in self.goal)):
            raise BadInput(f"the goal must be 3 finite numbers (x, y, theta), got {self.goal}")
        if not 0 <= self.partner.load_share <= 1:
            raise BadInput(f"the partner's load share must be in [0, 1], got "
                           f"{self.partner.load_share}")
        if not self.partner.max_force_n >= 0:
            raise BadInput(f"the partner's force limit must be >= 0 N, got "
                           f"{self.partner.max_force_n}")
        try:
            self.admittance.validate()
        except ValueError as error:
            raise BadInput(str(error)) from None
        return self


@dataclasses.dataclass(frozen=True)
class Grasp:
    """Where the table starts (held in half-sitting) and where each partner holds it."""

    X_WT: RigidTransform           # the table frame (top centre) at the start
    hands_in_table: list[RigidTransform]
    human_grip: np.ndarray         # the human's grip point, table frame
    height: float                  # of the table top

    @property
    def planar(self) -> np.ndarray:
        """(x, y, theta) of the table at the start."""
        return np.array([*self.X_WT.translation()[:2], yaw_of(self.X_WT.rotation())])


def grasp(robot_side: int) -> Grasp:
    """The table with its near edge in TALOS's half-sitting hands. Its x axis points
    toward subject 1's end, as in the data: toward TALOS if it replaces subject 1."""
    model = load_model_config()
    plant = build_control_plant(model)
    context = plant.CreateDefaultContext()
    hands = [plant.GetFrameByName(f).CalcPoseInWorld(context)
             for f in (model.left_hand_frame, model.right_hand_frame)]
    edge = np.mean([h.translation() for h in hands], axis=0)
    yaw = math.pi if robot_side == 1 else 0.0
    X_WT = RigidTransform(RotationMatrix.MakeZRotation(yaw),
                          [edge[0] + TABLE_LENGTH_M / 2, 0.0, edge[2]])
    human = np.array([-TABLE_LENGTH_M / 2 if robot_side == 1 else TABLE_LENGTH_M / 2, 0.0, 0.0])
    return Grasp(X_WT, [X_WT.inverse() @ h for h in hands], human, float(edge[2]))


def generated_carriage(start, goal, weights: CostWeights,
                       samples: int = REPLAY_SAMPLES) -> MeanTrajectory:
    """The OC model's table path from `start` to `goal` (x, y, theta) as a trajectory the
    human can lead along: `samples` poses evenly timed (its subjects stand at the table)."""
    generated = TrajectoryGenerator(weights).generate(start, goal)
    if not generated.success:
        raise BadInput(f"the OC model found no path to the goal {list(goal)}: "
                       f"{generated.message}")
    t = np.linspace(0.0, generated.t[-1], samples)
    poses = np.column_stack([np.interp(t, generated.t, generated.poses[:, k]) for k in range(3)])
    return MeanTrajectory(name="generated", leader="all", orientation_group="generated",
                          n_trials=0, table=poses, subject1=poses, subject2=poses,
                          duration_s=float(generated.t[-1]))


def build_carry_diagram(scenario: CarryScenario, data: Dataset, html: bool = False
                        ) -> tuple[Simulation, MeanTrajectory, Grasp]:
    """The carry Diagram, the replay the human follows and the grasp."""
    scenario.validate()
    hold = grasp(scenario.robot_side)
    weights = load_weights(scenario.weights)
    if scenario.goal:
        replay_trajectory = generated_carriage(hold.planar, scenario.goal, weights)
    else:
        measured = data.trajectory(scenario.trajectory)
        replay_trajectory = moved_rigidly(measured, measured.table[0], hold.planar)
    feet_xy, _, _ = initial_feet_and_com()
    robot_in_table = relative_pose([*feet_xy.mean(axis=0), 0.0], hold.planar)
    settings = scenario.prediction_settings(replay_trajectory)
    model = load_model_config()
    hand_load = (1 - scenario.partner.load_share) * TABLE_MASS_KG * GRAVITY / 2
    attachments: list[HandAttachment] = []

    def add_models(plant: MultibodyPlant, talos: ModelInstanceIndex) -> None:
        table = add_table(plant)
        for name, X_TH in zip((model.left_hand_frame, model.right_hand_frame),
                              hold.hands_in_table):
            hand = plant.GetFrameByName(name, talos)
            attachments.append(HandAttachment(hand.body().index(), hand.GetFixedPoseInBodyFrame(),
                                              X_TH))
        add_compliant_grasps(plant, table, attachments, scenario.grasp)
        plant.SetDefaultFloatingBaseBodyPose(table, hold.X_WT)

    def feed(builder: DiagramBuilder, generator: LeafSystem, plant: MultibodyPlant,
             controller: LeafSystem) -> dict:
        replay = builder.AddSystem(TrajectoryReplay(replay_trajectory))
        human = builder.AddSystem(HumanPartner(plant, "table", hold.human_grip, hold.height,
                                               TABLE_MASS_KG, scenario.partner))
        builder.Connect(plant.get_body_poses_output_port(), human.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        human.GetInputPort("body_spatial_velocities"))
        builder.Connect(replay.GetOutputPort("table_pose"), human.GetInputPort("table_target"))
        builder.Connect(human.GetOutputPort("applied_force"),
                        plant.get_applied_spatial_force_input_port())
        sensor = builder.AddSystem(TablePoseSensor(plant, "table"))
        builder.Connect(plant.get_body_poses_output_port(), sensor.get_input_port(0))
        adapter = RobotPathAdapter(tuple(robot_in_table))
        predictor = add_predictor_lead(builder, sensor.get_output_port(0), generator,
                                       TablePredictor(settings, weights, hold.planar), adapter)
        wrist = builder.AddSystem(WristForceSensor(plant.GetBodyByName("table").index(),
                                                   attachments, scenario.grasp))
        builder.Connect(plant.get_body_poses_output_port(), wrist.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        wrist.GetInputPort("body_spatial_velocities"))
        # The controller is told the hands' share of the weight, not the measured force:
        # fed back at 1 kHz, the grasps' stepping-shaken force made the walk unstable.
        load = builder.AddSystem(ConstantVectorSource(  # [torque, force] on each hand, world
            np.array([0, 0, 0, 0, 0, -hand_load] * 2, dtype=float)))
        builder.Connect(load.get_output_port(), controller.GetInputPort("hand_wrench"))
        logs = {}
        if scenario.yield_to_force:
            admittance = builder.AddSystem(ForceAdmittance(len(attachments), scenario.admittance))
            builder.Connect(wrist.GetOutputPort("hand_wrench"),
                            admittance.GetInputPort("hand_wrench"))
            builder.Connect(admittance.GetOutputPort("lead_velocity"),
                            adapter.GetInputPort("lead_velocity"))
            logs["lead_velocity"] = log_port(builder, admittance.GetOutputPort("lead_velocity"))
        return {**logs, "hand_wrench": log_port(builder, wrist.GetOutputPort("hand_wrench")),
                "table_pose": log_port(builder, sensor.get_output_port(0)),
                "table_target": log_port(builder, replay.GetOutputPort("table_pose")),
                "human_force": log_port(builder, human.GetOutputPort("force")),
                "human_grip": log_port(builder, human.GetOutputPort("grip_position")),
                "predictor_status": log_port(builder, predictor.GetOutputPort("status"))}

    config = robot_walking_config(scenario.walking_config)
    generator = WalkingPatternGenerator(config)
    duration = float(replay_trajectory.t[-1]) + scenario.settle_s
    sim = build_simulation(generator, duration, config.double_support_s, html, False,
                           feed, add_models=add_models)
    return sim, replay_trajectory, hold


def hand_forces(result: RunResult) -> np.ndarray:
    """The logged force (world) on each of TALOS's hands from the table: (hand, xyz, t)."""
    return result.signals["hand_wrench"].reshape(2, 6, -1)[:, 3:]


def carry_report(scenario: CarryScenario, sim: Simulation, result: RunResult,
                 replay_trajectory: MeanTrajectory) -> dict:
    """The DESIGN's `carry` keys, the table's lag behind the replay, the human's forces
    and the walking metrics."""
    table = result.signals["table_pose"]
    target = result.signals["table_target"]
    force = result.signals["human_force"]
    goal = replay_trajectory.table[-1]
    lag = np.linalg.norm(table[:2] - target[:2], axis=0)
    on_hands = hand_forces(result).sum(axis=0)  # (xyz, t), both hands
    return {
        "trajectory": replay_trajectory.name, "robot_side": scenario.robot_side,
        **walking_metrics(sim, result, walk_metrics.kinematics(result.state)),
        "table_goal_error_m": float(np.linalg.norm(table[:2, -1] - goal[:2])),
        "table_goal_error_rad": abs(float(wrap_angle(table[2, -1] - goal[2]))),
        "table_height_mean_m": float(np.mean(result.signals["human_grip"][2])),
        "hand_vertical_force_mean_n": float(np.mean(-on_hands[2])),
        "hand_horizontal_force_mean_n": float(np.mean(np.linalg.norm(on_hands[:2], axis=0))),
        "human_horizontal_force_mean_n": float(np.mean(np.linalg.norm(force[:2], axis=0))),
        "table_lag_rmse_m": float(np.sqrt(np.mean(lag**2))),
        "table_speed_mean_mps": float(np.linalg.norm(table[:2, -1] - table[:2, 0])
                                      / result.duration_s),
        "predictor_failures": int(result.signals["predictor_status"][1, -1]),
    }


def save_carry_plot(path, scenario: CarryScenario, report: dict, result: RunResult):
    """The run's table path and human force (`plotting.plot_carry`) as a PNG at `path`."""
    r = result.signals
    return plot_carry(path, f"{report['trajectory']}, TALOS at subject {scenario.robot_side}'s "
                            f"end: table {report['table_goal_error_m']:.2f} m from its goal",
                      result.t, r["table_pose"].T, r["table_target"].T, r["human_force"].T)
