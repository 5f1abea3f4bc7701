import dataclasses

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.walking.fixed_footsteps import (
    FixedFootstepPlan,
    GaitConfig,
    gait_for_speed,
    plan_footsteps,
    swing_windows,
)

HALF_WIDTH = 0.085
FEET_XY = np.array([[0.0, HALF_WIDTH], [0.0, -HALF_WIDTH]])  # left, right
COM = np.array([0.0, 0.0, 0.88])


def _plan(path, distance, speed, gait):
    gait = gait_for_speed(gait, path, speed)
    steps = plan_footsteps(path, distance, speed, HALF_WIDTH, gait)
    return FixedFootstepPlan(FEET_XY, np.zeros(2), COM, steps, gait)


@pytest.mark.parametrize("path", ["straight", "backward", "sideways", "turn"])
def test_footsteps_keep_the_feet_apart_and_end_side_by_side(path):
    steps = plan_footsteps(path, 1.0, 0.2, HALF_WIDTH, GaitConfig())
    last = {step.side: step for step in steps}
    assert set(last) == {"left", "right"}
    gap = last["left"].position - last["right"].position
    yaw = last["left"].yaw
    lateral = -np.sin(yaw) * gap[0] + np.cos(yaw) * gap[1]  # left minus right, across the path
    assert lateral == pytest.approx(2 * HALF_WIDTH, abs=1e-9)
    travelled = np.linalg.norm((last["left"].position + last["right"].position) / 2)
    assert travelled == pytest.approx(1.0 if path != "turn" else 2 * np.sin(0.5), abs=1e-9)


def test_footsteps_alternate_and_land_on_the_gait_timing():
    gait = GaitConfig()
    steps = plan_footsteps("straight", 0.5, 0.2, HALF_WIDTH, gait)
    # 4 strides, then together
    assert [s.side for s in steps] == ["left", "right", "left", "right", "left"]
    windows, end = swing_windows(gait, len(steps))
    assert [s.touchdown_s for s in steps] == [touchdown for _, touchdown in windows]
    assert windows[0] == (gait.start_s, gait.start_s + gait.single_support_s)
    assert end == pytest.approx(gait.start_s + len(steps) * 0.8)


def test_unknown_path_is_bad_input():
    with pytest.raises(BadInput, match="unknown path"):
        plan_footsteps("zigzag", 1.0, 0.2, HALF_WIDTH, GaitConfig())


def test_standing_plans_no_steps_and_keeps_both_feet_down():
    plan = _plan("stand", 0.0, 0.0, GaitConfig(start_s=0.5, end_s=0.0))
    assert plan.steps == [] and plan.landing_times == [] and plan.t[-1] == pytest.approx(0.5)
    assert np.all(plan.contact == 1.0)
    np.testing.assert_allclose(plan.com[:, :2], 0.0, atol=1e-9)
    assert plan.index(10.0) == len(plan.t) - 1


def test_plan_signals_are_consistent():
    gait = GaitConfig()
    plan = _plan("straight", 0.5, 0.2, gait)
    assert plan.contact.min() == 0.0 and np.all(plan.contact.sum(axis=1) >= 1)  # never both feet up
    swing_z = plan.feet[:, :, 2]
    assert swing_z.max() == pytest.approx(gait.step_height_m, abs=1e-4)
    assert np.all(swing_z[plan.contact.T == 1.0] == 0.0)  # feet in contact stay on the floor
    dt = plan.dt
    np.testing.assert_allclose(np.gradient(plan.feet[0, :, 0], dt), plan.feet[0, :, 4], atol=2e-3)
    np.testing.assert_allclose(np.gradient(plan.com[:, 0], dt), plan.com[:, 3], atol=2e-3)
    assert plan.com[-1, 0] == pytest.approx(np.mean([s.x for s in plan.steps[-2:]]), abs=0.01)
    for step, landing in zip(plan.steps, plan.landing_times):  # on the spot once landed
        foot = plan.feet[0 if step.side == "left" else 1, plan.index(landing)]
        np.testing.assert_array_equal(foot[[0, 1, 3]], [step.x, step.y, step.yaw])


def test_footsteps_off_the_gait_timing_are_bad_input():
    gait = GaitConfig()
    steps = plan_footsteps("straight", 0.5, 0.2, HALF_WIDTH, gait)
    late = [dataclasses.replace(steps[0], touchdown_s=steps[0].touchdown_s + 0.1), *steps[1:]]
    with pytest.raises(BadInput, match="lands at"):
        FixedFootstepPlan(FEET_XY, np.zeros(2), COM, late, gait)


def test_fast_gaits_shorten_the_step_period_not_lengthen_the_stride():
    gait = GaitConfig(max_step_m=0.3)
    assert gait_for_speed(gait, "straight", 0.2) is gait
    fast = gait_for_speed(gait, "straight", 0.6)
    period = fast.single_support_s + fast.double_support_s
    assert 0.6 * period == pytest.approx(0.3)
    assert fast.double_support_s / period == pytest.approx(0.25)
    side = gait_for_speed(gait, "sideways", 0.3)
    assert 2 * 0.3 * (side.single_support_s + side.double_support_s) == pytest.approx(0.3)


def test_the_gait_loads_from_yaml():
    from pydrake.common.yaml import yaml_load_typed

    gait = yaml_load_typed(schema=GaitConfig, data="single_support_s: 0.5\nstep_height_m: 0.04\n")
    assert gait == GaitConfig(single_support_s=0.5, step_height_m=0.04)
