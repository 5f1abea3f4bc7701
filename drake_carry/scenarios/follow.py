"""The follow scenario: TALOS walks its partner's side of a replayed human-human
carriage, guided by the table predictor, as in the paper's coupling (no physical table
yet): TrajectoryReplay -> TablePredictor -> PredictedPathReference -> RobotPathAdapter
-> WalkingPatternGenerator -> WholeBodyController -> plant.

The replayed trajectory is moved rigidly so that the subject the robot replaces starts
at the robot's half-sitting stance; the robot keeps that subject's pose in the
table frame at the start (its grip), and is scored against the subject's measured path.
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_carry.errors import BadInput
from drake_carry.scenarios import walk_metrics
from drake_carry.scenarios.replayed_role import (
    ReplayedRole,
    add_predictor_lead,
    grip_offset,
    moved_to_robot,
)
from drake_carry.scenarios.runner import RunResult
from drake_carry.scenarios.walk_metrics import walking_metrics
from drake_carry.scenarios.wiring import (
    Simulation,
    build_simulation,
    initial_feet_and_com,
    log_port,
    robot_walking_config,
)
from drake_carry.study.data import Dataset, MeanTrajectory
from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.systems.table_predictor import TablePredictor
from drake_carry.systems.trajectory_replay import TrajectoryReplay
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.table_model.weights import load_weights
from drake_carry.viz.plots import plot_follow
from drake_carry.walking.reference_paths import offset_poses


@dataclasses.dataclass
class FollowScenario(ReplayedRole):
    """TALOS walks its subject's side of the replayed carriage (no physical table)."""

    turn_to_travel_rad: float = 1.0  # the robot turns toward its travel by up to this
    max_walk_speed_mps: float = 0.6  # the carry gait's reach, as diagrams/follow.yaml

    def validate(self) -> "FollowScenario":
        """Raise `BadInput` on settings the scenario cannot run with; returns self."""
        super().validate()
        if self.turn_to_travel_rad < 0:
            raise BadInput(f"turn_to_travel_rad must be >= 0 rad, got {self.turn_to_travel_rad}")
        return self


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
                                       RobotPathAdapter(
                                           offset, turn_to_travel_rad=scenario.turn_to_travel_rad,
                                           max_speed_mps=scenario.max_walk_speed_mps))
        return {"table_pose": log_port(builder, replay.GetOutputPort("table_pose")),
                "partner_pose": log_port(
                    builder, replay.GetOutputPort(f"subject{scenario.robot_side}_pose")),
                "predictor_status": log_port(builder, predictor.GetOutputPort("status"))}

    config = robot_walking_config(scenario.walking_config)
    generator = WalkingPatternGenerator(config)
    duration = float(moved.t[-1]) + scenario.settle_s
    return build_simulation(generator, duration, config.double_support_s, html, False,
                            feed), moved


@dataclasses.dataclass(frozen=True)
class FollowTraces:
    """What a follow run did, at the 1 kHz log samples (world frame, horizontal)."""

    table: np.ndarray    # (n, 3) replayed table poses
    partner: np.ndarray  # (n, 2) the subject the robot replaces
    grip: np.ndarray     # (n, 2) the robot's spot beside the measured table
    kinematics: walk_metrics.Kinematics  # simulated CoM and soles

    @property
    def grip_gap(self) -> np.ndarray:
        return np.linalg.norm(self.kinematics.com[:, :2] - self.grip, axis=1)

    @property
    def partner_gap(self) -> np.ndarray:
        return np.linalg.norm(self.kinematics.com[:, :2] - self.partner, axis=1)


def follow_traces(scenario: FollowScenario, moved: MeanTrajectory, result: RunResult
                  ) -> FollowTraces:
    """The table, partner and grip-spot paths beside the simulated CoM and soles."""
    table = result.signals["table_pose"].T
    grip = offset_poses(table, grip_offset(moved, scenario.robot_side))[:, :2]
    return FollowTraces(table, result.signals["partner_pose"][:2].T, grip,
                        walk_metrics.kinematics(result.state))


def _rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(values**2)))


def follow_report(scenario: FollowScenario, sim: Simulation, result: RunResult,
                  traces: FollowTraces) -> dict:
    """Walking metrics; how far the robot's CoM was from the replaced subject (partner
    gap) and from its grip spot beside the measured table (grip gap: the lag of the
    predictor-led walk), horizontal distances over time; the predictor's health."""
    grip, partner = traces.grip_gap, traces.partner_gap
    status = result.signals["predictor_status"]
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
    landings = walk_metrics.landings(result.signals)
    return plot_follow(path, f"{scenario.trajectory}, TALOS as subject {scenario.robot_side}: "
                             f"grip gap {report['grip_gap_rmse_m']:.2f} m RMSE",
                       traces.table, traces.partner, traces.grip, traces.kinematics.com,
                       np.array([s.xy for s in landings]).reshape(-1, 2))
