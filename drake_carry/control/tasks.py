"""Tasks of the whole-body QP.

Each task asks `J vdot + Jdot v` to equal a desired acceleration
`a* = a_ref + kd (v_ref - v) + kp e`: its `Residual` rows `J x - (a* - Jdot v)`, with a
weight per row, over the generalized accelerations, or over the contact forces for the
CoM task (see `ComTask`). The QP's cost is the weighted least squares of all the tasks'
rows at once (`least_squares`).
"""

import dataclasses

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.tree import Frame

from drake_carry.control.config import TaskGains
from drake_carry.control.model import RobotModel
from drake_carry.geometry import GRAVITY, rotation_error

GRAVITY_W = np.array([0.0, 0.0, -GRAVITY])  # m/s^2, world frame


@dataclasses.dataclass(frozen=True)
class Residual:
    """Rows `J x - target` of a task, weighted by `weights` (one per row) in the cost."""

    J: np.ndarray  # (m, n)
    target: np.ndarray  # (m,)
    weights: np.ndarray  # (m,)
    over_forces: bool = False  # True: x is the stacked contact forces, not vdot


def least_squares(residuals: list[Residual]) -> tuple[np.ndarray, np.ndarray]:
    """(H, c) of `0.5 x' H x + c' x = sum_rows w |J x - target|^2` (the factor 2 folded
    in), from one product of the stacked rows: H = J' W J, c = -J' W target."""
    J = np.vstack([r.J for r in residuals])
    WJ = np.concatenate([r.weights for r in residuals])[:, None] * J
    return J.T @ WJ, -WJ.T @ np.concatenate([r.target for r in residuals])


class Task:
    """A task: error, Jacobian with bias, desired acceleration, residual rows."""

    def __init__(self, gains: TaskGains):
        self.gains = gains

    def compute_error(self, model: RobotModel) -> np.ndarray:
        """Reference minus current (position-level)."""
        raise NotImplementedError

    def compute_velocity_error(self, model: RobotModel) -> np.ndarray:
        """Reference minus current (velocity-level)."""
        raise NotImplementedError

    def compute_jacobian(self, model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
        """Task Jacobian J (m, nv) and bias acceleration Jdot v (m,)."""
        raise NotImplementedError

    def reference_acceleration(self) -> np.ndarray:
        """Feed-forward task acceleration."""
        raise NotImplementedError

    def desired_acceleration(self, model: RobotModel) -> np.ndarray:
        """a* = a_ref + kd (v_ref - v) + kp (x_ref - x)."""
        g = self.gains
        return (
            self.reference_acceleration()
            + g.kd * self.compute_velocity_error(model)
            + g.kp * self.compute_error(model)
        )

    def row_weights(self, rows: int) -> np.ndarray:
        """The cost weight of each of the task's `rows`."""
        return np.full(rows, self.gains.weight)

    def residual(self, model: RobotModel) -> Residual:
        """The task's rows at the model's state: J x - (a* - Jdot v)."""
        J, bias = self.compute_jacobian(model)
        target = self.desired_acceleration(model) - bias
        return Residual(J, target, self.row_weights(len(target)))


class ComTask(Task):
    """Centre-of-mass position, velocity and acceleration in world.

    Newton's law for the whole robot gives the CoM acceleration exactly and linearly in
    the contact forces, `a_com = (S f + f_ext) / m + g` with S summing the corner forces,
    so the task is posed on the forces (Drake's CoM bias acceleration costs about 0.3 ms).
    """

    def __init__(self, gains: TaskGains, mass: float, num_forces: int):
        super().__init__(gains)
        self.mass = mass
        self.S = np.tile(np.eye(3), num_forces // 3) / mass
        self.reference = np.zeros(9)
        self.external_force = np.zeros(3)
        self._p = self._v = None

    def set_reference(self, pva: np.ndarray) -> None:
        """[p (3), v (3), a (3)] of the CoM in world."""
        self.reference = np.asarray(pva, dtype=float)

    def compute_jacobian(self, model):
        """Map from contact forces to CoM acceleration, and the force-free CoM acceleration."""
        self._p, self._v = model.com()
        return self.S, GRAVITY_W + self.external_force / self.mass

    def compute_error(self, model):
        return self.reference[:3] - self._p

    def compute_velocity_error(self, model):
        return self.reference[3:6] - self._v

    def reference_acceleration(self):
        return self.reference[6:]

    def residual(self, model: RobotModel) -> Residual:
        return dataclasses.replace(super().residual(model), over_forces=True)


class FrameTask(Task):
    """Pose (6D) or orientation (3D) of a frame in world; rows ordered [rotation; translation]."""

    def __init__(self, frame: Frame, gains: TaskGains, orientation_only: bool = False):
        super().__init__(gains)
        self.frame = frame
        self.rows = slice(0, 3) if orientation_only else slice(0, 6)
        self.pose = RigidTransform()
        self.velocity = np.zeros(6)
        self.acceleration = np.zeros(6)
        self._X = self._J = self._bias = None

    def set_reference(self, pose: RigidTransform, velocity=None, acceleration=None) -> None:
        """X_WF reference and its spatial velocity/acceleration [w; v] in world."""
        self.pose = pose
        self.velocity = np.zeros(6) if velocity is None else np.asarray(velocity, float)
        self.acceleration = np.zeros(6) if acceleration is None else np.asarray(acceleration, float)

    def compute_jacobian(self, model):
        self._X = model.frame_pose(self.frame)
        J, bias = model.frame_jacobian(self.frame)
        self._J = J[self.rows]
        return self._J, bias[self.rows]

    def compute_error(self, model):
        error = np.concatenate(
            [rotation_error(self._X.rotation().matrix(), self.pose.rotation().matrix()),
             self.pose.translation() - self._X.translation()]
        )
        return error[self.rows]

    def compute_velocity_error(self, model):
        return self.velocity[self.rows] - self._J @ model.v

    def reference_acceleration(self):
        return self.acceleration[self.rows]

    def row_weights(self, rows: int) -> np.ndarray:
        """`gains.weight`, but `gains.rotation_weight` (when set) on the rotation rows."""
        weights = super().row_weights(rows)
        if self.gains.rotation_weight is not None:
            weights[:3] = self.gains.rotation_weight  # rows are [rotation; translation]
        return weights


class PostureTask(Task):
    """Joint positions (all one-dof joints) towards a reference posture."""

    def __init__(self, model: RobotModel, q_reference: np.ndarray, gains: TaskGains):
        super().__init__(gains)
        self.joint_q = model.joint_q
        self.set_reference(q_reference)
        self._J = np.zeros((len(model.joint_v), model.nv))
        self._J[np.arange(len(model.joint_v)), model.joint_v] = 1.0
        self._bias = np.zeros(len(model.joint_v))

    def set_reference(self, q_reference: np.ndarray) -> None:
        """A full configuration (nq,) whose one-dof joint positions are tracked."""
        self.q_reference = np.asarray(q_reference, float)[self.joint_q]

    def compute_jacobian(self, model):
        return self._J, self._bias

    def compute_error(self, model):
        return self.q_reference - model.q[model.joint_q]

    def compute_velocity_error(self, model):
        return -model.v[model.joint_v]

    def reference_acceleration(self):
        return self._bias
