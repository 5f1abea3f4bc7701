"""Tasks of the whole-body QP.

Each task asks `J vdot + Jdot v` to equal a desired acceleration
`a* = a_ref + kd (v_ref - v) + kp e`, with `e` the reference minus the current value: its
rows `J x - (a* - Jdot v)`, with a weight per row, over the generalized accelerations, or
over the contact forces for the CoM task (see `ComTask`). The QP's cost is the weighted
least squares of all the tasks' rows: each task adds its rows' `J' W J` and `-J' W target`
to the cost's `(H, c)` (`add_cost`, through `add_weighted_rows`).
"""

from typing import Protocol

import numpy as np
from numba import njit
from pydrake.multibody.tree import Frame

from drake_carry.control.config import TaskGains
from drake_carry.control.model import RobotModel
from drake_carry.geometry import GRAVITY, rotation_error

GRAVITY_W = np.array([0.0, 0.0, -GRAVITY])  # m/s^2, world frame


class Task(Protocol):
    """A term of the QP's cost: its weighted rows at the model's current state."""

    def add_cost(self, model: RobotModel, H: np.ndarray, c: np.ndarray) -> None:
        """Add its rows to (H, c), over the QP's x = [vdot (nv); f] (its size from c)."""


@njit(cache=True)
def add_weighted_rows(H: np.ndarray, c: np.ndarray, J: np.ndarray, target: np.ndarray,
                      weights: np.ndarray) -> None:
    """H += J' W J and c -= J' W target, W = diag(weights): the rows J x - target in the
    cost `0.5 x' H x + c' x = sum_rows w |J x - target|^2` (the factor 2 folded in), row by
    row over the nonzero entries of J (a frame's Jacobian is zero on the joints that do not
    move it)."""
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


@njit(cache=True)
def pd_target(a_ref: np.ndarray, velocity_error: np.ndarray, error: np.ndarray, kp: float,
              kd: float, bias: np.ndarray) -> np.ndarray:
    """Every task's rows' target a* - bias, a* = a_ref + kd velocity_error + kp error."""
    target = np.empty(len(a_ref))
    for i in range(len(a_ref)):
        target[i] = a_ref[i] + kd * velocity_error[i] + kp * error[i] - bias[i]
    return target


class ComTask:
    """Centre-of-mass position, velocity and acceleration in world.

    Newton's law for the whole robot gives the CoM acceleration exactly and linearly in
    the contact forces, `a_com = (S f + f_ext) / m + g` with S summing the corner forces,
    so the task is posed on the forces (Drake's CoM bias acceleration costs about 0.3 ms).
    """

    def __init__(self, gains: TaskGains, mass: float):
        self.gains, self.mass = gains, mass
        self.reference = np.zeros(9)
        self.external_force = np.zeros(3)

    def set_reference(self, pva: np.ndarray) -> None:
        """[p (3), v (3), a (3)] of the CoM in world."""
        self.reference = np.asarray(pva, dtype=float)

    def target(self, model: RobotModel) -> np.ndarray:
        """The rows' target a* - g - f_ext / m, for S f (m/s^2)."""
        p, v = model.com()
        return com_target(self.reference, p, v, self.gains.kp, self.gains.kd,
                          self.external_force, self.mass)

    def add_cost(self, model: RobotModel, H: np.ndarray, c: np.ndarray) -> None:
        """Its rows over the forces: x[nv:] of the QP's x = [vdot; f] (H, c over x)."""
        add_com_rows(H, c, model.nv, self.target(model), self.gains.weight, self.mass)


@njit(cache=True)
def com_target(reference: np.ndarray, p: np.ndarray, v: np.ndarray, kp: float, kd: float,
               external_force: np.ndarray, mass: float) -> np.ndarray:
    """a* - g - f_ext / m with a* = a_ref + kd (v_ref - v) + kp (p_ref - p), the reference
    [p v a] (9) and the CoM at p (m), v (m/s)."""
    return pd_target(reference[6:], reference[3:6] - v, reference[:3] - p, kp, kd,
                     GRAVITY_W + external_force / mass)


@njit(cache=True)
def add_com_rows(H: np.ndarray, c: np.ndarray, nv: int, target: np.ndarray, weight: float,
                 mass: float) -> None:
    """The rows S f = target, S = [I I ... I] / m summing the corner forces f = x[nv:], with
    weight w: H_ff += w S' S and c_f -= w S' target."""
    share = 1.0 / mass
    w_share, corners = weight * share, (len(c) - nv) // 3
    for axis in range(3):
        for a in range(corners):
            i = nv + 3 * a + axis
            c[i] -= w_share * target[axis]
            for b in range(corners):
                H[i, nv + 3 * b + axis] += w_share * share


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


@njit(cache=True)
def add_frame_tasks(H: np.ndarray, c: np.ndarray, R: np.ndarray, p: np.ndarray,
                    J: np.ndarray, bias: np.ndarray, v: np.ndarray, frame_rows: np.ndarray,
                    active: np.ndarray, rows: np.ndarray, kp: np.ndarray, kd: np.ndarray,
                    weights: np.ndarray, R_ref: np.ndarray, p_ref: np.ndarray,
                    V_ref: np.ndarray, A_ref: np.ndarray) -> int:
    """Every active task i's rows J_f[:rows_i] vdot = target_i (`frame_task_target`) into
    (H, c) over vdot, f = frame_rows[i] indexing the frames' R, p, J, bias, and -1; or,
    if an active task has no frame row yet (-1), nothing added and that task's index."""
    for i in range(len(active)):
        if active[i] and frame_rows[i] < 0:
            return i
    for i in range(len(active)):
        if active[i]:
            f, m = frame_rows[i], rows[i]
            target = frame_task_target(J[f], bias[f], R[f], p[f], v, R_ref[i], p_ref[i],
                                       V_ref[i], A_ref[i], kp[i], kd[i], m)
            add_weighted_rows(H, c, J[f, :m], target, weights[i, :m])
    return -1


class FrameTasks:
    """Pose (6 rows) or orientation (3 rows) tasks of frames in world, rows ordered
    [rotation; translation]; task i is row i of stacked references (R_WF `rotation`, p_WF
    `position`, spatial velocity and acceleration [w; v] in world, set by their user) and
    gains, and only the `active` ones enter the cost, in one compiled call."""

    def __init__(self, frames: list[Frame], gains: list[TaskGains],
                 orientation_only: list[bool]):
        count = len(frames)
        self.frames = frames
        self.rows = np.array([3 if only else 6 for only in orientation_only])
        self.kp = np.array([g.kp for g in gains], float)
        self.kd = np.array([g.kd for g in gains], float)
        self.weights = np.array([[g.weight] * 6 for g in gains], float)
        for i, g in enumerate(gains):
            if g.rotation_weight is not None:
                self.weights[i, :3] = g.rotation_weight  # rows are [rotation; translation]
        self.rotation = np.tile(np.eye(3), (count, 1, 1))
        self.position, self.velocity = np.zeros((count, 3)), np.zeros((count, 6))
        self.acceleration = np.zeros((count, 6))
        self.active = np.zeros(count, dtype=bool)
        # The frames' rows in the model's buffers, asked for when their task is first on
        # (the model computes the kinematics of those frames only).
        self._frame_rows = np.full(count, -1)

    def add_cost(self, model: RobotModel, H: np.ndarray, c: np.ndarray) -> None:
        """The active tasks' rows over vdot, x[:nv] of the QP's x (H, c over x)."""
        missing = 0
        while missing >= 0:  # until every active task's frame has its row in the model
            missing = add_frame_tasks(H, c, *model.frame_buffers(), model.v, self._frame_rows,
                                      self.active, self.rows, self.kp, self.kd, self.weights,
                                      self.rotation, self.position, self.velocity,
                                      self.acceleration)
            if missing >= 0:  # a task on for the first time
                self._frame_rows[missing] = model.frame_row(self.frames[missing])


class PostureTask:
    """Joint positions (all one-dof joints) towards a reference posture."""

    def __init__(self, model: RobotModel, q_reference: np.ndarray, gains: TaskGains):
        self.gains = gains
        self.joint_q, self.joint_v = model.joint_q, model.joint_v
        self.set_reference(q_reference)

    def set_reference(self, q_reference: np.ndarray) -> None:
        """A full configuration (nq,) whose one-dof joint positions are tracked."""
        self.q_reference = np.asarray(q_reference, float)

    def add_cost(self, model: RobotModel, H: np.ndarray, c: np.ndarray) -> None:
        """Its rows over vdot, x[:nv] of the QP's x (H, c over x)."""
        g = self.gains
        add_posture_rows(H, c, model.q, model.v, self.joint_q, self.joint_v, self.q_reference,
                         g.kp, g.kd, g.weight)


@njit(cache=True)
def add_posture_rows(H: np.ndarray, c: np.ndarray, q: np.ndarray, v: np.ndarray,
                     joint_q: np.ndarray, joint_v: np.ndarray, q_reference: np.ndarray,
                     kp: float, kd: float, weight: float) -> None:
    """Each one-dof joint's row vdot_j = kp (q_ref - q)_j - kd v_j (a joint coordinate has
    no bias), with weight w: H[j, j] += w and c[j] -= w target_j."""
    zero = np.zeros(len(joint_v))
    target = pd_target(zero, -v[joint_v], q_reference[joint_q] - q[joint_q], kp, kd, zero)
    for i in range(len(joint_v)):
        j = joint_v[i]
        c[j] -= weight * target[i]
        H[j, j] += weight
