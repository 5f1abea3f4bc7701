"""The rests the table holds before and after its optimal motion (`CostWeights.rest_s`)."""

import dataclasses
import json

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.study.data import Dataset
from drake_carry.table_model.comparison import compare_one
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.ioc import (
    REST_FIRST,
    IocSettings,
    fitted_rests,
    run_config,
    weight_vector,
)
from drake_carry.table_model.ioc import fit as ioc_fit
from drake_carry.table_model.ioc_log import EvaluationLog, read_log
from drake_carry.table_model.weights import PAPER_WEIGHTS, load_weights
from tests.conftest import write_durations, write_mean_file
from tests.table_model.conftest import COARSE, GOALS, TRUE_WEIGHTS

TRUE_RESTS = (0.3, 0.8)  # s


@pytest.fixture(scope="module")
def rested(tmp_path_factory):
    """The synthetic goals' OC motions made with TRUE_WEIGHTS between TRUE_RESTS."""
    folder = tmp_path_factory.mktemp("rested")
    generator = TrajectoryGenerator(dataclasses.replace(TRUE_WEIGHTS, rest_s=TRUE_RESTS), COARSE)
    durations = {}
    for name, goal in GOALS.items():
        trajectory = generator.generate((0.0, 0.0, 0.0), goal)
        assert trajectory.success
        write_mean_file(folder, name, trajectory.timed_poses(300))
        durations[name] = trajectory.duration_s
    write_durations(folder, durations)
    return Dataset(folder).trajectories()


def test_rests_round_trip_through_a_weights_file(tmp_path):
    weights = dataclasses.replace(PAPER_WEIGHTS, rest_s=(0.25, 0.75))
    path = tmp_path / "w.json"
    weights.save(path)
    assert json.loads(path.read_text())["rest_s"] == [0.25, 0.75]
    assert load_weights(str(path)) == weights
    PAPER_WEIGHTS.save(path)  # no rests: no field, as files written before them
    assert "rest_s" not in json.loads(path.read_text())


@pytest.mark.parametrize("rest_s, message", [
    ([0.2], "two rests"), ([-0.1, 0.5], "non-negative"), ([0.2, 9.0], "0 to 5 s"),
    (["a", 0.1], "must hold numbers"), (0.3, "not a list")])
def test_bad_rests_in_a_weights_file_are_refused_by_name(tmp_path, rest_s, message):
    path = tmp_path / "w.json"
    path.write_text(json.dumps({**PAPER_WEIGHTS.as_dict(), "rest_s": rest_s}))
    with pytest.raises(BadInput, match=message):
        load_weights(str(path))


def test_the_table_holds_still_through_its_rests():
    weights = dataclasses.replace(PAPER_WEIGHTS, rest_s=(0.5, 1.0))
    trajectory = TrajectoryGenerator(weights, COARSE).generate((0, 0, 0), (2.0, 1.0, 0.5))
    assert trajectory.duration_s == pytest.approx(trajectory.motion_s + 1.5)
    poses = trajectory.timed_poses(1001)
    t = np.linspace(0.0, trajectory.duration_s, 1001)
    np.testing.assert_array_equal(poses[t < 0.5], np.broadcast_to(poses[0], poses[t < 0.5].shape))
    after = t > trajectory.duration_s - 1.0
    np.testing.assert_allclose(poses[after], np.broadcast_to(trajectory.final_pose,
                                                             poses[after].shape))
    moving = np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1) > 0
    middle = np.abs(t[:-1] - 0.5 - trajectory.motion_s / 2) < trajectory.motion_s / 4
    assert moving[middle].all()


def test_rests_change_the_timed_distances_but_not_the_path(rested):
    generator = TrajectoryGenerator(TRUE_WEIGHTS, COARSE)
    still = compare_one(generator, rested[0])
    again = still.with_rests((0.0, 0.0))
    assert (again.d_xy, again.d_theta, again.d_xy_time) == (still.d_xy, still.d_theta,
                                                            still.d_xy_time)
    true = still.with_rests(TRUE_RESTS)
    assert true.d_xy == still.d_xy
    assert true.d_xy_time < 0.2 * still.d_xy_time
    assert abs(true.duration_error) < 1e-3 < abs(still.duration_error)


@pytest.mark.parametrize("criterion", ["paper", "timed", "bars"])
def test_fitted_rests_recover_the_rests_the_paths_were_made_with(solver, rested, criterion):
    comparisons = solver.solve(TRUE_WEIGHTS, rested)
    rest_s = fitted_rests(comparisons, criterion)
    tolerance = 0.1 if criterion == "paper" else 0.02  # d_theta alone sees less of them
    np.testing.assert_allclose(rest_s, TRUE_RESTS, atol=tolerance)


def test_a_rest_model_fit_logs_its_rests_and_resumes_as_one_run(solver, rested, tmp_path):
    settings = IocSettings(generator=COARSE, criterion="timed", model="linear-rest",
                           initial_weights=TRUE_WEIGHTS)
    config = run_config(settings, rested)
    log_path = tmp_path / "log.csv"
    with EvaluationLog(None, config, False) as log:
        straight = ioc_fit(rested, settings, solver, log, 6)
    with EvaluationLog(log_path, config, False) as log:
        ioc_fit(rested, settings, solver, log, 3)
    with EvaluationLog(log_path, config, True) as log:
        resumed = ioc_fit(rested, settings, solver, log, 6)
    assert resumed.weights == straight.weights and resumed.new_evaluations == 3
    rows = read_log(log_path, config)
    best = min(rows, key=lambda row: row.criterion)
    assert best.weights == tuple(weight_vector(straight.weights))  # the rests logged too
    assert all(min(row.weights[REST_FIRST:REST_FIRST + 2]) > 0 for row in rows)
