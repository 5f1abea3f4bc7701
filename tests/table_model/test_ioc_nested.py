"""The IOC's prior, its goal folds and the nested cross-validation of its recipe."""

import dataclasses
import json
import subprocess
import sys
import threading

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.table_model.ioc import (
    IocSettings,
    fit,
    goal_folds,
    run_config,
    score,
    searched_indices,
    start_vector,
    vector_weights,
)
from drake_carry.table_model.ioc_log import EvaluationLog
from drake_carry.table_model.ioc_nested import (
    SharedFits,
    candidate_name,
    nested_cross_validate,
    select_and_fit,
)
from drake_carry.table_model.weights import load_weights
from tests.table_model.conftest import COARSE, GOALS


def _log(settings, trajectories) -> EvaluationLog:
    return EvaluationLog(None, run_config(settings, trajectories), False)


def test_goal_folds_deal_the_sorted_goals_in_turn():
    goals = ["g3", "g1", "g2", "g5", "g4", "g1"]
    assert goal_folds(goals) == [("g1",), ("g2",), ("g3",), ("g4",), ("g5",)]
    assert goal_folds(goals, 2) == [("g1", "g3", "g5"), ("g2", "g4")]
    assert goal_folds(goals, 9) == goal_folds(goals)
    for bad in (1, -2):
        with pytest.raises(BadInput, match="folds"):
            goal_folds(goals, bad)
    with pytest.raises(BadInput, match="two goals"):
        goal_folds(["g1", "g1"])


def test_a_strong_prior_holds_the_start_weights_and_the_log_keeps_the_criterion(
        solver, trajectories):
    free = IocSettings(generator=COARSE, model="paper")
    held = dataclasses.replace(free, prior=1e6)
    with _log(free, trajectories) as log:
        moved = fit(trajectories, free, solver, log, 60)
    with _log(held, trajectories) as log:
        kept = fit(trajectories, held, solver, log, 60)
        rows = log.rows
    searched = searched_indices(free)
    start = np.log(start_vector(free)[searched])
    drift_free = np.abs(np.log(np.array(moved.weights.values)[searched]) - start).max()
    drift_held = np.abs(np.log(np.array(kept.weights.values)[searched]) - start).max()
    assert drift_free > 0.3 and drift_held < 0.05 * drift_free
    # Logged: the criterion alone, recomputed here from the logged weights' solves.
    last = rows[-1]
    data_only = sum(score(c, "paper")
                    for c in solver.solve(vector_weights(np.array(last.weights)), trajectories))
    assert last.criterion == pytest.approx(data_only, rel=1e-9)


def test_a_negative_or_nan_prior_is_refused():
    for bad in (-1.0, float("nan")):
        with pytest.raises(BadInput, match="prior"):
            IocSettings(prior=bad)


def _training_goals(result) -> set[str]:
    return set(result.fold.split("|")[1].split("+"))


def test_selection_keeps_the_candidate_with_the_best_inner_error(solver, trajectories):
    """The paper's weights held by a strong prior against a free search: the free one
    recovers the synthetic data's turn-rate weight and wins the inner cross-validation."""
    base = IocSettings(generator=COARSE, model="paper")
    candidates = [dataclasses.replace(base, prior=1e6), base]
    with _log(base, trajectories) as log:
        fits = SharedFits(solver, log, 40, threading.Event())
        selection = select_and_fit(trajectories, candidates, fits, inner_folds=0)
        folds = {row.fold for row in log.rows}
    assert selection.chosen == int(np.argmin(selection.errors)) == 1
    assert selection.errors[0] > selection.errors[1]
    goals = sorted(name.rsplit("_", 1)[0] for name in GOALS)
    pairs = {"+".join(g for g in goals if g != out) for out in goals}
    assert folds == ({f"{candidate_name(c)}|{p}" for c in candidates for p in pairs}
                     | {f"{candidate_name(base)}|{'+'.join(goals)}"})


def test_a_single_candidate_is_fitted_without_an_inner_cross_validation(solver,
                                                                       trajectories):
    """Nothing to choose between: the nested run is a plain leave-one-goal-out of the
    recipe, one fit per training set."""
    base = IocSettings(generator=COARSE, model="paper")
    goals = sorted(name.rsplit("_", 1)[0] for name in GOALS)
    with _log(base, trajectories) as log:
        outer, final = nested_cross_validate(trajectories, [base], solver, log, 2)
        names = {row.fold for row in log.rows}
    assert final.inner == [[]] and final.errors == [] and final.chosen == 0
    assert all(f.selection.inner == [[]] for f in outer)
    pairs = {"+".join(g for g in goals if g != out) for out in goals}
    assert names == {f"{candidate_name(base)}|{p}" for p in pairs | {"+".join(goals)}}


def test_nested_cross_validation_never_fits_on_the_goal_it_scores(solver, trajectories):
    base = IocSettings(generator=COARSE, model="paper")
    candidates = [base, dataclasses.replace(base, prior=1.0)]
    goals = sorted(name.rsplit("_", 1)[0] for name in GOALS)
    with _log(base, trajectories) as log:
        outer, final = nested_cross_validate(trajectories, candidates, solver, log, 2)
        rows = log.rows
    assert [f.goal for f in outer] == goals
    for fold in outer:
        assert [c.measured.goal for c in fold.left_out] == [fold.goal]
        selection = fold.selection
        used = [selection.fit] + [f.fit for folds in selection.inner for f in folds]
        assert all(fold.goal not in _training_goals(f) for f in used)
        assert _training_goals(selection.fit) == set(goals) - {fold.goal}
        assert selection.chosen == int(np.argmin(selection.errors))
    assert _training_goals(final.fit) == set(goals)
    # Each recipe fitted once per training set: 3 single goals and 3 pairs, and all three
    # goals for the chosen one; 2 evaluations each.
    names = {row.fold for row in rows}
    assert len(names) == 2 * 6 + 1 and len(rows) == 2 * len(names)
    assert {candidate_name(c) for c in candidates} == {n.split("|")[0] for n in names}


def test_cli_nested_cv_reports_each_goal_and_the_recipe(synthetic, tmp_path):
    out = tmp_path / "weights.json"
    result = subprocess.run(
        [sys.executable, "-m", "drake_carry.cli", "ioc", "--data", str(synthetic),
         "--n-intervals", "12", "--model", "paper", "--max-evals", "2", "--workers", "1",
         "--nested-cv", "paper:0,paper:0.5", "--inner-folds", "0", "--quiet", "--json",
         "--weights-out", str(out), "--cv-out", str(tmp_path / "cv.json")],
        capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout.strip().splitlines()[-1])
    nested = report["nested_cv"]
    assert [f["goal"] for f in nested["folds"]] == sorted(n.rsplit("_", 1)[0] for n in GOALS)
    assert nested["selection"]["chosen"] in ("paper prior 0", "paper prior 0.5")
    assert nested["d_xy_mean"] == pytest.approx(np.mean([f["d_xy_mean"]
                                                          for f in nested["folds"]]))
    record = json.loads((tmp_path / "cv.json").read_text())
    assert record["folds"] == nested["folds"] and record["max_evaluations"] == 2
    assert load_weights(str(out)).as_dict() == record["weights"]
    assert record["config"]["nested"]["candidates"] == ["paper prior 0", "paper prior 0.5"]


@pytest.mark.parametrize("args, message", [
    (["--nested-cv", "paper:x"], "prior must be a number"),
    (["--nested-cv", "nope:1"], "model must be one of"),
    (["--nested-cv", "paper:0,paper:0"], "must differ"),
    (["--nested-cv", "paper:0", "--cv"], "ask for one"),
    (["--cv-out", "x.json"], "records a --nested-cv run"),
])
def test_cli_refuses_bad_candidates(synthetic, args, message):
    result = subprocess.run([sys.executable, "-m", "drake_carry.cli", "ioc", "--data",
                             str(synthetic), "--quiet", *args], capture_output=True, text=True)
    assert result.returncode == 2
    assert message in result.stderr
