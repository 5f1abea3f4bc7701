"""Controller settings: the `controller:` section of models/talos.yaml."""

import dataclasses
from pathlib import Path

from drake_carry.yaml_files import load_typed


@dataclasses.dataclass
class TaskGains:
    """Weight of a task in the QP cost and the PD gains of its desired acceleration."""

    weight: float = 1.0
    kp: float = 100.0
    kd: float = 20.0
    rotation_weight: float | None = None  # of a frame task's rotation rows (default: weight)


@dataclasses.dataclass
class ControllerConfig:
    """Weights, gains and limits of the whole-body QP."""

    friction: float = 0.7
    min_normal_force: float = 1.0
    contact_damping: float = 20.0
    max_joint_acceleration: float = 200.0
    regularization: float = 1e-6
    force_regularization: float = 1e-5
    com: TaskGains = dataclasses.field(default_factory=TaskGains)
    swing_foot: TaskGains = dataclasses.field(default_factory=TaskGains)
    waist: TaskGains = dataclasses.field(default_factory=TaskGains)
    torso: TaskGains = dataclasses.field(default_factory=TaskGains)
    posture: TaskGains = dataclasses.field(default_factory=TaskGains)
    hand: TaskGains = dataclasses.field(default_factory=TaskGains)


def load_controller_config(path: str | Path | None = None) -> ControllerConfig:
    """The `controller:` section of a TALOS YAML file (default: the shipped models/talos.yaml)."""
    from drake_carry.robot.talos import talos_yaml

    return load_typed(ControllerConfig, *talos_yaml(path), child_name="controller")
