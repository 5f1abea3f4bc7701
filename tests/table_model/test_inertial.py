"""Inertial controls (`CostWeights.inertial`): the effort is the table's acceleration."""

import dataclasses
import json

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.table_model.dynamics import defects
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.ioc import IocSettings, run_config
from drake_carry.table_model.ioc import fit as ioc_fit
from drake_carry.table_model.ioc_log import EvaluationLog
from drake_carry.table_model.prediction import PathPredictor, PredictionSettings
from drake_carry.table_model.weights import PAPER_WEIGHTS, load_weights
from tests.table_model.conftest import COARSE, TRUE_WEIGHTS

INERTIAL = dataclasses.replace(TRUE_WEIGHTS, inertial=True)


def off_line(poses: np.ndarray, goal) -> float:
    """The path's largest distance (m) from the straight line from the origin to `goal`."""
    direction = np.array(goal[:2]) / np.hypot(*goal[:2])
    return float(np.max(np.abs(poses[:, 0] * direction[1] - poses[:, 1] * direction[0])))


def test_inertial_round_trips_through_a_weights_file_and_bad_values_are_refused(tmp_path):
    path = tmp_path / "w.json"
    INERTIAL.save(path)
    assert json.loads(path.read_text())["inertial"] is True
    assert load_weights(str(path)) == INERTIAL
    TRUE_WEIGHTS.save(path)  # the paper's controls: no field, as files written before it
    assert "inertial" not in json.loads(path.read_text())
    path.write_text(json.dumps({**PAPER_WEIGHTS.as_dict(), "inertial": "yes"}))
    with pytest.raises(BadInput, match="'inertial' must be true or false"):
        load_weights(str(path))


@pytest.mark.parametrize("goal", [(3.0, 0.0, np.pi / 2), (-2.0, 3.0, 3.0)])
def test_a_table_turning_on_its_way_goes_straight_with_inertial_controls(goal):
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
    assert np.max(np.abs(defects(inertial.states, inertial.controls, h, inertial=True))) < 1e-9


def test_the_inertial_optimum_is_a_local_minimum_and_a_warm_start_converges_at_once():
    generator = TrajectoryGenerator(INERTIAL)
    trajectory = generator.generate((0.0, 0.0, 0.0), (3.0, 1.0, 1.5))
    solver = generator.solver
    h = trajectory.t[1] - trajectory.t[0]
    z = generator.problem.layout.join(trajectory.states, trajectory.controls, h)
    best, p = solver.cost(z), solver.params_from_z(z)
    rng = np.random.default_rng(0)
    for _ in range(20):
        delta = 1e-3 * rng.standard_normal(len(p))
        delta[:6] = 0.0
        assert solver.cost(solver.z_from_params(p + delta)) >= best - 1e-12
    again = generator.generate((0.0, 0.0, 0.0), (3.0, 1.0, 1.5), warm_start=trajectory)
    assert again.success and again.iterations <= 2


@pytest.mark.parametrize("gamma", [(0.02, 0, 0, 0, 0, 0, 0), (0, 0, 0, 0, 0, 0, 0.05)])
def test_a_long_straight_carriage_does_not_spin_the_table(gamma):
    """With Euler's turn of the frame velocity a spin would speed the table up for free
    (the solver found it: 4 rad of spin on 8 m); the exact turn gives nothing for it."""
    weights = dataclasses.replace(PAPER_WEIGHTS, gamma=gamma, inertial=True)
    trajectory = TrajectoryGenerator(weights).generate((0.0, 0.0, 0.0), (8.0, 0.0, 0.0))
    assert trajectory.success, trajectory.message
    assert np.max(np.abs(trajectory.poses[:, 1:])) < 1e-3


def test_the_inertial_predictor_carries_a_turning_table_on_in_a_straight_line():
    """Measured: 0.5 m/s along x while the table turns at 0.3 rad/s. Least effort with
    inertial controls goes on straight; with the paper's it curves with the table."""
    settings = PredictionSettings(n0=20, n_oc=60, step=0.05)
    t = settings.step * np.arange(settings.n0)
    measured = np.column_stack([0.5 * t, np.zeros_like(t), 0.3 * t])

    def sideways(weights) -> float:
        update = PathPredictor(settings, weights).update(measured, t[-1])
        assert update.success, update.message
        return float(np.max(np.abs(update.path.poses[:, 1])))

    assert sideways(INERTIAL) < 0.01
    assert sideways(TRUE_WEIGHTS) > 0.05


def test_an_inertial_fit_keeps_its_controls_and_other_models_refuse_inertial_weights(
        solver, trajectories):
    settings = IocSettings(generator=COARSE, criterion="timed", model="inertial-rest",
                           initial_weights=TRUE_WEIGHTS)
    with EvaluationLog(None, run_config(settings, trajectories), False) as log:
        result = ioc_fit(trajectories, settings, solver, log, 3)
    assert result.weights.inertial and result.failures == 0
    with pytest.raises(BadInput, match="inertial controls"):
        IocSettings(model="linear-rest", initial_weights=INERTIAL)
