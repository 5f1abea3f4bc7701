"""Limits of the whole-body QP on the joint accelerations (the torque limits are rows of
the QP's dynamics: `qp.fill_dynamics_rows`)."""

import numpy as np
from numba import njit

from drake_carry.control.model import RobotModel

INFINITY = 1e20  # daqp treats bounds beyond 1e30 as absent; keep far from any real value


class JointAccelerationLimit:
    """Joint accelerations within +-max, and small enough to stop before a position limit.

    With `T` the horizon, `q + v T + vdot T^2 / 2` must stay within the joint limits.
    The floating base is free.
    """

    def __init__(self, model: RobotModel, max_acceleration: float, horizon_s: float = 0.05):
        self.joint_q, self.joint_v = model.joint_q, model.joint_v
        self.q_lower = model.plant.GetPositionLowerLimits()[self.joint_q]
        self.q_upper = model.plant.GetPositionUpperLimits()[self.joint_q]
        self.max_acceleration, self.horizon = max_acceleration, horizon_s

    def bounds(self, model: RobotModel, lower: np.ndarray, upper: np.ndarray) -> None:
        """Writes the bounds on vdot at the model's current state into `lower[:nv]` and
        `upper[:nv]` (the floating base's at +-INFINITY)."""
        acceleration_bounds(model.q, model.v, self.joint_q, self.joint_v, self.q_lower,
                            self.q_upper, self.max_acceleration, self.horizon, lower, upper)

    def max_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """Writes +-max into the joints' entries of `lower` and `upper` (no position limit)."""
        lower[self.joint_v], upper[self.joint_v] = -self.max_acceleration, self.max_acceleration


@njit(cache=True)
def acceleration_bounds(q: np.ndarray, v: np.ndarray, joint_q: np.ndarray,
                        joint_v: np.ndarray, q_lower: np.ndarray, q_upper: np.ndarray,
                        max_acceleration: float, T: float, lower: np.ndarray,
                        upper: np.ndarray) -> None:
    """For each joint, upper = min(max, 2 (q_upper - q - v T) / T^2), lower likewise
    (max(-max, ...)), lower no more than upper (past a limit: decelerate as hard as
    allowed); the floating base's entries of lower[:nv], upper[:nv] at -+INFINITY."""
    nv = len(v)
    lower[:nv] = -INFINITY
    upper[:nv] = INFINITY
    for i in range(len(joint_q)):
        qi, vi = q[joint_q[i]], v[joint_v[i]]
        up = min(max_acceleration, 2.0 * (q_upper[i] - qi - vi * T) / T**2)
        lo = max(-max_acceleration, 2.0 * (q_lower[i] - qi - vi * T) / T**2)
        lower[joint_v[i]], upper[joint_v[i]] = min(lo, up), up
