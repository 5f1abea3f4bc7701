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
        Bt = model.B.T
        A = np.hstack([Bt @ model.M, -Bt @ contact_map])
        offset = Bt @ h
        return A, -self.effort - offset, self.effort - offset


class JointAccelerationLimit:
    """|vdot_j| <= max for the one-dof joints; the floating base is free."""

    def __init__(self, model: RobotModel, max_acceleration: float):
        self.upper = np.full(model.nv, INFINITY)
        self.upper[model.joint_v] = max_acceleration

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) simple bounds on vdot."""
        return -self.upper, self.upper
