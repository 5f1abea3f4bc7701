import numpy as np
import pytest

from drake_carry.robot import talos
from drake_carry.systems.whole_body_controller import STATUS_SIZE, WholeBodyController


@pytest.fixture(scope="module")
def controller():
    return WholeBodyController(talos.build_control_plant())


def fix_standing_inputs(controller, context, state):
    plant = controller.core.model.plant
    m = controller.core.model
    m.update(state[: controller.nq], state[controller.nq :])
    com, _ = m.com()
    controller.GetInputPort("plant_state").FixValue(context, state)
    controller.GetInputPort("com_reference").FixValue(context, np.concatenate([com, np.zeros(6)]))
    for name, sole in zip(("left_foot_reference", "right_foot_reference"), controller.core.soles):
        ref = np.zeros(12)
        ref[:3] = m.frame_pose(sole).translation()
        controller.GetInputPort(name).FixValue(context, ref)
    controller.GetInputPort("contact_phase").FixValue(context, [1.0, 1.0])
    return plant


def test_ports_match_the_walking_pattern_generator_contract(controller):
    sizes = {controller.get_input_port(i).get_name(): controller.get_input_port(i).size()
             for i in range(controller.num_input_ports())}
    nq, nv = controller.nq, controller.nv
    assert sizes == {"plant_state": nq + nv, "com_reference": 9, "left_foot_reference": 12,
                     "right_foot_reference": 12, "contact_phase": 2, "posture_reference": nq,
                     "hand_wrench": 12, "hand_poses": 14, "hand_velocities": 12,
                     "inject_failure": 1}
    assert controller.GetOutputPort("actuation").size() == controller.nu == 32
    assert controller.GetOutputPort("status").size() == STATUS_SIZE


def test_updates_periodically_at_one_kilohertz(controller):
    attribute = controller.GetUniquePeriodicDiscreteUpdateAttribute()
    assert attribute.period_sec() == pytest.approx(1e-3)
    assert attribute.offset_sec() == 0.0


def test_failed_solve_keeps_previous_torques_and_counts_it(controller):
    context = controller.CreateDefaultContext()
    state = np.concatenate([controller.core.default_posture, np.zeros(controller.nv)])
    fix_standing_inputs(controller, context, state)
    context.SetDiscreteState(controller.EvalUniquePeriodicDiscreteUpdate(context))
    torques = controller.GetOutputPort("actuation").Eval(context)
    assert np.all(np.isfinite(torques)) and np.abs(torques).max() > 10.0
    np.testing.assert_array_equal(controller.GetOutputPort("status").Eval(context)[:2], [1.0, 0.0])

    bad = state.copy()
    bad[controller.nq + 3] = np.nan  # a NaN velocity makes the QP data invalid
    controller.GetInputPort("plant_state").FixValue(context, bad)
    context.SetDiscreteState(controller.EvalUniquePeriodicDiscreteUpdate(context))
    np.testing.assert_array_equal(controller.GetOutputPort("actuation").Eval(context), torques)
    ok, failures, tick_time, _ = controller.GetOutputPort("status").Eval(context)
    assert ok == 0.0 and failures == 1.0 and np.isfinite(tick_time)


def test_an_injected_failure_skips_the_solve_and_keeps_the_torques(controller):
    context = controller.CreateDefaultContext()
    state = np.concatenate([controller.core.default_posture, np.zeros(controller.nv)])
    fix_standing_inputs(controller, context, state)
    controller.GetInputPort("inject_failure").FixValue(context, [0.0])
    context.SetDiscreteState(controller.EvalUniquePeriodicDiscreteUpdate(context))
    torques = controller.GetOutputPort("actuation").Eval(context).copy()
    controller.GetInputPort("plant_state").FixValue(context, state + 0.01)  # other torques
    controller.GetInputPort("inject_failure").FixValue(context, [1.0])
    for _ in range(3):
        context.SetDiscreteState(controller.EvalUniquePeriodicDiscreteUpdate(context))
    np.testing.assert_array_equal(controller.GetOutputPort("actuation").Eval(context), torques)
    ok, failures, _, _ = controller.GetOutputPort("status").Eval(context)
    assert ok == 0.0 and failures == 3.0
    controller.GetInputPort("inject_failure").FixValue(context, [0.0])
    context.SetDiscreteState(controller.EvalUniquePeriodicDiscreteUpdate(context))
    assert controller.GetOutputPort("status").Eval(context)[0] == 1.0
    assert not np.array_equal(controller.GetOutputPort("actuation").Eval(context), torques)


def test_status_counts_the_ticks_solved_without_the_position_limits(controller):
    context = controller.CreateDefaultContext()
    state = np.concatenate([controller.core.default_posture, np.zeros(controller.nv)])
    fix_standing_inputs(controller, context, state)
    joint = controller.core.model.plant.GetJointByName("torso_2_joint")
    state[joint.position_start()] = joint.position_upper_limits()[0]
    state[controller.nq + joint.velocity_start()] = 20.0  # too fast to stop before it
    controller.GetInputPort("plant_state").FixValue(context, state)
    for _ in range(2):
        context.SetDiscreteState(controller.EvalUniquePeriodicDiscreteUpdate(context))
    ok, failures, _, relaxed = controller.GetOutputPort("status").Eval(context)
    assert ok == 1.0 and failures == 0.0 and relaxed == 2.0
