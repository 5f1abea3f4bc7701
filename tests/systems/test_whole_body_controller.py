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


@pytest.fixture(scope="module")
def solved_elsewhere():
    controller = WholeBodyController(talos.build_control_plant(), in_process=False)
    controller.process.wait_until_ready()
    yield controller
    controller.process.close()


def test_a_second_process_gives_the_same_torques_and_counts(controller, solved_elsewhere):
    state = np.concatenate([controller.core.default_posture, np.zeros(controller.nv)])
    contexts = {}
    hands = {"posture_reference": controller.core.default_posture,
             "hand_wrench": np.tile([0.0, 0.0, 0.0, 1.0, 0.0, -50.0], 2),
             "hand_poses": np.array([0.4, 0.3, 0.9, 1.0, 0.0, 0.0, 0.0] * 2),
             "hand_velocities": np.zeros(12)}  # the optional inputs packed too
    for system in (controller, solved_elsewhere):
        contexts[system] = system.CreateDefaultContext()
        fix_standing_inputs(system, contexts[system], state)
        for name, value in hands.items():
            system.GetInputPort(name).FixValue(contexts[system], value)
    asked = solved_elsewhere.process.requests
    for k in range(4):  # two solves, then a NaN state's failure, then a solve again
        moved = state + 0.002 * k
        if k == 2:
            moved[controller.nq + 3] = np.nan
        seen = []
        for system, context in contexts.items():
            system.GetInputPort("plant_state").FixValue(context, moved)
            context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context))
            seen.append((system.GetOutputPort("actuation").Eval(context).copy(),
                         system.GetOutputPort("status").Eval(context).copy()))
        (here, status_here), (there, status_there) = seen
        np.testing.assert_array_equal(here, there)  # bit for bit
        np.testing.assert_array_equal(status_here[[0, 1, 3]], status_there[[0, 1, 3]])
    assert status_there[1] == 1.0  # the NaN tick's failure, counted on
    assert solved_elsewhere.process.requests == asked + 4  # the other process solved them


def test_a_second_process_that_died_is_an_error_and_closing_stops_one(solved_elsewhere):
    import os
    import signal

    dying = WholeBodyController(talos.build_control_plant(), in_process=False)
    dying.process.wait_until_ready()
    context = dying.CreateDefaultContext()
    state = np.concatenate([dying.core.default_posture, np.zeros(dying.nv)])
    fix_standing_inputs(dying, context, state)
    os.kill(dying.process.pid, signal.SIGKILL)
    with pytest.raises(RuntimeError, match="controller's process stopped"):  # asking, or after
        context.SetDiscreteState(dying.EvalUniquePeriodicDiscreteUpdate(context))
        dying.GetOutputPort("actuation").Eval(context)
    dying.process.close()
    assert not dying.process.alive


def test_a_second_process_that_stopped_before_it_was_ready_is_said_and_this_one_solves():
    import os
    import signal
    import time

    early = WholeBodyController(talos.build_control_plant(), in_process=False)
    os.kill(early.process.pid, signal.SIGKILL)  # long before it has imported Drake
    while early.process.alive:
        time.sleep(0.01)
    with pytest.warns(RuntimeWarning, match="stopped before it was ready .exit code -9"):
        assert not early.process.ready
    assert not early.process.ready  # said once: it is closed
    context = early.CreateDefaultContext()
    fix_standing_inputs(early, context, np.concatenate([early.core.default_posture,
                                                        np.zeros(early.nv)]))
    context.SetDiscreteState(early.EvalUniquePeriodicDiscreteUpdate(context))
    assert np.all(np.isfinite(early.GetOutputPort("actuation").Eval(context)))
    assert early.GetOutputPort("status").Eval(context)[0] == 1.0  # solved, here
    assert early.process.requests == 0
