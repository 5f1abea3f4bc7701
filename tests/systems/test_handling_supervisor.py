import numpy as np
import pytest
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.handling.phases import HandlingSchedule, Phase
from drake_carry.systems.handling_supervisor import HandlingSupervisor

SCHEDULE = HandlingSchedule(reach_s=0.5, grip_s=0.2, lift_s=0.5, set_down_s=0.3,
                            release_s=0.2, stand_s=0.3)
GOAL = np.array([2.0, 0.0, np.pi])
AIRBORNE = (0.0,) * 4  # no leg on the floor: the table is carried


def _run(until: float, hold_error=(0.0, 0.0), legs=(40.0,) * 4, walking=1.0,
         table=GOAL, replay_s=1.0, settle_s=2.0):
    builder = DiagramBuilder()
    supervisor = builder.AddSystem(HandlingSupervisor(SCHEDULE, 2, replay_s, settle_s, GOAL,
                                                      0.78, 0.71))
    for name, value in (("hold_error", hold_error), ("leg_forces", legs),
                        ("walking", [walking]), ("table_pose", table)):
        source = builder.AddSystem(
            TrajectorySource(value) if isinstance(value, PiecewisePolynomial)
            else ConstantVectorSource(np.asarray(value, float)))
        builder.Connect(source.get_output_port(), supervisor.GetInputPort(name))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(until)
    context = supervisor.GetMyContextFromRoot(simulator.get_context())
    outputs = {supervisor.get_output_port(i).get_name():
               supervisor.get_output_port(i).Eval(context)[0]
               for i in range(supervisor.num_output_ports())}
    return supervisor, context, outputs


def test_the_ports():
    supervisor, _, outputs = _run(0.0)
    inputs = {supervisor.get_input_port(i).get_name(): supervisor.get_input_port(i).size()
              for i in range(supervisor.num_input_ports())}
    assert inputs == {"hold_error": 2, "leg_forces": 4, "walking": 1, "table_pose": 3}
    assert set(outputs) == {"phase", "grip", "hold_height", "crouch", "replay_time",
                            "hold_path", "stop_walking", "carry_time"}
    assert outputs["phase"] == Phase.REACH and outputs["grip"] == 0.0
    assert outputs["carry_time"] == -1.0


def test_it_grasps_lifts_and_carries_on_schedule():
    _, _, grasping = _run(SCHEDULE.reach_s + 0.1)
    assert grasping["phase"] == Phase.GRASP and 0 < grasping["grip"] < 1
    _, _, carrying = _run(SCHEDULE.carry_start_s() + 0.5, legs=AIRBORNE)
    assert carrying["phase"] == Phase.CARRY
    assert carrying["replay_time"] == pytest.approx(0.5, abs=0.011)
    assert carrying["carry_time"] == pytest.approx(carrying["replay_time"])
    assert carrying["hold_height"] == SCHEDULE.carry_height_m and carrying["grip"] == 1.0
    _, _, settling = _run(SCHEDULE.carry_start_s() + 1.5, legs=AIRBORNE, table=GOAL + 1)
    assert settling["phase"] == Phase.SETTLE and settling["replay_time"] == 1.0
    assert settling["carry_time"] == pytest.approx(1.5, abs=0.011)  # it goes on


def test_a_table_on_the_floor_while_carried_stops_the_carry():
    """Legs on the floor (the human let go of its end): TALOS stops to set it down;
    legs barely touching it (under leg_load_n) carries on."""
    after = SCHEDULE.carry_start_s() + 0.05
    _, _, touching = _run(after, legs=(0.0, 0.0, 4.0, 4.0))
    assert touching["phase"] == Phase.CARRY
    _, _, stopped = _run(after, legs=(0.0, 0.0, 30.0, 30.0))
    assert stopped["phase"] == Phase.STOP and stopped["stop_walking"] == 1.0


def test_the_replay_clock_holds_where_a_table_on_the_floor_stopped_the_carry():
    """The human then holds where its carriage had got to, instead of pulling the
    stopped TALOS toward the replay's end (4 m on, in a carry stopped 1.6 s in)."""
    touchdown = SCHEDULE.carry_start_s() + 0.3
    legs = PiecewisePolynomial.ZeroOrderHold([0.0, touchdown, touchdown + 10.0],
                                             np.array([AIRBORNE, (30.0,) * 4, (30.0,) * 4]).T)
    _, _, stopped = _run(touchdown + 0.5, legs=legs)
    assert stopped["phase"] == Phase.STOP
    assert stopped["replay_time"] == pytest.approx(0.3, abs=0.011)  # the replay lasts 1 s


def test_hands_away_from_their_holds_abort_the_task():
    supervisor, context, outputs = _run(SCHEDULE.reach_s + SCHEDULE.gate_timeout_s + 0.05,
                                        hold_error=(0.0, 0.05))
    assert outputs["phase"] == Phase.ABORTED and outputs["grip"] == 0.0
    assert outputs["stop_walking"] == 1.0 and not supervisor.finished(context)


def test_after_the_replay_it_settles_until_the_table_arrives_or_time_is_up():
    after_replay = SCHEDULE.carry_start_s() + 1.1  # the replay lasts 1 s
    _, _, arrived = _run(after_replay, legs=AIRBORNE)
    assert arrived["phase"] == Phase.STOP and arrived["stop_walking"] == 1.0
    assert arrived["replay_time"] == 1.0  # held at the replay's end
    away = GOAL + [0.5, 0.0, 0.0]
    _, _, waiting = _run(after_replay, table=away, legs=AIRBORNE)  # 0.1 s into the settling
    assert waiting["phase"] == Phase.SETTLE and waiting["stop_walking"] == 0.0
    assert 0.0 < waiting["hold_path"] < 0.1
    _, _, holding = _run(after_replay + SCHEDULE.settle_blend_s, table=away, legs=AIRBORNE)
    assert holding["phase"] == Phase.SETTLE and holding["hold_path"] == 1.0
    _, _, gave_up = _run(SCHEDULE.carry_start_s() + 3.1, table=away,
                         legs=AIRBORNE)  # settle_s = 2 s
    assert gave_up["phase"] == Phase.STOP


def test_a_full_task_ends_standing_with_open_hands():
    supervisor, context, outputs = _run(10.0, walking=0.0)
    assert outputs["phase"] == Phase.STAND and supervisor.finished(context)
    assert outputs["grip"] == 0.0 and outputs["hold_height"] == pytest.approx(0.78)


def test_the_set_down_waits_for_the_legs():
    # (three legs on the floor end the carry at once: grounded)
    _, _, outputs = _run(SCHEDULE.carry_start_s() + 0.8, walking=0.0,
                         legs=(40.0, 40.0, 40.0, 0.0))
    assert outputs["phase"] == Phase.SET_DOWN


def test_the_simulation_stops_itself_once_the_task_is_over():
    builder = DiagramBuilder()
    supervisor = builder.AddSystem(HandlingSupervisor(SCHEDULE, 2, 1.0, 2.0, GOAL, 0.78, 0.71))
    for name, value in (("hold_error", (0.0, 0.0)), ("leg_forces", (40.0,) * 4),
                        ("walking", [0.0]), ("table_pose", GOAL)):
        source = builder.AddSystem(ConstantVectorSource(np.asarray(value, float)))
        builder.Connect(source.get_output_port(), supervisor.GetInputPort(name))
    simulator = Simulator(builder.Build())
    status = simulator.AdvanceTo(60.0)
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    context = supervisor.GetMyContextFromRoot(simulator.get_context())
    phase, elapsed = supervisor.phase(context)
    assert phase == Phase.STAND and supervisor.finished(context)
    assert elapsed == pytest.approx(SCHEDULE.stand_s, abs=1e-9)  # at its first update there
