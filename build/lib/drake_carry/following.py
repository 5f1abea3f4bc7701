"""The follow scenario: TALOS walks its partner's side of a replayed human-human
carriage, guided by the table predictor, as in the paper's coupling (no physical table
yet): TrajectoryReplay -> TablePredictor -> PredictedPathReference -> RobotPathAdapter
-> WalkingPatternGenerator -> WholeBodyController -> plant.

The replayed trajectory is moved rigidly so that the subject the robot replaces starts
at the robot's half-sitting stance; the robot keeps that subject's pose in the
table frame at the start (its grip), and is scored against the subject's measured path.
"""


import dataclasses
import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_carry import tracking
from drake_carry.data import Dataset, MeanTrajectory
from drake_carry.errors import BadInput
from drake_carry.metrics import wrap_angle
from drake_carry.plotting import plot_follow
from drake_carry.runs import RunResult, walking_metrics
from drake_carry.scenarios import (Simulation, build_simulation, initial_feet_and_com, log_port,
                                   robot_walking_config)
from drake_carry.systems.predicted_path_reference import PredictedPathReference
from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.systems.table_predictor import TablePredictor
from drake_carry.systems.trajectory_replay import TrajectoryReplay
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.table_model.prediction import PredictionSettings
from drake_carry.table_model.weights import load_weights
from drake_carry.walking.reference_paths import offset_poses, planar_transform, relative_pose


@dataclasses.dataclass
class ReplayedRole:
    """A replayed carriage, the subject whose place TALOS takes, its predictor and
    walking timing (shared by `follow` and `carry`)."""

    trajectory: str = "d2_p7_jaune_1"
    robot_side: int = 1        # the subject (1 or 2) whose place the robot takes
    n0: int = 50               # measured table poses the predictor fits
    n_oc: int = 150            # nodes in all: n_oc - n0 predicted, one per sample
    weights: str = "paper"
    walking_config: str = "carry"
    settle_s: float = 2.0      # simulated after the replay has ended

    def validate(self):
        """Raise `BadInput` on settings the scenario cannot run with; returns self."""
        if self.robot_side not in (1, 2):
            raise BadInput(f"robot side must be 1 or 2, got {self.robot_side}")
        if not 2 <= self.n0 < self.n_oc:
            raise BadInput(f"need 2 <= N0 < N_OC, got N0={self.n0}, N_OC={self.n_oc}")
        if not (math.isfinite(self.settle_s) and self.settle_s >= 0):
            raise BadInput(f"settle time must be >= 0 s, got {self.settle_s}")
        return self

    def prediction_settings(self, trajectory: MeanTrajectory) -> PredictionSettings:
        """One predictor node per sample of the replayed trajectory."""
        return PredictionSettings(n0=self.n0, n_oc=self.n_oc, step=trajectory.dt)


@dataclasses.dataclass
class FollowScenario(ReplayedRole):
    """TALOS walks its subject's side of the replayed carriage (no physical table)."""

    turn_to_travel_rad: float = 1.0  # the robot turns toward its travel by up to this


def grip_offset(trajectory: MeanTrajectory, side: int) -> tuple[float, float, float]:
    """The subject's pose (forward, left, yaw) in the table frame at the start."""
    forward, left, yaw = relative_pose(getattr(trajectory, f"subject{side}")[0],
                                       trajectory.table[0])
    return float(forward), float(left), float(wrap_angle(yaw))


def moved_rigidly(trajectory: MeanTrajectory, anchor, target) -> MeanTrajectory:
    """The trajectory (table and subjects) moved rigidly in the plane so that the pose
    `anchor` (x, y, theta) lands on `target`."""
    def move(poses: np.ndarray) -> np.ndarray:
        return planar_transform(np.array([relative_pose(p, anchor) for p in poses]), target)

    return dataclasses.replace(trajectory, table=move(trajectory.table),
                               subject1=move(trajectory.subject1),
                               subject2=move(trajectory.subject2))


def moved_to_robot(trajectory: MeanTrajectory, side: int, stance) -> MeanTrajectory:
    """The trajectory moved rigidly so that subject `side` starts at `stance` (x, y, yaw)."""
    return moved_rigidly(trajectory, getattr(trajectory, f"subject{side}")[0], stance)


def add_predictor_lead(builder: DiagramBuilder, table_pose_port, generator: LeafSystem,
                       predictor: TablePredictor, adapter: RobotPathAdapter) -> TablePredictor:
    """Wire table poses -> `predictor` -> PredictedPathReference -> `adapter` -> the
    generator's `reference_path`; returns the predictor (added to `builder`)."""
    builder.AddSystem(predictor)
    to_reference = builder.AddSystem(PredictedPathReference(predictor.n_points))
    builder.AddSystem(adapter)
    builder.Connect(table_pose_port, predictor.GetInputPort("table_pose"))
    builder.Connect(predictor.GetOutputPort("predicted_path"),
                    to_reference.GetInputPort("predicted_path"))
    builder.Connect(to_reference.GetOutputPort("table_path"), adapter.GetInputPort("table_path"))
    builder.Connect(adapter.GetOutputPort("reference_path"),
                    generator.GetInputPort("reference_path"))
    return predictor


def build_follow_diagram(scenario: FollowScenario, data: Dataset, html: bool = False
                         ) -> tuple[Simulation, MeanTrajectory]:
    """The follow Diagram and the (moved) trajectory it replays."""
    scenario.validate()
    measured = data.trajectory(scenario.trajectory)
    feet_xy, _, _ = initial_feet_and_com()
    moved = moved_to_robot(measured, scenario.robot_side, (*feet_xy.mean(axis=0), 0.0))
    settings = scenario.prediction_settings(moved)
    offset = grip_offset(measured, scenario.robot_side)
    weights = load_weights(scenario.weights)

    def feed(builder: DiagramBuilder, generator: LeafSystem, *_) -> dict:
        replay = builder.AddSystem(TrajectoryReplay(moved))
        predictor = add_predictor_lead(builder, replay.GetOutputPort("table_pose"), generator,
                                       TablePredictor(settings, weights, moved.table[0]),
                                       RobotPathAdapter(offset, turn_to_travel_rad=
                                                        scenario.turn_to_travel_rad))
        return {"table_pose": log_port(builder, replay.GetOutputPort("table_pose")),
                "partner_pose": log_port(
                    builder, replay.GetOutputPort(f"subject{scenario.robot_side}_pose")),
                "predictor_status": log_port(builder, predictor.GetOutputPort("status"))}

    config = robot_walking_config(scenario.walking_config)
    generator = WalkingPatternGenerator(config)
    duration = float(moved.t[-1]) + scenario.settle_s
    return build_simulation(generator, duration, config.double_support_s, None, html, False,
                            feed), moved


@dataclasses.dataclass(frozen=True)
class FollowTraces:
    """What a follow run did, at the 1 kHz log samples (world frame, horizontal)."""

    table: np.ndarray    # (n, 3) replayed table poses
    partner: np.ndarray  # (n, 2) the subject the robot replaces
    grip: np.ndarray     # (n, 2) the robot's spot beside the measured table
    kinematics: tracking.Kinematics  # simulated CoM and soles

    @property
    def grip_gap(self) -> np.ndarray:
        return np.linalg.norm(self.kinematics.com[:, :2] - self.grip, axis=1)

    @property
    def partner_gap(self) -> np.ndarray:
        return np.linalg.norm(self.kinematics.com[:, :2] - self.partner, axis=1)


def follow_traces(scenario: FollowScenario, moved: MeanTrajectory, result: RunResult
                  ) -> FollowTraces:
    """The table, partner and grip-spot paths beside the simulated CoM and soles."""
    table = result.references["table_pose"].T
    grip = offset_poses(table, grip_offset(moved, scenario.robot_side))[:, :2]
    return FollowTraces(table, result.references["partner_pose"][:2].T, grip,
                        tracking.kinematics(result.state))


def _rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(values**2)))


def follow_report(scenario: FollowScenario, sim: Simulation, result: RunResult,
                  traces: FollowTraces) -> dict:
    """Walking metrics; how far the robot's CoM was from the replaced subject (partner
    gap) and from its grip spot beside the measured table (grip gap: the lag of the
    predictor-led walk), horizontal distances over time; the predictor's health."""
    grip, partner = traces.grip_gap, traces.partner_gap
    status = result.references["predictor_status"]
    solved = status[2][status[2] > 0]
    return {
        "trajectory": scenario.trajectory, "robot_side": scenario.robot_side,
        "n0": scenario.n0, "noc": scenario.n_oc,
        **walking_metrics(sim, result, traces.kinematics),
        "partner_gap_rmse_m": _rms(partner), "partner_gap_max_m": float(partner.max()),
        "partner_gap_final_m": float(partner[-1]),
        "grip_gap_rmse_m": _rms(grip), "grip_gap_max_m": float(grip.max()),
        "grip_gap_final_m": float(grip[-1]),
        "predictor_failures": int(status[1, -1]),
        "prediction_ms_median": float(np.median(solved)) if len(solved) else 0.0,
    }


def save_follow_plot(path, scenario: FollowScenario, report: dict, traces: FollowTraces,
                     result: RunResult):
    """The run's top view (`plotting.plot_follow`) as a PNG at `path`."""
    landings = tracking.landings(result.references)
    return plot_follow(path, f"{scenario.trajectory}, TALOS as subject {scenario.robot_side}: "
                             f"grip gap {report['grip_gap_rmse_m']:.2f} m RMSE",
                       traces.table, traces.partner, traces.grip, traces.kinematics.com,
                       np.array([s.xy for s in landings]).reshape(-1, 2))
