"""Gauss-Newton steps in collocation form for fixed-step problems with affine residuals.

The decision variables are all the states and controls, z without h (h is fixed by the
problem's bounds). When the residuals r(z) are affine with a constant Jacobian J, the
cost |r|^2 is an exact quadratic: its Hessian 2 J^T J is built once, and only its
linear term moves with the data. The Euler dynamics enter as defects linearised at the
current iterate: sparse linear equality constraints whose coefficients are updated in
place. Each step is one equality-constrained QP,

    min_x  x^T D x / 2 + g^T x   s.t.  A x = b,   D = diag(2 J^T J),

whose optimality (KKT) conditions are one linear system, [[D, A^T], [A, 0]] (x, lambda)
= (-g, b). By default (`riccati`) it is solved stage by stage, by a backward Riccati
recursion over the Euler dynamics (`riccati.riccati_step`, compiled). `banded` solves the
KKT system directly instead: ordered by stage (X[k], U[k], lambda[k]) it is banded with
the bandwidth of one interval, and LAPACK's banded LU (`scipy.linalg.solve_banded`)
solves it in O(N), at about twice the time. `clarabel` and `osqp` solve the same QP as a
`MathematicalProgram` built once (the baselines of `bench_prediction.py`). With a
good warm start one step lands within a small fraction of a millimetre of the converged
solution.

The solver reads the same `OptimalControlProblem` protocol as `NewtonShooting` and the
same dynamics (`dynamics.defects`, `dynamics.defect_jacobian_blocks`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from numba import njit
from pydrake.solvers import ClarabelSolver, MathematicalProgram, OsqpSolver, SolverOptions

from drake_carry.table_model.dynamics import (
    CONTROL_SIZE,
    STATE_SIZE,
    defect_jacobian_blocks,
    defect_jacobians_compiled,
    defects,
    defects_compiled,
)
from drake_carry.table_model.riccati import riccati_step
from drake_carry.table_model.sqp import BlockPattern, Layout, OptimalControlProblem, SolveResult

QP_SOLVERS = {"clarabel": ClarabelSolver, "osqp": OsqpSolver}
# The step by Riccati recursion, its KKT system by banded LU, or a QP solver.
STEP_SOLVERS = ("riccati", "banded", *QP_SOLVERS)
# The step QPs have only equality constraints: Clarabel solves them with one KKT
# factorisation, and its equilibration and presolve cost more time than they save.
DEFAULT_QP_OPTIONS = {"clarabel": (("equilibrate_enable", False), ("presolve_enable", False)),
                      "osqp": ()}


@dataclass(frozen=True)
class CollocationSettings:
    """Step solver (`STEP_SOLVERS`) and the feasibility tolerance that makes a step a
    success."""

    qp_solver: str = "riccati"
    qp_options: tuple[tuple[str, float | int], ...] | None = None  # None: DEFAULT_QP_OPTIONS
    defect_tolerance: float = 1e-5   # max |Euler defect| (m, rad, m/s, rad/s) of a success

    def __post_init__(self) -> None:
        if self.qp_solver not in STEP_SOLVERS:
            raise ValueError(f"qp_solver must be one of {', '.join(STEP_SOLVERS)}, "
                             f"got {self.qp_solver!r}")


@njit(cache=True)
def sparse_product(indptr: np.ndarray, indices: np.ndarray, data: np.ndarray, x: np.ndarray
                   ) -> np.ndarray:
    """A x for A in CSR form (scipy's `indptr`, `indices`, `data`): scipy's own product
    costs 5-8 us of dispatch at the prediction's size, this one about 1."""
    out = np.zeros(len(indptr) - 1)
    for row in range(len(indptr) - 1):
        for at in range(indptr[row], indptr[row + 1]):
            out[row] += data[at] * x[indices[at]]
    return out


def csr_arrays(matrix: sp.spmatrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`matrix`'s CSR arrays (indptr, indices, data), for `sparse_product`."""
    csr = sp.csr_matrix(matrix)
    csr.sort_indices()
    return csr.indptr, csr.indices, csr.data


@njit(cache=True)
def riccati_gauss_newton_step(states: np.ndarray, controls: np.ndarray, h: float,
                              coriolis: float, Q: np.ndarray, q: np.ndarray, R: np.ndarray,
                              r: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool, float]:
    """One step by `riccati_step`, the dynamics linearised at (states (N+1, 6), controls
    (N, 3)): X[k+1] = F X[k] + G U[k] + c with F = -dD/dX[k], G = -dD/dU[k] and
    c = X[k+1] - D_k - F X[k] - G U[k] (D_k the defect). Q, q, R, r: the stage
    diagonals and gradients. Returns (X, U, True, the new iterate's max |defect|), or
    False and an infinite defect when the recursion fails."""
    n = controls.shape[0]
    steps = np.full(n, h)
    d_state, d_control, _ = defect_jacobians_compiled(states, controls, steps, coriolis)
    defect = defects_compiled(states, controls, steps, coriolis)
    c = states[1:] - defect
    for k in range(n):
        for i in range(STATE_SIZE):
            for j in range(STATE_SIZE):
                c[k, i] += d_state[k, i, j] * states[k, j]
            for j in range(CONTROL_SIZE):
                c[k, i] += d_control[k, i, j] * controls[k, j]
    X, U, ok = riccati_step(Q, q, R, r, -d_state, -d_control, c)
    if not ok:
        return X, U, False, np.inf
    return X, U, True, np.max(np.abs(defects_compiled(X, U, steps, coriolis)))


class BandedKkt:
    """The step's KKT system [[D, A^T], [A, 0]] (x, lambda) = (-g, b) on a fixed sparsity,
    in stage order (X[k], U[k], lambda[k] for k < N, then X[N]); only A's values and the
    right-hand side change between solves. `a_rows`, `a_cols`: where A's values sit (A is
    over z without h, its rows the defects)."""

    def __init__(self, layout: Layout, diagonal: np.ndarray, a_rows: np.ndarray,
                 a_cols: np.ndarray) -> None:
        n_x, n = layout.size - 1, layout.n_intervals
        multipliers = n_x + np.arange(n * STATE_SIZE).reshape(n, STATE_SIZE)
        order = np.concatenate([np.concatenate([layout.state_cols[:-1], layout.control_cols,
                                                multipliers], axis=1).ravel(),
                                layout.state_cols[-1]])
        self._order = order
        self._position = np.empty(len(order), dtype=int)
        self._position[order] = np.arange(len(order))  # KKT index -> banded index
        rows, cols = self._position[n_x + a_rows], self._position[a_cols]
        self.bandwidth = int(np.max(np.abs(rows - cols)))
        self._banded = np.zeros((2 * self.bandwidth + 1, len(order)))
        self._x_at = self._position[:n_x]  # where x sits in the banded order
        self._banded[self.bandwidth, self._x_at] = diagonal
        # A at (rows, cols) and A^T at (cols, rows), as LAPACK's band storage [ku + i - j, j]
        self._a_at = (self.bandwidth + rows - cols, cols)
        self._a_transposed_at = (self.bandwidth + cols - rows, rows)

    def solve(self, a_values: np.ndarray, gradient: np.ndarray, rhs: np.ndarray
              ) -> np.ndarray | None:
        """x minimising x^T D x / 2 + gradient^T x subject to A x = rhs, or None when the
        system is singular."""
        self._banded[self._a_at] = a_values
        self._banded[self._a_transposed_at] = a_values
        right = np.concatenate([-gradient, rhs])[self._order]
        try:
            banded = sla.solve_banded((self.bandwidth, self.bandwidth), self._banded, right,
                                      check_finite=False)
        except np.linalg.LinAlgError:  # singular
            return None
        return banded[self._x_at]


class CollocationGaussNewton:
    """Solves one problem shape repeatedly; its step system (or QP program) is built once."""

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
        self._jacobian_rows = csr_arrays(self._jacobian)
        self._jacobian_transposed_rows = csr_arrays(self._jacobian.T)
        hessian = 2.0 * (self._jacobian.T @ self._jacobian).tocoo()
        if np.any(hessian.row != hessian.col):
            raise ValueError("collocation form needs a diagonal Gauss-Newton Hessian")
        diagonal = np.zeros(layout.size - 1)
        np.add.at(diagonal, hessian.row, hessian.data)
        self._origin = np.zeros(layout.size)  # x = 0 at the fixed step
        self._origin[-1] = self.step
        if problem.residual_curvature(z).any():
            raise ValueError("collocation form needs residuals affine in z")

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
        if settings.qp_solver == "riccati":
            if not np.array_equal(self._defect_blocks(probe)[:, :, STATE_SIZE:2 * STATE_SIZE],
                                  np.broadcast_to(np.eye(STATE_SIZE), (n, STATE_SIZE,
                                                                        STATE_SIZE))):
                raise ValueError("the Riccati step needs defects X[k+1] - step(X[k], U[k])")
            self._stage_cols = (layout.state_cols, layout.control_cols)
            self._stage_diagonals = tuple(diagonal[cols] for cols in self._stage_cols)
        elif settings.qp_solver == "banded":
            a_cols = np.repeat(np.arange(pattern.shape[1]), np.diff(self._matrix.indptr))
            self._kkt = BandedKkt(layout, diagonal, self._matrix.indices, a_cols)
        else:
            self._build_program(diagonal, self._defect_matrix(self._defect_blocks(z)))

    def _build_program(self, diagonal: np.ndarray, defect_matrix: sp.csc_matrix) -> None:
        """The step QP as a `MathematicalProgram` for `settings.qp_solver`."""
        layout, settings = self.problem.layout, self.settings
        self._prog = MathematicalProgram()
        self._x = self._prog.NewContinuousVariables(layout.size - 1, "z")
        for cols in (*layout.state_cols, *layout.control_cols):  # one small cost per node
            weighted = cols[diagonal[cols] > 0]
            if len(weighted):
                self._prog.AddQuadraticCost(np.diag(diagonal[weighted]), np.zeros(len(weighted)),
                                            self._x[weighted], is_convex=True)
        self._linear = self._prog.AddLinearCost(np.zeros(layout.size - 1), 0.0, self._x)
        self._dynamics = self._prog.AddLinearEqualityConstraint(
            defect_matrix, np.zeros(defect_matrix.shape[0]), self._x)
        self._solver = QP_SOLVERS[settings.qp_solver]()
        self._options = SolverOptions()
        options = settings.qp_options
        for name, value in DEFAULT_QP_OPTIONS[settings.qp_solver] if options is None else options:
            self._options.SetOption(self._solver.solver_id(), name, value)

    def _step(self, z: np.ndarray, gradient: np.ndarray
              ) -> tuple[np.ndarray | None, float, str]:
        """The step QP's solution x at the iterate z (None if it failed), its max |defect|
        and what failed."""
        states, controls, h = self.problem.layout.split(z)
        coriolis = self.problem.coriolis
        if self.settings.qp_solver == "riccati":
            (Q, R), (state_cols, control_cols) = self._stage_diagonals, self._stage_cols
            X, U, ok, worst = riccati_gauss_newton_step(
                states, controls, h, coriolis, Q, gradient[state_cols], R,
                gradient[control_cols])
            return ((np.concatenate([X.ravel(), U.ravel()]) if ok else None), worst,
                    "a stage's Riccati step is not positive definite")
        matrix = self._defect_matrix(self._defect_blocks(z))
        rhs = matrix @ z[:-1] - defects(states, controls, h, coriolis).ravel()
        if self.settings.qp_solver == "banded":
            x, failure = self._kkt.solve(matrix.data, gradient, rhs), "singular KKT system"
        else:
            x, failure = self._qp_step(matrix, rhs, gradient)
        return x, (np.inf if x is None else self.max_defect(np.append(x, h))), failure

    def _qp_step(self, matrix: sp.csc_matrix, rhs: np.ndarray, gradient: np.ndarray
                 ) -> tuple[np.ndarray | None, str]:
        """The step QP by `settings.qp_solver`'s `MathematicalProgram`."""
        self._dynamics.evaluator().UpdateCoefficients(matrix, rhs)
        self._linear.evaluator().UpdateCoefficients(gradient, 0.0)
        result = self._solver.Solve(self._prog, None, self._options)
        if not result.is_success():
            return None, f"QP failed ({result.get_solution_result()})"
        return result.get_x_val(), "QP failed"  # the program has no other variables

    def _defect_blocks(self, z: np.ndarray) -> np.ndarray:
        """d defect_k / d(X[k], X[k+1], U[k]), shape (N, 6, 15)."""
        states, controls, h = self.problem.layout.split(z)
        d_state, d_next, d_control, _ = defect_jacobian_blocks(states, controls, h,
                                                         self.problem.coriolis)
        return np.concatenate([d_state, d_next, d_control], axis=2)

    def _defect_matrix(self, blocks: np.ndarray) -> sp.csc_matrix:
        """The defect Jacobian w.r.t. z without h (its `_defect_blocks`), on its fixed
        sparsity."""
        self._matrix.data = blocks[:, self._mask].ravel()[self._order]
        return self._matrix

    def max_defect(self, z: np.ndarray) -> float:
        states, controls, h = self.problem.layout.split(z)
        return float(np.max(np.abs(defects(states, controls, h, self.problem.coriolis))))

    def cost(self, z: np.ndarray) -> float:
        r, _ = self.problem.residuals(z)
        return float(r @ r + self.problem.linear_gradient() @ z)

    def _cost(self, x: np.ndarray, offset: np.ndarray, linear: np.ndarray) -> float:
        """|J x + offset|^2 + linear . z for z = (x, the fixed step)."""
        r = sparse_product(*self._jacobian_rows, x) + offset
        return float(r @ r + linear[:-1] @ x + linear[-1] * self.step)

    def solve(self, z0: np.ndarray, max_iterations: int = 1) -> SolveResult:
        """Gauss-Newton steps from `z0` (its h replaced by the fixed step) until the
        defects are within tolerance or `max_iterations` steps are taken."""
        began = time.perf_counter()
        z = np.array(z0, dtype=float)
        z[-1] = self.step
        # The residuals are affine, r(z) = J x + offset, their offset r at x = 0 (the
        # data): the step's gradient is the same for every step of one solve.
        offset, _ = self.problem.residuals(self._origin)
        linear = self.problem.linear_gradient()
        history = [self._cost(z[:-1], offset, linear)]
        success, message, iteration = False, "iteration limit", 0
        if not np.isfinite(z).all() or not np.isfinite(history[0]):
            return SolveResult(z, False, 0, history[0], "non-finite initial guess",
                               time.perf_counter() - began, history)
        gradient = 2.0 * sparse_product(*self._jacobian_transposed_rows, offset) + linear[:-1]
        while iteration < max_iterations:
            iteration += 1
            solution, worst, failure = self._step(z, gradient)
            if solution is None or not np.isfinite(solution).all():
                message = failure
                break
            z = np.append(solution, self.step)
            history.append(self._cost(solution, offset, linear))
            if worst <= self.settings.defect_tolerance:
                success, message = True, "converged"
                break
        return SolveResult(z=z, success=success, iterations=iteration, cost=history[-1],
                           message=message, solve_time_s=time.perf_counter() - began,
                           history=history)
