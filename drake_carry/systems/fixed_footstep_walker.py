"""FixedFootstepWalker: a stand-in walking pattern generator over fixed footsteps.

The CoM follows Drake's `ZmpPlanner` (linear inverted pendulum, preview control) over
a piecewise-linear ZMP reference through the footsteps; swing feet follow quintic
blends with a vertical bump. The output ports have the names and layouts of the real
walking pattern generator's, so replacing this system is a one-line change.
"""

import dataclasses

import numpy as np
from pydrake.planning import ZmpPlanner
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.errors import BadInput

PATHS = ("stand", "straight", "turn", "sideways", "backward")
GRAVITY = 9.81
ZMP_PLANNER_R = 1e-4  # weight of the CoM acceleration against the ZMP error (Qy = I)


@dataclasses.dataclass(frozen=True)
class Footstep:
    """A planned landing: which foot (0 left, 1 right), its sole centre xy and yaw."""

    foot: int
    xy: np.ndarray
    yaw: float


@dataclasses.dataclass
class GaitConfig:
    """Timing and geometry of the stand-in gait."""

    single_support_s: float = 0.6
    double_support_s: float = 0.2
    start_s: float = 1.0
    end_s: float = 1.0
    step_height_m: float = 0.05
    turn_radius_m: float = 1.0


def _centre(path: str, s: float, radius: float) -> tuple[np.ndarray, float]:
    """Pose (xy, yaw) of the feet's midpoint after travelling s along a path, start frame."""
    if path == "turn":
        return np.array([radius * np.sin(s / radius), radius * (1 - np.cos(s / radius))]), s / radius
    direction = {"straight": (1, 0), "backward": (-1, 0), "sideways": (0, 1), "stand": (0, 0)}[path]
    return s * np.array(direction, float), 0.0


def plan_footsteps(path: str, distance: float, speed: float, half_width: float, gait: GaitConfig) -> list[Footstep]:
    """Footsteps along a path at `speed`: alternating strides, or paired side steps for `sideways`.

    A stride advances the feet's midpoint by `speed * T` per step (T = single + double
    support); a pair of side steps (leading foot, then trailing foot) by `2 speed T`.
    """
    if path not in PATHS:
        raise BadInput(f"unknown path {path!r}; choose from {', '.join(PATHS)}")
    if path == "stand" or distance <= 0:
        return []
    step = speed * (gait.single_support_s + gait.double_support_s) * (2 if path == "sideways" else 1)
    n = int(np.ceil(distance / step - 1e-9))
    stops = np.minimum(np.arange(1, n + 1) * step, distance)
    if path == "sideways":  # leading (left) foot then trailing foot to the same stop
        order = [(s, foot) for s in stops for foot in (0, 1)]
    else:  # alternate, starting with the left; the last step brings the feet together
        order = [(s, k % 2) for k, s in enumerate(stops)]
        order.append((distance, n % 2))
    steps = []
    for s, foot in order:
        xy, yaw = _centre(path, s, gait.turn_radius_m)
        side = half_width if foot == 0 else -half_width
        steps.append(Footstep(foot, xy + side * np.array([-np.sin(yaw), np.cos(yaw)]), yaw))
    return steps


def _quintic(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Smooth 0->1 blend and its first two derivatives in tau."""
    return (
        10 * tau**3 - 15 * tau**4 + 6 * tau**5,
        30 * tau**2 - 60 * tau**3 + 30 * tau**4,
        60 * tau - 180 * tau**2 + 120 * tau**3,
    )


class WalkPlan:
    """The reference signals sampled at `dt`: CoM (n, 9), feet (2, n, 12), contact (n, 2)."""

    def __init__(self, feet_xy: np.ndarray, feet_yaw: np.ndarray, com: np.ndarray, steps: list[Footstep], gait: GaitConfig, dt: float = 1e-3):
        ss, ds = gait.single_support_s, gait.double_support_s
        self.dt, self.steps = dt, steps
        duration = gait.start_s + len(steps) * (ss + ds) + gait.end_s
        self.t = np.arange(0.0, duration + dt / 2, dt)
        n = len(self.t)
        pose = np.array([[*feet_xy[i], feet_yaw[i]] for i in range(2)])  # current x, y, yaw
        feet = np.zeros((2, n, 12))
        feet[:, :, :2], feet[:, :, 3] = pose[:, None, :2], pose[:, None, 2]
        contact = np.ones((n, 2))
        zmp_t, zmp = [0.0, gait.start_s - ds], [feet_xy.mean(axis=0)] * 2
        self.landing_times = []
        t0 = gait.start_s
        for step in steps:
            stance = 1 - step.foot
            zmp_t += [t0, t0 + ss]
            zmp += [pose[stance, :2].copy()] * 2
            lift, land = t0, t0 + ss
            idx = (self.t >= lift) & (self.t < land)
            tau = (self.t[idx] - lift) / ss
            blend, dblend, ddblend = _quintic(tau)
            target = np.array([*step.xy, step.yaw])
            delta = target - pose[step.foot]
            f = feet[step.foot]
            f[idx, 0:2] = pose[step.foot, :2] + blend[:, None] * delta[:2]
            f[idx, 3] = pose[step.foot, 2] + blend * delta[2]
            f[idx, 4:6] = dblend[:, None] * delta[:2] / ss
            f[idx, 7] = dblend * delta[2] / ss
            f[idx, 8:10] = ddblend[:, None] * delta[:2] / ss**2
            f[idx, 11] = ddblend * delta[2] / ss**2
            h = gait.step_height_m
            f[idx, 2] = 64 * h * tau**3 * (1 - tau) ** 3
            f[idx, 6] = 64 * h * (3 * tau**2 * (1 - tau) ** 3 - 3 * tau**3 * (1 - tau) ** 2) / ss
            f[idx, 10] = 64 * h * (6 * tau * (1 - tau) ** 3 - 18 * tau**2 * (1 - tau) ** 2 + 6 * tau**3 * (1 - tau)) / ss**2
            contact[idx, step.foot] = 0.0
            pose[step.foot] = target
            after = self.t >= land
            f[after, 0:2], f[after, 3], f[after, 4:] = target[:2], target[2], 0.0
            self.landing_times.append(land)
            t0 = land + ds
        zmp_t += [t0, self.t[-1] + 1.0]
        zmp += [pose[:, :2].mean(axis=0)] * 2
        zmp_d = PiecewisePolynomial.FirstOrderHold(zmp_t, np.array(zmp).T)
        planner = ZmpPlanner()
        # A light CoM-acceleration weight, so the planned ZMP stays on the footsteps.
        planner.Plan(zmp_d, np.concatenate([com[:2], np.zeros(2)]), com[2], GRAVITY, np.eye(2), ZMP_PLANNER_R * np.eye(2))
        self.com = np.zeros((n, 9))
        self.com[:, 2] = com[2]
        for k, trajectory in enumerate((planner.get_nominal_com(), planner.get_nominal_comd(), planner.get_nominal_comdd())):
            self.com[:, 3 * k : 3 * k + 2] = np.array([trajectory.value(ti).ravel() for ti in self.t])
        self.feet, self.contact = feet, contact

    def index(self, t: float) -> int:
        """Sample index at time t (held after the end)."""
        return min(int(round(t / self.dt)), len(self.t) - 1)


class FixedFootstepWalker(LeafSystem):
    """Outputs `com_reference` (9), `left_foot_reference`, `right_foot_reference` (12), `contact_phase` (2)."""

    def __init__(self, plan: WalkPlan):
        super().__init__()
        self.plan = plan
        self.DeclareVectorOutputPort("com_reference", 9, lambda c, o: self._out(c, o, plan.com))
        self.DeclareVectorOutputPort("left_foot_reference", 12, lambda c, o: self._out(c, o, plan.feet[0]))
        self.DeclareVectorOutputPort("right_foot_reference", 12, lambda c, o: self._out(c, o, plan.feet[1]))
        self.DeclareVectorOutputPort("contact_phase", 2, lambda c, o: self._out(c, o, plan.contact))

    def _out(self, context, output: BasicVector, samples: np.ndarray) -> None:
        output.SetFromVector(samples[self.plan.index(context.get_time())])
