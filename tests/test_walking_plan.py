"""Bars of issue 5 on the offline plans; the full sweep is marked slow."""

import numpy as np
import pytest

from drake_carry.walking import ReferencePath, load_walking_config, plan_walk, standard_path
from drake_carry.walking.evaluation import step_table, summary


def _check_bars(report):
    assert report["zmp_margin_min_m"] >= 0.0
    assert report["steps_outside_box"] == 0
    assert report["com_end_error_m"] <= 0.10
    assert not report["feet_crossed"]
    assert report["qp_failures"] == 0


def test_straight_walk_at_0_4_meets_the_bars():
    config = load_walking_config("fast")
    plan = plan_walk(standard_path("straight", 0.4, config.initial_double_support_s), config)
    report = summary(plan)
    _check_bars(report)
    assert report["mean_speed_mps"] == pytest.approx(0.4, rel=0.10)
    assert np.all(np.isfinite(plan.com)) and np.all(np.isfinite(plan.zmp))


@pytest.mark.slow
@pytest.mark.parametrize("config_name,speed", [("fast", 0.3), ("paper", 0.15)])
@pytest.mark.parametrize("path", ["straight", "turn", "sideways", "backward"])
def test_standard_paths_meet_the_bars(path, config_name, speed):
    config = load_walking_config(config_name)
    report = summary(plan_walk(standard_path(path, speed, config.initial_double_support_s),
                               config))
    _check_bars(report)


@pytest.mark.slow
def test_fast_config_tracks_0_2():
    config = load_walking_config("fast")
    report = summary(plan_walk(standard_path("straight", 0.2, config.initial_double_support_s),
                               config))
    assert report["mean_speed_mps"] == pytest.approx(0.2, rel=0.10)


def test_a_5_m_jump_in_the_reference_gives_bounded_flagged_steps():
    config = load_walking_config("fast")
    t = np.array([0.0, 1.0, 1.001, 6.0])
    poses = np.array([[0, 0, 0], [0, 0, 0], [5.0, 0, 0], [5.0, 0, 0]], dtype=float)
    jump = ReferencePath(__import__("pydrake.trajectories", fromlist=["x"])
                         .PiecewisePolynomial.FirstOrderHold(t, poses.T))
    plan = plan_walk(jump, config, duration=6.0)
    steps = step_table(plan)
    assert all(s["inside"] for s in steps)
    assert max(s["size"] for s in steps) <= config.reach_forward_m + 1e-5
    assert sum(s["at_reach_limit"] for s in steps) >= 3
    for array in (plan.com, plan.zmp, plan.feet["left"], plan.feet["right"]):
        assert np.all(np.isfinite(array))
    assert summary(plan)["zmp_margin_min_m"] >= 0.0
