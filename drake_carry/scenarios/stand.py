"""The stand scenario: TALOS in half-sitting under the whole-body controller, optionally
pushed on the pelvis (its references from the stand-in fixed-footstep walker)."""

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_carry.errors import BadInput
from drake_carry.robot.talos import load_model_config
from drake_carry.scenarios.settings import check_numbers
from drake_carry.scenarios.walk import make_plan
from drake_carry.scenarios.wiring import Feed, Simulation, build_simulation
from drake_carry.systems.fixed_footstep_walker import FixedFootstepWalker
from drake_carry.systems.pelvis_push import PelvisPush
from drake_carry.walking.fixed_footsteps import GaitConfig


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
        check_numbers(self)
        for name in ("push_force_n", "push_start_s", "push_duration_s"):
            if getattr(self, name) < 0:  # push_direction says which way
                raise BadInput(f"{name} must be >= 0, got {getattr(self, name)}")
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


def pelvis_push(scenario: StandScenario) -> Feed:
    """Wire a `PelvisPush` of the scenario's force on TALOS's pelvis (none if zero)."""
    def feed(builder: DiagramBuilder, generator: LeafSystem, plant: MultibodyPlant, *_) -> dict:
        if scenario.push_force_n:
            direction = np.asarray(scenario.push_direction, float)
            force = scenario.push_force_n * direction / np.linalg.norm(direction)
            pelvis = plant.GetBodyByName(load_model_config().base_body).index()
            pusher = builder.AddSystem(PelvisPush(pelvis, force, scenario.push_start_s,
                                                  scenario.push_duration_s))
            builder.Connect(pusher.get_output_port(),
                            plant.get_applied_spatial_force_input_port())
        return {}
    return feed


def build_stand_diagram(scenario: StandScenario, html: bool = False,
                        foot_forces: bool = False) -> Simulation:
    """TALOS standing still under the whole-body controller, with an optional push."""
    gait = GaitConfig(start_s=scenario.duration_s, end_s=0.0)
    plan = make_plan("stand", 0.0, 0.0, gait)
    return build_simulation(FixedFootstepWalker(plan), float(plan.t[-1]), gait.double_support_s,
                            html, foot_forces, pelvis_push(scenario))
