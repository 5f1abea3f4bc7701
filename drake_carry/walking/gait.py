"""The single/double support state machine: which feet carry the ZMP at a time.

Footstep indices: -2 and -1 are the initial feet (-2 swings first); step i >= 0 lifts
off at `liftoff(i)`, touches down `single_support_s` later, and is followed by a
double support in which the ZMP moves from step i - 1 to step i. Before the first
step the ZMP moves from between the feet to foot -1; after the last step it returns
half-way between the feet and the robot stands.
"""

from __future__ import annotations

import dataclasses
import math

from drake_carry.walking.config import WalkingConfig

_EPS = 1e-9


@dataclasses.dataclass(frozen=True)
class Phase:
    """The ZMP polygon is blended from footstep `from_step` to `to_step` by `blend`
    (0: all `from_step`, 1: all `to_step`); `swing_step` is in the air, or None."""

    from_step: int
    to_step: int
    blend: float
    swing_step: int | None


class Gait:
    """Fixed step timing; `n_steps=None` walks (or steps in place) forever."""

    def __init__(self, config: WalkingConfig, n_steps: int | None = None):
        self.config = config
        self.n_steps = n_steps
        self.start = config.initial_double_support_s

    def side(self, step: int) -> str:
        """'left' or 'right': the foot that makes footstep `step`."""
        other = "left" if self.config.first_swing == "right" else "right"
        return self.config.first_swing if step % 2 == 0 else other

    def liftoff(self, step: int) -> float:
        return self.start + step * self.config.step_duration_s

    def touchdown(self, step: int) -> float:
        return self.liftoff(step) + self.config.single_support_s

    def exists(self, step: int) -> bool:
        return step < 0 or self.n_steps is None or step < self.n_steps

    def step_index(self, t: float) -> int:
        """The step whose cycle (single then double support) contains t; -1 before."""
        if t < self.start - _EPS:
            return -1
        return int(math.floor((t - self.start) / self.config.step_duration_s + _EPS))

    def phase(self, t: float) -> Phase:
        """The support phase at time t."""
        c = self.config
        if t < self.start - _EPS:
            return Phase(-2, -1, 0.5 + 0.5 * max(t, 0.0) / self.start, None)
        i = self.step_index(t)
        if not self.exists(i):
            return Phase(self.n_steps - 2, self.n_steps - 1, 0.5, None)
        local = t - self.liftoff(i)
        if local < c.single_support_s - _EPS:
            return Phase(i - 1, i - 1, 0.0, i)
        blend = min(max((local - c.single_support_s) / c.double_support_s, 0.0), 1.0)
        if not self.exists(i + 1):
            blend *= 0.5
        return Phase(i - 1, i, blend, None)
