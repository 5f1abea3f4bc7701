"""Offline walking plans: run the planner along a reference and sample it at 1 kHz."""

from __future__ import annotations

import dataclasses
import itertools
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


def plan_walk(reference: ReferencePath, config: WalkingConfig,
              duration: float | None = None, n_steps: int | None = None,
              footsteps: list[Footstep] | None = None) -> WalkPlan:
    """Plan a walk along `reference` from t = 0, sampled at 1 kHz.

    By default the robot walks until the reference has ended and its next stance is
    centred on the path's end (`WalkingPlanner.stop_when_arrived`), then closes its
    feet and stands for one step duration. `n_steps` fixes the number of steps instead,
    `duration` the planned time; `footsteps` (initial feet, then each step) fixes the
    footstep plan.
    """
    planner = WalkingPlanner(config, n_steps, footsteps)
    period_ms = round(config.period_s * RATE_HZ)
    samples = []
    for ms in itertools.count():
        t = ms / RATE_HZ
        planned_end = planner.end_time()
        end = duration if duration is not None else (
            math.inf if planned_end is None else planned_end)
        if t > end + 1e-9:
            break
        if ms % period_ms == 0:
            planner.update(t, reference)
            if n_steps is None:
                planner.stop_when_arrived(t, reference)
        samples.append(planner.sample(t))
    feet = {side: np.array([s.feet[side] for s in samples]) for side in SIDES}
    contact = {side: np.array([s.contact[side] for s in samples]) for side in SIDES}
    return WalkPlan(config, reference, np.arange(len(samples)) / RATE_HZ,
                    np.array([s.com for s in samples]), np.array([s.zmp for s in samples]),
                    feet, contact, planner.footsteps(), np.array(planner.solve_times),
                    np.array(planner.cpu_times), planner.state.failures)
