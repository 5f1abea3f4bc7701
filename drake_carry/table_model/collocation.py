"""Gauss-Newton steps in collocation form for fixed-step problems with affine residuals.

The decision variables are all the states and controls, z without h (h is fixed by the
problem's bounds). When the residuals r(z) are affine with a constant Jacobian J, the
cost |r|^2 is an exact quadratic: its Hessian 2 J^T J is built once, and only its
linear term moves with the data. The Euler dynamics enter as defects linearised at the
current iterate: sparse linear equality constraints whose coefficients are updated in
place. Each step is one convex QP of one `MathematicalProgram` built once (Clarabel by
default); with a good warm start one step lands within a small fraction of a
millimetre of the converged solution.

The solver reads the same `OptimalControlProblem` protocol as `NewtonShooting` and the
same dynamics (`dynamics.defects`, `dynamics.defect_jacobian_blocks`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from pydrake.solvers import ClarabelSolver, MathematicalProgram, OsqpSolver, SolverOptions

from drake_carry.table_model.dynamics import (
    CONTROL_SIZE,
    STATE_SIZE,
    defect_jacobian_blocks,
    defects,
)
from drake_carry.table_model.sqp import BlockPattern, OptimalControlProblem, SolveResult

QP_SOLVERS = {"clarabel": ClarabelSolver, "osqp": OsqpSolver}
# The step QPs have only equality constraints: Clarabel solves them with one KKT
# factorisation, and its equilibration and presolve cost more time than they save.
DEFAULT_QP_OPTIONS = {"clarabel": (("equilibrate_enable", False), ("presolve_enable", False)),
                      "osqp": ()}


@dataclass(frozen=True)
class CollocationSettings:
    """QP solver and the feasibility tolerance that makes a step a success."""

    qp_solver: str = "clarabel"
    qp_options: tuple[tuple[str, float | int], ...] | None = None  # None: DEFAULT_QP_OPTIONS
    defect_tolerance: float = 1e-5   # max |Euler defect| (m, rad, m/s, rad/s) of a success


class CollocationGaussNewton:
    """Solves one problem shape repeatedly; its QP program is built once."""

    def __init__(self, problem: OptimalControlProblem,
                 settings: CollocationSettings = CollocationSettings()) -> None:
        self.problem = problem
        self.settings = settings
        layout = problem.layout
        n = layout.n_intervals
        lower, upper = problem.bounds()
        if lower[-1] != upper[-1] or np.isfinite(lower[:-1]).any() or np.isfinite(
                upper[:-1]).any():
            raise ValueError("collocation form needs a fixed step and free X_0, U")
        self.step = float(lower[-1])
        z = layout.join(np.zeros((n + 1, STATE_SIZE)), np.zeros((n, CONTROL_SIZE)), self.step)
        _, jacobian = problem.residuals(z)
        self._jacobian = sp.csc_matrix(jacobian)[:, :-1]
        hessian = 2.0 * (self._jacobian.T @ self._jacobian).tocoo()
        if np.any(hessian.row != hessian.col):
            raise ValueError("collocation form needs a diagonal Gauss-Newton Hessian")
        diagonal = np.zeros(layout.size - 1)
        np.add.at(diagonal, hessian.row, hessian.data)
        if problem.residual_curvature(z).any():
            raise ValueError("collocation form needs residuals affine in z")

        self._prog = MathematicalProgram()
        self._x = self._prog.NewContinuousVariables(layout.size - 1, "z")
        for cols in (*layout.state_cols, *layout.control_cols):  # one small cost per node
            weighted = cols[diagonal[cols] > 0]
            if len(weighted):
                self._prog.AddQuadraticCost(np.diag(diagonal[weighted]), np.zeros(len(weighted)),
                                            self._x[weighted], is_convex=True)
        self._linear = self._prog.AddLinearCost(np.zeros(layout.size - 1), 0.0, self._x)
        rows = np.arange(n * STATE_SIZE).reshape(n, STATE_SIZE)
        cols = np.concatenate([layout.state_cols[:-1], layout.state_cols[1:],
                               layout.control_cols], axis=1)
        pattern = BlockPattern(rows, cols, (n * STATE_SIZE, layout.size - 1))
        # The defect Jacobian's structural non-zeros, from a state where none vanishes by
        # chance; its CSC matrix is built once and only its values change.
        probe = layout.join(0.3 + 0.1 * np.arange((n + 1) * STATE_SIZE).reshape(n + 1, -1),
                            np.ones((n, CONTROL_SIZE)), self.step)
        self._mask = np.any(self._defect_blocks(probe) != 0, axis=0)
        block_rows = pattern.rows.reshape(n, *self._mask.shape)[:, self._mask].ravel()
        block_cols = pattern.cols.reshape(n, *self._mask.shape)[:, self._mask].ravel()
        self._matrix = sp.csc_matrix((np.arange(1.0, len(block_rows) + 1), (block_rows,
                                                                            block_cols)),
                                     shape=pattern.shape)
        self._order = self._matrix.data.astype(int) - 1
        self._dynamics = self._prog.AddLinearEqualityConstraint(
            self._defect_matrix(z), np.zeros(n * STATE_SIZE), self._x)
        self._solver = QP_SOLVERS[settings.qp_solver]()
        self._options = SolverOptions()
        options = settings.qp_options
        for name, value in DEFAULT_QP_OPTIONS[settings.qp_solver] if options is None else options:
            self._options.SetOption(self._solver.solver_id(), name, value)

    def _defect_blocks(self, z: np.ndarray) -> np.ndarray:
        """d defect_k / d(X[k], X[k+1], U[k]), shape (N, 6, 15)."""
        states, controls, h = self.problem.layout.split(z)
        d_state, d_next, d_control, _ = defect_jacobian_blocks(states, controls, h,
                                                         self.problem.coriolis)
        return np.concatenate([d_state, d_next, d_control], axis=2)

    def _defect_matrix(self, z: np.ndarray) -> sp.csc_matrix:
        """The defect Jacobian w.r.t. z without h, on its fixed sparsity."""
        self._matrix.data = self._defect_blocks(z)[:, self._mask].ravel()[self._order]
        return self._matrix

    def max_defect(self, z: np.ndarray) -> float:
        states, controls, h = self.problem.layout.split(z)
        return float(np.max(np.abs(defects(states, controls, h, self.problem.coriolis))))

    def cost(self, z: np.ndarray) -> float:
        r, _ = self.problem.residuals(z)
        return float(r @ r + self.problem.linear_gradient() @ z)

    def solve(self, z0: np.ndarray, max_iterations: int = 1) -> SolveResult:
        """Gauss-Newton steps from `z0` (its h replaced by the fixed step) until the
        defects are within tolerance or `max_iterations` steps are taken."""
        began = time.perf_counter()
        z = np.array(z0, dtype=float)
        z[-1] = self.step
        history = [self.cost(z)]
        success, message, iteration = False, "iteration limit", 0
        if not np.all(np.isfinite(z)) or not np.isfinite(history[0]):
            return SolveResult(z, False, 0, history[0], "non-finite initial guess",
                               time.perf_counter() - began, history)
        while iteration < max_iterations:
            iteration += 1
            states, controls, h = self.problem.layout.split(z)
            matrix = self._defect_matrix(z)
            x = z[:-1]
            self._dynamics.evaluator().UpdateCoefficients(
                matrix, matrix @ x - defects(states, controls, h, self.problem.coriolis).ravel())
            r, _ = self.problem.residuals(z)
            offset = r - self._jacobian @ x  # r(z) = J x + offset
            gradient = 2.0 * (self._jacobian.T @ offset) + self.problem.linear_gradient()[:-1]
            self._linear.evaluator().UpdateCoefficients(gradient, 0.0)
            result = self._solver.Solve(self._prog, None, self._options)
            solution = result.get_x_val()  # the program has no other variables
            if not result.is_success() or not np.all(np.isfinite(solution)):
                message = f"QP failed ({result.get_solution_result()})"
                break
            z = np.append(solution, self.step)
            history.append(self.cost(z))
            if self.max_defect(z) <= self.settings.defect_tolerance:
                success, message = True, "converged"
                break
        return SolveResult(z=z, success=success, iterations=iteration, cost=history[-1],
                           message=message, solve_time_s=time.perf_counter() - began,
                           history=history)
