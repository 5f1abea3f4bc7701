import numpy as np

from drake_carry.systems.fixed_footstep_walker import FixedFootstepWalker
from drake_carry.walking.fixed_footsteps import FixedFootstepPlan, GaitConfig, plan_footsteps

FEET_XY = np.array([[0.0, 0.085], [0.0, -0.085]])
COM = np.array([0.0, 0.0, 0.88])


def test_walker_ports_have_the_pattern_generator_layout():
    gait = GaitConfig(start_s=0.5, end_s=0.0)
    walker = FixedFootstepWalker(FixedFootstepPlan(FEET_XY, np.zeros(2), COM, [], gait))
    sizes = {walker.get_output_port(i).get_name(): walker.get_output_port(i).size()
             for i in range(walker.num_output_ports())}
    assert sizes == {"com_reference": 9, "left_foot_reference": 12, "right_foot_reference": 12,
                     "contact_phase": 2}
    assert walker.num_input_ports() == 0
    context = walker.CreateDefaultContext()
    np.testing.assert_array_equal(walker.GetOutputPort("contact_phase").Eval(context), [1.0, 1.0])


def test_walker_plays_the_plan_back_at_the_context_time():
    gait = GaitConfig()
    plan = FixedFootstepPlan(FEET_XY, np.zeros(2), COM,
                             plan_footsteps("straight", 0.4, 0.2, 0.085, gait), gait)
    walker = FixedFootstepWalker(plan)
    context = walker.CreateDefaultContext()
    for t in (0.0, 1.3, 2.05, 100.0):
        context.SetTime(t)
        i = plan.index(t)
        for name, samples in [("com_reference", plan.com), ("left_foot_reference", plan.feet[0]),
                              ("right_foot_reference", plan.feet[1]),
                              ("contact_phase", plan.contact)]:
            np.testing.assert_array_equal(walker.GetOutputPort(name).Eval(context), samples[i])
