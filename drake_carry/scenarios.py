"""Typed scenario configs (loaded from diagrams/*.yaml) and the stand / walk diagrams."""

import dataclasses
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_load_typed
from pydrake.geometry import Meshcat
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import VectorLogSink

from drake_carry import replay
from drake_carry.robots import add_talos_world, build_control_plant, load_model_config
from drake_carry.systems.fixed_footstep_walker import (
    FixedFootstepWalker,
    GaitConfig,
    WalkPlan,
    gait_for_speed,
    plan_footsteps,
)
from drake_carry.systems.foot_force_sensor import FootForceSensor
from drake_carry.systems.pelvis_push import PelvisPush
from drake_carry.systems.whole_body_controller import WholeBodyController

DIAGRAMS_DIR = Path(__file__).resolve().parent.parent / "diagrams"
LOG_PERIOD = 1e-3
REFERENCE_PORTS = ("com_reference", "left_foot_reference", "right_foot_reference", "contact_phase")


@dataclasses.dataclass
class StandScenario:
    """TALOS standing in half-sitting, optionally pushed on the pelvis."""

    duration_s: float = 10.0
    push_force_n: float = 0.0
    push_start_s: float = 2.0
    push_duration_s: float = 0.2
    push_direction: list[float] = dataclasses.field(default_factory=lambda: [1.0, 0.0, 0.0])


@dataclasses.dataclass
class WalkScenario:
    """TALOS walking a fixed path at a constant speed."""

    path: str = "straight"
    speed_mps: float = 0.2
    distance_m: float = 2.0
    gait: GaitConfig = dataclasses.field(default_factory=GaitConfig)


def load_scenario(schema, name: str):
    """A scenario dataclass from diagrams/<name>.yaml."""
    return yaml_load_typed(schema=schema, filename=str(DIAGRAMS_DIR / f"{name}.yaml"))


@dataclasses.dataclass
class Simulation:
    """A built diagram and the handles the commands read after simulating."""

    diagram: Diagram
    plant: MultibodyPlant
    talos: ModelInstanceIndex
    controller: WholeBodyController
    state_log: VectorLogSink
    status_log: VectorLogSink
    foot_force_log: VectorLogSink | None  # only when asked: contact results cost ~5% of a step
    reference_logs: dict[str, VectorLogSink]  # the walking references, by port name
    meshcat: Meshcat | None
    duration_s: float  # how long the references last


def _initial_feet_and_com():
    """Sole xy, yaw and CoM of the default (half-sitting) posture."""
    model = load_model_config()
    plant = build_control_plant(model)
    context = plant.CreateDefaultContext()
    feet_xy, feet_yaw = [], []
    for name in (model.left_sole_frame, model.right_sole_frame):
        X = plant.GetFrameByName(name).CalcPoseInWorld(context)
        feet_xy.append(X.translation()[:2])
        feet_yaw.append(np.arctan2(X.rotation().matrix()[1, 0], X.rotation().matrix()[0, 0]))
    return np.array(feet_xy), np.array(feet_yaw), plant.CalcCenterOfMassPositionInWorld(context)


def make_plan(path: str, distance: float, speed: float, gait: GaitConfig) -> WalkPlan:
    """The stand-in walker's plan from the half-sitting stance."""
    gait = gait_for_speed(gait, path, speed)
    feet_xy, feet_yaw, com = _initial_feet_and_com()
    half_width = (feet_xy[0, 1] - feet_xy[1, 1]) / 2
    steps = plan_footsteps(path, distance, speed, half_width, gait)
    origin = feet_xy.mean(axis=0)
    steps = [dataclasses.replace(s, xy=s.xy + origin) for s in steps]
    return WalkPlan(feet_xy, feet_yaw, com, steps, gait)


def _build(plan: WalkPlan, push: StandScenario | None, html: bool, foot_forces: bool) -> Simulation:
    builder = DiagramBuilder()
    plant, scene_graph, talos = add_talos_world(builder)
    plant.Finalize()
    model = load_model_config()
    controller = builder.AddSystem(WholeBodyController(build_control_plant(model), model))
    walker = builder.AddSystem(FixedFootstepWalker(plan))  # the walking pattern generator's place
    reference_logs = {}
    for name in REFERENCE_PORTS:
        builder.Connect(walker.GetOutputPort(name), controller.GetInputPort(name))
        reference_logs[name] = _log(builder, walker.GetOutputPort(name))
    builder.Connect(plant.get_state_output_port(talos), controller.GetInputPort("plant_state"))
    builder.Connect(controller.GetOutputPort("actuation"), plant.get_actuation_input_port(talos))
    if push is not None and push.push_force_n:
        direction = np.asarray(push.push_direction, float)
        force = push.push_force_n * direction / np.linalg.norm(direction)
        pelvis = plant.GetBodyByName(model.base_body, talos).index()
        pusher = builder.AddSystem(PelvisPush(pelvis, force, push.push_start_s, push.push_duration_s))
        builder.Connect(pusher.get_output_port(), plant.get_applied_spatial_force_input_port())
    foot_force_log = None
    if foot_forces:
        soles = (model.left_sole_frame, model.right_sole_frame)
        sensor = builder.AddSystem(FootForceSensor(*[plant.GetFrameByName(f, talos).body().index() for f in soles]))
        builder.Connect(plant.get_contact_results_output_port(), sensor.get_input_port())
        foot_force_log = _log(builder, sensor.get_output_port())
    state_log = _log(builder, plant.get_state_output_port(talos))
    status_log = _log(builder, controller.GetOutputPort("status"))
    meshcat = replay.add_recorder(builder, scene_graph) if html else None
    return Simulation(
        builder.Build(), plant, talos, controller, state_log, status_log, foot_force_log,
        reference_logs, meshcat, float(plan.t[-1]),
    )


def _log(builder: DiagramBuilder, port) -> VectorLogSink:
    """A 1 kHz logger of a vector output port."""
    log = builder.AddSystem(VectorLogSink(port.size(), LOG_PERIOD))
    builder.Connect(port, log.get_input_port())
    return log


def build_stand_diagram(scenario: StandScenario, html: bool = False, foot_forces: bool = False) -> Simulation:
    """TALOS standing still under the whole-body controller, with an optional push."""
    plan = make_plan("stand", 0.0, 0.0, GaitConfig(start_s=scenario.duration_s, end_s=0.0))
    return _build(plan, scenario, html, foot_forces)


def build_walk_diagram(scenario: WalkScenario, html: bool = False, foot_forces: bool = False) -> Simulation:
    """TALOS walking the stand-in walker's fixed footsteps under the whole-body controller."""
    plan = make_plan(scenario.path, scenario.distance_m, scenario.speed_mps, scenario.gait)
    return _build(plan, None, html, foot_forces)
