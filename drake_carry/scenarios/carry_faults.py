"""The carry's faults wired into its Diagram (`handling.faults`): a `FaultInjector` on the
supervisor's clocks, and what it acts on."""

from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPort

from drake_carry.handling.faults import Fault, FaultSizes
from drake_carry.handling.pose_filter import PoseFilterSettings
from drake_carry.robot.table import TABLE_MASS_KG
from drake_carry.robot.talos import load_model_config
from drake_carry.systems.degraded_pose_sensor import DegradedPoseSensor
from drake_carry.systems.fault_injector import FaultInjector
from drake_carry.systems.table_pose_filter import TablePoseFilter


def add_fault_injector(builder: DiagramBuilder, faults: list[Fault], sizes: FaultSizes,
                       plant: MultibodyPlant, supervisor: LeafSystem) -> FaultInjector:
    """A `FaultInjector` of `faults` on the supervisor's `carry_time` and `replay_time`,
    its forces on the plant's `table` body and TALOS's pelvis (connect its
    `applied_force` to the plant's applied forces)."""
    injector = builder.AddSystem(FaultInjector(
        faults, sizes, plant.GetBodyByName("table").index(),
        plant.GetBodyByName(load_model_config().base_body).index(), TABLE_MASS_KG))
    for name in ("carry_time", "replay_time"):
        builder.Connect(supervisor.GetOutputPort(name), injector.GetInputPort(name))
    return injector


def measured_pose(builder: DiagramBuilder, true_pose: OutputPort,
                  injector: FaultInjector | None,
                  pose_filter: PoseFilterSettings) -> OutputPort:
    """What TALOS measures of the table: `true_pose`, or, when a `noisy-pose` fault is
    among the injector's, a `DegradedPoseSensor` of it, through a `TablePoseFilter` of
    `pose_filter` unless that is disabled."""
    if injector is None or not any(f.name == "noisy-pose" for f in injector.faults):
        return true_pose
    sensor = builder.AddSystem(DegradedPoseSensor(injector.sizes))
    builder.Connect(true_pose, sensor.GetInputPort("table_pose"))
    degraded = injector.GetOutputPort("pose_degraded")
    builder.Connect(degraded, sensor.GetInputPort("degraded"))
    if not pose_filter.enabled:
        return sensor.GetOutputPort("measured_pose")
    estimate = builder.AddSystem(TablePoseFilter(pose_filter))
    builder.Connect(sensor.GetOutputPort("measured_pose"),
                    estimate.GetInputPort("measured_pose"))
    builder.Connect(degraded, estimate.GetInputPort("streaming"))
    return estimate.GetOutputPort("table_pose")
