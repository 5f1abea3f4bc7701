"""Offline walking plans: run the planner along a reference and sample it at 1 kHz."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_carry.walking.config import WalkingConfig
from drake_carry.walking.footsteps import Footstep
from drake_carry.walking.planner import SIDES, WalkingPlanner
from drake_carry.walking.reference_paths import ReferencePath

RATE_HZ = 1000


@dataclasses.dataclass
class WalkPlan:
    """A walking plan sampled at 1 kHz (world frame). `feet[side]` has shape (n, 3, 4):
    position, velocity, acceleration of the sole centre (x, y, z, yaw)."""

    config: WalkingConfig
    reference: ReferencePath
    t: np.ndarray  # (n,)
    com: np.ndarray  # (n, 3, 3): position, velocity, acceleration of (x, y, z)
    zmp: np.ndarray  # (n, 2)
    feet: dict[str, np.ndarray]
    contact: dict[str, np.ndarray]  # side -> (n,) bool
    footsteps: list[Footstep]
    solve_times_s: np.ndarray  # wall clock of each NMPC iteration
    solve_cpu_times_s: np.ndarray  # CPU time of each NMPC iteration
    qp_failures: int


def default_step_count(reference: ReferencePath, config: WalkingConfig) -> int:
    """Enough steps to follow the reference to its end, plus two to close the feet."""
    walking_time = max(reference.end_time - config.initial_double_support_s, 0.0)
    return math.ceil(walking_time / config.step_duration_s) + 2


def plan_walk(reference: ReferencePath, config: WalkingConfig,
              duration: float | None = None, n_steps: int | None = None,
              footsteps: list[Footstep] | None = None) -> WalkPlan:
    """Plan a walk along `reference` from t = 0 for `duration` seconds (default: until
    the robot has made `n_steps` steps and stood still for one step duration).
    `footsteps` (initial feet, then each step) fixes the footstep plan."""
    planner = WalkingPlanner(config, n_steps or default_step_count(reference, config),
                             footsteps)
    if duration is None:
        duration = planner.gait.liftoff(planner.gait.n_steps) + config.step_duration_s
    period_ms = round(config.period_s * RATE_HZ)
    total_ms = round(duration * RATE_HZ)
    n = total_ms + 1
    com, zmp = np.zeros((n, 3, 3)), np.zeros((n, 2))
    feet = {side: np.zeros((n, 3, 4)) for side in SIDES}
    contact = {side: np.zeros(n, dtype=bool) for side in SIDES}
    for ms in range(n):
        if ms % period_ms == 0:
            planner.update(ms / RATE_HZ, reference)
        sample = planner.sample(ms / RATE_HZ)
        com[ms], zmp[ms] = sample.com, sample.zmp
        for side in SIDES:
            feet[side][ms] = sample.feet[side]
            contact[side][ms] = sample.contact[side]
    return WalkPlan(config, reference, np.arange(n) / RATE_HZ, com, zmp, feet, contact,
                    planner.footsteps(), np.array(planner.solve_times), np.array(planner.cpu_times),
                    planner.state.failures)
