"""Rigid unilateral foot contacts: four corner forces per sole with friction pyramids.

Forces are expressed in world on a flat floor (normal +z); keeping every corner's
normal force non-negative keeps the centre of pressure inside the sole rectangle.
"""

import numpy as np
from pydrake.multibody.tree import Frame

from drake_carry.control.model import RobotModel


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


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
        self._corner_skews = np.vstack([_skew(c) for c in self.corners])  # (12, 3), sole frame
        self.J = self.bias = self.corner_jacobian = None

    def update(self, model: RobotModel) -> None:
        """Sole spatial Jacobian and bias, and the stacked corner point Jacobians (12, nv)."""
        self.J, self.bias = model.frame_jacobian(self.frame)
        R = model.frame_pose(self.frame).rotation().matrix()
        # v_corner = v + w x r = v - [r]x w with r = R c in world, and [R c]x = R [c]x R^T.
        rotated = R @ (self._corner_skews @ (R.T @ self.J[:3])).reshape(4, 3, -1)
        self.corner_jacobian = (self.J[3:] - rotated).reshape(12, -1)

    def acceleration_constraint(self, model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
        """(A, b) with A vdot = b: the sole's spatial acceleration damps its velocity to zero."""
        return self.J, -self.bias - self.damping * (self.J @ model.v)

    def generalized_force_matrix(self) -> np.ndarray:
        """(nv, 12) map from corner forces to generalized forces, J_c^T."""
        return self.corner_jacobian.T

    def wrench(self, forces: np.ndarray, model: RobotModel) -> np.ndarray:
        """Net [torque; force] (6,) at the sole frame origin, world, of corner forces (4, 3)."""
        R = model.frame_pose(self.frame).rotation().matrix()
        r = self.corners @ R.T
        return np.concatenate([np.cross(r, forces).sum(axis=0), forces.sum(axis=0)])

    def centre_of_pressure(self, forces: np.ndarray, model: RobotModel) -> np.ndarray:
        """CoP (x, y) in world of corner forces (4, 3) on the floor."""
        p = model.frame_pose(self.frame).translation()
        r = self.corners @ model.frame_pose(self.frame).rotation().matrix().T
        return p[:2] + (forces[:, 2] @ r[:, :2]) / forces[:, 2].sum()
