"""The single/double support state machine: which feet carry the ZMP at a time.

Footstep indices: -2 and -1 are the initial feet (-2 swings first); step i >= 0 lifts
off at `liftoff(i)`, touches down `single_support_s` later, and is followed by a
double support in which the ZMP moves from step i - 1 to step i. Before the first
step the robot stands for `standing_s` (ZMP between the feet), then the ZMP moves to
foot -1 over the initial double support; after the last step it returns half-way
between the feet and the robot stands.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_carry.walking.config import WalkingConfig

_EPS = 1e-9
NO_SWING = -100  # `phases`' swing_step where both feet are down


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
        self.standing = config.standing_s
        self.start = config.standing_s + config.initial_double_support_s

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

    def swing_step(self, t: float) -> int | None:
        """The step whose foot is in the air at t (`phase(t).swing_step`, without the
        blend), or None."""
        i = self.step_index(t)
        if i < 0 or (self.n_steps is not None and i >= self.n_steps):
            return None
        return i if t - self.liftoff(i) < self.config.single_support_s - _EPS else None

    def _step_indices(self, times: np.ndarray) -> np.ndarray:
        cycles = np.floor((times - self.start) / self.config.step_duration_s + _EPS)
        return np.where(times < self.start - _EPS, -1, cycles).astype(int)

    def phase(self, t: float) -> Phase:
        """The support phase at time t."""
        from_step, to_step, blend, swing = (a[0] for a in self.phases(np.array([t])))
        return Phase(int(from_step), int(to_step), float(blend),
                     None if swing == NO_SWING else int(swing))

    def phases(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """`phase` at many times: arrays (from_step, to_step, blend, swing_step), with
        NO_SWING where no foot is in the air."""
        c = self.config
        i = self._step_indices(times)
        local = times - (self.start + i * c.step_duration_s)
        single = local < c.single_support_s - _EPS
        blend = np.where(single, 0.0,
                         np.clip((local - c.single_support_s) / c.double_support_s, 0.0, 1.0))
        from_step, to_step = i - 1, np.where(single, i - 1, i)
        swing = np.where(single, i, NO_SWING)
        if self.n_steps is not None:
            n = self.n_steps
            blend = np.where(i == n - 1, 0.5 * blend, blend)  # the last transfer: half-way
            standing = i >= n
            from_step = np.where(standing, n - 2, from_step)
            to_step = np.where(standing, n - 1, to_step)
            blend = np.where(standing, 0.5, blend)
            swing = np.where(standing, NO_SWING, swing)
        before = i < 0
        from_step, to_step = np.where(before, -2, from_step), np.where(before, -1, to_step)
        transfer = np.clip((times - self.standing) / (self.start - self.standing), 0.0, 1.0)
        blend = np.where(before, 0.5 + 0.5 * transfer, blend)
        swing = np.where(before, NO_SWING, swing)
        return from_step, to_step, blend, swing
