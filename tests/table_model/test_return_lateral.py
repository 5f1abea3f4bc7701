"""lambda (`CostWeights.return_lateral`): on a return trip the g6 goal distance counts
the offset across the goal's heading lambda times, so the table closes the distance
along the goal's heading first."""

import dataclasses

import numpy as np

from drake_carry.table_model.generation import TrajectoryGenerator, goal_metric
from drake_carry.table_model.weights import PAPER_WEIGHTS

# The linear goal distance on, strong enough to shape the path.
PULLED = dataclasses.replace(PAPER_WEIGHTS, gamma=(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.05))
START, GOAL = (0.0, 0.0, np.pi / 2), (-3.0, -2.25, np.pi / 2)  # like d1_p4_jaune's paths


def lead_along_heading(poses: np.ndarray) -> float:
    """The largest lead (fraction of the way) of the progress along the goal's heading
    over the progress across it, over the path."""
    to_goal_frame = goal_metric(GOAL[2], 1.0)
    along, across = to_goal_frame @ (np.asarray(GOAL[:2]) - np.asarray(START[:2]))
    moved = (poses[:, :2] - np.asarray(START[:2])) @ to_goal_frame.T
    return float(np.max(moved[:, 0] / along - moved[:, 1] / across))


def test_the_metric_rotates_into_the_goal_frame_and_shrinks_the_lateral_offset():
    heading = 0.7
    along = np.array([np.cos(heading), np.sin(heading)])
    across = np.array([-np.sin(heading), np.cos(heading)])
    metric = goal_metric(heading, 0.25)
    np.testing.assert_allclose(metric @ along, [1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(metric @ across, [0.0, 0.25], atol=1e-15)
    np.testing.assert_allclose(goal_metric(heading, 1.0).T @ goal_metric(heading, 1.0),
                               np.eye(2), atol=1e-15)


def test_a_return_trip_with_lambda_below_1_closes_the_heading_axis_first():
    plain = TrajectoryGenerator(PULLED)
    lateral = TrajectoryGenerator(dataclasses.replace(PULLED, return_lateral=0.3))
    runs = {"plain return": plain.generate(START, GOAL, trip="return"),
            "lambda forward": lateral.generate(START, GOAL, trip="forward"),
            "lambda return": lateral.generate(START, GOAL, trip="return")}
    assert all(run.success for run in runs.values())
    for run in runs.values():
        assert np.hypot(*(run.final_pose[:2] - GOAL[:2])) < 0.05
    assert lead_along_heading(runs["plain return"].poses) < 0.02  # straight
    assert lead_along_heading(runs["lambda forward"].poses) < 0.02  # forward trips: unchanged
    np.testing.assert_allclose(runs["lambda forward"].poses, runs["plain return"].poses,
                               atol=1e-6)
    assert lead_along_heading(runs["lambda return"].poses) > 0.08  # bows
