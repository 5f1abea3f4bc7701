"""The wiring every scenario shares: TALOS's plant, the whole-body controller and a
walking pattern generator in one Diagram, with 1 kHz loggers (`build_simulation`)."""

import dataclasses
from typing import Callable

import numpy as np
from pydrake.geometry import Meshcat
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import VectorLogSink

from drake_carry.cores import controller_in_own_process
from drake_carry.geometry import yaw_of
from drake_carry.robot.talos import add_talos_world, build_control_plant, load_model_config
from drake_carry.scenarios.settings import check_numbers
from drake_carry.systems.foot_force_sensor import FootForceSensor
from drake_carry.systems.snapshot_recorder import SnapshotRecorder
from drake_carry.systems.whole_body_controller import WholeBodyController
from drake_carry.viz import replay
from drake_carry.walking import WalkingConfig, load_walking_config

LOG_PERIOD = 1e-3
REFERENCE_PORTS = ("com_reference", "left_foot_reference", "right_foot_reference", "contact_phase")


@dataclasses.dataclass
class Simulation:
    """A built diagram and the handles the commands read after simulating."""

    diagram: Diagram
    plant: MultibodyPlant
    controller: WholeBodyController
    state_log: VectorLogSink
    status_log: VectorLogSink
    foot_force_log: VectorLogSink | None  # only when asked: contact results cost ~5% of a step
    signal_logs: dict[str, VectorLogSink]  # 1 kHz logs: walking references and the rest
    meshcat: Meshcat | None
    duration_s: float  # how long the references last (at most, if `finished` is set)
    generator: LeafSystem  # the walking pattern generator feeding the controller
    double_support_s: float  # of the generator's gait (feet settle within it)
    # The walk is over (root context); None: the run lasts `duration_s` unless a system ends
    # it (the carry's `HandlingSupervisor` does).
    finished: Callable[[Context], bool] | None = None
    # Sampled abstract signals (e.g. predictions, footstep plans) by name.
    snapshots: dict[str, SnapshotRecorder] = dataclasses.field(default_factory=dict)


def initial_feet_and_com():
    """Sole xy, yaw and CoM of the default (half-sitting) posture."""
    model = load_model_config()
    plant = build_control_plant(model)
    context = plant.CreateDefaultContext()
    feet_xy, feet_yaw = [], []
    for name in (model.left_sole_frame, model.right_sole_frame):
        X = plant.GetFrameByName(name).CalcPoseInWorld(context)
        feet_xy.append(X.translation()[:2])
        feet_yaw.append(yaw_of(X.rotation()))
    return np.array(feet_xy), np.array(feet_yaw), plant.CalcCenterOfMassPositionInWorld(context)


def robot_walking_config(name_or_path: str) -> WalkingConfig:
    """A walking config with TALOS's half-sitting CoM height (less the config's
    `com_lowering_m`) and foot separation; a NaN or an infinity in it is `BadInput`
    naming its key."""
    config = load_walking_config(name_or_path)
    check_numbers(config, f"walking config {name_or_path}: ")
    feet_xy, _, com = initial_feet_and_com()
    config.com_height_m = float(com[2]) - config.com_lowering_m
    config.foot_separation_m = float(feet_xy[0, 1] - feet_xy[1, 1])
    return config.validate()


# Wires what feeds the generator's inputs (and any other inputs of the plant or the
# controller); returns extra 1 kHz logs by name.
Feed = Callable[[DiagramBuilder, LeafSystem, MultibodyPlant, WholeBodyController],
                dict[str, VectorLogSink]]
# Adds bodies or constraints to the plant before it is finalized.
AddModels = Callable[[MultibodyPlant, ModelInstanceIndex], None]


def build_simulation(generator: LeafSystem, duration_s: float, double_support_s: float,
                     html: bool, foot_forces: bool,
                     feed: Feed | None = None,
                     finished: Callable[[Context], bool] | None = None,
                     add_models: AddModels | None = None) -> Simulation:
    """The plant (with `add_models`' additions), controller and `generator` (its inputs
    wired by `feed`), with loggers."""
    builder = DiagramBuilder()
    plant, scene_graph, talos = add_talos_world(builder)
    if add_models is not None:
        add_models(plant, talos)
    plant.Finalize()
    model = load_model_config()
    controller = builder.AddSystem(WholeBodyController(
        build_control_plant(model), model, in_process=not controller_in_own_process()))
    builder.AddSystem(generator)
    signal_logs = {} if feed is None else feed(builder, generator, plant, controller)
    for name in REFERENCE_PORTS:  # unless `feed` connected (and logged) the input itself
        if not builder.IsConnectedOrExported(controller.GetInputPort(name)):
            builder.Connect(generator.GetOutputPort(name), controller.GetInputPort(name))
        if name not in signal_logs:
            signal_logs[name] = log_port(builder, generator.GetOutputPort(name))
    builder.Connect(plant.get_state_output_port(talos), controller.GetInputPort("plant_state"))
    builder.Connect(controller.GetOutputPort("actuation"), plant.get_actuation_input_port(talos))
    foot_force_log = None
    if foot_forces:
        soles = (model.left_sole_frame, model.right_sole_frame)
        sensor = builder.AddSystem(
            FootForceSensor(*[plant.GetFrameByName(f, talos).body().index() for f in soles]))
        builder.Connect(plant.get_contact_results_output_port(), sensor.get_input_port())
        foot_force_log = log_port(builder, sensor.get_output_port())
    state_log = log_port(builder, plant.get_state_output_port(talos))
    status_log = log_port(builder, controller.GetOutputPort("status"))
    meshcat = replay.add_recorder(builder, scene_graph) if html else None
    return Simulation(
        builder.Build(), plant, controller, state_log, status_log, foot_force_log,
        signal_logs, meshcat, duration_s, generator, double_support_s, finished,
    )


def log_port(builder: DiagramBuilder, port) -> VectorLogSink:
    """A 1 kHz logger of a vector output port."""
    log = builder.AddSystem(VectorLogSink(port.size(), LOG_PERIOD))
    builder.Connect(port, log.get_input_port())
    return log
