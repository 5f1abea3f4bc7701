"""One weighted inverse-dynamics QP per control tick, solved with daqp.

Decision variables x = [vdot (nv); f of each stance foot (12 each)] (corner forces,
world; a swing foot's are zero and not variables), torques eliminated:
  minimise   sum_tasks w |J vdot + Jdot v - a*|^2 + regularisation
  subject to floating-base rows of  M vdot + h = J_c^T f + tau_ext   (6 equalities)
             stance sole spatial acceleration = -kd V_sole            (6 per stance foot)
             friction pyramids and f_z >= f_min on stance corners
             |B^T (M vdot + h - J_c^T f - tau_ext)| <= effort
             |vdot_joint| <= max, and no joint overshoots its position limits
The tasks' rows are stacked into one weighted least squares (`tasks.least_squares`); the
constraint rows are rebuilt from the model each tick (daqp refactorises anyway: the
Hessian changes with the state), those fixed by the stance feet kept (`_Layout`).
"""

import dataclasses

import daqp
import numpy as np

from drake_carry.control.contacts import FootContact
from drake_carry.control.limits import INFINITY, JointAccelerationLimit, TorqueLimit
from drake_carry.control.model import RobotModel
from drake_carry.control.tasks import Task, least_squares

_EQUALITY = 5  # daqp sense flag of an equality row


@dataclasses.dataclass(frozen=True)
class QpSolution:
    """Result of one tick; on failure `torques` is None."""

    ok: bool
    torques: np.ndarray | None
    vdot: np.ndarray
    forces: np.ndarray  # (contacts, 4, 3) corner forces in world
    exitflag: int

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
        torque_limit: TorqueLimit,
        acceleration_limit: JointAccelerationLimit,
        min_normal_force: float,
        regularization: float,
        force_regularization: float,
    ):
        self.model, self.contacts = model, contacts
        self.torque_limit, self.acceleration_limit = torque_limit, acceleration_limit
        self.min_normal_force = min_normal_force
        self.regularization, self.force_regularization = regularization, force_regularization
        self.nv = model.nv
        self._layouts: dict[tuple[int, ...], _Layout] = {}

    def _layout(self, stance: tuple[int, ...]) -> "_Layout":
        """What does not change with the state for the stance feet `stance` (kept)."""
        layout = self._layouts.get(stance)
        if layout is None:
            nv, size = self.nv, FootContact.num_forces
            nf = size * len(stance)
            friction = [self.contacts[k].friction_matrix for k in stance]
            friction_rows = np.zeros((sum(len(f) for f in friction), nv + nf))
            row = 0
            for j, matrix in enumerate(friction):
                friction_rows[row : row + len(matrix), nv + size * j : nv + size * (j + 1)] = matrix
                row += len(matrix)
            layout = self._layouts[stance] = _Layout(
                force_columns=np.array([size * k + i for k in stance for i in range(size)], int),
                regularization=np.diag(np.concatenate(
                    [np.full(nv, self.regularization), np.full(nf, self.force_regularization)])),
                friction_rows=friction_rows)
        return layout

    def solve(
        self,
        tasks: list[Task],
        in_contact: list[bool],
        external_force: np.ndarray | None = None,
    ) -> QpSolution:
        """Solve for the model's current state (call `model.update` and set task references first).

        `external_force` (nv) is a known generalized force on the robot, e.g. J^T of a hand wrench.
        """
        m, nv = self.model, self.nv
        stance = tuple(k for k, active in enumerate(in_contact) if active)
        layout = self._layout(stance)
        nf = len(layout.force_columns)
        H, c = layout.regularization.copy(), np.zeros(nv + nf)
        residuals = [task.residual(m) for task in tasks]
        on_forces = [dataclasses.replace(r, J=r.J[:, layout.force_columns])
                     for r in residuals if r.over_forces]
        for block, group in ((slice(0, nv), [r for r in residuals if not r.over_forces]),
                             (slice(nv, nv + nf), on_forces if nf else [])):
            if group:
                H_block, c_block = least_squares(group)
                H[block, block] += H_block
                c[block] += c_block
        h = m.h if external_force is None else m.h - external_force
        # Simple bounds on x: joint accelerations, stance corner forces.
        lower, upper = np.full(nv + nf, -INFINITY), np.full(nv + nf, INFINITY)
        lower[:nv], upper[:nv] = self.acceleration_limit.bounds(m)
        lower[nv + 2 :: 3] = self.min_normal_force
        for k in stance:
            self.contacts[k].update(m)
        # J_c^T: corner forces to generalized forces, (nv, nf).
        contact_map = (np.hstack([self.contacts[k].generalized_force_matrix() for k in stance])
                       if stance else np.zeros((nv, 0)))
        base = m.unactuated  # Newton-Euler of the floating base: no actuation
        equalities = [(np.hstack([m.M[base], -contact_map[base]]), -h[base])]
        for k in stance:  # each stance sole's acceleration
            J, b = self.contacts[k].acceleration_constraint(m)
            equalities.append((np.hstack([J, np.zeros((6, nf))]), b))
        A_tau, tau_lo, tau_up = self.torque_limit.constraint(m, contact_map, h)
        A = np.vstack([a for a, _ in equalities] + [layout.friction_rows, A_tau])
        b_eq = np.concatenate([b for _, b in equalities])
        n_friction = len(layout.friction_rows)
        lo = np.concatenate([lower, b_eq, np.full(n_friction, -INFINITY), tau_lo])
        up = np.concatenate([upper, b_eq, np.zeros(n_friction), tau_up])
        sense = np.zeros(len(lo), dtype=np.int32)
        sense[nv + nf : nv + nf + len(b_eq)] = _EQUALITY
        x, _, exitflag, _ = daqp.solve(H, c, A, up, lo, sense)
        ok = exitflag > 0 and bool(np.isfinite(x.sum()))
        forces = np.zeros(FootContact.num_forces * len(self.contacts))
        forces[layout.force_columns] = x[nv:]
        vdot = x[:nv]
        torques = (m.M @ vdot + h - contact_map @ x[nv:])[m.actuator_rows] if ok else None
        return QpSolution(ok, torques, vdot, forces.reshape(len(self.contacts), 4, 3),
                          int(exitflag))


@dataclasses.dataclass(frozen=True)
class _Layout:
    """The parts of the QP fixed by which feet are in contact."""

    force_columns: np.ndarray  # the stance feet's forces among all the contacts' forces
    regularization: np.ndarray  # (n, n) diagonal
    friction_rows: np.ndarray  # friction pyramids, A_f f <= 0, over x
