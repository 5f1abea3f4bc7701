"""What `follow` and `carry` share: the replayed carriage and the subject whose place
TALOS takes (`ReplayedRole`), the trajectory moved to TALOS, and the predictor lead
(table poses -> TablePredictor -> PredictedPathReference -> RobotPathAdapter -> the
walking pattern generator's reference)."""

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_carry.errors import BadInput
from drake_carry.geometry import wrap_angle
from drake_carry.scenarios.prediction_assessment import settings_for
from drake_carry.scenarios.settings import check_numbers
from drake_carry.study.data import MeanTrajectory
from drake_carry.systems.predicted_path_reference import PredictedPathReference
from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.systems.table_predictor import TablePredictor
from drake_carry.table_model.prediction import PredictionSettings
from drake_carry.walking.reference_paths import planar_transform, relative_pose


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
    max_walk_speed_mps: float = 0.55  # TALOS's reference at most this fast

    def validate(self):
        """Raise `BadInput` on settings the scenario cannot run with (any NaN or infinity
        too, in a subclass's fields as well: `check_numbers`); returns self."""
        check_numbers(self)
        if self.robot_side not in (1, 2):
            raise BadInput(f"robot_side must be 1 or 2, got {self.robot_side}")
        if not 2 <= self.n0 < self.n_oc:
            raise BadInput(f"need 2 <= n0 < n_oc, got n0={self.n0}, n_oc={self.n_oc}")
        if self.settle_s < 0:
            raise BadInput(f"settle_s must be >= 0 s, got {self.settle_s}")
        if not self.max_walk_speed_mps > 0:  # finite: check_numbers
            raise BadInput(f"max_walk_speed_mps must be a finite speed > 0 m/s, got "
                           f"{self.max_walk_speed_mps}")
        return self

    def prediction_settings(self, trajectory: MeanTrajectory) -> PredictionSettings:
        """One predictor node per sample of the replayed trajectory."""
        return settings_for(trajectory, self.n0, self.n_oc)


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


def slowed_to(trajectory: MeanTrajectory, max_speed_mps: float) -> MeanTrajectory:
    """The trajectory played uniformly slower so that its table's peak speed is at most
    `max_speed_mps` (m/s; the paper's simulation played the carriages at 0.2 m/s at
    most); unchanged if it is already that slow."""
    velocity = np.gradient(trajectory.table[:, :2], trajectory.t, axis=0)
    peak = float(np.linalg.norm(velocity, axis=1).max())
    if peak <= max_speed_mps:
        return trajectory
    return dataclasses.replace(trajectory, duration_s=trajectory.duration_s * peak / max_speed_mps)


def moved_to_robot(trajectory: MeanTrajectory, side: int, stance) -> MeanTrajectory:
    """The trajectory moved rigidly so that subject `side` starts at `stance` (x, y, yaw)."""
    return moved_rigidly(trajectory, getattr(trajectory, f"subject{side}")[0], stance)


def add_path_lead(builder: DiagramBuilder, table_path_port, generator: LeafSystem,
                  adapter: RobotPathAdapter) -> None:
    """Wire a table path (a `ReferencePath` output port) -> `adapter` (added to
    `builder`) -> the generator's `reference_path`."""
    builder.AddSystem(adapter)
    builder.Connect(table_path_port, adapter.GetInputPort("table_path"))
    builder.Connect(adapter.GetOutputPort("reference_path"),
                    generator.GetInputPort("reference_path"))


def add_predictor_lead(builder: DiagramBuilder, table_pose_port, generator: LeafSystem,
                       predictor: TablePredictor, adapter: RobotPathAdapter) -> TablePredictor:
    """Wire table poses -> `predictor` -> PredictedPathReference -> `adapter` -> the
    generator's `reference_path`; returns the predictor (added to `builder`)."""
    builder.AddSystem(predictor)
    to_reference = builder.AddSystem(PredictedPathReference(predictor.n_points))
    builder.Connect(table_pose_port, predictor.GetInputPort("table_pose"))
    builder.Connect(predictor.GetOutputPort("predicted_path"),
                    to_reference.GetInputPort("predicted_path"))
    add_path_lead(builder, to_reference.GetOutputPort("table_path"), generator, adapter)
    return predictor
