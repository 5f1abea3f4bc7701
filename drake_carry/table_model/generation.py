"""Generating a table trajectory between a start and a goal (paper Eq. 3-4).

Discretisation (a documented modelling choice): N explicit-Euler intervals of a
common step h, which is a decision variable, so the duration T = N h is free. The
cost is

    sum_k (h / dt_ref) [a0 + a4 psi_k^2 + dt_ref^2 (a1 u_vf,k^2 + a2 u_vo,k^2 + a3 u_om,k^2)]
    + phi_t(X_N),

plus the extension's running terms (`running_linear_map`) and its jerk term
g4 dt_ref^3 sum_{k=0..N} |U[k] - U[k-1]|^2 / h (U[-1] = U[N] = 0), that is, at
h = dt_ref, g4 times the squared control increments per node: the integral of the
squared jerk scaled like the control terms. The table then leaves rest and comes to
rest smoothly (the acceleration is zero at both ends), as the humans' mean paths do.
The g6 term charges the distance to the goal along the way linearly beyond 0.1 m
(`GoalDistanceTerms`), where g0 charges it squared: its pull towards the goal does
not fade as the table closes in. On a return trip it measures the offset across the
goal's heading lambda times (`CostWeights.return_lateral`): the study's return paths
close the distance along the goal's heading first and the lateral offset last.
The table may also rest, still, for rest_s = (r0, r1) seconds before its motion begins
and after it ends (`CostWeights.rest_s`): the humans' mean paths do, and no motion that
the cost prices can, since time costs a0 whether the table moves or not.
On a `return` trip (carrying the table back to where the carriage began) time costs
a0 + g5 instead of a0: the study's return paths take 0.76-0.88 times as long as the
forward ones to the same goal.

that is, at h = dt_ref = 0.1 s, the per-node sum of the authors' Crocoddyl models with
the control terms expressed as velocity increments per node (u dt_ref)^2. Read as a
plain integral the Eq. 5 weights give ~30 s trajectories; this reading gives human-like
durations (see `drake-carry compare`, which reports them beside the humans').
The goal heading is taken literally: goals theta and theta + 2 pi differ by a turn.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from drake_carry.errors import BadInput
from drake_carry.geometry import wrap_angle
from drake_carry.table_model.dynamics import CONTROL_SIZE, STATE_SIZE, rollout
from drake_carry.table_model.sqp import (
    BlockPattern,
    Layout,
    NewtonShooting,
    SolveResult,
    SolverSettings,
)
from drake_carry.table_model.weights import (
    GOAL_DISTANCE_INDEX,
    JERK_INDEX,
    NO_REST,
    PAPER_WEIGHTS,
    RETURN_TIME_INDEX,
    CostWeights,
)

DT_REF = 0.1
PSI_EPSILON = 1e-4  # m^2: floor of the squared goal distance in the bearing gradient
GOAL_DISTANCE_EPSILON = 0.1  # m: where the g6 goal-distance term turns from squared to linear
GUESS_SPEED = 0.5   # m/s, for the initial guess's duration
GUESS_TURN_RATE = 0.6  # rad/s
TRIPS = ("forward", "return")  # to a goal, or back to where the carriage began


@dataclass(frozen=True)
class GeneratorSettings:
    """Discretisation of the generation problem."""

    n_intervals: int = 50
    dt_ref: float = DT_REF
    min_step: float = 0.02   # s: T >= 1 s at 50 intervals
    max_step: float = 1.0    # s: T <= 50 s
    solver: SolverSettings = SolverSettings()


@dataclass(frozen=True)
class TableTrajectory:
    """A generated trajectory: the optimal motion's states (N+1, 6) at times t (from the
    moment the table starts moving), controls (N, 3); and the rests (s) the table holds
    still before and after that motion (`CostWeights.rest_s`)."""

    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    success: bool
    cost: float
    iterations: int
    solve_time_s: float
    message: str
    rest_s: tuple[float, float] = NO_REST

    @property
    def poses(self) -> np.ndarray:
        """The motion's poses (x, y, theta) at its nodes."""
        return self.states[:, :3]

    @property
    def motion_s(self) -> float:
        """How long the table moves (s)."""
        return float(self.t[-1])

    @property
    def duration_s(self) -> float:
        """The whole trajectory (s): rest, motion, rest."""
        return self.rest_s[0] + self.motion_s + self.rest_s[1]

    def timed_poses(self, samples: int) -> np.ndarray:
        """`samples` poses evenly timed over `duration_s`, the rests included (linear
        between the motion's nodes)."""
        times = np.linspace(0.0, self.duration_s, samples) - self.rest_s[0]
        return np.column_stack([np.interp(times, self.t, self.poses[:, k]) for k in range(3)])

    @property
    def final_pose(self) -> np.ndarray:
        return self.states[-1, :3]


def control_scale(weights: CostWeights, dt_ref: float) -> np.ndarray:
    """c such that an interval's running control cost is (h / dt_ref) |c * U|^2.

    c_i = dt_ref sqrt(a_i): the controls enter as velocity increments per dt_ref.
    Generation and prediction share this scaling.
    """
    return dt_ref * np.sqrt(np.asarray(weights.alpha[1:4], dtype=float))


INTERVAL_SIZE = STATE_SIZE + CONTROL_SIZE  # (X[k], U[k]) columns of a running residual
# The extension terms (CostWeights.gamma), each the state columns it weighs.
EXTENSION_COLUMNS = ((0, 1), (3,), (4,), (5,))  # goal distance (x, y), v_f, v_o, omega


def running_linear_map(weights: CostWeights, dt_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, goal_rows): the running residuals that are linear in (X[k], U[k]).

    An interval's linear running cost is (h / dt_ref) |A (X[k], U[k]) - A_goal|^2, with
    A (m, 9): the scaled controls first (`control_scale`), then one row per state
    column of each extension term that is on. `goal_rows` marks the rows measured from
    the goal (distance to the goal), whose offset is A times the goal's (x, y).
    """
    controls = np.eye(CONTROL_SIZE, INTERVAL_SIZE, STATE_SIZE)
    rows = [controls * control_scale(weights, dt_ref)[:, None]]
    goal_rows = [False] * CONTROL_SIZE
    for index, (weight, columns) in enumerate(zip(weights.gamma[:JERK_INDEX], EXTENSION_COLUMNS)):
        if weight > 0:
            block = np.zeros((len(columns), INTERVAL_SIZE))
            block[np.arange(len(columns)), columns] = np.sqrt(weight)
            rows.append(block)
            goal_rows += [index == 0] * len(columns)
    return np.vstack(rows), np.array(goal_rows)


# (x, y, h) within an interval's (X[k], U[k], h) block
GOAL_DISTANCE_COLUMNS = np.array([0, 1, INTERVAL_SIZE])


class GoalDistanceTerms:
    """The g6 running term of the intervals, c_k = w |e_k|^2 / sqrt(|e_k|^2 + eps^2) with
    e_k = M d_k, d_k = (x, y)[k] - goal, M the distance's metric (`goal_metric`) and
    w = g6 h / dt_ref: squared within eps of the goal, linear beyond, so that its pull
    towards the goal does not fade with the distance as the squared term's (g0) does.
    As residuals r_k = sqrt(w) e_k q_k^(-1/4), q = |e|^2 + eps^2.
    """

    def __init__(self, offsets: np.ndarray, weight: float, metric: np.ndarray) -> None:
        self.offsets, self.weight, self.metric = offsets @ metric.T, weight, metric
        self.q = np.sum(self.offsets ** 2, axis=1) + GOAL_DISTANCE_EPSILON ** 2
        self.residuals = np.sqrt(weight) * self.offsets * self.q[:, None] ** -0.25

    def jacobian(self, h: float) -> np.ndarray:
        """d r_k / d (x, y, h), (N, 2, 3): sqrt(w) (q^-1/4 I - e e^T q^-5/4 / 2) M, then
        r_k / (2 h) (w is proportional to h)."""
        outer = self.offsets[:, :, None] * self.offsets[:, None, :]
        position = np.sqrt(self.weight) * (self.q[:, None, None] ** -0.25 * np.eye(2)
                                           - 0.5 * outer * self.q[:, None, None] ** -1.25)
        return np.concatenate([position @ self.metric, self.residuals[:, :, None] / (2.0 * h)],
                              axis=2)

    def curvature(self, h: float) -> np.ndarray:
        """The Hessian of c_k over (x, y, h) beyond Gauss-Newton's 2 J^T J, (N, 3, 3).

        With u = |e|^2 and psi(u) = u q^(-1/2): psi' = (u + 2 eps^2) / (2 q^1.5),
        psi'' = -(u + 4 eps^2) / (4 q^2.5); c = w psi is linear in h (w = g6 h / dt_ref).
        The Hessian over (e, h) is mapped to (x, y, h) by blockdiag(M, 1) (e is linear in
        (x, y))."""
        u = self.q - GOAL_DISTANCE_EPSILON ** 2
        e = self.offsets
        first = (u + 2 * GOAL_DISTANCE_EPSILON ** 2) / (2.0 * self.q ** 1.5)
        second = -(u + 4 * GOAL_DISTANCE_EPSILON ** 2) / (4.0 * self.q ** 2.5)
        outer = e[:, :, None] * e[:, None, :]
        exact = np.zeros((len(e), 3, 3))
        exact[:, :2, :2] = self.weight * (2 * first[:, None, None] * np.eye(2)
                                          + 4 * second[:, None, None] * outer)
        exact[:, :2, 2] = exact[:, 2, :2] = self.weight / h * 2 * first[:, None] * e
        to_position = np.eye(3)
        to_position[:2, :2] = self.metric
        exact = to_position.T @ exact @ to_position
        jacobian = self.jacobian(h)
        return exact - 2.0 * np.einsum("kri,krj->kij", jacobian, jacobian)


def goal_metric(goal_heading: float, lateral: float) -> np.ndarray:
    """M = diag(1, lateral) R(goal_heading)^T: a world offset as (along, lateral times
    `lateral`) in the goal's frame (at 1 a rotation: the plain distance)."""
    c, s = np.cos(goal_heading), np.sin(goal_heading)
    return np.array([[c, s], [-lateral * s, lateral * c]])


def bearing(states: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """psi = atan2(y_f - y, x_f - x) - theta wrapped to [-pi, pi), and d psi/d(x, y, theta)."""
    dx = goal[0] - states[:, 0]
    dy = goal[1] - states[:, 1]
    psi = wrap_angle(np.arctan2(dy, dx) - states[:, 2])
    rho2 = np.maximum(dx * dx + dy * dy, PSI_EPSILON)
    gradient = np.column_stack([dy / rho2, -dx / rho2, -np.ones(len(states))])
    return psi, gradient


class GenerationProblem:
    """The least-squares form of the generation OC problem for one start and goal.

    Per interval the running residuals are sqrt(h / dt_ref) times: the linear ones
    (`running_linear_map`), then sqrt(a4) psi; then the terminal residuals; then, with
    the jerk term on, sqrt(g4 dt_ref^3 / h) (U[k] - U[k-1]) for k = 0..N.
    """

    def __init__(self, settings: GeneratorSettings, weights: CostWeights) -> None:
        self.settings = settings
        self.layout = Layout(settings.n_intervals)
        self.coriolis = weights.coriolis
        self.start = np.zeros(STATE_SIZE)
        self.goal = np.zeros(3)
        n = settings.n_intervals
        a, b = np.asarray(weights.alpha), np.asarray(weights.beta)
        self._weights = weights
        self._linear_map, self._goal_rows = running_linear_map(weights, settings.dt_ref)
        self._psi_scale = np.sqrt(a[4])
        self._terminal_scale = np.sqrt(np.array([b[0], b[0], b[1], b[2], b[2], b[3]]))
        layout = self.layout
        per_interval = len(self._linear_map) + 1
        running_rows = np.arange(per_interval * n).reshape(n, per_interval)
        running_cols = np.concatenate([layout.state_cols[:-1], layout.control_cols,
                                       np.full((n, 1), layout.step_col)], axis=1)
        jerk_weight = weights.gamma[JERK_INDEX]
        self._jerk_scale = np.sqrt(jerk_weight * settings.dt_ref ** 3)
        jerk_first = per_interval * n + STATE_SIZE
        goal_first = jerk_first + (CONTROL_SIZE * (n + 1) if jerk_weight > 0 else 0)
        self._goal_distance_weight = weights.gamma[GOAL_DISTANCE_INDEX]
        n_residuals = goal_first + (2 * n if self._goal_distance_weight > 0 else 0)
        shape = (n_residuals, layout.size)
        self._goal_distance = BlockPattern(
            goal_first + np.arange(2 * n).reshape(n, 2),
            np.concatenate([layout.state_cols[:-1, :2], np.full((n, 1), layout.step_col)],
                           axis=1), shape)
        self._running = BlockPattern(running_rows, running_cols, shape)
        self._terminal = BlockPattern(per_interval * n + np.arange(STATE_SIZE)[None, :],
                                      layout.state_cols[-1:], shape)
        jerk_rows = jerk_first + np.arange(CONTROL_SIZE * (n + 1)).reshape(n + 1, CONTROL_SIZE)
        # Residual k over (U[k], h) (the last, U[N] = 0, over h only), from the second on
        # over U[k-1].
        self._jerk_current = BlockPattern(jerk_rows[:-1], np.concatenate(
            [layout.control_cols, np.full((n, 1), layout.step_col)], axis=1), shape)
        self._jerk_landing = BlockPattern(jerk_rows[-1:], np.array([[layout.step_col]]), shape)
        self._jerk_previous = BlockPattern(jerk_rows[1:], layout.control_cols, shape)
        self._time_weights = {"forward": a[0], "return": a[0] + weights.gamma[RETURN_TIME_INDEX]}
        self._laterals = {"forward": 1.0, "return": weights.return_lateral}
        self._linear = np.zeros(layout.size)
        self.set_trip("forward")

    def set_trip(self, trip: str) -> None:
        """Price time as on a `forward` or a `return` trip (see `TRIPS`)."""
        if trip not in TRIPS:
            raise BadInput(f"the trip must be one of {', '.join(TRIPS)}, got {trip!r}")
        n, dt_ref = self.layout.n_intervals, self.settings.dt_ref
        self._linear[self.layout.step_col] = self._time_weights[trip] * n / dt_ref
        self._lateral = self._laterals[trip]

    def _linear_residuals(self, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """A (X[k], U[k]) - A_goal per interval, (N, m), before the sqrt(h / dt_ref) scale."""
        values = np.concatenate([states[:-1], controls], axis=1) @ self._linear_map.T
        goal = np.zeros(INTERVAL_SIZE)
        goal[:2] = self.goal[:2]
        return values - np.where(self._goal_rows, self._linear_map @ goal, 0.0)

    def residuals(self, z: np.ndarray) -> tuple[np.ndarray, sp.csc_matrix]:
        states, controls, h = self.layout.split(z)
        dt_ref, n = self.settings.dt_ref, self.layout.n_intervals
        scale = np.sqrt(h / dt_ref)
        psi, psi_gradient = bearing(states[:-1], self.goal)
        inner = np.column_stack([self._linear_residuals(states, controls),
                                 self._psi_scale * psi])
        running = scale * inner
        m = len(self._linear_map)
        blocks = np.zeros((n, m + 1, INTERVAL_SIZE + 1))
        blocks[:, :m, :INTERVAL_SIZE] = scale * self._linear_map
        blocks[:, m, :3] = scale * self._psi_scale * psi_gradient
        blocks[:, :, -1] = inner / (2.0 * np.sqrt(h * dt_ref))
        end = states[-1]
        offset = np.array([end[0] - self.goal[0], end[1] - self.goal[1], end[2] - self.goal[2],
                           end[3], end[4], end[5]])
        terminal = self._terminal_scale * offset
        jacobian = self._running.matrix(blocks) + self._terminal.matrix(
            np.diag(self._terminal_scale)[None])
        residuals = [running.ravel(), terminal]
        if self._jerk_scale > 0:
            jerk = self._jerk_residuals(controls, h)
            gain = self._jerk_scale / np.sqrt(h) * np.eye(CONTROL_SIZE)
            step = -jerk[:, :, None] / (2.0 * h)
            current = np.concatenate([np.broadcast_to(gain, (n, CONTROL_SIZE, CONTROL_SIZE)),
                                      step[:-1]], axis=2)
            jacobian = (jacobian + self._jerk_current.matrix(current)
                        + self._jerk_landing.matrix(step[-1:])
                        + self._jerk_previous.matrix(np.broadcast_to(-gain, (n,) + gain.shape)))
            residuals.append(jerk.ravel())
        if self._goal_distance_weight > 0:
            distance = self._goal_distance_terms(states, h)
            jacobian = jacobian + self._goal_distance.matrix(distance.jacobian(h))
            residuals.append(distance.residuals.ravel())
        return np.concatenate(residuals), jacobian

    def _goal_distance_terms(self, states: np.ndarray, h: float) -> GoalDistanceTerms:
        return GoalDistanceTerms(states[:-1, :2] - self.goal[:2],
                                 self._goal_distance_weight * h / self.settings.dt_ref,
                                 goal_metric(self.goal[2], self._lateral))

    def _jerk_residuals(self, controls: np.ndarray, h: float) -> np.ndarray:
        """sqrt(g4 dt_ref^3 / h) (U[k] - U[k-1]) for k = 0..N with U[-1] = U[N] = 0,
        (N + 1, 3)."""
        rest = np.zeros((1, CONTROL_SIZE))
        increments = np.diff(controls, axis=0, prepend=rest, append=rest)
        return self._jerk_scale / np.sqrt(h) * increments

    def residual_curvature(self, z: np.ndarray) -> np.ndarray:
        """The linear residuals sqrt(h / dt_ref) w(X, U) curve in (X, U, h) jointly; psi's
        curvature is left to Gauss-Newton (its weight is tiny).

        A jerk residual r_k = s (U[k] - U[k-1]) / sqrt(h) curves in (U, h) only:
        2 r_k d2r_k/dU[k]dh = -s r_k h^-1.5 (and the opposite for U[k-1]) and
        2 r_k d2r_k/dh2 = 1.5 r_k^2 / h^2, so every entry sits in interval k's block (the
        landing residual r_N's h term in the last one)."""
        states, controls, h = self.layout.split(z)
        dt_ref = self.settings.dt_ref
        inner = self._linear_residuals(states, controls)
        blocks = np.zeros((self.layout.n_intervals, INTERVAL_SIZE + 1, INTERVAL_SIZE + 1))
        cross = inner @ self._linear_map / dt_ref
        blocks[:, :-1, -1] = blocks[:, -1, :-1] = cross
        blocks[:, -1, -1] = -np.sum(inner ** 2, axis=1) / (2.0 * h * dt_ref)
        if self._jerk_scale > 0:
            jerk = self._jerk_residuals(controls, h)
            control_h = self._jerk_scale * h ** -1.5 * (jerk[1:] - jerk[:-1])
            blocks[:, STATE_SIZE:-1, -1] += control_h
            blocks[:, -1, STATE_SIZE:-1] += control_h
            blocks[:, -1, -1] += 1.5 * np.sum(jerk[:-1] ** 2, axis=1) / h ** 2
            blocks[-1, -1, -1] += 1.5 * np.sum(jerk[-1] ** 2) / h ** 2
        if self._goal_distance_weight > 0:
            at = np.ix_(np.arange(len(blocks)), GOAL_DISTANCE_COLUMNS, GOAL_DISTANCE_COLUMNS)
            blocks[at] += self._goal_distance_terms(states, h).curvature(h)
        return blocks

    def linear_gradient(self) -> np.ndarray:
        return self._linear

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        n_params = STATE_SIZE + CONTROL_SIZE * self.layout.n_intervals + 1
        lower = np.full(n_params, -np.inf)
        upper = np.full(n_params, np.inf)
        lower[:STATE_SIZE] = upper[:STATE_SIZE] = self.start
        lower[-1], upper[-1] = self.settings.min_step, self.settings.max_step
        return lower, upper


def initial_guess(start: np.ndarray, goal: np.ndarray, n_intervals: int,
                  coriolis: float = 0.0) -> tuple[np.ndarray, np.ndarray, float]:
    """A dynamically consistent guess: straight line, smooth speed, heading interpolated
    (`coriolis`: the dynamics' kappa)."""
    distance = float(np.hypot(*(goal[:2] - start[:2])))
    turn = abs(float(goal[2] - start[2]))
    duration = max(2.0, distance / GUESS_SPEED, turn / GUESS_TURN_RATE)
    h = duration / n_intervals
    s = np.linspace(0.0, 1.0, n_intervals + 1)
    profile = s * s * s * (10.0 + s * (-15.0 + 6.0 * s))  # quintic: rest to rest
    poses = start[:3] + profile[:, None] * (goal - start[:3])
    states = np.zeros((n_intervals + 1, STATE_SIZE))
    states[:, :3] = poses
    delta = np.diff(poses, axis=0) / h
    c, s_ = np.cos(poses[:-1, 2]), np.sin(poses[:-1, 2])
    states[:-1, 3] = c * delta[:, 0] + s_ * delta[:, 1]
    states[:-1, 4] = -s_ * delta[:, 0] + c * delta[:, 1]
    states[:-1, 5] = delta[:, 2]
    controls = np.diff(states[:, 3:], axis=0) / h
    if coriolis:  # the velocity's free turn taken out (`dynamics`): u = (w' - e^(-i h r) w) / h
        w = states[:, 3] + 1j * states[:, 4]
        pushes = (w[1:] - np.exp(-1j * h * coriolis * states[:-1, 5]) * w[:-1]) / h
        controls[:, 0], controls[:, 1] = pushes.real, pushes.imag
    states = rollout(states[0], controls, h, coriolis)
    return states, controls, h


def validate_pose(pose, name: str) -> np.ndarray:
    """A finite (x, y, theta) as a float array, or BadInput naming `name`."""
    try:
        array = np.asarray(pose, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise BadInput(f"{name} must be three numbers x y theta, got {pose!r}") from None
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise BadInput(f"{name} must be three finite numbers x y theta, got {list(np.ravel(pose))}")
    return array


class TrajectoryGenerator:
    """Generates OC trajectories for one weight set; reuses its QP program across calls."""

    def __init__(self, weights: CostWeights = PAPER_WEIGHTS,
                 settings: GeneratorSettings = GeneratorSettings()) -> None:
        self.settings = settings
        self.rest_s = weights.rest_s
        self.problem = GenerationProblem(settings, weights)
        self.solver = NewtonShooting(self.problem, settings.solver)

    def generate(self, start, goal, warm_start: TableTrajectory | None = None,
                 trip: str = "forward") -> TableTrajectory:
        """The optimal trajectory from `start` (x, y, theta; at rest) towards `goal`, on
        a `forward` or a `return` trip (`TRIPS`), between the weights' rests."""
        start = validate_pose(start, "start")
        goal = validate_pose(goal, "goal")
        self.problem.set_trip(trip)
        began = time.perf_counter()
        n = self.settings.n_intervals
        self.problem.start = np.concatenate([start, np.zeros(3)])
        self.problem.goal = goal
        if warm_start is not None and len(warm_start.controls) == n:
            h = warm_start.t[1] - warm_start.t[0]
            z0 = self.problem.layout.join(warm_start.states, warm_start.controls, h)
        else:
            z0 = self.problem.layout.join(*initial_guess(self.problem.start, goal, n,
                                                         self.problem.coriolis))
        result = self.solver.solve(z0)
        return self._trajectory(result, time.perf_counter() - began)

    def _trajectory(self, result: SolveResult, elapsed: float) -> TableTrajectory:
        states, controls, h = self.problem.layout.split(result.z)
        return TableTrajectory(
            t=h * np.arange(len(states)), states=states.copy(), controls=controls.copy(),
            success=result.success, cost=result.cost, iterations=result.iterations,
            solve_time_s=elapsed, message=result.message, rest_s=self.rest_s,
        )
