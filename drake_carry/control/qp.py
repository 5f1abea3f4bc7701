"""One weighted inverse-dynamics QP per control tick, solved with daqp.

Decision variables x = [vdot (nv); f_left (12); f_right (12)], torques eliminated:
  minimise   sum_tasks w |J vdot + Jdot v - a*|^2 + regularisation
  subject to floating-base rows of  M vdot + h = J_c^T f + tau_ext   (6 equalities)
             stance sole spatial acceleration = -kd V_sole            (6 per stance foot)
             friction pyramids, f_z >= f_min on stance corners; f = 0 on swing feet
             |B^T (M vdot + h - J_c^T f - tau_ext)| <= effort,  |vdot_joint| <= max
"""

import dataclasses
import time

import daqp
import numpy as np

from drake_carry.control.contacts import FootContact
from drake_carry.control.limits import INFINITY, JointAccelerationLimit, TorqueLimit
from drake_carry.control.model import RobotModel
from drake_carry.control.tasks import Task

_EQUALITY, _INEQUALITY = 5, 0


@dataclasses.dataclass(frozen=True)
class QpSolution:
    """Result of one tick; on failure `torques` is None."""

    ok: bool
    torques: np.ndarray | None
    vdot: np.ndarray
    forces: np.ndarray  # (contacts, 4, 3) corner forces in world
    solve_time_s: float
    exitflag: int

    @classmethod
    def failure(cls, nv: int, num_contacts: int, exitflag: int = 0) -> "QpSolution":
        """A flagged non-solution (no torques, zero accelerations and forces)."""
        return cls(False, None, np.zeros(nv), np.zeros((num_contacts, 4, 3)), 0.0, exitflag)


class WholeBodyQP:
    """The QP's fixed layout and buffers, built once; `solve` refills them each tick."""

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
        self.n_base, self.nu = len(model.unactuated), model.B.shape[1]
        n_rows = self.n_base + 6 * len(contacts) + 16 * len(contacts) + self.nu
        self.A = np.zeros((n_rows, self.nx))
        self.lower = np.zeros(self.nx + n_rows)
        self.upper = np.zeros(self.nx + n_rows)
        self.sense = np.zeros(self.nx + n_rows, dtype=np.int32)
        self.regularization = np.concatenate(
            [np.full(nv, regularization), np.full(nf, force_regularization)]
        )

    def solve(
        self,
        tasks: list[Task],
        in_contact: list[bool],
        external_force: np.ndarray | None = None,
    ) -> QpSolution:
        """Solve for the model's current state (call `model.update` and set task references first)."""
        start = time.perf_counter()
        m, nv, nx = self.model, self.nv, self.nx
        H = np.diag(self.regularization)
        c = np.zeros(nx)
        for task in tasks:
            objective = task.objective(m)
            block = slice(nv, nx) if objective.over_forces else slice(0, nv)
            H[block, block] += objective.H
            c[block] += objective.c
        contact_map = np.zeros((nv, self.nf))
        for k, (contact, active) in enumerate(zip(self.contacts, in_contact)):
            if active:  # a swing foot's forces are fixed to zero: its columns stay zero
                contact.update(m)
                contact_map[:, 12 * k : 12 * (k + 1)] = contact.generalized_force_matrix()
        h = m.h if external_force is None else m.h - external_force
        A, lo, up, sense = self.A, self.lower, self.upper, self.sense
        A[:] = 0.0
        sense[:] = _INEQUALITY
        # Simple bounds: joint accelerations, then corner forces.
        lo[:nv], up[:nv] = self.acceleration_limit.bounds()
        base = m.unactuated
        A[:self.n_base, :nv] = m.M[base]
        A[:self.n_base, nv:] = -contact_map[base]
        lo[nx : nx + self.n_base] = up[nx : nx + self.n_base] = -h[base]
        sense[nx : nx + self.n_base] = _EQUALITY
        row = self.n_base
        for k, (contact, active) in enumerate(zip(self.contacts, in_contact)):
            f = slice(nv + 12 * k, nv + 12 * (k + 1))
            fz = np.arange(f.start + 2, f.stop, 3)
            if active:
                lo[f], up[f] = -INFINITY, INFINITY
                lo[fz] = self.min_normal_force
                J, b = contact.acceleration_constraint(m)
                A[row : row + 6, :nv] = J
                lo[nx + row : nx + row + 6] = up[nx + row : nx + row + 6] = b
                sense[nx + row : nx + row + 6] = _EQUALITY
            else:
                lo[f] = up[f] = 0.0
                lo[nx + row : nx + row + 6], up[nx + row : nx + row + 6] = -INFINITY, INFINITY
            row += 6
            A[row : row + 16, f] = contact.friction_matrix
            lo[nx + row : nx + row + 16], up[nx + row : nx + row + 16] = -INFINITY, 0.0
            row += 16
        A_tau, tau_lo, tau_up = self.torque_limit.constraint(m, contact_map)
        if external_force is not None:
            shift = m.B.T @ external_force
            tau_lo, tau_up = tau_lo + shift, tau_up + shift
        A[row:] = A_tau
        lo[nx + row :], up[nx + row :] = tau_lo, tau_up
        x, _, exitflag, _ = daqp.solve(H, c, A, up, lo, sense)
        ok = exitflag > 0 and bool(np.all(np.isfinite(x)))
        vdot, forces = x[:nv], x[nv:].reshape(len(self.contacts), 4, 3)
        applied = contact_map @ x[nv:] if external_force is None else contact_map @ x[nv:] + external_force
        torques = m.torques(vdot, applied) if ok else None
        return QpSolution(ok, torques, vdot, forces, time.perf_counter() - start, int(exitflag))
