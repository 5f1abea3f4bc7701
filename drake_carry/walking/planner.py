"""The walking pattern generator's state: NMPC updates and the interpolated plan.

`WalkingPlanner` is the one core shared by the LeafSystem and the offline
`plan_walk`: `update(t, reference)` runs one NMPC iteration (every period), and
`sample(t)` evaluates the plan at any time (the CoM is the exact LIPM cubic, swing
feet are quintics re-planned at each update from their current state, with the lift
profile of `interpolation.lift_profile`). A failed QP keeps the previous plan.

Everything an iteration depends on is in its `PlanState` (the NMPC's warm start
included): a planner given a copy of a state continues it exactly. `PlanView` reads a
state (sample, footsteps, end time) without a planner and without changing anything,
which is what the LeafSystem's outputs use.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numba import njit

from drake_carry.geometry import GRAVITY
from drake_carry.walking.config import WalkingConfig
from drake_carry.walking.footsteps import Footstep, rotation
from drake_carry.walking.gait import Gait
from drake_carry.walking.interpolation import Quintic, lift_profile, quintic_rows, settle_profile
from drake_carry.walking.lipm import integrate_jerks
from drake_carry.walking.nmpc import NmpcResult, WalkingNmpc
from drake_carry.walking.reference_paths import ReferencePath

SIDES = ("left", "right")
ARRIVAL_TOLERANCE_M = 0.03
MAX_EXTRA_STEPS = 20


@dataclasses.dataclass
class WalkSample:
    """The plan at one instant (world frame). Feet: sole centre (x, y, z, yaw)."""

    com: np.ndarray  # (3, 3): rows position, velocity, acceleration; columns x, y, z
    zmp: np.ndarray  # (2,)
    feet: dict[str, np.ndarray]  # side -> (3, 4): rows pos, vel, acc of (x, y, z, yaw)
    contact: dict[str, bool]


@dataclasses.dataclass
class PlanState:
    """Everything the plan depends on (deep-copyable: a Drake abstract state)."""

    horizon: int
    n_steps: int | None = None  # None: keep stepping
    steps: dict[int, Footstep] = dataclasses.field(default_factory=dict)
    t_update: float | None = None
    com_state: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((3, 2)))
    jerk: np.ndarray | None = None  # (horizon, 2) from t_update, one per period
    swings: dict[int, Quintic] = dataclasses.field(default_factory=dict)
    failures: int = 0
    last_ok: bool = True
    # The last successful positions QP (first free step, solution): the next warm start.
    warm_start: tuple[int, np.ndarray] | None = None

    def __post_init__(self):
        if self.jerk is None:
            self.jerk = np.zeros((self.horizon, 2))


# `PlanView.sample_vector`'s layout.
SAMPLE_COM, SAMPLE_FEET = slice(0, 9), (slice(9, 21), slice(21, 33))
SAMPLE_CONTACT, SAMPLE_ZMP, SAMPLE_SIZE = slice(33, 35), slice(35, 37), 37


@njit(cache=True)
def plan_sample(com_state: np.ndarray, t_update: float, jerks: np.ndarray, period: float,
                t: float, com_height: float, lowering: float, settle_s: float,
                in_air: np.ndarray, poses: np.ndarray, swings: np.ndarray, times: np.ndarray,
                swing_height: float) -> np.ndarray:
    """The plan at t (`PlanView.sample_vector`'s layout). The CoM: its state (3, 2) at
    t_update integrated under the jerks (`lipm.integrate_jerks`), at `com_height`
    (lowered to it from `com_height + lowering` over the first `settle_s`:
    `interpolation.settle_profile`), and the ZMP c - (h / g) c''. Foot k (left, right):
    if `in_air[k]`, its quintic's coefficients `swings[k]` (6, 3: x, y, yaw) on
    [t0, t0 + duration] and the lift profile between lift-off and touch-down (`times[k]`
    = t0, duration, lift-off, touch-down); else standing still at `poses[k]` (x, y,
    yaw). Compiled."""
    out = np.zeros(SAMPLE_SIZE)
    state = integrate_jerks(com_state, t_update, jerks, period, t)
    k_zmp = com_height / GRAVITY
    for row in range(3):
        out[3 * row], out[3 * row + 1] = state[row, 0], state[row, 1]
    z = settle_profile(t, settle_s, lowering)
    out[2], out[5], out[8] = com_height + z[0], z[1], z[2]
    out[35], out[36] = state[0, 0] - k_zmp * state[2, 0], state[0, 1] - k_zmp * state[2, 1]
    for k in range(2):
        first = 9 + 12 * k  # rows p, v, a; columns x, y, z, yaw
        if in_air[k]:
            t0, duration, liftoff, touchdown = times[k]
            planar = quintic_rows(swings[k], t - t0, duration)
            z = lift_profile(t, liftoff, touchdown, swing_height)
            for row in range(3):
                out[first + 4 * row], out[first + 4 * row + 1] = planar[row, 0], planar[row, 1]
                out[first + 4 * row + 2], out[first + 4 * row + 3] = z[row], planar[row, 2]
        else:
            out[first], out[first + 1], out[first + 3] = poses[k, 0], poses[k, 1], poses[k, 2]
            out[33 + k] = 1.0
    return out


class PlanView:
    """A `PlanState` of one configuration, read: the plan at any time, its footsteps and
    when the walk ends. Nothing here changes the state (cheap to make: one per read)."""

    def __init__(self, config: WalkingConfig, state: PlanState):
        self.config = config
        self.gait = Gait(config, state.n_steps)
        self.state = state

    @property
    def state(self) -> PlanState:
        return self._state

    @state.setter
    def state(self, value: PlanState) -> None:
        self._state = value
        self.gait.n_steps = value.n_steps

    @staticmethod
    def _pose(step: Footstep) -> np.ndarray:
        return np.array([step.x, step.y, step.yaw])

    def _com_state(self, t: float) -> np.ndarray:
        """CoM state (3, 2) at t, integrating the planned jerks from the last update."""
        return integrate_jerks(self.state.com_state, self.state.t_update, self.state.jerk,
                               self.config.period_s, t)

    def _swing(self, step: int) -> Quintic:
        """The quintic of (x, y, yaw) of the foot in the air for `step`."""
        swing = self.state.swings.get(step)
        if swing is None:  # no update since lift-off: from the old to the planned pose
            zero = np.zeros(3)
            swing = Quintic(self.gait.liftoff(step), self.gait.touchdown(step),
                            self._pose(self.state.steps[step - 2]), zero, zero,
                            self._pose(self.state.steps[step]))
        return swing

    def _current_step(self, side: str, t: float) -> int:
        """The latest footstep of `side` that has lifted off by t."""
        i = self.gait.step_index(t)
        j = i if self.gait.side(i) == side else i - 1
        while not self.gait.exists(j):
            j -= 2
        return j

    def sample(self, t: float) -> WalkSample:
        """The plan at time t (after at least one update)."""
        flat = self.sample_vector(t)
        feet = {side: flat[SAMPLE_FEET[k]].reshape(3, 4) for k, side in enumerate(SIDES)}
        contact = {side: bool(flat[SAMPLE_CONTACT][k]) for k, side in enumerate(SIDES)}
        return WalkSample(flat[SAMPLE_COM].reshape(3, 3), flat[SAMPLE_ZMP], feet, contact)

    def sample_vector(self, t: float) -> np.ndarray:
        """`sample(t)` as one vector (`SAMPLE_SIZE`): the CoM's (3, 3), the left then the
        right foot's (3, 4), each row by row, the feet's contact flags and the ZMP
        (`SAMPLE_COM`, `SAMPLE_FEET`, `SAMPLE_CONTACT`, `SAMPLE_ZMP`), in one compiled call
        (`plan_sample`) after the gait's bookkeeping."""
        gait, steps = self.gait, self.state.steps
        swing_step = gait.swing_step(t)
        in_air, poses = np.zeros(2, dtype=np.bool_), np.zeros((2, 3))
        swings, times = np.zeros((2, 6, 3)), np.zeros((2, 4))
        for k, side in enumerate(SIDES):
            j = self._current_step(side, t)
            if swing_step == j:
                swing = self._swing(j)
                in_air[k], swings[k] = True, swing.coefficients
                times[k] = swing.t0, swing.duration, gait.liftoff(j), gait.touchdown(j)
            else:
                step = steps[j]
                poses[k] = step.x, step.y, step.yaw
        return plan_sample(self.state.com_state, self.state.t_update, self.state.jerk,
                           self.config.period_s, t, self.config.com_height_m,
                           self.config.com_lowering_m, self.config.initial_double_support_s,
                           in_air, poses, swings, times, self.config.swing_height_m)

    def arrived(self, reference: ReferencePath) -> bool:
        """Whether the stance after the current step is centred on the reference's end
        (within `ARRIVAL_TOLERANCE_M`)."""
        i = max(self.gait.step_index(self.state.t_update), 0)
        stance = [self.state.steps.get(j) for j in (i - 1, i)]
        if None in stance:
            return False
        middle = (stance[0].position + stance[1].position) / 2
        end = reference.pose(reference.end_time)[:2]
        return bool(np.linalg.norm(middle - end) < ARRIVAL_TOLERANCE_M)

    def end_time(self) -> float | None:
        """When the walk is over (feet closed, then one step duration standing), once
        the number of steps is known; None while it keeps stepping."""
        if self.gait.n_steps is None:
            return None
        return self.gait.liftoff(self.gait.n_steps) + self.config.step_duration_s

    def footsteps(self) -> list[Footstep]:
        """Every footstep so far and planned, in order (the initial feet first)."""
        return [self.state.steps[i] for i in sorted(self.state.steps) if self.gait.exists(i)]


class WalkingPlanner(PlanView):
    """NMPC walking pattern generator for one configuration: the QP workspace (reused
    across iterations; it keeps nothing between them) and a `PlanState`, which `update`
    advances. `solve_times` and `cpu_times` log this planner's `update`s (the offline
    plan's timings); `advance` is `update` without them."""

    def __init__(self, config: WalkingConfig, n_steps: int | None = None,
                 fixed_footsteps: list[Footstep] | None = None):
        """`fixed_footsteps`: the initial left/right feet then every step, to follow a
        given footstep plan (sets n_steps) instead of planning the footsteps."""
        fixed = {} if fixed_footsteps is None else dict(enumerate(fixed_footsteps, -2))
        if fixed_footsteps is not None:
            n_steps = len(fixed_footsteps) - 2
        super().__init__(config.validate(), PlanState(config.horizon, n_steps))
        self.fixed = fixed
        self.nmpc = WalkingNmpc(config, self.gait, self.fixed)
        self.solve_times: list[float] = []  # wall clock, per NMPC iteration
        self.cpu_times: list[float] = []

    # -- initial state ------------------------------------------------------------------

    def _initialise(self, t: float, reference: ReferencePath) -> None:
        x, y, yaw = reference.pose(t)
        half = self.config.foot_separation_m / 2
        if self.fixed:
            self.state.steps.update({i: self.fixed[i] for i in (-2, -1)})
            x, y = (self.fixed[-2].position + self.fixed[-1].position) / 2
        for index in (-2, -1):
            if index in self.state.steps:
                continue
            side = self.gait.side(index)
            sign = 1.0 if side == "left" else -1.0
            px, py = np.array([x, y]) + rotation(yaw)[:, 1] * sign * half
            self.state.steps[index] = Footstep(side, float(px), float(py), float(yaw), -np.inf)
        self.state.com_state = np.zeros((3, 2))
        self.state.com_state[0] = (x, y)

    # -- NMPC update --------------------------------------------------------------------

    def update(self, t: float, reference: ReferencePath,
               com_measured: np.ndarray | None = None) -> bool:
        """One NMPC iteration at time t; `com_measured` = (p_xy, v_xy) replaces the
        planned CoM position and velocity (feedback). Returns whether the QP succeeded;
        its times are appended to `solve_times` and `cpu_times`."""
        result = self.advance(t, reference, com_measured)
        self.solve_times.append(result.solve_time_s)
        self.cpu_times.append(result.cpu_time_s)
        return result.ok

    def advance(self, t: float, reference: ReferencePath,
                com_measured: np.ndarray | None = None,
                zmp_shift: np.ndarray | None = None) -> NmpcResult:
        """`update`, keeping nothing but the new `state`: returns the NMPC's result (its
        timings included). `zmp_shift`: a known load's move of the ZMP (2, m; see
        `WalkingNmpc.solve`)."""
        if self.state.t_update is None:
            self._initialise(t, reference)
        else:
            self.state.com_state = self._com_state(t)
        if com_measured is not None:
            self.state.com_state[:2] = np.asarray(com_measured, dtype=float).reshape(2, 2)
        swing_state = {i: self.state.swings[i](t) for i in self._swinging_steps(t)
                       if i in self.state.swings}
        result = self.nmpc.solve(t, self.state.com_state, self.state.steps, reference,
                                 self.state.warm_start, zmp_shift)
        self.state.last_ok = result.ok
        elapsed = (0 if self.state.t_update is None
                   else round((t - self.state.t_update) / self.config.period_s))
        if result.ok:
            self.state.warm_start = result.warm_start
            self.state.jerk = result.jerk
            for j, footstep in enumerate(result.footsteps):
                self.state.steps[result.first_free + j] = footstep
        else:
            self.state.failures += 1
            self.state.jerk = np.vstack([self.state.jerk[elapsed:], np.zeros((elapsed, 2))])
            self._step_in_place_until(self.nmpc.first_free_step(t) + self.nmpc.nf)
        self.state.t_update = t
        self._replan_swings(t, swing_state)
        return result

    def _step_in_place_until(self, last: int) -> None:
        """Fill never-planned footsteps (after failed QPs) beside their support foot."""
        for i in range(last):
            if i not in self.state.steps and self.gait.exists(i):
                support = self.state.steps[i - 1]
                sign = 1.0 if self.gait.side(i) == "left" else -1.0
                x, y = support.position + rotation(support.yaw)[:, 1] * sign * \
                    self.config.foot_separation_m
                self.state.steps[i] = Footstep(self.gait.side(i), float(x), float(y),
                                               support.yaw, self.gait.touchdown(i))

    def _swinging_steps(self, t: float) -> list[int]:
        """Steps whose foot is in the air at some time in [t, t + period]."""
        i = max(self.gait.step_index(t), 0)
        horizon = t + self.config.period_s
        return [s for s in (i, i + 1) if self.gait.exists(s)
                and self.gait.liftoff(s) < horizon and self.gait.touchdown(s) > t]

    def _replan_swings(self, t: float, state_at_t: dict[int, np.ndarray]) -> None:
        """Swing quintics to the (possibly moved) targets, from the foot's state at t."""
        for i in self._swinging_steps(t):
            target = self._pose(self.state.steps[i])
            liftoff = self.gait.liftoff(i)
            if i in state_at_t and t > liftoff:
                p0, v0, a0 = state_at_t[i]
                self.state.swings[i] = Quintic(t, self.gait.touchdown(i), p0, v0, a0, target)
            else:
                p0 = self._pose(self.state.steps[i - 2])
                self.state.swings[i] = Quintic(liftoff, self.gait.touchdown(i), p0, 0 * p0,
                                               0 * p0, target)
        for old in [i for i in self.state.swings if i < self.gait.step_index(t) - 1]:
            del self.state.swings[old]

    def stop(self, t: float) -> None:
        """Make the step after the current one the last (it closes the feet)."""
        self.state.n_steps = self.gait.n_steps = max(self.gait.step_index(t), 0) + 2

    def stop_when_arrived(self, t: float, reference: ReferencePath) -> None:
        """Stop once the reference has ended and the robot has `arrived` (or
        `MAX_EXTRA_STEPS` step durations after the end, if it cannot get there)."""
        if self.state.n_steps is not None or t < reference.end_time:
            return
        give_up = reference.end_time + MAX_EXTRA_STEPS * self.config.step_duration_s
        if self.arrived(reference) or t >= give_up:
            self.stop(t)
