"""The walk scenario: TALOS walking a named path under the whole-body controller, led by
the NMPC walking pattern generator (or the stand-in fixed-footstep walker)."""

import dataclasses

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantValueSource, VectorLogSink

from drake_carry.errors import BadInput
from drake_carry.scenarios.runner import RunResult
from drake_carry.scenarios.settings import check_numbers
from drake_carry.scenarios.walk_metrics import Kinematics, kinematics, walking_metrics
from drake_carry.scenarios.wiring import (
    Feed,
    Simulation,
    build_simulation,
    initial_feet_and_com,
    robot_walking_config,
)
from drake_carry.systems.fixed_footstep_walker import FixedFootstepWalker
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.walking import ReferencePath, WalkingConfig, standard_path
from drake_carry.walking.fixed_footsteps import (
    PATHS,
    FixedFootstepPlan,
    GaitConfig,
    gait_for_speed,
    plan_footsteps,
)
from drake_carry.walking.planner import MAX_EXTRA_STEPS

GENERATORS = ("nmpc", "fixed")
WALK_PATHS = tuple(p for p in PATHS if p != "stand")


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
        """Raise `BadInput` on settings the scenario cannot run with (`gait`'s too); returns
        self."""
        check_numbers(self)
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


def make_plan(path: str, distance: float, speed: float, gait: GaitConfig) -> FixedFootstepPlan:
    """The stand-in walker's plan from the half-sitting stance."""
    gait = gait_for_speed(gait, path, speed)
    feet_xy, feet_yaw, com = initial_feet_and_com()
    half_width = (feet_xy[0, 1] - feet_xy[1, 1]) / 2
    steps = plan_footsteps(path, distance, speed, half_width, gait)
    origin = feet_xy.mean(axis=0)
    steps = [dataclasses.replace(s, x=float(s.x + origin[0]), y=float(s.y + origin[1]))
             for s in steps]
    return FixedFootstepPlan(feet_xy, feet_yaw, com, steps, gait)


def walk_reference(scenario: WalkScenario, config: WalkingConfig) -> ReferencePath:
    """The scenario's path from the half-sitting stance, after the initial double support."""
    feet_xy, _, _ = initial_feet_and_com()
    return standard_path(scenario.path, scenario.speed_mps, config.initial_double_support_s,
                         length=scenario.distance_m, origin=feet_xy.mean(axis=0))


def constant_reference(reference: ReferencePath) -> Feed:
    """Feed the generator's `reference_path` a fixed path."""
    def feed(builder: DiagramBuilder, generator: LeafSystem, *_) -> dict[str, VectorLogSink]:
        source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(reference)))
        builder.Connect(source.get_output_port(), generator.GetInputPort("reference_path"))
        return {}
    return feed


def build_walk_diagram(scenario: WalkScenario, html: bool = False,
                       foot_forces: bool = False) -> Simulation:
    """TALOS walking the scenario's path under the whole-body controller, its references
    from the NMPC walking pattern generator (or the stand-in fixed-footstep walker)."""
    scenario.validate()
    if scenario.generator == "fixed":
        plan = make_plan(scenario.path, scenario.distance_m, scenario.speed_mps, scenario.gait)
        ds = gait_for_speed(scenario.gait, scenario.path, scenario.speed_mps).double_support_s
        return build_simulation(FixedFootstepWalker(plan), float(plan.t[-1]), ds, html,
                                foot_forces)
    config = robot_walking_config(scenario.walking_config)
    reference = walk_reference(scenario, config)
    generator = WalkingPatternGenerator(config, stop_at_path_end=True)
    cap = reference.end_time + (MAX_EXTRA_STEPS + 3) * config.step_duration_s
    return build_simulation(generator, cap, config.double_support_s, html, foot_forces,
                            constant_reference(reference),
                            lambda root: generator.finished(generator.GetMyContextFromRoot(root)))


def walk_report(scenario: WalkScenario, sim: Simulation, result: RunResult,
                kin: Kinematics | None = None) -> dict:
    """The `walk` command's metrics of a finished walk (see `walking_metrics`).
    `kin`: the logged states' kinematics, if already computed."""
    kin = kinematics(result.state) if kin is None else kin
    return {"path": scenario.path, "speed_mps": scenario.speed_mps,
            "generator": scenario.generator, **walking_metrics(sim, result, kin)}
