"""Rigid unilateral foot contacts: four corner forces per sole with friction pyramids.

Forces are expressed in world on a flat floor (normal +z); keeping every corner's
normal force non-negative keeps the centre of pressure inside the sole rectangle.
"""

import numpy as np
from numba import njit
from pydrake.multibody.tree import Frame

from drake_carry.control.model import RobotModel


@njit(cache=True)
def corner_jacobian(J: np.ndarray, R: np.ndarray, corners: np.ndarray, out: np.ndarray) -> None:
    """Into `out` (3 n, nv): the Jacobians of the points at `corners` (n, 3; sole frame) of
    a sole at rotation R (world) with spatial Jacobian J (6, nv), rows [w; v]:
    v_corner = v + w x r, so J_corner = J_v - [r]x J_w with r = R c in world."""
    n, nv = corners.shape[0], J.shape[1]
    r = np.empty(3)
    for i in range(n):
        for a in range(3):
            r[a] = R[a, 0] * corners[i, 0] + R[a, 1] * corners[i, 1] + R[a, 2] * corners[i, 2]
        for k in range(nv):
            w0, w1, w2 = J[0, k], J[1, k], J[2, k]
            out[3 * i, k] = J[3, k] + w1 * r[2] - w2 * r[1]
            out[3 * i + 1, k] = J[4, k] + w2 * r[0] - w0 * r[2]
            out[3 * i + 2, k] = J[5, k] + w0 * r[1] - w1 * r[0]


@njit(cache=True)
def sole_acceleration_rows(J: np.ndarray, bias: np.ndarray, v: np.ndarray, damping: float,
                           A: np.ndarray, lower: np.ndarray, upper: np.ndarray, row: int,
                           bound: int) -> None:
    """A[row : row + 6, :nv] = J and lower = upper = b from `bound` on: the sole's spatial
    acceleration J vdot + Jdot v = -damping J v (its velocity damped to zero)."""
    nv = J.shape[1]
    for i in range(6):
        velocity = 0.0
        for k in range(nv):
            A[row + i, k] = J[i, k]
            velocity += J[i, k] * v[k]
        lower[bound + i] = upper[bound + i] = -bias[i] - damping * velocity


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

    def update(self, model: RobotModel, corner_rows: np.ndarray) -> None:
        """The sole's spatial Jacobian and bias, and its corners' point Jacobians (12, nv),
        written into `corner_rows` (kept as `corner_jacobian`)."""
        R, _, self.J, self.bias = model.frame_kinematics(self.frame)
        corner_jacobian(self.J, R, self.corners, corner_rows)
        self.corner_jacobian = corner_rows

    def write_acceleration_rows(self, model: RobotModel, A: np.ndarray, lower: np.ndarray,
                                upper: np.ndarray, row: int, bound: int) -> None:
        """A vdot = b at A's rows `row` to `row + 6` (bounds from index `bound`): the sole's
        spatial acceleration damps its velocity to zero (after `update`)."""
        sole_acceleration_rows(self.J, self.bias, model.v, self.damping, A, lower, upper, row,
                               bound)

    def centre_of_pressure(self, forces: np.ndarray, model: RobotModel) -> np.ndarray:
        """CoP (x, y) in world of corner forces (4, 3) on the floor."""
        R, p, _, _ = model.frame_kinematics(self.frame)
        r = self.corners @ R.T
        return p[:2] + (forces[:, 2] @ r[:, :2]) / forces[:, 2].sum()
