"""Tasks of the whole-body QP.

Each task asks `J vdot + Jdot v` to equal a desired acceleration
`a* = a_ref + kd (v_ref - v) + kp e`, with `e` the reference minus the current value: its
`Residual` rows `J x - (a* - Jdot v)`, with a weight per row, over the generalized
accelerations, or over the contact forces for the CoM task (see `ComTask`). The QP's cost
is the weighted least squares of all the tasks' rows (`least_squares`).
"""

from typing import NamedTuple

import numpy as np
from numba import njit
from pydrake.multibody.tree import Frame

from drake_carry.control.config import TaskGains
from drake_carry.control.model import RobotModel
from drake_carry.geometry import GRAVITY, rotation_error

GRAVITY_W = np.array([0.0, 0.0, -GRAVITY])  # m/s^2, world frame


class Residual(NamedTuple):
    """Rows `J x - target` of a task, weighted by `weights` (one per row) in the cost."""

    J: np.ndarray  # (m, n)
    target: np.ndarray  # (m,)
    weights: np.ndarray  # (m,)
    over_forces: bool = False  # True: x is the stacked contact forces, not vdot


def least_squares(residuals: list[Residual], n: int) -> tuple[np.ndarray, np.ndarray]:
    """(H, c) (n x n, n) of `0.5 x' H x + c' x = sum_rows w |J x - target|^2` (the factor
    2 folded in): H = sum J' W J, c = -sum J' W target over the residuals' rows."""
    H, c = np.zeros((n, n)), np.zeros(n)
    for r in residuals:
        add_weighted_rows(H, c, r.J, r.target, r.weights)
    return H, c


@njit(cache=True)
def add_weighted_rows(H: np.ndarray, c: np.ndarray, J: np.ndarray, target: np.ndarray,
                      weights: np.ndarray) -> None:
    """H += J' W J and c -= J' W target, W = diag(weights), row by row over the nonzero
    entries of J (a posture task's rows each have one)."""
    n = J.shape[1]
    nonzero = np.empty(n, dtype=np.int64)
    for row in range(J.shape[0]):
        count = 0
        for k in range(n):
            if J[row, k] != 0.0:
                nonzero[count] = k
                count += 1
        w = weights[row]
        for a in range(count):
            i = nonzero[a]
            wJ = w * J[row, i]
            c[i] -= wJ * target[row]
            for b in range(count):
                j = nonzero[b]
                H[i, j] += wJ * J[row, j]


class Task:
    """A task of the QP's cost: its weighted rows at the model's current state."""

    def __init__(self, gains: TaskGains):
        self.gains = gains

    def residual(self, model: RobotModel) -> Residual:
        """The task's rows at the model's state: J x - (a* - Jdot v)."""
        raise NotImplementedError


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
        self.weights = np.full(3, gains.weight)
        self.reference = np.zeros(9)
        self.external_force = np.zeros(3)

    def set_reference(self, pva: np.ndarray) -> None:
        """[p (3), v (3), a (3)] of the CoM in world."""
        self.reference = np.asarray(pva, dtype=float)

    def residual(self, model: RobotModel) -> Residual:
        """Rows over the contact forces: S f = a* - g - f_ext / m."""
        p, v = model.com()
        r, g = self.reference, self.gains
        target = pd_target(r[6:], r[3:6] - v, r[:3] - p, g.kp, g.kd,
                           GRAVITY_W + self.external_force / self.mass)
        return Residual(self.S, target, self.weights, over_forces=True)


@njit(cache=True)
def pd_target(a_ref: np.ndarray, velocity_error: np.ndarray, error: np.ndarray, kp: float,
              kd: float, bias: np.ndarray) -> np.ndarray:
    """Every task's rows' target a* - bias, a* = a_ref + kd velocity_error + kp error."""
    target = np.empty(len(a_ref))
    for i in range(len(a_ref)):
        target[i] = a_ref[i] + kd * velocity_error[i] + kp * error[i] - bias[i]
    return target


@njit(cache=True)
def frame_task_target(J: np.ndarray, bias: np.ndarray, R: np.ndarray, p: np.ndarray,
                      v: np.ndarray, R_ref: np.ndarray, p_ref: np.ndarray, V_ref: np.ndarray,
                      A_ref: np.ndarray, kp: float, kd: float, rows: int) -> np.ndarray:
    """The first `rows` of `a* - Jdot v` for a frame at (R, p) (world) with Jacobian J (6,
    nv) and bias Jdot v, rows [w; v]: a* = A_ref + kd (V_ref - J v) + kp e, with e the
    rotation vector from R to R_ref (`geometry.rotation_error`) above p_ref - p."""
    e = np.empty(6)
    e[:3] = rotation_error(R, R_ref)
    e[3:] = p_ref - p
    velocity_error = np.empty(rows)
    for i in range(rows):
        velocity = 0.0
        for k in range(J.shape[1]):
            velocity += J[i, k] * v[k]
        velocity_error[i] = V_ref[i] - velocity
    return pd_target(A_ref[:rows], velocity_error, e[:rows], kp, kd, bias[:rows])


class FrameTask(Task):
    """Pose (6D) or orientation (3D) of a frame in world; rows ordered [rotation; translation]."""

    def __init__(self, frame: Frame, gains: TaskGains, orientation_only: bool = False):
        super().__init__(gains)
        self.frame = frame
        self.rows = 3 if orientation_only else 6
        self.weights = np.full(self.rows, gains.weight)
        if gains.rotation_weight is not None:
            self.weights[:3] = gains.rotation_weight  # rows are [rotation; translation]
        self.set_reference(np.eye(3), np.zeros(3))

    def set_reference(self, rotation: np.ndarray, position: np.ndarray,
                      velocity: np.ndarray | None = None,
                      acceleration: np.ndarray | None = None) -> None:
        """R_WF (3x3) and p_WF (m) reference, and its spatial velocity/acceleration [w; v]
        in world (zero when not given)."""
        self.rotation = np.asarray(rotation, float)
        self.position = np.asarray(position, float)
        self.velocity = np.zeros(6) if velocity is None else np.asarray(velocity, float)
        self.acceleration = np.zeros(6) if acceleration is None else np.asarray(acceleration, float)

    def residual(self, model: RobotModel) -> Residual:
        R, p, J, bias = model.frame_kinematics(self.frame)
        g = self.gains
        target = frame_task_target(J, bias, R, p, model.v, self.rotation, self.position,
                                   self.velocity, self.acceleration, g.kp, g.kd, self.rows)
        return Residual(J[: self.rows], target, self.weights)


class PostureTask(Task):
    """Joint positions (all one-dof joints) towards a reference posture."""

    def __init__(self, model: RobotModel, q_reference: np.ndarray, gains: TaskGains):
        super().__init__(gains)
        self.joint_q, self.joint_v = model.joint_q, model.joint_v
        self.set_reference(q_reference)
        self.J = np.zeros((len(model.joint_v), model.nv))
        self.J[np.arange(len(model.joint_v)), model.joint_v] = 1.0
        self.weights = np.full(len(model.joint_v), gains.weight)
        self._zero = np.zeros(len(model.joint_v))  # no feed-forward, no bias

    def set_reference(self, q_reference: np.ndarray) -> None:
        """A full configuration (nq,) whose one-dof joint positions are tracked."""
        self.q_reference = np.asarray(q_reference, float)[self.joint_q]

    def residual(self, model: RobotModel) -> Residual:
        """Rows vdot_joints = kp (q_ref - q) - kd v (the bias of a joint coordinate is 0)."""
        g = self.gains
        target = pd_target(self._zero, -model.v[self.joint_v],
                           self.q_reference - model.q[self.joint_q], g.kp, g.kd, self._zero)
        return Residual(self.J, target, self.weights)
