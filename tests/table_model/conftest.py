"""Synthetic IOC data: OC trajectories made by the model itself from known weights."""

from pathlib import Path

import pytest

from drake_carry.study.data import Dataset
from drake_carry.study.distances import resample_by_time
from drake_carry.table_model.generation import GeneratorSettings, TrajectoryGenerator
from drake_carry.table_model.ioc_evaluation import InnerSolver
from drake_carry.table_model.weights import PAPER_WEIGHTS, CostWeights
from tests.conftest import write_durations, write_mean_file

COARSE = GeneratorSettings(n_intervals=12)
# The paper's weights but a 5x dearer turn rate: paths 0.06-0.11 m from the paper's.
TRUE_WEIGHTS = CostWeights((3.01e-3, 6.03, 5.99, 0.43, 1e-7), PAPER_WEIGHTS.beta)
GOALS = {"d1_p1_syn_1": (3.0, 1.5, 1.2), "d1_p2_syn_1": (2.0, -2.0, -1.5),
         "d1_p3_syn_1": (-1.0, 3.0, 2.5)}


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory) -> Path:
    """Three mean files holding OC trajectories made with TRUE_WEIGHTS, and durations."""
    folder = tmp_path_factory.mktemp("synthetic_ioc")
    generator = TrajectoryGenerator(TRUE_WEIGHTS, COARSE)
    durations = {}
    for name, goal in GOALS.items():
        trajectory = generator.generate((0.0, 0.0, 0.0), goal)
        assert trajectory.success
        write_mean_file(folder, name, resample_by_time(trajectory.poses))
        durations[name] = trajectory.duration_s
    write_durations(folder, durations)
    return folder


@pytest.fixture(scope="module")
def trajectories(synthetic):
    return Dataset(synthetic).trajectories()


@pytest.fixture(scope="module")
def solver():
    return InnerSolver(COARSE)


