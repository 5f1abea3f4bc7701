"""Limits of the whole-body QP: actuator torques and joint accelerations."""

import numpy as np

from drake_carry.control.model import RobotModel

INFINITY = 1e20  # daqp treats bounds beyond 1e30 as absent; keep far from any real value


class TorqueLimit:
    """|u| <= effort with u = B^T (M vdot + h - J_c^T f), as rows over x = [vdot; f]."""

    def __init__(self, effort: np.ndarray):
        self.effort = np.asarray(effort, float)

    def constraint(self, model: RobotModel, contact_map: np.ndarray, h: np.ndarray):
        """(A, lower, upper) with lower <= A [vdot; f] <= upper; `h` as in `M vdot + h`."""
        rows = model.actuator_rows  # B^T
        A = np.hstack([model.M[rows], -contact_map[rows]])
        offset = h[rows]
        return A, -self.effort - offset, self.effort - offset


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
        self.nv = model.nv

    def bounds(self, model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) simple bounds on vdot at the model's current state."""
        q, v, T = model.q[self.joint_q], model.v[self.joint_v], self.horizon
        upper = np.minimum(self.max_acceleration, 2 * (self.q_upper - q - v * T) / T**2)
        lower = np.maximum(-self.max_acceleration, 2 * (self.q_lower - q - v * T) / T**2)
        lower = np.minimum(lower, upper)  # past a limit: decelerate as hard as allowed
        lo, up = np.full(self.nv, -INFINITY), np.full(self.nv, INFINITY)
        lo[self.joint_v], up[self.joint_v] = lower, upper
        return lo, up
