"""One weighted inverse-dynamics QP per control tick, solved with daqp.

Decision variables x = [vdot (nv); f of each stance foot (12 each)] (corner forces,
world; a swing foot's are zero and not variables), torques eliminated:
  minimise   sum_tasks w |J vdot + Jdot v - a*|^2 + regularisation
  subject to floating-base rows of  M vdot + h = J_c^T f + tau_ext   (6 equalities)
             stance sole spatial acceleration = -kd V_sole            (6 per stance foot)
             friction pyramids and f_z >= f_min on stance corners
             |B^T (M vdot + h - J_c^T f - tau_ext)| <= effort
             |vdot_joint| <= max, and no joint overshoots its position limits
If no x meets them all (e.g. a joint at its limit asks to be stopped harder than the
torque limits allow), the QP is solved again without the position limits' bounds
(|vdot_joint| <= max only): the plant's own joint limits stop that joint, where keeping
the last torques would not (`QpSolution.relaxed`).
The tasks' rows are stacked into one weighted least squares (each task's `add_cost`); the
constraint rows that depend on the state are rewritten each tick into buffers kept per
set of stance feet (`_Layout`, with the friction rows), by compiled loops (numba) where
numpy's slicing cost more than the arithmetic.
"""

import dataclasses
import math
from typing import NamedTuple

import daqp
import numpy as np
from numba import njit

from drake_carry.control.contacts import FootContact
from drake_carry.control.limits import INFINITY, JointAccelerationLimit
from drake_carry.control.model import RobotModel
from drake_carry.control.tasks import Task

_EQUALITY = 5  # daqp sense flag of an equality row
_INFEASIBLE = -1  # daqp exit flag


class QpSolution(NamedTuple):
    """Result of one tick; on failure `torques` is None."""

    ok: bool
    torques: np.ndarray | None
    vdot: np.ndarray
    forces: np.ndarray  # (contacts, 4, 3) corner forces in world
    exitflag: int
    relaxed: bool = False  # solved without the joints' position-limit bounds

    @classmethod
    def failure(cls, nv: int, num_contacts: int, exitflag: int = 0) -> "QpSolution":
        """A flagged non-solution (no torques, zero accelerations and forces)."""
        return cls(False, None, np.zeros(nv), np.zeros((num_contacts, 4, 3)), exitflag)


class WholeBodyQP:
    """The QP's layout and settings, fixed at construction; `solve` fills it for one tick.

    Only the stance feet's forces are variables: x = [vdot; f of each stance foot]."""

    def __init__(
        self,
        model: RobotModel,
        contacts: list[FootContact],
        effort: np.ndarray,
        acceleration_limit: JointAccelerationLimit,
        min_normal_force: float,
        regularization: float,
        force_regularization: float,
    ):
        self.model, self.contacts = model, contacts
        self.effort, self.acceleration_limit = np.asarray(effort, float), acceleration_limit
        self.min_normal_force = min_normal_force
        self.regularization, self.force_regularization = regularization, force_regularization
        self.nv = model.nv
        self._layouts: dict[tuple[bool, ...], _Layout] = {}  # by the feet in contact

    def _layout(self, in_contact: tuple[bool, ...]) -> "_Layout":
        """What does not change with the state for the feet `in_contact` (kept)."""
        layout = self._layouts.get(in_contact)
        if layout is None:
            stance = tuple(k for k, active in enumerate(in_contact) if active)
            nv, size = self.nv, FootContact.num_forces
            nf = size * len(stance)
            n = nv + nf
            friction = [self.contacts[k].friction_matrix for k in stance]
            n_friction = sum(len(f) for f in friction)
            first_torque = 6 + 6 * len(stance) + n_friction
            A = np.zeros((first_torque + len(self.model.actuator_rows), n))
            row = 6 + 6 * len(stance)
            for j, matrix in enumerate(friction):
                A[row : row + len(matrix), nv + size * j : nv + size * (j + 1)] = matrix
                row += len(matrix)
            lower = np.full(n + len(A), -INFINITY)
            upper = np.full(n + len(A), INFINITY)
            lower[nv + 2 : n : 3] = self.min_normal_force  # stance corners' normal forces
            upper[n + first_torque - n_friction : n + first_torque] = 0.0  # A_f f <= 0
            sense = np.zeros(n + len(A), dtype=np.int32)
            sense[n : n + 6 + 6 * len(stance)] = _EQUALITY
            layout = self._layouts[in_contact] = _Layout(
                stance=stance,
                force_columns=np.array([size * k + i for k in stance for i in range(size)], int),
                regularization=np.concatenate(
                    [np.full(nv, self.regularization), np.full(nf, self.force_regularization)]),
                A=A, lower=lower, upper=upper, sense=sense, first_torque_row=first_torque,
                corner_rows=np.zeros((nf, nv)))
        return layout

    def solve(
        self,
        tasks: list[Task],
        in_contact: tuple[bool, ...],
        external_force: np.ndarray | None = None,
    ) -> QpSolution:
        """Solve for the model's current state (call `model.update` and set task references first).

        `external_force` (nv) is a known generalized force on the robot, e.g. J^T of a hand wrench.
        """
        m, nv = self.model, self.nv
        layout = self._layout(tuple(in_contact))
        stance = layout.stance
        nf = len(layout.force_columns)
        n = nv + nf
        H, c = np.zeros((n, n)), np.zeros(n)
        for task in tasks:
            task.add_cost(m, H, c)
        H.flat[:: n + 1] += layout.regularization  # its diagonal
        h = m.h if external_force is None else m.h - external_force
        A, lower, upper = layout.A, layout.lower, layout.upper
        size = FootContact.num_forces
        for j, k in enumerate(stance):  # each stance sole's acceleration: A vdot = b
            self.contacts[k].update(m, layout.corner_rows[size * j : size * (j + 1)])
            self.contacts[k].write_acceleration_rows(m, A, lower, upper, 6 + 6 * j,
                                                     n + 6 + 6 * j)
        self.acceleration_limit.bounds(m, lower, upper)
        fill_dynamics_rows(A, lower, upper, m.M, h, layout.corner_rows, m.unactuated,
                           m.actuator_rows, self.effort, layout.first_torque_row)
        x, _, exitflag, _ = daqp.solve(H, c, A, upper, lower, layout.sense)
        relaxed = exitflag == _INFEASIBLE
        if relaxed:
            self.acceleration_limit.max_bounds(lower, upper)
            x, _, exitflag, _ = daqp.solve(H, c, A, upper, lower, layout.sense)
        ok = exitflag > 0 and math.isfinite(x.sum())  # no NaN or infinity in x
        forces = np.zeros(size * len(self.contacts))
        forces[layout.force_columns] = x[nv:]
        vdot = x[:nv]
        torques = actuated_torques(m.M, h, layout.corner_rows, x, m.actuator_rows) if ok else None
        return QpSolution(ok, torques, vdot, forces.reshape(len(self.contacts), 4, 3),
                          int(exitflag), relaxed)


@njit(cache=True)
def actuated_torques(M: np.ndarray, h: np.ndarray, corner_rows: np.ndarray, x: np.ndarray,
                     actuated: np.ndarray) -> np.ndarray:
    """The actuated joints' torques (M vdot + h - J_c^T f)[actuated] at x = [vdot; f], J_c
    the corners' Jacobians (nf, nv)."""
    nv, nf = M.shape[0], corner_rows.shape[0]
    torques = np.empty(len(actuated))
    for i in range(len(actuated)):
        j = actuated[i]
        total = h[j]
        for k in range(nv):
            total += M[j, k] * x[k]
        for k in range(nf):
            total -= corner_rows[k, j] * x[nv + k]
        torques[i] = total
    return torques


@njit(cache=True)
def fill_dynamics_rows(A: np.ndarray, lower: np.ndarray, upper: np.ndarray, M: np.ndarray,
                       h: np.ndarray, corner_rows: np.ndarray, unactuated: np.ndarray,
                       actuated: np.ndarray, effort: np.ndarray, first_torque_row: int) -> None:
    """The rows of M vdot + h - J_c^T f over x = [vdot; f] into A (its first 6 rows, the
    floating base's, equal to 0: `lower` = `upper` = -h there; from `first_torque_row` on,
    the actuated joints', within +-effort), with their bounds (`lower`, `upper` index the
    simple bounds on x first, then A's rows)."""
    nv, nf = M.shape[0], corner_rows.shape[0]
    n = nv + nf
    for block, rows, first in ((0, unactuated, 0), (1, actuated, first_torque_row)):
        for i in range(len(rows)):
            j, row = rows[i], first + i
            for k in range(nv):
                A[row, k] = M[j, k]
            for k in range(nf):
                A[row, nv + k] = -corner_rows[k, j]
            if block == 0:
                lower[n + row] = upper[n + row] = -h[j]
            else:
                lower[n + row] = -effort[i] - h[j]
                upper[n + row] = effort[i] - h[j]


@dataclasses.dataclass(frozen=True)
class _Layout:
    """The parts of the QP fixed by which feet are in contact, and its buffers: the
    constraint matrix (friction rows fixed, the rest rewritten each tick), the bounds
    (simple bounds on x, then A's rows) and daqp's row senses."""

    stance: tuple[int, ...]  # the feet in contact
    force_columns: np.ndarray  # the stance feet's forces among all the contacts' forces
    regularization: np.ndarray  # (n,) the cost's diagonal
    A: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    sense: np.ndarray
    first_torque_row: int  # A's rows: base (6), stance soles (6 each), friction, torques
    corner_rows: np.ndarray  # (nf, nv) the stance corners' point Jacobians J_c
