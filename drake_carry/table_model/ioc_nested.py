"""Choosing the IOC recipe by cross-validation, and estimating that choice's error.

A recipe is an `IocSettings` (which terms are free, the prior's strength, the restart
schedule, ...). `select_and_fit` runs, for each candidate recipe, a K-fold
cross-validation by goal on the trajectories it is given, keeps the candidate whose
left-out trajectories score best on the criterion (mean per trajectory), and fits it on
all of them. That is the whole fitting procedure; `nested_cross_validate` estimates its
error on goals it has not seen: for each goal, `select_and_fit` on the other goals, then
scored on that goal. So the reported error is the procedure's, selection included, not
that of its best run.

Every fit is one fold of the evaluation log, named `<outer goal or all>/<candidate>/
<inner fold or all>`, so a run resumes where it stopped. All the searches run at once on
an engine of several workers (threads sharing the engine), each deterministic.
"""

from __future__ import annotations

import functools
import threading
from dataclasses import dataclass

import numpy as np

from drake_carry.errors import BadInput
from drake_carry.study.data import MeanTrajectory
from drake_carry.table_model.comparison import Comparison
from drake_carry.table_model.ioc import (
    FULL_FOLD,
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


def select_and_fit(trajectories: list[MeanTrajectory], candidates: list[IocSettings],
                   solver: InnerSolver, log: EvaluationLog, max_evaluations: int,
                   inner_folds: int, prefix: str = FULL_FOLD,
                   stop: threading.Event | None = None) -> Selection:
    """Cross-validate every candidate on `trajectories` (`inner_folds`: see
    `ioc.goal_folds`), choose the best and fit it on all of them."""
    check_candidates(candidates)
    stop = stop if stop is not None else threading.Event()
    parallel = solver.engine.workers > 1
    jobs = [functools.partial(cross_validate, trajectories, settings, solver, log,
                              max_evaluations, n_folds=inner_folds,
                              prefix=f"{prefix}/{candidate_name(settings)}/", stop=stop)
            for settings in candidates]
    inner = run_together(jobs, parallel, stop)
    errors = [inner_error(folds, candidates[0].criterion) for folds in inner]
    chosen = int(np.argmin(errors))
    settings = candidates[chosen]
    final = fit(trajectories, settings, solver, log, max_evaluations,
                fold=f"{prefix}/{candidate_name(settings)}/{FULL_FOLD}", stop=stop)
    return Selection(candidates, inner, errors, chosen, final)


def nested_cross_validate(trajectories: list[MeanTrajectory], candidates: list[IocSettings],
                          solver: InnerSolver, log: EvaluationLog, max_evaluations: int,
                          inner_folds: int = 3) -> tuple[list[NestedFold], Selection]:
    """Leave-one-goal-out around `select_and_fit`, and `select_and_fit` on everything
    (the recipe's fit to ship), all run at once."""
    check_candidates(candidates)
    goals = [g for (g,) in goal_folds([m.goal for m in trajectories])]
    if len(goals) < 3:
        raise BadInput("nested cross-validation needs trajectories to at least three goals")
    stop = threading.Event()

    def outer(goal: str) -> NestedFold:
        kept = [m for m in trajectories if m.goal != goal]
        selection = select_and_fit(kept, candidates, solver, log, max_evaluations,
                                   inner_folds, prefix=goal, stop=stop)
        left_out = [m for m in trajectories if m.goal == goal]
        return NestedFold(goal, selection, solver.solve(selection.fit.weights, left_out))

    jobs = [functools.partial(outer, goal) for goal in goals]
    jobs.append(functools.partial(select_and_fit, trajectories, candidates, solver, log,
                                  max_evaluations, inner_folds, FULL_FOLD, stop))
    *folds, final = run_together(jobs, solver.engine.workers > 1, stop)
    return folds, final
