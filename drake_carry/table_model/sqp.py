"""A Newton solver for the table's discrete optimal-control problems (shooting + QP steps).

The problem is written over z = [X_0 .. X_N (6 each), U_0 .. U_{N-1} (3 each), h]:
squared residuals (plus a term linear in h) and explicit-Euler dynamics. The solver
works on the parameters p = [X_0, U, h], the states following by rollout (shooting),
and takes Newton steps with the exact Hessian of the Lagrangian reduced to p: the
residuals' Gauss-Newton part, the problem's residual curvature and the dynamics'
curvature weighted by adjoint multipliers, mapped through the state sensitivities.
Where that Hessian is indefinite (far from the optimum) the step falls back to
Gauss-Newton. Each step is a box-constrained QP with Levenberg-Marquardt damping, one
Drake `MathematicalProgram` built once per problem size and updated in place; equal
bounds fix parameters (a fixed start, a fixed step).

Why exact curvature: the costs on u_vf and u_vo are nearly equal, so rotating the
heading profile together with the velocity frame costs almost nothing. That curved
valley makes Gauss-Newton crawl (linear convergence over 100+ iterations); with the
dynamics' curvature the iterations converge quadratically (about 20-25 in all).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import scipy.sparse as sp
from pydrake.solvers import ChooseBestSolver, MakeSolver, MathematicalProgram

from drake_carry.table_model.dynamics import (
    CONTROL_SIZE,
    STATE_SIZE,
    defect_curvature_blocks,
    defect_jacobian_blocks,
    rollout,
)


@dataclass(frozen=True)
class Layout:
    """Where states, controls and the time step sit in the decision vector."""

    n_intervals: int

    @property
    def size(self) -> int:
        return (self.n_intervals + 1) * STATE_SIZE + self.n_intervals * CONTROL_SIZE + 1

    @property
    def state_cols(self) -> np.ndarray:
        """(N+1, 6) indices of the states."""
        return np.arange((self.n_intervals + 1) * STATE_SIZE).reshape(-1, STATE_SIZE)

    @property
    def control_cols(self) -> np.ndarray:
        """(N, 3) indices of the controls."""
        first = (self.n_intervals + 1) * STATE_SIZE
        return first + np.arange(self.n_intervals * CONTROL_SIZE).reshape(-1, CONTROL_SIZE)

    @property
    def step_col(self) -> int:
        return self.size - 1

    def split(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """(states (N+1, 6), controls (N, 3), h) views of z."""
        n_states = (self.n_intervals + 1) * STATE_SIZE
        states = z[:n_states].reshape(-1, STATE_SIZE)
        controls = z[n_states:-1].reshape(-1, CONTROL_SIZE)
        return states, controls, float(z[-1])

    def join(self, states: np.ndarray, controls: np.ndarray, h: float) -> np.ndarray:
        return np.concatenate([np.ravel(states), np.ravel(controls), [h]])


class BlockPattern:
    """The sparsity of a matrix made of dense blocks: rows (B, r) and columns (B, c)."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int]) -> None:
        self.rows = np.broadcast_to(rows[:, :, None], rows.shape + (cols.shape[1],)).ravel()
        self.cols = np.broadcast_to(cols[:, None, :], (len(cols), rows.shape[1], cols.shape[1])
                                    ).ravel()
        self.shape = shape

    def matrix(self, blocks: np.ndarray) -> sp.csc_matrix:
        """The sparse matrix holding `blocks` (B, r, c) at this pattern."""
        return sp.csc_matrix((np.ravel(blocks), (self.rows, self.cols)), shape=self.shape)


class OptimalControlProblem(Protocol):
    """What the solver needs from a problem, besides the shared Euler dynamics."""

    layout: Layout
    coriolis: float  # kappa of the dynamics (`dynamics`; 0: the paper's)

    def residuals(self, z: np.ndarray) -> tuple[np.ndarray, sp.csc_matrix]:
        """Residuals r(z) (cost = sum r^2 + linear_gradient . z) and dr/dz."""

    def residual_curvature(self, z: np.ndarray) -> np.ndarray:
        """sum_i 2 r_i Hess(r_i) beyond Gauss-Newton, per interval over (X[k], U[k], h):
        (N, 10, 10)."""

    def linear_gradient(self) -> np.ndarray:
        """Gradient of the cost's linear part w.r.t. z (constant)."""

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of p = [X_0, U, h]; equal bounds fix a parameter."""


@dataclass(frozen=True)
class SolverSettings:
    """Iteration limits, tolerances and the QP solver."""

    max_iterations: int = 80
    cost_tolerance: float = 1e-12     # relative cost decrease at convergence
    step_tolerance: float = 1e-9      # max |dp| / (1 + |p|) at convergence
    initial_damping: float = 1e-6     # Levenberg-Marquardt, relative to diag(H)


@dataclass
class SolveResult:
    """The last accepted iterate and how the iterations went."""

    z: np.ndarray
    success: bool
    iterations: int
    cost: float
    message: str
    solve_time_s: float
    history: list[float] = field(default_factory=list)


class NewtonShooting:
    """Solves one problem shape repeatedly; its QP program is built once."""

    def __init__(self, problem: OptimalControlProblem,
                 settings: SolverSettings = SolverSettings()) -> None:
        self.problem = problem
        self.settings = settings
        layout = problem.layout
        n = layout.n_intervals
        self.n_params = STATE_SIZE + n * CONTROL_SIZE + 1
        self._interval_cols = np.concatenate(
            [layout.state_cols[:-1], layout.control_cols, np.full((n, 1), layout.step_col)],
            axis=1)
        self._prog = MathematicalProgram()
        self._dp = self._prog.NewContinuousVariables(self.n_params, "dp")
        self._cost = self._prog.AddQuadraticCost(np.eye(self.n_params), np.zeros(self.n_params),
                                                 self._dp, is_convex=True)
        # Fixed parameters and parameters clamped at a bound enter as equalities, so that
        # each step is an equality-constrained QP (Drake solves those by one KKT solve).
        self._clamp = self._prog.AddLinearEqualityConstraint(
            np.eye(1, self.n_params), np.zeros(1), self._dp)
        self._solver = MakeSolver(ChooseBestSolver(self._prog))
        self._identity = np.eye(self.n_params)

    def params_from_z(self, z: np.ndarray) -> np.ndarray:
        states, controls, h = self.problem.layout.split(z)
        return np.concatenate([states[0], controls.ravel(), [h]])

    def z_from_params(self, p: np.ndarray) -> np.ndarray:
        controls = p[STATE_SIZE:-1].reshape(-1, CONTROL_SIZE)
        return self.problem.layout.join(rollout(p[:STATE_SIZE], controls, p[-1],
                                                       self.problem.coriolis), controls, p[-1])

    def cost(self, z: np.ndarray) -> float:
        r, _ = self.problem.residuals(z)
        return float(r @ r + self.problem.linear_gradient() @ z)

    def _z_sensitivity(self, step: np.ndarray, by_control: np.ndarray, by_h: np.ndarray
                       ) -> np.ndarray:
        """dz/dp, dense (size of z, n_params), by forward sensitivity of the rollout, from
        the steps' Jacobians X[k+1] w.r.t. X[k] (N, 6, 6), U[k] (N, 6, 3) and h (N, 6)."""
        n = len(step)
        sens = np.zeros((n + 1, STATE_SIZE, self.n_params))
        sens[0, :, :STATE_SIZE] = np.eye(STATE_SIZE)
        for k in range(n):
            sens[k + 1] = step[k] @ sens[k]
            first = STATE_SIZE + CONTROL_SIZE * k
            sens[k + 1, :, first:first + CONTROL_SIZE] += by_control[k]
            sens[k + 1, :, -1] += by_h[k]
        dz_dp = np.zeros((self.problem.layout.size, self.n_params))
        dz_dp[:(n + 1) * STATE_SIZE] = sens.reshape(-1, self.n_params)
        dz_dp[(n + 1) * STATE_SIZE:, STATE_SIZE:] = np.eye(n * CONTROL_SIZE + 1)
        return dz_dp

    def _multipliers(self, step: np.ndarray, gradient_z: np.ndarray) -> np.ndarray:
        """Adjoint multipliers of the dynamics: grad_z J + (d defects/dz)^T lambda = 0 on X_1..N."""
        n = len(step)
        state_cols = self.problem.layout.state_cols
        lam = np.zeros((n, STATE_SIZE))
        lam[n - 1] = -gradient_z[state_cols[n]]
        for j in range(n - 1, 0, -1):
            lam[j - 1] = step[j].T @ lam[j] - gradient_z[state_cols[j]]
        return lam

    def _newton_model(self, z: np.ndarray, r: np.ndarray, jr: sp.csc_matrix
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Gradient, exact Hessian and Gauss-Newton Hessian w.r.t. p."""
        states, controls, h = self.problem.layout.split(z)
        coriolis = self.problem.coriolis
        # A step X[k+1] = step(X[k], U[k], h) has the defect's Jacobians, negated.
        d_state, _, d_control, d_step = defect_jacobian_blocks(states, controls, h, coriolis)
        dz_dp = self._z_sensitivity(-d_state, -d_control, -d_step)
        gradient_z = 2.0 * (jr.T @ r) + self.problem.linear_gradient()
        jacobian = jr @ dz_dp
        gauss_newton = 2.0 * (jacobian.T @ jacobian)
        curvature = self.problem.residual_curvature(z) + defect_curvature_blocks(
            states, controls, h, self._multipliers(-d_state, gradient_z), coriolis)
        interval_sens = dz_dp[self._interval_cols]  # (N, 10, n_params)
        flat = interval_sens.reshape(-1, self.n_params)
        exact = gauss_newton + flat.T @ (curvature @ interval_sens).reshape(-1, self.n_params)
        return dz_dp.T @ gradient_z, exact, gauss_newton

    def solve(self, z0: np.ndarray, max_iterations: int | None = None) -> SolveResult:
        """Iterate from the parameters of `z0` (clipped into the bounds)."""
        began = time.perf_counter()
        settings = self.settings
        lower, upper = self.problem.bounds()
        free = lower < upper
        p = np.clip(self.params_from_z(np.asarray(z0, dtype=float)), lower, upper)
        z = self.z_from_params(p)
        r, jr = self.problem.residuals(z)
        cost = float(r @ r + self.problem.linear_gradient() @ z)
        damping = settings.initial_damping
        history = [cost]
        budget = settings.max_iterations if max_iterations is None else max_iterations
        success, message, iteration = False, "iteration limit", 0
        if not np.isfinite(cost):
            budget, message = 0, "non-finite cost at the initial guess"
        while iteration < budget:
            iteration += 1
            gradient, hessian, gauss_newton = self._newton_model(z, r, jr)
            if not _is_positive_definite(hessian[np.ix_(free, free)]):
                hessian = gauss_newton
            hessian[~free, :] = 0.0
            hessian[:, ~free] = 0.0
            scale = np.where(free, np.maximum(np.diag(hessian), 1e-9), 1.0)
            step, predicted = None, 0.0
            while damping < 1e6:
                dp = self._step(hessian + np.diag(damping * scale), gradient, p, lower, upper)
                if dp is None:
                    damping = max(5.0 * damping, 1e-8)
                    continue
                predicted = -(gradient @ dp + 0.5 * dp @ hessian @ dp)
                if predicted <= settings.cost_tolerance * (1.0 + abs(cost)):
                    break  # no decrease left to find: converged
                trial_z = self.z_from_params(p + dp)
                trial_r, trial_jr = self.problem.residuals(trial_z)
                trial_cost = float(trial_r @ trial_r + self.problem.linear_gradient() @ trial_z)
                if np.isfinite(trial_cost) and trial_cost <= cost:
                    ratio = (cost - trial_cost) / predicted
                    damping *= 0.2 if ratio > 0.75 else (3.0 if ratio < 0.25 else 1.0)
                    damping = max(damping, 1e-12)
                    step = dp
                    break
                damping = max(5.0 * damping, 1e-8)
            if step is None:
                success = predicted <= settings.cost_tolerance * (1.0 + abs(cost))
                message = "converged" if success else "no descent step"
                break
            decrease = cost - trial_cost
            p, z, r, jr, cost = p + step, trial_z, trial_r, trial_jr, trial_cost
            history.append(cost)
            if (np.max(np.abs(step) / (1.0 + np.abs(p))) < settings.step_tolerance
                    or decrease <= settings.cost_tolerance * (1.0 + abs(cost))):
                success, message = True, "converged"
                break
        return SolveResult(z=z, success=success, iterations=iteration, cost=cost,
                           message=message, solve_time_s=time.perf_counter() - began,
                           history=history)


    def _step(self, hessian: np.ndarray, gradient: np.ndarray, p: np.ndarray,
              lower: np.ndarray, upper: np.ndarray) -> np.ndarray | None:
        """The QP step within the bounds: an active set over the parameters' bounds."""
        clamped = lower >= upper
        target = np.where(clamped, lower - p, 0.0)
        self._cost.evaluator().UpdateCoefficients(hessian, gradient, 0.0, is_convex=True)
        for _ in range(len(p)):
            rows = np.flatnonzero(clamped)
            self._clamp.evaluator().UpdateCoefficients(self._identity[rows], target[rows])
            result = self._solver.Solve(self._prog)
            if not result.is_success():
                return None
            dp = result.GetSolution(self._dp)
            dp[clamped] = target[clamped]
            below = ~clamped & (p + dp < lower)
            above = ~clamped & (p + dp > upper)
            if not (below | above).any():
                return dp
            clamped |= below | above
            target = np.where(below, lower - p, np.where(above, upper - p, target))
        return None


def _is_positive_definite(matrix: np.ndarray) -> bool:
    try:
        np.linalg.cholesky(matrix)
    except np.linalg.LinAlgError:
        return False
    return True
