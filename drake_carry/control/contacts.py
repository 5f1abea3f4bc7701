"""Rigid unilateral foot contacts: four corner forces per sole with friction pyramids.

Forces are expressed in world on a flat floor (normal +z); keeping every corner's
normal force non-negative keeps the centre of pressure inside the sole rectangle.
"""

import numpy as np
from numba import njit
from pydrake.multibody.tree import Frame

from drake_carry.control.model import RobotModel


@njit(cache=True)
def corner_jacobian(J: np.ndarray, R: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """(3 n, nv) Jacobians of the points at `corners` (n, 3; sole frame) of a sole at
    rotation R (world) with spatial Jacobian J (6, nv), rows [w; v]:
    v_corner = v + w x r, so J_corner = J_v - [r]x J_w with r = R c in world."""
    n, nv = corners.shape[0], J.shape[1]
    out = np.empty((3 * n, nv))
    r = np.empty(3)
    for i in range(n):
        for a in range(3):
            r[a] = R[a, 0] * corners[i, 0] + R[a, 1] * corners[i, 1] + R[a, 2] * corners[i, 2]
        for k in range(nv):
            w0, w1, w2 = J[0, k], J[1, k], J[2, k]
            out[3 * i, k] = J[3, k] + w1 * r[2] - w2 * r[1]
            out[3 * i + 1, k] = J[4, k] + w2 * r[0] - w0 * r[2]
            out[3 * i + 2, k] = J[5, k] + w0 * r[1] - w1 * r[0]
    return out


class FootContact:
    """One sole in contact: corner forces f (4 x 3, world) acting at the corners."""

    num_forces = 12

    def __init__(self, frame: Frame, corners: np.ndarray, friction: float, damping: float):
        self.frame = frame
        self.corners = np.asarray(corners, float)
        self.damping = damping
        # |f_t| <= mu f_z per tangential axis: 4 rows per corner, A_f f <= 0.
        rows = np.array([[1, 0, -friction], [-1, 0, -friction], [0, 1, -friction],
                         [0, -1, -friction]])
        self.friction_matrix = np.kron(np.eye(4), rows)
        self.J = self.bias = self.corner_jacobian = None

    def update(self, model: RobotModel) -> None:
        """Sole spatial Jacobian and bias, and the stacked corner point Jacobians (12, nv)."""
        R, _, self.J, self.bias = model.frame_kinematics(self.frame)
        self.corner_jacobian = corner_jacobian(self.J, R, self.corners)

    def acceleration_constraint(self, model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
        """(A, b) with A vdot = b: the sole's spatial acceleration damps its velocity to zero."""
        return self.J, -self.bias - self.damping * (self.J @ model.v)

    def generalized_force_matrix(self) -> np.ndarray:
        """(nv, 12) map from corner forces to generalized forces, J_c^T."""
        return self.corner_jacobian.T

    def centre_of_pressure(self, forces: np.ndarray, model: RobotModel) -> np.ndarray:
        """CoP (x, y) in world of corner forces (4, 3) on the floor."""
        p = model.frame_pose(self.frame).translation()
        r = self.corners @ model.frame_pose(self.frame).rotation().matrix().T
        return p[:2] + (forces[:, 2] @ r[:, :2]) / forces[:, 2].sum()
