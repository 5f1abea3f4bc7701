"""Typed scenario configs (loaded from diagrams/*.yaml) and the stand / walk diagrams."""

import dataclasses
import os
from typing import Callable, TypeVar

import numpy as np
from pydrake.geometry import Meshcat
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantValueSource, VectorLogSink

from drake_carry import replay
from drake_carry.errors import BadInput
from drake_carry.robots import add_talos_world, build_control_plant, load_model_config
from drake_carry.systems.fixed_footstep_walker import (
    PATHS,
    FixedFootstepWalker,
    GaitConfig,
    WalkPlan,
    gait_for_speed,
    plan_footsteps,
)
from drake_carry.systems.foot_force_sensor import FootForceSensor
from drake_carry.systems.pelvis_push import PelvisPush
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.systems.whole_body_controller import WholeBodyController
from drake_carry.walking import ReferencePath, WalkingConfig, load_walking_config, standard_path
from drake_carry.walking.planner import MAX_EXTRA_STEPS
from drake_carry.yaml_files import load_typed, resource_text, user_text

DIAGRAMS_PACKAGE = "drake_carry.diagrams"  # the repository's diagrams/, installed with the package
LOG_PERIOD = 1e-3
REFERENCE_PORTS = ("com_reference", "left_foot_reference", "right_foot_reference", "contact_phase")
GENERATORS = ("nmpc", "fixed")
WALK_PATHS = tuple(p for p in PATHS if p != "stand")
S = TypeVar("S")


@dataclasses.dataclass
class StandScenario:
    """TALOS standing in half-sitting, optionally pushed on the pelvis."""

    duration_s: float = 10.0
    push_force_n: float = 0.0
    push_start_s: float = 2.0
    push_duration_s: float = 0.2
    push_direction: list[float] = dataclasses.field(default_factory=lambda: [1.0, 0.0, 0.0])

    def validate(self) -> "StandScenario":
        """Raise `BadInput` on settings the scenario cannot run with; returns self."""
        standing = GaitConfig().double_support_s  # the stand-in walker's shortest plan
        if not self.duration_s > standing:
            raise BadInput(f"duration_s must exceed {standing:g} s, got {self.duration_s}")
        if self.push_force_n and self.push_start_s >= self.duration_s:
            raise BadInput(f"duration_s ({self.duration_s}) must exceed push_start_s "
                           f"({self.push_start_s}) to push")
        if len(self.push_direction) != 3 or not np.linalg.norm(self.push_direction) > 0:
            raise BadInput(f"push_direction must be a nonzero 3-vector, got "
                           f"{self.push_direction}")
        return self


@dataclasses.dataclass
class WalkScenario:
    """TALOS walking a named path at a constant speed.

    `generator`: `nmpc`, the NMPC walking pattern generator with the shipped
    `walking_config` (`fast` or `paper`) or a YAML file of one; or `fixed`, the
    stand-in walker (Drake's ZmpPlanner over fixed footsteps, timed by `gait`).
    """

    path: str = "straight"
    speed_mps: float = 0.2
    distance_m: float = 2.0
    generator: str = "nmpc"
    walking_config: str = "fast"
    gait: GaitConfig = dataclasses.field(default_factory=GaitConfig)

    def validate(self) -> "WalkScenario":
        """Raise `BadInput` on settings the scenario cannot run with; returns self."""
        if self.path not in WALK_PATHS:
            raise BadInput(f"unknown path {self.path!r}; choose from {', '.join(WALK_PATHS)}")
        if not 0 < self.speed_mps <= 1.5:
            raise BadInput(f"speed_mps must be in (0, 1.5], got {self.speed_mps}")
        if not 0 < self.distance_m <= 20:
            raise BadInput(f"distance_m must be in (0, 20], got {self.distance_m}")
        if self.generator not in GENERATORS:
            raise BadInput(f"unknown generator {self.generator!r}; choose from "
                           f"{', '.join(GENERATORS)}")
        return self


def load_scenario(schema: type[S], name: str, user_file: str | os.PathLike | None = None) -> S:
    """The scenario dataclass `schema` from diagrams/<name>.yaml (the defaults), with the
    settings of a user's YAML file over them if given."""
    scenario = load_typed(schema, resource_text(DIAGRAMS_PACKAGE, f"{name}.yaml"),
                          f"diagrams/{name}.yaml")
    if user_file is None:
        return scenario
    return load_typed(schema, user_text(user_file, "scenario file"), str(user_file),
                      defaults=scenario)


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
    duration_s: float  # how long the references last (at most, if `finished` is set)
    generator: LeafSystem  # the walking pattern generator feeding the controller
    double_support_s: float  # of the generator's gait (feet settle within it)
    finished: Callable[[Context], bool] | None = None  # the walk is over (root context)


def initial_feet_and_com():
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
    feet_xy, feet_yaw, com = initial_feet_and_com()
    half_width = (feet_xy[0, 1] - feet_xy[1, 1]) / 2
    steps = plan_footsteps(path, distance, speed, half_width, gait)
    origin = feet_xy.mean(axis=0)
    steps = [dataclasses.replace(s, xy=s.xy + origin) for s in steps]
    return WalkPlan(feet_xy, feet_yaw, com, steps, gait)


def robot_walking_config(name_or_path: str) -> WalkingConfig:
    """A walking config with TALOS's half-sitting CoM height and foot separation."""
    config = load_walking_config(name_or_path)
    feet_xy, _, com = initial_feet_and_com()
    config.com_height_m = float(com[2])
    config.foot_separation_m = float(feet_xy[0, 1] - feet_xy[1, 1])
    return config.validate()


def walk_reference(scenario: "WalkScenario", config: WalkingConfig) -> ReferencePath:
    """The scenario's path from the half-sitting stance, after the initial double support."""
    feet_xy, _, _ = initial_feet_and_com()
    return standard_path(scenario.path, scenario.speed_mps, config.initial_double_support_s,
                         length=scenario.distance_m, origin=feet_xy.mean(axis=0))


# Wires what feeds the generator's inputs (and any other inputs of the plant or the
# controller); returns extra 1 kHz logs by name.
Feed = Callable[[DiagramBuilder, LeafSystem, MultibodyPlant, WholeBodyController],
                dict[str, VectorLogSink]]
# Adds bodies or constraints to the plant before it is finalized.
AddModels = Callable[[MultibodyPlant, ModelInstanceIndex], None]


def constant_reference(reference: ReferencePath) -> Feed:
    """Feed the generator's `reference_path` a fixed path."""
    def feed(builder: DiagramBuilder, generator: LeafSystem, *_) -> dict[str, VectorLogSink]:
        source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(reference)))
        builder.Connect(source.get_output_port(), generator.GetInputPort("reference_path"))
        return {}
    return feed


def build_simulation(generator: LeafSystem, duration_s: float, double_support_s: float,
                     push: StandScenario | None, html: bool, foot_forces: bool,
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
    controller = builder.AddSystem(WholeBodyController(build_control_plant(model), model))
    builder.AddSystem(generator)
    reference_logs = {} if feed is None else feed(builder, generator, plant, controller)
    for name in REFERENCE_PORTS:
        builder.Connect(generator.GetOutputPort(name), controller.GetInputPort(name))
        reference_logs[name] = log_port(builder, generator.GetOutputPort(name))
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
        foot_force_log = log_port(builder, sensor.get_output_port())
    state_log = log_port(builder, plant.get_state_output_port(talos))
    status_log = log_port(builder, controller.GetOutputPort("status"))
    meshcat = replay.add_recorder(builder, scene_graph) if html else None
    return Simulation(
        builder.Build(), plant, talos, controller, state_log, status_log, foot_force_log,
        reference_logs, meshcat, duration_s, generator, double_support_s, finished,
    )


def log_port(builder: DiagramBuilder, port) -> VectorLogSink:
    """A 1 kHz logger of a vector output port."""
    log = builder.AddSystem(VectorLogSink(port.size(), LOG_PERIOD))
    builder.Connect(port, log.get_input_port())
    return log


def build_stand_diagram(scenario: StandScenario, html: bool = False, foot_forces: bool = False) -> Simulation:
    """TALOS standing still under the whole-body controller, with an optional push."""
    gait = GaitConfig(start_s=scenario.duration_s, end_s=0.0)
    plan = make_plan("stand", 0.0, 0.0, gait)
    return build_simulation(FixedFootstepWalker(plan), float(plan.t[-1]), gait.double_support_s, scenario,
                  html, foot_forces)


def build_walk_diagram(scenario: WalkScenario, html: bool = False, foot_forces: bool = False) -> Simulation:
    """TALOS walking the scenario's path under the whole-body controller, its references
    from the NMPC walking pattern generator (or the stand-in fixed-footstep walker)."""
    scenario.validate()
    if scenario.generator == "fixed":
        plan = make_plan(scenario.path, scenario.distance_m, scenario.speed_mps, scenario.gait)
        ds = gait_for_speed(scenario.gait, scenario.path, scenario.speed_mps).double_support_s
        return build_simulation(FixedFootstepWalker(plan), float(plan.t[-1]), ds, None, html, foot_forces)
    config = robot_walking_config(scenario.walking_config)
    reference = walk_reference(scenario, config)
    generator = WalkingPatternGenerator(config, stop_at_path_end=True)
    cap = reference.end_time + (MAX_EXTRA_STEPS + 3) * config.step_duration_s
    return build_simulation(generator, cap, config.double_support_s, None, html, foot_forces,
                  constant_reference(reference),
                  lambda root: generator.finished(generator.GetMyContextFromRoot(root)))
