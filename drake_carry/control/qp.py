"""One weighted inverse-dynamics QP per control tick, solved with daqp.

Decision variables x = [vdot (nv); f_left (12); f_right (12)] (corner forces, world),
torques eliminated:
  minimise   sum_tasks w |J vdot + Jdot v - a*|^2 + regularisation
  subject to floating-base rows of  M vdot + h = J_c^T f + tau_ext   (6 equalities)
             stance sole spatial acceleration = -kd V_sole            (6 per stance foot)
             friction pyramids and f_z >= f_min on stance corners; f = 0 on swing feet
             |B^T (M vdot + h - J_c^T f - tau_ext)| <= effort
             |vdot_joint| <= max, and no joint overshoots its position limits
The QP's rows are rebuilt from the model each tick (daqp refactorises anyway: the
Hessian changes with the state).
"""

import dataclasses

import daqp
import numpy as np

from drake_carry.control.contacts import FootContact
from drake_carry.control.limits import INFINITY, JointAccelerationLimit, TorqueLimit
from drake_carry.control.model import RobotModel
from drake_carry.control.tasks import Task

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
    """The QP's layout and settings, fixed at construction; `solve` fills it for one tick."""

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
        nv, nf = model.nv, FootContact.num_forces * len(contacts)
        self.nv, self.nf, self.nx = nv, nf, nv + nf
        self.regularization = np.diag(
            np.concatenate([np.full(nv, regularization), np.full(nf, force_regularization)])
        )

    def _forces(self, k: int) -> slice:
        start = self.nv + FootContact.num_forces * k
        return slice(start, start + FootContact.num_forces)

    def solve(
        self,
        tasks: list[Task],
        in_contact: list[bool],
        external_force: np.ndarray | None = None,
    ) -> QpSolution:
        """Solve for the model's current state (call `model.update` and set task references first).

        `external_force` (nv) is a known generalized force on the robot, e.g. J^T of a hand wrench.
        """
        m, nv, nx = self.model, self.nv, self.nx
        H, c = self.regularization.copy(), np.zeros(nx)
        for task in tasks:
            objective = task.objective(m)
            block = slice(nv, nx) if objective.over_forces else slice(0, nv)
            H[block, block] += objective.H
            c[block] += objective.c
        h = m.h if external_force is None else m.h - external_force
        # Simple bounds on x: joint accelerations, stance corner forces.
        lower, upper = np.full(nx, -INFINITY), np.full(nx, INFINITY)
        lower[:nv], upper[:nv] = self.acceleration_limit.bounds(m)
        contact_map = np.zeros((nv, self.nf))
        equalities, friction = [], []
        keep = [np.arange(nv)]  # the variables solved for: swing-foot forces are zero
        for k, (contact, active) in enumerate(zip(self.contacts, in_contact)):
            f = self._forces(k)
            if not active:
                continue
            keep.append(np.arange(f.start, f.stop))
            contact.update(m)
            contact_map[:, f.start - nv : f.stop - nv] = contact.generalized_force_matrix()
            lower[f.start + 2 : f.stop : 3] = self.min_normal_force
            J, b = contact.acceleration_constraint(m)
            equalities.append((np.hstack([J, np.zeros((6, self.nf))]), b))
            rows = np.zeros((contact.friction_matrix.shape[0], nx))
            rows[:, f] = contact.friction_matrix
            friction.append(rows)
        base = m.unactuated  # Newton-Euler of the floating base: no actuation
        equalities.insert(0, (np.hstack([m.M[base], -contact_map[base]]), -h[base]))
        A_tau, tau_lo, tau_up = self.torque_limit.constraint(m, contact_map, h)
        n_eq = sum(len(b) for _, b in equalities)
        n_friction = sum(len(r) for r in friction)
        A = np.vstack([a for a, _ in equalities] + friction + [A_tau])
        b_eq = np.concatenate([b for _, b in equalities])
        keep = np.concatenate(keep)
        lo = np.concatenate([lower[keep], b_eq, np.full(n_friction, -INFINITY), tau_lo])
        up = np.concatenate([upper[keep], b_eq, np.zeros(n_friction), tau_up])
        sense = np.zeros(len(lo), dtype=np.int32)
        sense[len(keep) : len(keep) + n_eq] = _EQUALITY
        if len(keep) < nx:
            H, c, A = H[np.ix_(keep, keep)], c[keep], A[:, keep]
        x = np.zeros(nx)
        x[keep], _, exitflag, _ = daqp.solve(H, c, A, up, lo, sense)
        ok = exitflag > 0 and bool(np.isfinite(x.sum()))
        vdot, forces = x[:nv], x[nv:].reshape(len(self.contacts), 4, 3)
        torques = (m.M @ vdot + h - contact_map @ x[nv:])[m.actuator_rows] if ok else None
        return QpSolution(ok, torques, vdot, forces, int(exitflag))
