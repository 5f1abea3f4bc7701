"""The table OC problem for Crocoddyl's FDDP: the peer the benchmarks compare against.

Benchmark-only (the `bench` extra); the package never imports Crocoddyl. The action
models implement the same discrete problem as `drake_carry.table_model.generation`
at a fixed step h: explicit Euler, the running cost (h / dt_ref)[a0 + a4 psi^2 +
dt_ref^2 sum a_i u_i^2], the terminal cost phi_t. Costs use Gauss-Newton Hessians,
as Crocoddyl's own residual models do.
"""

from __future__ import annotations

import crocoddyl
import numpy as np

from drake_carry.table_model.dynamics import state_derivative, state_jacobian
from drake_carry.table_model.generation import DT_REF, bearing
from drake_carry.table_model.weights import CostWeights


class TableRunningModel(crocoddyl.ActionModelAbstract):
    """One Euler interval of the table with the generation problem's running cost."""

    def __init__(self, h: float, weights: CostWeights, goal: np.ndarray,
                 dt_ref: float = DT_REF) -> None:
        super().__init__(crocoddyl.StateVector(6), 3, 4)
        self.h, self.goal, self.dt_ref = h, np.asarray(goal, dtype=float), dt_ref
        self.alpha = np.asarray(weights.alpha)
        self.control_weights = 2.0 * h * dt_ref * self.alpha[1:4]

    def calc(self, data, x, u=None):
        if u is None:
            u = np.zeros(3)
        psi, _ = bearing(x[None], self.goal)
        data.xnext[:] = x + self.h * state_derivative(x, u)
        data.cost = (self.h / self.dt_ref) * (self.alpha[0] + self.alpha[4] * psi[0] ** 2) \
            + 0.5 * float(self.control_weights @ (u * u))

    def calcDiff(self, data, x, u=None):
        if u is None:
            u = np.zeros(3)
        psi, gradient = bearing(x[None], self.goal)
        scale = 2.0 * (self.h / self.dt_ref) * self.alpha[4]
        data.Fx[:, :] = np.eye(6) + self.h * state_jacobian(x)
        data.Fu[:, :] = 0.0
        data.Fu[3:, :] = self.h * np.eye(3)
        lx = np.zeros(6)
        lx[:3] = scale * psi[0] * gradient[0]
        data.Lx[:] = lx
        lxx = np.zeros((6, 6))
        lxx[:3, :3] = scale * np.outer(gradient[0], gradient[0])
        data.Lxx[:, :] = lxx
        data.Lu[:] = self.control_weights * u
        data.Luu[:, :] = np.diag(self.control_weights)
        data.Lxu[:, :] = 0.0


class TableTerminalModel(crocoddyl.ActionModelAbstract):
    """phi_t at the final node."""

    def __init__(self, weights: CostWeights, goal: np.ndarray) -> None:
        super().__init__(crocoddyl.StateVector(6), 0, 6)
        b = np.asarray(weights.beta)
        self.diagonal = np.array([b[0], b[0], b[1], b[2], b[2], b[3]])
        self.target = np.concatenate([np.asarray(goal, dtype=float), np.zeros(3)])

    def calc(self, data, x, u=None):
        offset = x - self.target
        data.xnext[:] = x
        data.cost = float(self.diagonal @ (offset * offset))

    def calcDiff(self, data, x, u=None):
        data.Fx[:, :] = np.eye(6)
        data.Lx[:] = 2.0 * self.diagonal * (x - self.target)
        data.Lxx[:, :] = np.diag(2.0 * self.diagonal)


def solve_generation(start: np.ndarray, goal: np.ndarray, h: float, n_intervals: int,
                     weights: CostWeights, init_states: np.ndarray, init_controls: np.ndarray,
                     max_iterations: int = 500) -> tuple[np.ndarray, float, int]:
    """FDDP on the fixed-step generation problem: (states, cost, iterations)."""
    running = [TableRunningModel(h, weights, goal) for _ in range(n_intervals)]
    problem = crocoddyl.ShootingProblem(np.concatenate([start, np.zeros(3)]), running,
                                        TableTerminalModel(weights, goal))
    solver = crocoddyl.SolverFDDP(problem)
    solver.th_stop = 1e-10
    solver.solve(list(init_states), list(init_controls), max_iterations)
    return np.array(solver.xs), float(solver.cost), int(solver.iter)
