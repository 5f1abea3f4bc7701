"""IOC on synthetic data made by the OC model itself from known weights (coarse grid)."""

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.sweep.engine import PoolEngine
from drake_carry.table_model.comparison import compare_one
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.ioc import (
    BARS,
    CORIOLIS_START,
    EXTENSION_START,
    FAILURE_PENALTY,
    RETURN_LATERAL_START,
    IocSettings,
    cross_validate,
    fit,
    run_config,
    score,
    searched_indices,
    start_vector,
    weight_vector,
)
from drake_carry.table_model.ioc_evaluation import InnerSolver
from drake_carry.table_model.ioc_log import COLUMNS, EvaluationLog, read_log
from drake_carry.table_model.sqp import SolverSettings
from drake_carry.table_model.weights import PAPER_WEIGHTS, CostWeights, load_weights
from tests.conftest import interrupted_cli
from tests.table_model.conftest import COARSE, GOALS


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drake_carry.cli", "ioc", *args],
                          capture_output=True, text=True)


def _fit(solver, trajectories, settings, evaluations, log_path=None, resume=False):
    config = run_config(settings, trajectories)
    with EvaluationLog(log_path, config, resume) as log:
        result = fit(trajectories, settings, solver, log, evaluations)
        return result, log.rows


@pytest.fixture(scope="module")
def logged(solver, trajectories, tmp_path_factory) -> tuple[Path, dict]:
    """A log of three evaluations (read-only for the tests)."""
    path = tmp_path_factory.mktemp("log") / "log.csv"
    settings = IocSettings(generator=COARSE)
    _fit(solver, trajectories, settings, 3, path)
    return path, run_config(settings, trajectories)


def test_scaling_all_weights_changes_no_trajectory():
    scaled = CostWeights(tuple(7.0 * np.array(PAPER_WEIGHTS.alpha)),
                         tuple(7.0 * np.array(PAPER_WEIGHTS.beta)))
    a = TrajectoryGenerator(PAPER_WEIGHTS, COARSE).generate((0, 0, 0), (3.0, 1.0, 1.0))
    b = TrajectoryGenerator(scaled, COARSE).generate((0, 0, 0), (3.0, 1.0, 1.0))
    # the same optimum, up to the solver's tolerance
    np.testing.assert_allclose(a.states, b.states, atol=1e-4)
    assert a.duration_s == pytest.approx(b.duration_s, rel=1e-5)


def test_ioc_recovers_weights_that_reproduce_synthetic_trajectories(solver, trajectories):
    solves = solver.solves
    settings = IocSettings(generator=COARSE, model="paper", initial_step=1.0)
    before = solver.solve(PAPER_WEIGHTS, trajectories)
    result, _ = _fit(solver, trajectories, settings, 90)
    after = solver.solve(result.weights, trajectories)
    assert max(c.d_xy for c in before) > 0.05  # the start point is visibly wrong
    assert max(c.d_xy for c in after) < 0.02, result.weights
    assert solver.solves - solves == 3 * 92  # 90 evaluations and the two checks, 3 paths each


def test_fit_is_deterministic_given_the_seed_whatever_the_workers(solver, trajectories):
    settings = IocSettings(generator=COARSE, seed=3)
    _, one = _fit(solver, trajectories, settings, 6)
    with PoolEngine(2) as pool:
        _, two = _fit(InnerSolver(COARSE, pool), trajectories, settings, 6)
    assert [r.weights for r in one] == [r.weights for r in two]
    assert [r.criterion for r in one] == [r.criterion for r in two]
    _, other_seed = _fit(solver, trajectories, dataclasses.replace(settings, seed=4), 6)
    assert [r.weights for r in other_seed][1:] != [r.weights for r in one][1:]


def test_resume_replays_the_log_and_continues_as_one_run(solver, trajectories, tmp_path):
    settings = IocSettings(generator=COARSE)
    _, straight = _fit(solver, trajectories, settings, 8)
    log = tmp_path / "log.csv"
    _fit(solver, trajectories, settings, 4, log)
    result, rows = _fit(solver, trajectories, settings, 8, log, resume=True)
    assert result.new_evaluations == 4
    assert [r.weights for r in rows] == [r.weights for r in straight]
    assert [r.criterion for r in read_log(log, run_config(settings, trajectories))] == \
        [r.criterion for r in straight]


def test_a_log_of_another_seed_is_refused(solver, trajectories, logged, tmp_path):
    path, _ = logged
    settings = IocSettings(generator=COARSE, seed=9)
    with pytest.raises(BadInput, match="different run"):
        _fit(solver, trajectories, settings, 3, path, resume=True)


def test_edited_weights_in_a_log_are_refused(solver, trajectories, logged, tmp_path):
    log = tmp_path / "log.csv"
    settings = IocSettings(generator=COARSE)
    log.write_text(logged[0].read_text())
    lines = log.read_text().splitlines(keepends=True)
    fields = lines[3].split(",")
    fields[4] = "0.5"  # a0 of evaluation 1
    log.write_text("".join(lines[:3]) + ",".join(fields) + "".join(lines[4:]))
    with pytest.raises(BadInput, match="other weights"):
        _fit(solver, trajectories, settings, 5, log, resume=True)


@pytest.mark.parametrize("corrupt, message", [
    (lambda text: text[:-7], "truncated"),
    (lambda text: text.replace("fold,evaluation", "fold,evals"), "header"),
    (lambda text: text.replace(",0,", ",zero,", 1), "not a number"),
    (lambda text: text + "all,3,nan" + ",1" * (len(COLUMNS) - 3) + "\n", "not finite"),
    (lambda text: text + "all,7" + ",1" * (len(COLUMNS) - 2) + "\n", "out of sequence"),
    (lambda text: text + "all,3,1\n", "fields"),
    (lambda text: "garbage\n" + text, "not a drake-carry ioc log"),
])
def test_a_corrupt_log_is_refused(logged, tmp_path, corrupt, message):
    path, config = logged
    assert len(read_log(path, config)) == 3
    broken = tmp_path / "broken.csv"
    broken.write_text(corrupt(path.read_text()))
    with pytest.raises(BadInput, match=message):
        read_log(broken, config)


def test_cli_refuses_a_truncated_log_with_exit_2_and_leaves_it(synthetic, logged, tmp_path):
    path, _ = logged
    broken = tmp_path / "broken.csv"
    broken.write_text(path.read_text()[:-5])
    before = broken.read_text()
    result = run_cli("--data", str(synthetic), "--n-intervals", "12", "--out", str(broken),
                     "--resume", "--max-evals", "4", "--quiet")
    assert result.returncode == 2, result.stderr
    assert "truncated" in result.stderr
    assert broken.read_text() == before


def test_cli_refuses_to_overwrite_a_log_without_resume(synthetic, logged):
    path, _ = logged
    result = run_cli("--data", str(synthetic), "--out", str(path), "--quiet")
    assert result.returncode == 2
    assert "--resume" in result.stderr


def test_each_criterion_sums_its_scores_and_bars_weighs_them_by_their_bars(trajectories):
    comparison = compare_one(TrajectoryGenerator(PAPER_WEIGHTS, COARSE), trajectories[0])
    scores = {"d_xy": comparison.d_xy, "d_theta": comparison.d_theta,
              "d_xy_time": comparison.d_xy_time, "duration": abs(comparison.duration_error)}
    assert min(scores.values()) > 0  # Eq. 5 does not reproduce these paths
    assert score(comparison, "paper") == pytest.approx(scores["d_xy"] + scores["d_theta"])
    assert score(comparison, "timed") == pytest.approx(sum(scores.values()))
    assert score(comparison, "bars") == pytest.approx(
        scores["d_xy"] / 0.045 + scores["d_theta"] / 0.08 + scores["d_xy_time"] / 0.10
        + scores["duration"] / 0.12)
    assert set(BARS) == set(scores)


def test_failed_inner_solves_are_penalised_and_counted(trajectories):
    hopeless = dataclasses.replace(COARSE, solver=SolverSettings(max_iterations=1))
    result, rows = _fit(InnerSolver(hopeless), trajectories, IocSettings(generator=hopeless), 2)
    assert result.failures == 2 * len(trajectories)
    assert rows[0].criterion == FAILURE_PENALTY * len(trajectories)


def test_cross_validation_leaves_each_goal_out(solver, trajectories):
    settings = IocSettings(generator=COARSE)
    goals = sorted(name.rsplit("_", 1)[0] for name in GOALS)
    with EvaluationLog(None, run_config(settings, trajectories), False) as log:
        folds = cross_validate(trajectories, settings, solver, log, 2)
    assert [f.goal for f in folds] == goals
    for f in folds:
        assert [c.measured.goal for c in f.left_out] == [f.goal]
    assert {r.fold for r in log.rows} == set(goals)
    for row in log.rows:  # each fold starts afresh from the initial weights
        if row.evaluation == 0:
            np.testing.assert_allclose(row.weights, start_vector(settings), rtol=1e-12)


def test_the_extended_model_also_searches_the_terms_beyond_the_paper():
    paper = IocSettings(model="paper")
    extended = IocSettings(model="extended")
    assert list(searched_indices(paper)) == [0, 2, 3, 4, 5, 6, 7, 8]
    jerk = IocSettings(model="jerk")
    assert list(searched_indices(extended)) == [0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
    assert list(searched_indices(jerk)) == [0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13]
    trip = IocSettings(model="trip")
    assert list(searched_indices(trip)) == [0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14]
    reduced = IocSettings(model="reduced")
    assert list(searched_indices(reduced)) == [0, 2, 7, 9, 10, 11, 12, 13, 14]
    linear = IocSettings(model="linear")  # g6 in place of g0
    assert list(searched_indices(linear)) == [0, 2, 7, 10, 11, 12, 13, 14, 15]
    assert list(start_vector(reduced)[:9]) == list(PAPER_WEIGHTS.values[:9])
    linear_rest = IocSettings(model="linear-rest")  # and the rests, fitted per evaluation
    assert list(searched_indices(linear_rest)) == list(searched_indices(linear))
    coriolis = IocSettings(model="coriolis-rest")  # and kappa
    assert list(searched_indices(coriolis)) == list(searched_indices(linear)) + [18]
    lateral = IocSettings(model="lateral-rest")  # and lambda
    assert list(searched_indices(lateral)) == list(searched_indices(coriolis)) + [19]
    assert list(start_vector(paper)[9:]) == [0.0] * 10 + [1.0]  # lambda 1: the plain distance
    starts = list(EXTENSION_START)
    assert list(start_vector(extended)[9:16]) == starts[:4] + [0.0, 0.0, 0.0]
    assert list(start_vector(jerk)[9:16]) == starts[:5] + [0.0, 0.0]
    assert list(start_vector(trip)[9:16]) == starts[:4] + [0.0, starts[5], 0.0]
    assert list(start_vector(linear)[9:16]) == [0.0] + starts[1:]
    assert list(start_vector(linear_rest)[16:]) == [0.0] * 3 + [1.0]  # rests not searched
    assert list(start_vector(coriolis)[16:]) == [0.0, 0.0, CORIOLIS_START, 1.0]
    assert list(start_vector(lateral)[16:]) == [0.0, 0.0, CORIOLIS_START, RETURN_LATERAL_START]
    assert list(start_vector(extended)[:9]) == list(weight_vector(PAPER_WEIGHTS)[:9])
    with pytest.raises(BadInput, match="extended model"):
        IocSettings(model="paper", initial_weights=load_weights("fitted"))


@pytest.mark.parametrize("spec", ["fitted", "fitted-timed", "fitted-cv"])
def test_the_shipped_fits_load(spec):
    weights = load_weights(spec)
    assert weights != PAPER_WEIGHTS
    assert weight_vector(weights)[1] == PAPER_WEIGHTS.alpha[1]  # a1 fixed for scale


@pytest.mark.slow
def test_ctrl_c_leaves_a_resumable_log(synthetic, tmp_path):
    log = tmp_path / "log.csv"
    args = ["--data", str(synthetic), "--n-intervals", "12", "--out", str(log), "--quiet",
            "--workers", "2"]
    interrupted_cli(["ioc", *args, "--max-evals", "200"], log, 5)
    lines = log.read_text().splitlines()
    result = run_cli(*args, "--resume", "--max-evals", str(len(lines) - 2 + 2), "--json")
    assert result.returncode == 0, result.stderr
    assert '"new_evaluations": 2' in result.stdout


@pytest.mark.parametrize("spec", ["fitted", "fitted-timed", "fitted-cv"])
def test_the_shipped_fits_beat_the_paper_weights_on_the_study_data(study_data, spec):
    """The IOC criterion (sum of d_xy + d_theta) of each shipped fit is below Eq. 5's."""
    trajectories = study_data.trajectories()

    def criterion(weights):
        generator = TrajectoryGenerator(weights)
        comparisons = [compare_one(generator, m) for m in trajectories]
        assert all(c.generated.success for c in comparisons)
        return sum(c.d_xy + c.d_theta for c in comparisons) / len(comparisons)

    assert criterion(load_weights(spec)) < criterion(PAPER_WEIGHTS) - 0.005


@pytest.mark.slow
def test_cross_validation_on_a_dask_cluster_reproduces_the_in_process_numbers(synthetic,
                                                                                capsys):
    distributed = pytest.importorskip("distributed")
    from drake_carry.cli import main

    args = ["ioc", "--data", str(synthetic), "--n-intervals", "12", "--max-evals", "5",
            "--cv", "--quiet", "--json"]

    def report(*where: str) -> dict:
        assert main([*args, *where]) == 0
        return json.loads(capsys.readouterr().out.strip().splitlines()[-1])

    serial = report("--workers", "1")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = report("--scheduler", cluster.scheduler_address)
    assert remote["workers"] == 2 and serial["workers"] == 1
    assert len(serial["cv"]["folds"]) == 3
    assert remote["cv"] == serial["cv"]  # every fold's weights and distances, bit for bit
    for key in ("criterion_value", "alpha", "beta", "gamma", "rows", "paper", "inner_solves"):
        assert remote.get(key) == serial.get(key), key
