import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.scenarios.walk import make_plan
from drake_carry.systems.fixed_footstep_walker import FixedFootstepWalker, GaitConfig, plan_footsteps


@pytest.mark.parametrize("path", ["straight", "backward", "sideways", "turn"])
def test_footsteps_keep_the_feet_apart_and_end_side_by_side(path):
    steps = plan_footsteps(path, 1.0, 0.2, 0.085, GaitConfig())
    last = {step.foot: step for step in steps}
    assert set(last) == {0, 1}
    gap = last[0].xy - last[1].xy
    yaw = last[0].yaw
    lateral = -np.sin(yaw) * gap[0] + np.cos(yaw) * gap[1]  # left minus right, across the path
    assert lateral == pytest.approx(0.17, abs=1e-9)
    travelled = np.linalg.norm((last[0].xy + last[1].xy) / 2)
    assert travelled == pytest.approx(1.0 if path != "turn" else 2 * np.sin(0.5), abs=1e-9)


def test_unknown_path_is_bad_input():
    with pytest.raises(BadInput, match="unknown path"):
        plan_footsteps("zigzag", 1.0, 0.2, 0.085, GaitConfig())


def test_plan_signals_are_consistent():
    gait = GaitConfig()
    plan = make_plan("straight", 0.5, 0.2, gait)
    assert plan.contact.min() == 0.0 and np.all(plan.contact.sum(axis=1) >= 1)  # never both feet up
    swing_z = plan.feet[:, :, 2]
    assert swing_z.max() == pytest.approx(gait.step_height_m, abs=1e-4)
    assert np.all(swing_z[plan.contact.T == 1.0] == 0.0)  # feet in contact stay on the floor
    dt = plan.dt
    np.testing.assert_allclose(np.gradient(plan.feet[0, :, 0], dt), plan.feet[0, :, 4], atol=2e-3)
    np.testing.assert_allclose(np.gradient(plan.com[:, 0], dt), plan.com[:, 3], atol=2e-3)
    assert plan.com[-1, 0] == pytest.approx(np.mean([s.xy[0] for s in plan.steps[-2:]]), abs=0.01)


def test_walker_ports_have_the_pattern_generator_layout():
    walker = FixedFootstepWalker(make_plan("stand", 0.0, 0.0, GaitConfig(start_s=0.5, end_s=0.0)))
    sizes = {walker.get_output_port(i).get_name(): walker.get_output_port(i).size() for i in range(walker.num_output_ports())}
    assert sizes == {"com_reference": 9, "left_foot_reference": 12, "right_foot_reference": 12, "contact_phase": 2}
    context = walker.CreateDefaultContext()
    np.testing.assert_array_equal(walker.GetOutputPort("contact_phase").Eval(context), [1.0, 1.0])


def test_fast_gaits_shorten_the_step_period_not_lengthen_the_stride():
    from drake_carry.systems.fixed_footstep_walker import gait_for_speed

    gait = GaitConfig(max_step_m=0.3)
    assert gait_for_speed(gait, "straight", 0.2) is gait
    fast = gait_for_speed(gait, "straight", 0.6)
    period = fast.single_support_s + fast.double_support_s
    assert 0.6 * period == pytest.approx(0.3)
    assert fast.double_support_s / period == pytest.approx(0.25)
    side = gait_for_speed(gait, "sideways", 0.3)
    assert 2 * 0.3 * (side.single_support_s + side.double_support_s) == pytest.approx(0.3)
