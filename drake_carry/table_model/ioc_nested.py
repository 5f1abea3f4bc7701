"""Choosing the IOC recipe by cross-validation, and estimating that choice's error.

A recipe is an `IocSettings` (which terms are free, the prior's strength, the restart
schedule, ...). `select_and_fit` runs, for each candidate recipe, a K-fold
cross-validation by goal on the trajectories it is given, keeps the candidate whose
left-out trajectories score best on the criterion (mean per trajectory), and fits it on
all of them. That is the whole fitting procedure; `nested_cross_validate` estimates its
error on goals it has not seen: for each goal, `select_and_fit` on the other goals, then
scored on that goal. So the reported error is the procedure's, selection included, not
that of its best run.

The same recipe fitted on the same goals gives the same fit (the search is
deterministic), and the nesting asks for many such twins (leave-one-goal-out inside
leave-one-goal-out: 28 distinct training sets out of 56 fits on seven goals), so each
is computed once (`SharedFits`) and logged as the fold `<recipe>|<its training goals>`;
a run resumes where it stopped. All searches run at once on an engine of several
workers (threads sharing the engine).
"""

from __future__ import annotations

import threading
from concurrent.futures import Future
from dataclasses import dataclass

import numpy as np

from drake_carry.errors import BadInput
from drake_carry.study.data import MeanTrajectory
from drake_carry.table_model.comparison import Comparison
from drake_carry.table_model.ioc import (
    Fit,
    FoldResult,
    IocSettings,
    cross_validate,
    fit,
    goal_folds,
    run_together,
    score,
)
from drake_carry.table_model.ioc_evaluation import InnerSolver
from drake_carry.table_model.ioc_log import EvaluationLog


def candidate_name(settings: IocSettings) -> str:
    """`<model> prior <lambda>`: how logs and reports name a candidate recipe."""
    return f"{settings.model} prior {settings.prior:g}"


@dataclass(frozen=True)
class Selection:
    """The candidates' inner cross-validation, the chosen one and its fit on all."""

    candidates: list[IocSettings]
    inner: list[list[FoldResult]]   # per candidate, its inner folds
    errors: list[float]             # per candidate: mean criterion per left-out trajectory
                                    # (none for a single candidate)
    chosen: int
    fit: Fit

    @property
    def chosen_name(self) -> str:
        return candidate_name(self.candidates[self.chosen])


@dataclass(frozen=True)
class NestedFold:
    """An outer fold: the selection made without `goal`, and its comparisons on it."""

    goal: str
    selection: Selection
    left_out: list[Comparison]


def check_candidates(candidates: list[IocSettings]) -> None:
    """At least one candidate, all scored by the same criterion, all named apart."""
    if not candidates:
        raise BadInput("the recipe selection needs at least one candidate")
    if len({c.criterion for c in candidates}) != 1:
        raise BadInput("the candidate recipes must share one criterion to be compared")
    names = [candidate_name(c) for c in candidates]
    if len(set(names)) != len(names):
        raise BadInput(f"candidate recipes must differ in model or prior, got {names}")


def inner_error(folds: list[FoldResult], criterion: str) -> float:
    """The criterion's mean per left-out trajectory over the folds."""
    return float(np.mean([score(c, criterion) for f in folds for c in f.left_out]))


class SharedFits:
    """Fits of one run keyed by recipe and training goals: the first thread to ask
    computes one, the others wait for it."""

    def __init__(self, solver: InnerSolver, log: EvaluationLog, max_evaluations: int,
                 stop: threading.Event) -> None:
        self.solver, self.log, self.max_evaluations, self.stop = solver, log, max_evaluations, stop
        self._fits: dict[str, Future] = {}
        self._lock = threading.Lock()

    def fit(self, trajectories: list[MeanTrajectory], settings: IocSettings) -> Fit:
        goals = "+".join(sorted({m.goal for m in trajectories}))
        name = f"{candidate_name(settings)}|{goals}"
        with self._lock:
            future = self._fits.get(name)
            owner = future is None
            if owner:
                future = self._fits[name] = Future()
        if not owner:
            return future.result()
        try:
            result = fit(trajectories, settings, self.solver, self.log, self.max_evaluations,
                         fold=name, stop=self.stop)
        except BaseException as error:
            future.set_exception(error)
            raise
        future.set_result(result)
        return result


def select_and_fit(trajectories: list[MeanTrajectory], candidates: list[IocSettings],
                   fits: SharedFits, inner_folds: int) -> Selection:
    """Cross-validate every candidate on `trajectories` (`inner_folds`: see
    `ioc.goal_folds`), choose the best and fit it on all of them. A single candidate
    has nothing to be chosen against: it is fitted on all of them at once, with no inner
    cross-validation (no inner folds, no errors)."""
    check_candidates(candidates)
    if len(candidates) == 1:
        return Selection(candidates, [[]], [], 0, fits.fit(trajectories, candidates[0]))
    solver = fits.solver

    def validated(settings: IocSettings) -> list[FoldResult]:
        return cross_validate(trajectories, settings, solver, fits.log, fits.max_evaluations,
                              n_folds=inner_folds, stop=fits.stop,
                              fitter=lambda kept, _name, _position: fits.fit(kept, settings))

    inner = run_together([lambda c=c: validated(c) for c in candidates],
                         solver.engine.workers > 1, fits.stop)
    errors = [inner_error(folds, candidates[0].criterion) for folds in inner]
    chosen = int(np.argmin(errors))
    return Selection(candidates, inner, errors, chosen, fits.fit(trajectories, candidates[chosen]))


def nested_cross_validate(trajectories: list[MeanTrajectory], candidates: list[IocSettings],
                          solver: InnerSolver, log: EvaluationLog, max_evaluations: int,
                          inner_folds: int = 0) -> tuple[list[NestedFold], Selection]:
    """Leave-one-goal-out around `select_and_fit`, and `select_and_fit` on everything
    (the recipe's fit to ship), all run at once."""
    check_candidates(candidates)
    goals = [g for (g,) in goal_folds([m.goal for m in trajectories])]
    if len(goals) < 3:
        raise BadInput("nested cross-validation needs trajectories to at least three goals")
    fits = SharedFits(solver, log, max_evaluations, threading.Event())

    def outer(goal: str) -> NestedFold:
        kept = [m for m in trajectories if m.goal != goal]
        selection = select_and_fit(kept, candidates, fits, inner_folds)
        left_out = [m for m in trajectories if m.goal == goal]
        return NestedFold(goal, selection, solver.solve(selection.fit.weights, left_out))

    jobs = [lambda g=g: outer(g) for g in goals]
    jobs.append(lambda: select_and_fit(trajectories, candidates, fits, inner_folds))
    *folds, final = run_together(jobs, solver.engine.workers > 1, fits.stop)
    return folds, final
