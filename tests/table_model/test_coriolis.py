"""kappa (`CostWeights.coriolis`): how much of the table's turn its velocity does not
follow for free; at 1 the controls are the table's acceleration. And the fit of kappa or
of lambda (`CostWeights.return_lateral`), both bounded by 1."""

import dataclasses

import numpy as np
import pytest

from drake_carry.table_model.dynamics import defects
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.ioc import (
    CORIOLIS_INDEX,
    CORIOLIS_START,
    RETURN_LATERAL_INDEX,
    RETURN_LATERAL_START,
    IocSettings,
    run_config,
)
from drake_carry.table_model.ioc import fit as ioc_fit
from drake_carry.table_model.ioc_log import EvaluationLog, read_log
from drake_carry.table_model.prediction import PathPredictor, PredictionSettings
from drake_carry.table_model.weights import PAPER_WEIGHTS
from tests.table_model.conftest import COARSE, TRUE_WEIGHTS

INERTIAL = dataclasses.replace(TRUE_WEIGHTS, coriolis=1.0)


def off_line(poses: np.ndarray, goal) -> float:
    """The path's largest distance (m) from the straight line from the origin to `goal`."""
    direction = np.array(goal[:2]) / np.hypot(*goal[:2])
    return float(np.max(np.abs(poses[:, 0] * direction[1] - poses[:, 1] * direction[0])))


@pytest.mark.parametrize("goal", [(3.0, 0.0, np.pi / 2), (-2.0, 3.0, 3.0)])
def test_a_table_turning_on_its_way_goes_straight_with_kappa_1(goal):
    """The paper's controls let a turning table bow into an arc; the table's acceleration
    as the control does not."""
    paper = TrajectoryGenerator(TRUE_WEIGHTS).generate((0.0, 0.0, 0.0), goal)
    inertial = TrajectoryGenerator(INERTIAL).generate((0.0, 0.0, 0.0), goal)
    assert paper.success and inertial.success
    assert off_line(paper.poses, goal) > 0.1
    assert off_line(inertial.poses, goal) < 0.02
    final = inertial.final_pose
    assert np.hypot(*(final[:2] - np.array(goal[:2]))) < 0.05 and abs(final[2] - goal[2]) < 0.05
    h = inertial.t[1] - inertial.t[0]
    assert np.max(np.abs(defects(inertial.states, inertial.controls, h, 1.0))) < 1e-9


@pytest.mark.parametrize("gamma", [(0.02, 0, 0, 0, 0, 0, 0), (0, 0, 0, 0, 0, 0, 0.05)])
def test_a_long_straight_carriage_does_not_spin_the_table(gamma):
    """With Euler's turn of the frame velocity a spin would speed the table up for free
    (the solver found it: 4 rad of spin on 8 m); the exact turn gives nothing for it."""
    weights = dataclasses.replace(PAPER_WEIGHTS, gamma=gamma, coriolis=1.0)
    trajectory = TrajectoryGenerator(weights).generate((0.0, 0.0, 0.0), (8.0, 0.0, 0.0))
    assert trajectory.success, trajectory.message
    assert np.max(np.abs(trajectory.poses[:, 1:])) < 1e-3


def test_a_kappa_1_predictor_carries_a_turning_table_on_in_a_straight_line():
    """Measured: 0.5 m/s along x while the table turns at 0.3 rad/s. Least effort with
    kappa = 1 goes on straight; with the paper's dynamics it curves with the table."""
    settings = PredictionSettings(n0=20, n_oc=60, step=0.05)
    t = settings.step * np.arange(settings.n0)
    measured = np.column_stack([0.5 * t, np.zeros_like(t), 0.3 * t])

    def sideways(weights) -> float:
        update = PathPredictor(settings, weights).update(measured, t[-1])
        assert update.success, update.message
        return float(np.max(np.abs(update.path.poses[:, 1])))

    assert sideways(INERTIAL) < 0.01
    assert sideways(TRUE_WEIGHTS) > 0.05


@pytest.mark.parametrize("model, index, start", [
    ("coriolis-rest", CORIOLIS_INDEX, CORIOLIS_START),
    ("lateral-rest", RETURN_LATERAL_INDEX, RETURN_LATERAL_START)])
def test_a_fit_searches_kappa_or_lambda_within_0_and_1_and_resumes_as_one_run(
        solver, trajectories, tmp_path, model, index, start):
    settings = IocSettings(generator=COARSE, criterion="timed", model=model,
                           initial_weights=TRUE_WEIGHTS, initial_step=3.0)
    config = run_config(settings, trajectories)
    with EvaluationLog(None, config, False) as log:
        straight = ioc_fit(trajectories, settings, solver, log, 8)
    with EvaluationLog(tmp_path / "log.csv", config, False) as log:
        ioc_fit(trajectories, settings, solver, log, 4)
    with EvaluationLog(tmp_path / "log.csv", config, True) as log:
        resumed = ioc_fit(trajectories, settings, solver, log, 8)
    assert resumed.weights == straight.weights and resumed.new_evaluations == 4
    values = [row.weights[index] for row in read_log(tmp_path / "log.csv", config)]
    assert values[0] == start and all(0.0 < v <= 1.0 for v in values)
    assert len(set(values)) > 1 and max(values) == 1.0  # searched, and held at its bound
