"""Inverse optimal control (IOC): the cost weights that best reproduce measured paths.

Bilevel, as in the paper (Sec. II-B.2): an outer derivative-free search over the
weights (scipy's Nelder-Mead, or Powell) whose every evaluation runs the inner OC solve
from each measured mean trajectory's first pose to its last and scores the result.

Criterion, summed over trajectories (`comparison.py` and `metrics.py` score them):
- `paper`: d_xy + d_theta (the paper's, Eq. 1);
- `timed`: also d_xy_time + |T / T_human - 1|, fitting the speed profile and duration;
- `bars`: the same four scores, each divided by the bar a shipped fit must meet on the
  mean over the paths (`BARS`: 0.045 m, 0.08 rad, 0.10 m, 12 %), so the sum weighs each
  score by how much of its bar it uses (d_xy twice as much as in `timed`).
A failed inner solve scores `FAILURE_PENALTY` instead, and is counted.

Models. `paper` searches the paper's nine weights (alpha, beta); `extended` (the
default) also four running terms beyond the paper (gamma: distance to the goal,
v_f^2, v_o^2, omega^2; see `weights.CostWeights`); `jerk` also the jerk term, `trip`
the extended terms and the return trip's time weight instead, `full` all of them but
g6. `reduced` searches g0-g5 but of the paper's weights only a0 (time), a2 (u_vo^2)
and b2 (final speed): on the shared data, putting any other alpha or beta of a `full`
fit back to Eq. 5 moves the timed criterion by less than 1 %. `linear` is `reduced`
with the distance to the goal charged linearly (g6 instead of g0). A searched gamma
term is started at `EXTENSION_START` when the start weights have it off; the weights
not searched keep their start values.

Rests. `linear-rest` searches what `linear` does and also fits the rests the table
holds at both ends (`CostWeights.rest_s`). They do not change the optimal motion, only
its timing, so each evaluation fits them to its own motions (`fitted_rests`: the
criterion's minimum over the two rests, a small bounded search from `REST_START`)
instead of the outer search carrying two more dimensions. `coriolis-rest` also searches
kappa (`CostWeights.coriolis`, see `dynamics`, started at `CORIOLIS_START` when off, at
most 1): how much of the table's turn its velocity does not follow for free, so how
far a table that turns on its way is drawn into an arc. `lateral-rest` also searches
lambda (`CostWeights.return_lateral`, started at `RETURN_LATERAL_START` when off, at
most 1): how little a return trip's goal distance counts the offset across the goal's
heading.

Parametrisation. The discrete cost (see `generation.py`) is linear in the weights
jointly: a0 multiplies the duration, the others scale squared residuals, and neither
the step bounds nor the solver's relative tolerances depend on them. Scaling all of them
by c > 0 scales the cost by c and leaves every optimal trajectory unchanged (checked by
a test), so one weight is redundant: a1 stays at its start value and the search runs
over the natural logarithms of the others (positive, scale-free, bounded to
[1e-9, 1e4]). Weights that the criterion cannot see (e.g. a4 ~ 1e-7) simply stay put.

Prior. With `prior` = lambda > 0 the search minimises the criterion plus
lambda n_traj mean_i (ln w_i - ln w0_i)^2 over the searched weights, w0 the start
point: the weights stay near the start unless the data pulls them away, by an amount
that does not depend on how many trajectories a fold holds. The log and the reports
keep the criterion alone.

Inner solves start cold by default, exactly as `drake-carry compare` solves. Warm
starts (`warm_start=True`: per trajectory, from the previous evaluation's solution)
save about a third of the Newton iterations, but the OC problem has nearly equal local
minima for some trajectories (e.g. the table's heading bulging either way on
d1_p4_jaune_1: costs 0.40471 and 0.40480, d_theta 0.02 and 0.16 rad), so a warm start
can keep a basin that a cold start would not reach: the search then optimises what
`compare` does not see. The search is deterministic given the seed, which rotates the
initial simplex (Nelder-Mead) or orders the weights' line searches (Powell); resuming
a warm-started run reproduces it only to the solver's tolerance (its first new
evaluation starts cold).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from typing import Callable, Sequence, TypeVar

import numpy as np
import scipy.optimize
from tqdm import tqdm

from drake_carry.errors import BadInput
from drake_carry.study.data import MeanTrajectory
from drake_carry.table_model.comparison import Comparison
from drake_carry.table_model.generation import GeneratorSettings, TableTrajectory
from drake_carry.table_model.ioc_evaluation import InnerSolver
from drake_carry.table_model.ioc_log import EvaluationLog, LoggedEvaluation
from drake_carry.table_model.weights import MAX_REST_S, PAPER_WEIGHTS, CostWeights

CRITERIA = ("paper", "timed", "bars")
METHODS = ("nelder-mead", "powell")
GAMMA_FIRST = 9                      # where gamma starts in the weight vector
SCALE_INDEX = 1                      # a1, fixed: it sets the scale of the cost
PAPER_FREE = tuple(i for i in range(GAMMA_FIRST) if i != SCALE_INDEX)
ALL_GAMMA = tuple(range(GAMMA_FIRST, GAMMA_FIRST + 7))
REST_FIRST = GAMMA_FIRST + len(ALL_GAMMA)  # where the two rests start in the vector
REST_INDICES = (REST_FIRST, REST_FIRST + 1)
CORIOLIS_INDEX = REST_FIRST + 2      # kappa, after the rests
RETURN_LATERAL_INDEX = CORIOLIS_INDEX + 1  # lambda, last
SIX_GAMMA = ALL_GAMMA[:6]            # g0-g5: all but the linear goal distance
# Per model, the indices of the weight vector (alpha, beta, gamma) its search moves.
MODEL_WEIGHTS = {
    "paper": PAPER_FREE,
    "extended": PAPER_FREE + ALL_GAMMA[:4],
    "jerk": PAPER_FREE + ALL_GAMMA[:5],
    "trip": PAPER_FREE + ALL_GAMMA[:4] + ALL_GAMMA[5:6],
    "full": PAPER_FREE + SIX_GAMMA,
    "reduced": (0, 2, 7) + SIX_GAMMA,  # a0, a2, b2
    "linear": (0, 2, 7) + ALL_GAMMA[1:],  # reduced, the goal distance linear (g6, not g0)
}
MODEL_WEIGHTS["linear-rest"] = MODEL_WEIGHTS["linear"]
MODEL_WEIGHTS["coriolis-rest"] = MODEL_WEIGHTS["linear"] + (CORIOLIS_INDEX,)
MODEL_WEIGHTS["lateral-rest"] = MODEL_WEIGHTS["coriolis-rest"] + (RETURN_LATERAL_INDEX,)
# the models whose evaluations fit the rests
REST_MODELS = ("linear-rest", "coriolis-rest", "lateral-rest")
MODELS = tuple(MODEL_WEIGHTS)
# s: where `fitted_rests` starts, near the shared paths' rests (speed under 5 % of its
# peak for 0.3-0.5 s at the start, 0.6-1.1 s at the end, part of it the motion's own).
REST_START = (0.2, 0.5)
# Each gamma weight's start when the start point has it off: where it begins to matter.
# g0-g3 and g5 at 1e-3; the jerk at 10 (its effect on the shared paths grows from ~1e-3 m
# of d_xy at 10 to ~0.03 m at 1000).
EXTENSION_START = (1e-3, 1e-3, 1e-3, 1e-3, 10.0, 1e-3, 1e-3)
# kappa's start when the start point has it off: halfway between the paper's frame
# velocities (0) and the table's acceleration (1).
CORIOLIS_START = 0.5
# lambda's start when the start point has it off (1, the plain distance).
RETURN_LATERAL_START = 0.5
LOG_BOUNDS = (math.log(1e-9), math.log(1e4))
LOG_UNIT_MAX = 0.0                   # ln 1: kappa and lambda are at most 1
UNIT_INDICES = (CORIOLIS_INDEX, RETURN_LATERAL_INDEX)
# `bars`: the bar on each score's mean over the paths (d_xy m, d_theta rad, d_xy_time m,
# mean abs duration error), issue 17's.
BARS = {"d_xy": 0.045, "d_theta": 0.08, "d_xy_time": 0.10, "duration": 0.12}
FAILURE_PENALTY = 10.0               # per failed inner solve (typical scores: 0.1-0.5)
FULL_FOLD = "all"
T = TypeVar("T")


@dataclass(frozen=True)
class IocSettings:
    """What defines an IOC run (all of it is recorded in the evaluation log)."""

    criterion: str = "paper"
    model: str = "extended"
    method: str = "nelder-mead"
    seed: int = 0
    initial_weights: CostWeights = PAPER_WEIGHTS
    initial_step: float = 1.0        # natural-log size of the initial simplex / directions
    restart_every: int = 150         # Nelder-Mead: evaluations per run before a restart
    prior: float = 0.0               # lambda: pull towards the start weights, in log space
    warm_start: bool = False
    generator: GeneratorSettings = field(default_factory=GeneratorSettings)

    def __post_init__(self) -> None:
        if self.criterion not in CRITERIA:
            raise BadInput(f"criterion must be one of {', '.join(CRITERIA)}")
        if self.method not in METHODS:
            raise BadInput(f"method must be one of {', '.join(METHODS)}")
        if self.model not in MODELS:
            raise BadInput(f"model must be one of {', '.join(MODELS)}")
        if self.model == "paper" and self.initial_weights.extended:
            raise BadInput("the start weights use terms beyond the paper's model (gamma); "
                           "fit them with the extended model")
        if not self.initial_step > 0:
            raise BadInput("the initial step must be positive")
        if self.restart_every < 0:
            raise BadInput("the restart interval must be non-negative (0: no restarts)")
        if not (math.isfinite(self.prior) and self.prior >= 0):
            raise BadInput(f"the prior's strength must be a finite number >= 0, got {self.prior}")


def weight_vector(weights: CostWeights) -> np.ndarray:
    """(a0..a4, b0..b3, g0..g6, r0, r1, kappa, lambda)."""
    return np.array(weights.values, dtype=float)


def vector_weights(vector: np.ndarray) -> CostWeights:
    values = [float(v) for v in vector]
    return CostWeights(tuple(values[:5]), tuple(values[5:9]),
                       tuple(values[GAMMA_FIRST:REST_FIRST]),
                       tuple(values[REST_FIRST:CORIOLIS_INDEX]), values[CORIOLIS_INDEX],
                       values[RETURN_LATERAL_INDEX])


def start_vector(settings: IocSettings) -> np.ndarray:
    """The search's start point: the initial weights, with every gamma term the model
    searches turned on at `EXTENSION_START` if it was off, kappa at `CORIOLIS_START` and
    lambda at `RETURN_LATERAL_START` (off: 1)."""
    vector = weight_vector(settings.initial_weights)
    searched = searched_indices(settings)
    searched = searched[searched >= GAMMA_FIRST]
    starts = np.append(EXTENSION_START, [0.0, 0.0, CORIOLIS_START, RETURN_LATERAL_START])
    off = weight_vector(PAPER_WEIGHTS)[searched]
    vector[searched] = np.where(vector[searched] == off, starts[searched - GAMMA_FIRST],
                                vector[searched])
    return vector


def log_bounds(searched: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The bounds of the searched log-weights: `LOG_BOUNDS`, kappa and lambda at most 1."""
    lower = np.full(len(searched), LOG_BOUNDS[0])
    upper = np.where(np.isin(searched, UNIT_INDICES), LOG_UNIT_MAX, LOG_BOUNDS[1])
    return lower, upper


def searched_indices(settings: IocSettings) -> np.ndarray:
    """Indices of the weight vector the search moves (never a1, the scale)."""
    return np.array(MODEL_WEIGHTS[settings.model], dtype=int)


def score(comparison: Comparison, criterion: str) -> float:
    """One trajectory's share of the criterion."""
    if not comparison.generated.success:
        return FAILURE_PENALTY
    scores = {"d_xy": comparison.d_xy, "d_theta": comparison.d_theta,
              "d_xy_time": comparison.d_xy_time, "duration": abs(comparison.duration_error)}
    if criterion == "paper":
        value = scores["d_xy"] + scores["d_theta"]
    elif criterion == "timed":
        value = sum(scores.values())
    else:
        value = sum(scores[name] / bar for name, bar in BARS.items())
    return value if math.isfinite(value) else FAILURE_PENALTY


def fitted_rests(comparisons: list[Comparison], criterion: str) -> tuple[float, float]:
    """The rests (s, each in [0, MAX_REST_S]) that minimise the criterion summed over
    `comparisons` (their motions' timing only: d_xy does not depend on them).
    Deterministic: a bounded Nelder-Mead from `REST_START`, to about 5 ms."""
    def criterion_at(rest: np.ndarray) -> float:
        rest_s = (float(rest[0]), float(rest[1]))
        return sum(score(c.with_rests(rest_s), criterion) for c in comparisons)

    result = scipy.optimize.minimize(criterion_at, REST_START, method="Nelder-Mead",
                                     bounds=[(0.0, MAX_REST_S)] * 2,
                                     options={"xatol": 5e-3, "fatol": 1e-4, "maxfev": 200})
    return float(result.x[0]), float(result.x[1])


def data_fingerprint(trajectories: list[MeanTrajectory]) -> str:
    """A digest of the measured data a run fits (names, poses, durations)."""
    digest = hashlib.sha256()
    for measured in trajectories:
        digest.update(measured.name.encode())
        digest.update(np.ascontiguousarray(measured.table, dtype=float).tobytes())
        digest.update(np.float64(measured.duration_s).tobytes())
    return digest.hexdigest()[:16]


def run_config(settings: IocSettings, trajectories: list[MeanTrajectory]) -> dict:
    """The identity of a run, as JSON-ready values (compared on resume)."""
    config = {"settings": asdict(settings), "data": data_fingerprint(trajectories),
              "trajectories": [m.name for m in trajectories]}
    return json.loads(json.dumps(config))


@dataclass(frozen=True)
class Fit:
    """The best weights found for one fold and what it took."""

    fold: str
    weights: CostWeights
    criterion: float          # what the search minimised: the criterion, plus the prior's term
    evaluations: int          # all evaluations of the fold, resumed ones included
    new_evaluations: int      # those computed by this run
    failures: int             # failed inner solves in this run's evaluations
    inner_iterations: int     # Newton iterations of this run's inner solves
    wall_s: float


# A fold's fit: (trajectories, the fold's name, its progress bar's line) -> Fit.
Fitter = Callable[[list[MeanTrajectory], str, int], "Fit"]


class _BudgetSpent(Exception):
    """Stops the outer search when the evaluation budget is used up."""


class _Stopped(Exception):
    """Stops a fold's search when another fold has failed or the run was interrupted."""


class _Objective:
    """The criterion as a function of the free log-weights; logs and replays evaluations."""

    def __init__(self, fold: str, trajectories: list[MeanTrajectory], settings: IocSettings,
                 solver: InnerSolver, log: EvaluationLog, budget: int, progress: bool,
                 position: int, stop: threading.Event | None) -> None:
        self.fold, self.trajectories, self.settings = fold, trajectories, settings
        self.solver, self.log, self.budget, self.stop = solver, log, budget, stop
        self.replay = log.previous(fold)
        self.start = start_vector(settings)
        self.searched = searched_indices(settings)
        self.bounds = log_bounds(self.searched)
        self.prior_centre = np.clip(np.log(self.start[self.searched]), *self.bounds)
        self.count = self.failures = self.iterations = 0
        self.best: tuple[float, CostWeights] | None = None
        self.best_point: np.ndarray | None = None  # the best evaluation's log-weights
        self.warm: list[TableTrajectory | None] = [None] * len(trajectories)
        self.bar = tqdm(total=budget, desc=f"ioc {fold}", unit="eval", disable=not progress,
                        initial=0, dynamic_ncols=True, position=position)

    def weights(self, x: np.ndarray) -> CostWeights:
        vector = self.start.copy()
        vector[self.searched] = np.exp(np.clip(x, *self.bounds))
        return vector_weights(vector)

    def __call__(self, x: np.ndarray) -> float:
        if self.count >= self.budget:
            raise _BudgetSpent
        if self.stop is not None and self.stop.is_set():
            raise _Stopped
        weights = self.weights(x)
        if self.count < len(self.replay):
            value, weights = self._replayed(self.replay[self.count], weights)
        else:
            value, weights = self._evaluated(weights)
        value += self.penalty(x)
        if self.best is None or value < self.best[0]:
            self.best = (value, weights)
            self.best_point = np.clip(x, *self.bounds)
        self.count += 1
        self.bar.update(1)
        self.bar.set_postfix(best=f"{self.best[0]:.4f}")
        return value

    def penalty(self, x: np.ndarray) -> float:
        """The prior's term: lambda n_traj mean (ln w - ln w0)^2 (zero without a prior)."""
        if self.settings.prior == 0.0:
            return 0.0
        offset = np.clip(x, *self.bounds) - self.prior_centre
        return self.settings.prior * len(self.trajectories) * float(np.mean(offset ** 2))

    def _replayed(self, row: LoggedEvaluation, weights: CostWeights
                  ) -> tuple[float, CostWeights]:
        """The logged criterion and weights (with their fitted rests, if fitted)."""
        asked = weight_vector(weights)
        compared = [i for i in range(len(asked))
                    if i not in REST_INDICES or self.settings.model not in REST_MODELS]
        if [row.weights[i] for i in compared] != list(asked[compared]):
            raise BadInput(f"--resume: evaluation {row.evaluation} of fold {self.fold} in the "
                           "log has other weights than this run asks for (log not from this "
                           "run's seed and config, or edited)")
        return row.criterion, vector_weights(np.array(row.weights))

    def _evaluated(self, weights: CostWeights) -> tuple[float, CostWeights]:
        """Solve, score and log `weights`; with a rest model, at the rests that fit."""
        began = time.perf_counter()
        starts = self.warm if self.settings.warm_start else None
        comparisons = self.solver.solve(weights, self.trajectories, starts)
        failures = sum(not c.generated.success for c in comparisons)
        if self.settings.model in REST_MODELS and not failures:
            rest_s = fitted_rests(comparisons, self.settings.criterion)
            weights = dataclasses.replace(weights, rest_s=rest_s)
            comparisons = [c.with_rests(rest_s) for c in comparisons]
        iterations = sum(c.generated.iterations for c in comparisons)
        for i, c in enumerate(comparisons):
            if c.generated.success:
                self.warm[i] = c.generated
        value = float(sum(score(c, self.settings.criterion) for c in comparisons))
        self.failures += failures
        self.iterations += iterations
        self.log.append(LoggedEvaluation(
            fold=self.fold, evaluation=self.count, criterion=value,
            weights=tuple(weight_vector(weights)),
            d_xy_mean=float(np.mean([c.d_xy for c in comparisons])),
            d_theta_mean=float(np.mean([c.d_theta for c in comparisons])),
            d_xy_time_mean=float(np.mean([c.d_xy_time for c in comparisons])),
            duration_abs_error_mean=float(np.mean([abs(c.duration_error)
                                                   for c in comparisons])),
            failures=failures, inner_iterations=iterations,
            wall_s=time.perf_counter() - began))
        return value, weights


def _nelder_mead(objective: _Objective, x0: np.ndarray, step: float,
                 rng: np.random.Generator, budget: int) -> None:
    """One Nelder-Mead run from x0 on a randomly rotated simplex, of at most `budget`
    evaluations."""
    n = len(x0)
    rotation, _ = np.linalg.qr(rng.standard_normal((n, n)))
    simplex = np.clip(np.vstack([x0, x0 + step * rotation.T]), *objective.bounds)
    scipy.optimize.minimize(objective, x0, method="Nelder-Mead",
                            bounds=list(zip(*objective.bounds)),
                            options={"initial_simplex": simplex, "adaptive": True,
                                     "maxfev": budget, "maxiter": 10**9,
                                     "xatol": 1e-4, "fatol": 1e-7})


def _search(objective: _Objective, settings: IocSettings) -> None:
    x0 = np.log(start_vector(settings)[searched_indices(settings)])
    if not np.all(np.isfinite(x0)):
        raise BadInput("initial weights must be positive to be searched in log space")
    x0 = np.clip(x0, *objective.bounds)
    n = len(x0)
    rng = np.random.default_rng(settings.seed)
    try:
        if settings.method == "nelder-mead":
            # Restarts from the best point on a fresh simplex: a long run's simplex
            # flattens along the directions it has stopped exploring.
            while objective.count < objective.budget:
                run_budget = objective.budget - objective.count
                if settings.restart_every > 0:
                    run_budget = min(run_budget, settings.restart_every)
                _nelder_mead(objective, x0, settings.initial_step, rng, run_budget)
                x0 = objective.best_point
        else:  # one weight at a time, in a seeded order; the objective clips to the bounds
            directions = settings.initial_step * np.eye(n)[rng.permutation(n)]
            scipy.optimize.minimize(objective, x0, method="Powell",
                                    options={"direc": directions, "maxfev": 10**9,
                                             "xtol": 1e-3, "ftol": 1e-6})
    except _BudgetSpent:
        pass


def fit(trajectories: list[MeanTrajectory], settings: IocSettings, solver: InnerSolver,
        log: EvaluationLog, max_evaluations: int, fold: str = FULL_FOLD,
        progress: bool = False, position: int = 0, stop: threading.Event | None = None
        ) -> Fit:
    """Search the weights minimising the criterion on `trajectories`.

    Evaluations already in `log` for `fold` are replayed (checked, not recomputed); the
    search stops after `max_evaluations` in all, or when it converges (or, once `stop`
    is set, at its next evaluation). `position`: the progress bar's line.
    """
    if not trajectories:
        raise BadInput(f"fold {fold}: no trajectories to fit")
    if max_evaluations < 1:
        raise BadInput("--max-evals must be at least 1")
    began = time.perf_counter()
    objective = _Objective(fold, trajectories, settings, solver, log, max_evaluations,
                           progress, position, stop)
    try:
        _search(objective, settings)
    finally:
        objective.bar.close()
    if objective.best is None:
        raise BadInput(f"fold {fold}: no evaluation was made")
    value, weights = objective.best
    return Fit(fold=fold, weights=weights, criterion=value, evaluations=objective.count,
               new_evaluations=max(0, objective.count - len(objective.replay)),
               failures=objective.failures, inner_iterations=objective.iterations,
               wall_s=time.perf_counter() - began)


@dataclass(frozen=True)
class FoldResult:
    """A cross-validation fold: the fit without the goals of `goal` (their names joined
    by '+') and its comparisons on them."""

    goal: str
    fit: Fit
    left_out: list[Comparison]


def goal_folds(goals: Sequence[str], n_folds: int = 0) -> list[tuple[str, ...]]:
    """The held-out goal sets of a K-fold cross-validation by goal: the sorted goals
    dealt in turn to `n_folds` sets; 0 (or at least as many folds as goals): one goal
    each, leave-one-goal-out."""
    goals = sorted(set(goals))
    if len(goals) < 2:
        raise BadInput("cross-validation needs trajectories to at least two goals")
    if n_folds < 0 or n_folds == 1:
        raise BadInput(f"cross-validation needs 0 (one goal a fold) or at least 2 folds, "
                       f"got {n_folds}")
    count = len(goals) if n_folds == 0 else min(n_folds, len(goals))
    return [tuple(goals[i::count]) for i in range(count)]


def run_together(jobs: list[Callable[[], T]], parallel: bool,
                 stop: threading.Event) -> list[T]:
    """The jobs' results in order: one thread each when `parallel` (their inner solves
    share the engine), else one after another. The first to fail (or Ctrl-C) sets
    `stop`, which stops the others at their next evaluation."""
    if not parallel:
        return [job() for job in jobs]
    executor = ThreadPoolExecutor(len(jobs), thread_name_prefix="ioc-fold")
    try:
        futures = [executor.submit(job) for job in jobs]
        return [future.result() for future in futures]
    except BaseException:
        stop.set()
        raise
    finally:
        executor.shutdown(wait=False, cancel_futures=True)


def cross_validate(trajectories: list[MeanTrajectory], settings: IocSettings,
                   solver: InnerSolver, log: EvaluationLog, max_evaluations: int,
                   progress: bool = False, n_folds: int = 0,
                   stop: threading.Event | None = None,
                   fitter: Fitter | None = None) -> list[FoldResult]:
    """For each fold's goals (both directions together): fit on the others, score them.

    `n_folds`: see `goal_folds`. Each fold's fit is `fit` under the fold's goals as its
    name in the log, unless a `fitter` (trajectories, name, bar position) is given.
    On an engine of several workers the folds' searches run at once: each search is
    deterministic, so the folds come out as if run one after another.
    """
    folds = goal_folds([m.goal for m in trajectories], n_folds)
    stop = stop if stop is not None else threading.Event()
    if fitter is None:
        def fitter(kept: list[MeanTrajectory], name: str, position: int) -> Fit:
            return fit(kept, settings, solver, log, max_evaluations, fold=name,
                       progress=progress, position=position, stop=stop)

    def fold(position: int, goals: tuple[str, ...]) -> FoldResult:
        kept = [m for m in trajectories if m.goal not in goals]
        left_out = [m for m in trajectories if m.goal in goals]
        name = "+".join(goals)
        result = fitter(kept, name, position)
        return FoldResult(name, result, solver.solve(result.weights, left_out))

    jobs = [functools.partial(fold, position, goals) for position, goals in enumerate(folds)]
    return run_together(jobs, solver.engine.workers > 1, stop)
