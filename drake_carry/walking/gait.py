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
from numba import njit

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

    def phase(self, t: float) -> Phase:
        """The support phase at time t."""
        from_step, to_step, blend, swing = (a[0] for a in self.phases(np.array([t])))
        return Phase(int(from_step), int(to_step), float(blend),
                     None if swing == NO_SWING else int(swing))

    def phases(self, times: np.ndarray) -> tuple[np.ndarray, ...]:
        """`phase` at many times: arrays (from_step, to_step, blend, swing_step), with
        NO_SWING where no foot is in the air."""
        c = self.config
        return _phases(np.asarray(times, dtype=float), self.start, self.standing,
                       c.step_duration_s, c.single_support_s, c.double_support_s,
                       -1 if self.n_steps is None else self.n_steps)


@njit(cache=True)
def _phases(times: np.ndarray, start: float, standing: float, step_duration: float,
            single_support: float, double_support: float, n_steps: int
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """`Gait.phases` (n_steps -1: unbounded). Step i's cycle starts at start + i T:
    single support (step i swings, the ZMP on step i - 1) for `single_support`, then
    the ZMP moves to step i over `double_support`; the last transfer stops half-way,
    after it and before the first step the ZMP rests between the two feet."""
    m = len(times)
    from_step, to_step = np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64)
    blend, swing = np.empty(m), np.empty(m, dtype=np.int64)
    for k in range(m):
        t = times[k]
        i = -1 if t < start - _EPS else int(math.floor((t - start) / step_duration + _EPS))
        if i < 0:
            transfer = min(max((t - standing) / (start - standing), 0.0), 1.0)
            from_step[k], to_step[k], blend[k], swing[k] = -2, -1, 0.5 + 0.5 * transfer, NO_SWING
            continue
        local = t - (start + i * step_duration)
        if local < single_support - _EPS:
            from_step[k], to_step[k], blend[k], swing[k] = i - 1, i - 1, 0.0, i
        else:
            fraction = min(max((local - single_support) / double_support, 0.0), 1.0)
            from_step[k], to_step[k], blend[k], swing[k] = i - 1, i, fraction, NO_SWING
        if n_steps >= 0 and i == n_steps - 1:
            blend[k] *= 0.5  # the last transfer: half-way
        if n_steps >= 0 and i >= n_steps:
            from_step[k], to_step[k], blend[k], swing[k] = n_steps - 2, n_steps - 1, 0.5, NO_SWING
    return from_step, to_step, blend, swing
