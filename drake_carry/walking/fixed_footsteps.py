"""The stand-in walker's plan: fixed footsteps along a named path, swing quintics, and
the CoM from Drake's `ZmpPlanner` (linear inverted pendulum, preview control) over a
piecewise-linear ZMP reference through the footsteps. No Drake systems:
`systems.FixedFootstepWalker` plays a `FixedFootstepPlan` back on the walking pattern
generator's ports.

The swing is the closed-form rest-to-rest blend (`_swing`), not
`interpolation.Quintic` / `lift_profile`: the same curves, but different floats.
"""

import dataclasses

import numpy as np
from pydrake.planning import ZmpPlanner
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.errors import BadInput, require_nonnegative
from drake_carry.geometry import GRAVITY
from drake_carry.walking.footsteps import Footstep
from drake_carry.walking.planner import SIDES

PATHS = ("stand", "straight", "turn", "sideways", "backward")
ZMP_PLANNER_R = 1e-4  # weight of the CoM acceleration against the ZMP error (Qy = I)


# Field types stay real types (no `from __future__ import annotations`): scenario YAML
# files are loaded into `GaitConfig` by pydrake's typed YAML loader.
@dataclasses.dataclass
class GaitConfig:
    """Timing and geometry of the stand-in gait."""

    single_support_s: float = 0.6
    double_support_s: float = 0.2
    start_s: float = 1.0
    end_s: float = 1.0
    step_height_m: float = 0.05
    turn_radius_m: float = 1.0
    max_step_m: float = 0.35  # faster walks shorten the step period instead of lengthening steps

    def validate(self) -> "GaitConfig":
        """Raise ValueError naming the first setting out of its range; returns self."""
        require_nonnegative(self, "gait", positive=("single_support_s", "double_support_s",
                                                    "turn_radius_m", "max_step_m"))
        return self


def _advance_per_step(path: str) -> int:
    """How many step periods the feet's midpoint travels per footstep stride (side steps go in
    pairs)."""
    return 2 if path == "sideways" else 1


def gait_for_speed(gait: GaitConfig, path: str, speed: float) -> GaitConfig:
    """The gait with its support phases shortened so that no stride exceeds `max_step_m`."""
    period = gait.single_support_s + gait.double_support_s
    stride = speed * period * _advance_per_step(path)
    if stride <= gait.max_step_m:
        return gait
    scale = gait.max_step_m / stride
    return dataclasses.replace(
        gait, single_support_s=gait.single_support_s * scale,
        double_support_s=gait.double_support_s * scale
    )


def path_centre(path: str, s: float, radius: float) -> tuple[np.ndarray, float]:
    """Pose (xy, yaw) of the feet's midpoint after travelling s along a path, start frame."""
    if path == "turn":
        return (np.array([radius * np.sin(s / radius), radius * (1 - np.cos(s / radius))]),
                s / radius)
    direction = {"straight": (1, 0), "backward": (-1, 0), "sideways": (0, 1), "stand": (0, 0)}[path]
    return s * np.array(direction, float), 0.0


def swing_windows(gait: GaitConfig, n_steps: int) -> tuple[list[tuple[float, float]], float]:
    """([(lift-off, touchdown)] (s) of each of `n_steps` swings, and when the last double
    support ends): double support `start_s`, then per step single support (the swing)
    and double support."""
    ss, ds = gait.single_support_s, gait.double_support_s
    windows, lift = [], gait.start_s
    for _ in range(n_steps):
        windows.append((lift, lift + ss))
        lift += ss + ds
    return windows, lift


def plan_footsteps(path: str, distance: float, speed: float, half_width: float,
                   gait: GaitConfig) -> list[Footstep]:
    """Footsteps along a path at `speed`: alternating strides, or paired side steps for `sideways`.

    A stride advances the feet's midpoint by `speed * T` per step (T = single + double
    support); a pair of side steps (leading foot, then trailing foot) by `2 speed T`.
    Positions are in the start frame (the feet's midpoint at the origin, facing +x);
    `touchdown_s` is from `swing_windows(gait, ...)`.
    """
    if path not in PATHS:
        raise BadInput(f"unknown path {path!r}; choose from {', '.join(PATHS)}")
    if path == "stand" or distance <= 0:
        return []
    step = speed * (gait.single_support_s + gait.double_support_s) * _advance_per_step(path)
    n = int(np.ceil(distance / step - 1e-9))
    stops = np.minimum(np.arange(1, n + 1) * step, distance)
    if path == "sideways":  # leading (left) foot then trailing foot to the same stop
        order = [(s, foot) for s in stops for foot in (0, 1)]
    else:  # alternate, starting with the left; the last step brings the feet together
        order = [(s, k % 2) for k, s in enumerate(stops)]
        order.append((distance, n % 2))
    windows, _ = swing_windows(gait, len(order))
    steps = []
    for (s, foot), (_, touchdown) in zip(order, windows):
        xy, yaw = path_centre(path, s, gait.turn_radius_m)
        side = half_width if foot == 0 else -half_width
        x, y = xy + side * np.array([-np.sin(yaw), np.cos(yaw)])
        steps.append(Footstep(SIDES[foot], float(x), float(y), float(yaw), touchdown))
    return steps


def _swing(tau: np.ndarray, start: np.ndarray, target: np.ndarray, duration: float,
           height: float) -> np.ndarray:
    """Foot reference rows (len(tau), 12) from pose start to target [x, y, yaw], tau in [0, 1).

    x, y and yaw follow a quintic blend; z = 64 h tau^3 (1 - tau)^3 peaks at h mid-swing.
    All start and end with zero velocity and acceleration.
    """
    blend = np.stack([10 * tau**3 - 15 * tau**4 + 6 * tau**5,
                      (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / duration,
                      (60 * tau - 180 * tau**2 + 120 * tau**3) / duration**2])
    u, w = tau, 1 - tau
    bump = 64 * height * np.stack([u**3 * w**3,
                                   (3 * u**2 * w**3 - 3 * u**3 * w**2) / duration,
                                   (6 * u * w**3 - 18 * u**2 * w**2 + 6 * u**3 * w) / duration**2])
    delta = target - start
    rows = np.zeros((len(tau), 12))
    for k in range(3):  # position, velocity, acceleration blocks of [x, y, z, yaw]
        rows[:, 4 * k : 4 * k + 2] = (k == 0) * start[:2] + blend[k][:, None] * delta[:2]
        rows[:, 4 * k + 2] = bump[k]
        rows[:, 4 * k + 3] = (k == 0) * start[2] + blend[k] * delta[2]
    return rows


def _com_from_zmp(t: np.ndarray, zmp_t: list[float], zmp: list[np.ndarray],
                  com: np.ndarray) -> np.ndarray:
    """CoM [p, v, a] (len(t), 9) at constant height tracking a piecewise-linear ZMP."""
    planner = ZmpPlanner()
    zmp_d = PiecewisePolynomial.FirstOrderHold(zmp_t, np.array(zmp).T)
    # A light CoM-acceleration weight, so the planned ZMP stays on the footsteps.
    planner.Plan(zmp_d, np.concatenate([com[:2], np.zeros(2)]), com[2], GRAVITY, np.eye(2),
                 ZMP_PLANNER_R * np.eye(2))
    samples = np.zeros((len(t), 9))
    samples[:, 2] = com[2]
    trajectories = (planner.get_nominal_com(), planner.get_nominal_comd(),
                    planner.get_nominal_comdd())
    for k, trajectory in enumerate(trajectories):
        samples[:, 3 * k : 3 * k + 2] = np.array([trajectory.value(ti).ravel() for ti in t])
    return samples


class FixedFootstepPlan:
    """The reference signals sampled at `dt`: CoM (n, 9), feet (2, n, 12: left, right),
    contact (n, 2).

    Double support `start_s`, then per footstep single support (the swing) and double
    support, then `end_s` (the timing of `swing_windows(gait, len(steps))`); the ZMP
    moves to the next stance foot in each double support. `feet_xy` (2, 2), `feet_yaw`
    (2,): the initial left and right soles; `com` (3,): the initial CoM.
    """

    def __init__(self, feet_xy: np.ndarray, feet_yaw: np.ndarray, com: np.ndarray,
                 steps: list[Footstep], gait: GaitConfig, dt: float = 1e-3):
        ss, ds = gait.single_support_s, gait.double_support_s
        self.dt, self.steps = dt, steps
        self.t = np.arange(0.0, gait.start_s + len(steps) * (ss + ds) + gait.end_s + dt / 2, dt)
        pose = np.column_stack([feet_xy, feet_yaw])  # current [x, y, yaw] of each foot
        self.feet = np.zeros((2, len(self.t), 12))
        self.feet[:, :, :2], self.feet[:, :, 3] = pose[:, None, :2], pose[:, None, 2]
        self.contact = np.ones((len(self.t), 2))
        zmp_t, zmp = [0.0, gait.start_s - ds], [feet_xy.mean(axis=0)] * 2
        self.landing_times = []
        windows, end = swing_windows(gait, len(steps))
        for step, (lift, touchdown) in zip(steps, windows):
            if not np.isclose(step.touchdown_s, touchdown, rtol=0.0, atol=1e-9):
                raise BadInput(f"a {step.side} footstep lands at {step.touchdown_s} s, but "
                               f"the gait lands it at {touchdown} s")
            foot = SIDES.index(step.side)
            zmp_t += [lift, touchdown]
            zmp += [pose[1 - foot, :2].copy()] * 2
            swing = (self.t >= lift) & (self.t < touchdown)
            target = np.array([step.x, step.y, step.yaw])
            self.feet[foot, swing] = _swing((self.t[swing] - lift) / ss, pose[foot], target, ss,
                                            gait.step_height_m)
            self.contact[swing, foot] = 0.0
            landed = self.t >= touchdown  # held there until a later swing overwrites
            self.feet[foot, landed] = np.concatenate([target[:2], [0.0], target[2:], np.zeros(8)])
            pose[foot] = target
            self.landing_times.append(touchdown)
        zmp_t += [end, self.t[-1] + 1.0]
        zmp += [pose[:, :2].mean(axis=0)] * 2
        self.com = _com_from_zmp(self.t, zmp_t, zmp, com)

    def index(self, t: float) -> int:
        """Sample index at time t (held after the end)."""
        return min(int(round(t / self.dt)), len(self.t) - 1)
