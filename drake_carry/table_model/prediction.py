"""Predicting the table's future path from its recent past (paper Sec. II-C).

The prediction problem has N_OC nodes one sample T_OC apart (h = T_OC fixed):

    min  sum_{k < N0} |W (pose_k - measured_k)|^2  +  sum_k (h / dt_ref) |A (X_k, U_k)|^2

under the generator's Euler dynamics, with X_0 (pose and velocities) free. The second
term is the generator's running cost without a goal (same weights, same dt_ref scaling,
see `generation.running_linear_map`): the control effort, and the velocity terms of the
extension when they are on. The generator's time term a0 h is a constant at fixed h,
and without a goal there is no bearing term, no distance to the goal (g0, g6) and no
terminal cost; the jerk and the return trip's time (gamma g4, g5) are left out too (there is no
trip, and the acceleration before the first fitted node is unknown). Nodes
N0-1 .. N_OC-1 are the predicted path: since only effort (and speed, with the
extension) is charged there, the prediction extrapolates the fitted state at the last
measurement with least effort (slowing down as the velocity terms ask).

`PathPredictor` solves it online: warm-started from the previous solution shifted by
one sample, one Gauss-Newton step per update (`CollocationGaussNewton`), a second one
only when the first leaves the dynamics violated beyond tolerance.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from drake_carry.table_model.collocation import CollocationGaussNewton, CollocationSettings
from drake_carry.table_model.dynamics import CONTROL_SIZE, STATE_SIZE, rollout, rollout_compiled
from drake_carry.table_model.generation import DT_REF, running_linear_map
from drake_carry.table_model.sqp import Layout, SolveResult
from drake_carry.table_model.weights import PAPER_WEIGHTS, CostWeights

TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class PredictionSettings:
    """Sizes, sampling and tracking weights of the prediction problem."""

    n0: int = 50                   # measured poses fitted
    n_oc: int = 100                # nodes in all (N_OC - N0 future nodes)
    step: float = 0.015            # s, T_OC: one node per measurement
    dt_ref: float = DT_REF         # the generator's control-cost scaling
    position_weight: float = 1e4   # 1/m^2 per fitted node
    heading_weight: float = 1e2    # 1/rad^2 per fitted node
    update_iterations: int = 2     # at most, per warm-started update (one usually suffices)
    cold_iterations: int = 10      # steps allowed for the first solve
    solver: CollocationSettings = CollocationSettings()

    def __post_init__(self) -> None:
        if self.n0 < 2 or self.n_oc <= self.n0:
            raise ValueError(f"need 2 <= N0 < N_OC, got N0={self.n0}, N_OC={self.n_oc}")
        if not self.step > 0:
            raise ValueError(f"T_OC must be positive, got {self.step}")

    @property
    def n_future(self) -> int:
        return self.n_oc - self.n0


class PredictionProblem:
    """The least-squares prediction problem; its residuals are affine in z."""

    def __init__(self, settings: PredictionSettings, weights: CostWeights = PAPER_WEIGHTS
                 ) -> None:
        self.settings = settings
        self.layout = Layout(settings.n_oc - 1)
        self.coriolis = weights.coriolis
        self.measured = np.zeros((settings.n0, 3))
        layout, n0, n = self.layout, settings.n0, self.layout.n_intervals
        self._tracking_scale = np.sqrt([settings.position_weight, settings.position_weight,
                                        settings.heading_weight])
        linear_map, goal_rows = running_linear_map(weights, settings.dt_ref)
        self._running_map = np.sqrt(settings.step / settings.dt_ref) * linear_map[~goal_rows]
        # Each running residual weighs one column of (X[k], U[k]): the Hessian is diagonal.
        map_rows, map_cols = np.nonzero(self._running_map)
        interval_cols = np.concatenate([layout.state_cols[:-1], layout.control_cols], axis=1)
        tracking_rows = 3 * n0
        rows = np.concatenate([np.arange(tracking_rows), (
            tracking_rows + len(self._running_map) * np.arange(n)[:, None] + map_rows).ravel()])
        cols = np.concatenate([layout.state_cols[:n0, :3].ravel(),
                               interval_cols[:, map_cols].ravel()])
        values = np.concatenate([np.tile(self._tracking_scale, n0),
                                 np.tile(self._running_map[map_rows, map_cols], n)])
        self._jacobian = sp.csc_matrix(
            (values, (rows, cols)), shape=(tracking_rows + len(self._running_map) * n,
                                           layout.size))

    def set_measurements(self, poses: np.ndarray) -> None:
        """The N0 measured poses (x, y, theta), oldest first, theta on one branch."""
        self.measured = np.array(poses, dtype=float).reshape(self.settings.n0, 3)

    def residuals(self, z: np.ndarray) -> tuple[np.ndarray, sp.csc_matrix]:
        states, controls, _ = self.layout.split(z)
        n0 = self.settings.n0
        tracking = self._tracking_scale * (states[:n0, :3] - self.measured)
        running = np.concatenate([states[:-1], controls], axis=1) @ self._running_map.T
        return np.concatenate([tracking.ravel(), running.ravel()]), self._jacobian

    def residual_curvature(self, z: np.ndarray) -> np.ndarray:
        """Zero: the residuals are affine in z (h is fixed, so the effort scale is too)."""
        size = STATE_SIZE + CONTROL_SIZE + 1
        return np.zeros((self.layout.n_intervals, size, size))

    def linear_gradient(self) -> np.ndarray:
        return np.zeros(self.layout.size)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """X_0 and U free; h fixed at T_OC."""
        n_params = STATE_SIZE + CONTROL_SIZE * self.layout.n_intervals + 1
        lower = np.full(n_params, -np.inf)
        upper = np.full(n_params, np.inf)
        lower[-1] = upper[-1] = self.settings.step
        return lower, upper


@dataclass(frozen=True)
class PredictedPath:
    """Predicted poses (M, 3) at times t (M,): from the last measurement on."""

    t: np.ndarray
    poses: np.ndarray

    @property
    def final_pose(self) -> np.ndarray:
        return self.poses[-1]

    @property
    def d_pred(self) -> float:
        """Distance (m) between the first and the last predicted point."""
        return float(np.hypot(*(self.poses[-1, :2] - self.poses[0, :2])))


@dataclass(frozen=True)
class PredictionUpdate:
    """One update: the path (None if the solve failed) and the solution for warm starts."""

    path: PredictedPath | None
    z: np.ndarray | None
    success: bool
    iterations: int
    message: str
    solve_time_s: float


def shift_solution(layout: Layout, z: np.ndarray, coriolis: float = 0.0) -> np.ndarray:
    """The solution one sample later: drop the first node, append a zero-control step."""
    n_states = (layout.n_intervals + 1) * STATE_SIZE
    shifted = np.empty_like(z)
    shifted[:n_states - STATE_SIZE] = z[STATE_SIZE:n_states]
    shifted[n_states - STATE_SIZE:n_states] = rollout_compiled(
        z[n_states - STATE_SIZE:n_states], np.zeros((1, CONTROL_SIZE)), z[-1], coriolis)[1]
    shifted[n_states:-1 - CONTROL_SIZE] = z[n_states + CONTROL_SIZE:-1]
    shifted[-1 - CONTROL_SIZE:] = 0.0, 0.0, 0.0, z[-1]
    return shifted


def guess_from_measurements(layout: Layout, measured: np.ndarray, h: float,
                            coriolis: float = 0.0) -> np.ndarray:
    """A cold start: measured poses, finite-difference velocities, then no control."""
    n0 = len(measured)
    rate = np.gradient(measured, h, axis=0)
    c, s = np.cos(measured[:, 2]), np.sin(measured[:, 2])
    velocity = np.column_stack([c * rate[:, 0] + s * rate[:, 1],
                                -s * rate[:, 0] + c * rate[:, 1], rate[:, 2]])
    states = np.zeros((layout.n_intervals + 1, STATE_SIZE))
    states[:n0] = np.column_stack([measured, velocity])
    controls = np.zeros((layout.n_intervals, CONTROL_SIZE))
    controls[:n0 - 1] = np.diff(velocity, axis=0) / h
    states[n0 - 1:] = rollout(states[n0 - 1], controls[n0 - 1:], h, coriolis)
    return layout.join(states, controls, h)


def unwrap_measurements(poses: np.ndarray, reference_heading: float | None) -> np.ndarray:
    """Poses with theta unwrapped (each step taken modulo 2*pi into [-pi, pi], as
    `numpy.unwrap`), on the 2*pi branch nearest `reference_heading`."""
    measured = np.array(poses, dtype=float)
    steps = np.diff(measured[:, 2])
    measured[1:, 2] -= TWO_PI * np.cumsum(np.round(steps / TWO_PI))
    if reference_heading is not None:
        measured[:, 2] += TWO_PI * round((reference_heading - measured[0, 2]) / TWO_PI)
    return measured


class PathPredictor:
    """Online prediction for one (N0, N_OC): one problem and one solver, built once."""

    def __init__(self, settings: PredictionSettings = PredictionSettings(),
                 weights: CostWeights = PAPER_WEIGHTS) -> None:
        self.settings = settings
        self.problem = PredictionProblem(settings, weights)
        self.solver = CollocationGaussNewton(self.problem, settings.solver)

    @property
    def layout(self) -> Layout:
        return self.problem.layout

    def update(self, poses: np.ndarray, t_last: float, previous: np.ndarray | None = None,
               max_iterations: int | None = None) -> PredictionUpdate:
        """Fit the last N0 `poses` (oldest first, the newest taken at `t_last`) and predict.

        `previous` is the last update's solution (warm start, shifted by one sample);
        without it the solve starts cold from the measurements.
        """
        began = time.perf_counter()
        poses = np.asarray(poses, dtype=float)
        settings = self.settings
        if poses.shape != (settings.n0, 3) or not np.isfinite(poses).all():
            return PredictionUpdate(None, None, False, 0, "non-finite or mis-shaped poses",
                                    time.perf_counter() - began)
        if previous is not None:
            z0 = shift_solution(self.layout, previous, self.problem.coriolis)
            measured = unwrap_measurements(poses, self.layout.split(z0)[0][0, 2])
            budget = settings.update_iterations
        else:
            measured = unwrap_measurements(poses, None)
            z0 = guess_from_measurements(self.layout, measured, settings.step,
                                         self.problem.coriolis)
            budget = settings.cold_iterations
        self.problem.set_measurements(measured)
        result = self.solver.solve(z0, budget if max_iterations is None else max_iterations)
        return self._update(result, poses[-1, 2], t_last, time.perf_counter() - began)

    def _update(self, result: SolveResult, heading: float, t_last: float, elapsed: float
                ) -> PredictionUpdate:
        if not result.success:
            return PredictionUpdate(None, None, False, result.iterations, result.message, elapsed)
        n0 = self.settings.n0
        poses = self.layout.split(result.z)[0][n0 - 1:, :3].copy()
        poses[:, 2] += TWO_PI * round((heading - poses[0, 2]) / TWO_PI)
        path = PredictedPath(t=t_last + self.settings.step * np.arange(len(poses)), poses=poses)
        return PredictionUpdate(path, result.z, True, result.iterations, result.message, elapsed)
