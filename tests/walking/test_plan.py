"""Bars of issue 5 on the offline plans; the full sweep is marked slow."""

import numpy as np
import pytest
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.walking import (
    ReferencePath,
    WalkingPlanner,
    load_walking_config,
    plan_walk,
    standard_path,
)
from drake_carry.walking.nmpc import NmpcResult
from drake_carry.walking.plan_checks import step_table, summary


def _check_bars(report):
    assert report["zmp_margin_min_m"] >= 0.0
    assert report["steps_outside_box"] == 0
    assert report["com_end_error_m"] <= 0.10
    assert not report["feet_crossed"]
    assert report["qp_failures"] == 0


@pytest.mark.parametrize("solver", ["osqp", "daqp"])
def test_straight_walk_at_0_4_meets_the_bars(solver):
    config = load_walking_config("fast")
    config.solver = solver
    plan = plan_walk(standard_path("straight", 0.4, config.initial_double_support_s), config)
    report = summary(plan)
    _check_bars(report)
    assert report["mean_speed_mps"] == pytest.approx(0.4, rel=0.10)
    assert np.all(np.isfinite(plan.com)) and np.all(np.isfinite(plan.zmp))


def test_daqp_plans_the_footsteps_osqp_does_to_its_tolerance():
    steps = {}
    for solver in ("osqp", "daqp"):
        config = load_walking_config("carry")
        config.solver = solver
        plan = plan_walk(standard_path("turn", 0.5, config.initial_double_support_s), config)
        _check_bars(summary(plan))
        steps[solver] = np.array([[f.x, f.y, f.yaw] for f in plan.footsteps])
    assert steps["osqp"].shape == steps["daqp"].shape
    assert np.abs(steps["osqp"] - steps["daqp"]).max() < 0.005  # m, rad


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
    jump = ReferencePath(PiecewisePolynomial.FirstOrderHold(t, poses.T))
    plan = plan_walk(jump, config, duration=6.0)
    steps = step_table(plan)
    assert all(s["inside"] for s in steps)
    assert max(s["size"] for s in steps) <= config.reach_forward_m + 1e-5
    assert sum(s["at_reach_limit"] for s in steps) >= 3
    for array in (plan.com, plan.zmp, plan.feet["left"], plan.feet["right"]):
        assert np.all(np.isfinite(array))
    assert summary(plan)["zmp_margin_min_m"] >= 0.0


def test_a_failed_qp_keeps_the_previous_plan():
    config = load_walking_config("fast")
    reference = standard_path("straight", 0.3, config.initial_double_support_s)
    planner = WalkingPlanner(config)
    for k in range(20):
        planner.update(k * config.period_s, reference)
    t = 20 * config.period_s
    expected = planner.sample(t + 0.05)
    steps_before = dict(planner.state.steps)
    planner.nmpc.solve = lambda *args: NmpcResult(False, np.full((16, 2), np.nan), 0, [], 0, 0)
    assert not planner.update(t, reference)
    assert (planner.state.failures, planner.state.last_ok) == (1, False)
    sample = planner.sample(t + 0.05)
    assert sample.com == pytest.approx(expected.com, abs=1e-12)
    assert planner.state.steps == steps_before
    for k in range(21, 60):  # keeps failing: still no NaN, steps in place
        planner.update(k * config.period_s, reference)
        sample = planner.sample(k * config.period_s + 0.05)
        assert np.all(np.isfinite(sample.com)) and np.all(np.isfinite(sample.zmp))
    assert planner.state.failures == 40


def test_a_heading_given_2_pi_off_asks_for_the_same_turn():
    # A table at heading pi measured as -pi: the robot's path then comes 2 pi below the
    # feet's branch, and must not send the feet round a full turn the other way.
    config = load_walking_config("carry")
    turn = standard_path("turn", 0.3, config.initial_double_support_s)
    times = np.linspace(turn.start_time, turn.end_time, 200)
    poses = turn.poses(times)
    same, shifted = (ReferencePath.from_samples(times, poses - [0, 0, k * 2 * np.pi])
                     for k in (0, 1))
    yaws = []
    for reference in (same, shifted):
        planner = WalkingPlanner(config)
        planner.update(0.0, same)  # the feet start on the path's own branch
        for t in np.arange(1, 30) * config.period_s:  # later updates read `reference`
            assert planner.update(float(t), reference)
        yaws.append([step.yaw for step in planner.footsteps()])
    assert max(yaws[0]) > 0.5  # it turns left
    assert yaws[1] == pytest.approx(yaws[0], abs=1e-9)


@pytest.mark.parametrize("heading", [0.0, np.pi])
def test_a_reference_restarting_at_the_com_is_walked_at_its_speed(heading):
    # The carry's reference starts where TALOS is at every update, so no position error
    # builds up to make up for a plan slower than its reference: the nominal footsteps
    # must sit where the CoM passes over them (mid-stance), not a quarter stride behind
    # (which planned 0.44 m/s for 0.55).
    config = load_walking_config("carry")
    planner, speed = WalkingPlanner(config), 0.55
    direction = np.array([np.cos(heading), np.sin(heading)])
    com, times = np.zeros(2), np.linspace(0.0, 1.8, 10)
    track = []
    for k in range(100):
        t = k * config.period_s
        if k:
            com = planner.sample(t).com[0, :2]
        poses = [[*(com + direction * speed * s), heading] for s in times]
        planner.update(t, ReferencePath.from_samples(t + times, np.array(poses)))
        track.append(com)
    steady = np.array(track[60:])  # 6-10 s: well into the walk
    walked = np.linalg.norm(steady[-1] - steady[0]) / ((len(steady) - 1) * config.period_s)
    assert walked == pytest.approx(speed, rel=0.05)
    assert planner.state.failures == 0


@pytest.mark.parametrize("cut_m", [0.40, np.inf])
def test_the_corner_cut_keeps_backward_diagonal_steps_short(cut_m):
    """A reference backward and to the left at 0.8 m/s, beyond the `carry` gait: its steps
    fill the reach box's corner (0.3 m back, 0.25 m out) unless the corner is cut."""
    config = load_walking_config("carry")
    config.reach_diagonal_m = cut_m
    s = np.linspace(0.0, 2.0, 101)
    poses = np.stack([-s / np.sqrt(2), s / np.sqrt(2), 0 * s], axis=1)
    path = ReferencePath.from_samples(config.initial_double_support_s + s / 0.8, poses)
    plan = plan_walk(path, config, duration=8.0)
    _check_bars(summary(plan))
    steps = step_table(plan)
    longest = max(s["outward"] - config.foot_separation_m + abs(s["forward"]) for s in steps)
    if np.isfinite(cut_m):
        assert all(s["inside"] for s in steps)
        assert longest == pytest.approx(cut_m, abs=1e-3)  # at the cut, not beyond
    else:
        assert longest > 0.50  # the corner: 0.3 m back and 0.25 m out at once
