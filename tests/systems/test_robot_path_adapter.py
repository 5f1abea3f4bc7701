import math

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.walking import ReferencePath, standard_path


def test_robot_path_adapter_offsets_in_the_table_frame_and_retimes():
    table = ReferencePath.from_samples([0, 4], [[0, 0, math.pi / 2], [0, 2, math.pi / 2]])
    builder = DiagramBuilder()
    adapter = builder.AddSystem(RobotPathAdapter(offset=(-0.9, 0.0, 0.0)))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(table)))
    speed = builder.AddSystem(ConstantVectorSource([1.0]))
    builder.Connect(source.get_output_port(), adapter.GetInputPort("table_path"))
    builder.Connect(speed.get_output_port(), adapter.GetInputPort("table_speed"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    robot = adapter.GetOutputPort("reference_path").Eval(adapter.GetMyContextFromRoot(context))
    assert robot.pose(0.0) == pytest.approx([0, -0.9, math.pi / 2], abs=1e-9)  # behind
    assert robot.end_time == pytest.approx(2.0)  # 2 m at the measured 1 m/s
    assert robot.pose(2.0) == pytest.approx([0, 1.1, math.pi / 2], abs=1e-9)


def test_adapter_feeds_the_walking_pattern_generator():
    from pydrake.systems.analysis import Simulator

    from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
    from drake_carry.walking import load_walking_config

    config = load_walking_config("fast")
    table = standard_path("straight", 0.3, start_time=config.initial_double_support_s)
    builder = DiagramBuilder()
    adapter = builder.AddSystem(RobotPathAdapter(offset=(-0.9, 0.0, 0.0)))
    wpg = builder.AddSystem(WalkingPatternGenerator(config))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(table)))
    speed = builder.AddSystem(ConstantVectorSource([0.3]))
    builder.Connect(source.get_output_port(), adapter.GetInputPort("table_path"))
    builder.Connect(speed.get_output_port(), adapter.GetInputPort("table_speed"))
    builder.Connect(adapter.GetOutputPort("reference_path"), wpg.GetInputPort("reference_path"))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(3.0)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    assert list(wpg.GetOutputPort("status").Eval(context)) == [1.0, 0.0]
    com = wpg.GetOutputPort("com_reference").Eval(context)
    # from 0.9 m behind the table, forward at about the table's 0.3 m/s since it set off
    walked = 0.3 * (3.0 - config.initial_double_support_s)
    assert com[0] + 0.9 == pytest.approx(walked, abs=0.15)


def test_a_lead_velocity_moves_the_path_ahead_by_the_time_from_now():
    table = ReferencePath.from_samples([0, 4], [[0, 0, 0], [2, 0, 0]])
    adapter = RobotPathAdapter(offset=(-0.9, 0.0, 0.0))
    context = adapter.CreateDefaultContext()
    context.SetTime(1.0)
    adapter.GetInputPort("table_path").FixValue(context, table)
    plain = adapter.GetOutputPort("reference_path").Eval(context)
    assert plain.pose(3.0) == pytest.approx([0.6, 0, 0], abs=1e-9)
    adapter.GetInputPort("lead_velocity").FixValue(context, [0.1, -0.2, 0.0])
    led = adapter.GetOutputPort("reference_path").Eval(context)
    assert led.pose(1.0) == pytest.approx(plain.pose(1.0), abs=1e-9)  # now: unchanged
    assert led.pose(3.0) == pytest.approx([0.6 + 0.2, -0.4, 0], abs=1e-9)  # 2 s ahead


def test_a_lead_ahead_time_puts_the_robot_ahead_now_by_the_lead_times_that_time():
    table = ReferencePath.from_samples([0, 4], [[0, 0, 0], [2, 0, 0]])
    adapter = RobotPathAdapter(offset=(-0.9, 0.0, 0.0), lead_ahead_s=0.5)
    context = adapter.CreateDefaultContext()
    context.SetTime(1.0)
    adapter.GetInputPort("table_path").FixValue(context, table)
    plain = adapter.GetOutputPort("reference_path").Eval(context)
    adapter.GetInputPort("lead_velocity").FixValue(context, [0.2, -0.2, 0.0])
    led = adapter.GetOutputPort("reference_path").Eval(context)
    assert led.pose(1.0) == pytest.approx(plain.pose(1.0) + [0.1, -0.1, 0], abs=1e-9)
    assert led.pose(3.0) == pytest.approx(plain.pose(3.0) + [0.5, -0.5, 0], abs=1e-9)
    with pytest.raises(ValueError, match="lead_ahead_s"):
        RobotPathAdapter(offset=(-0.9, 0.0, 0.0), lead_ahead_s=-0.1)


def test_a_lead_turn_rate_turns_the_robot_about_the_table_centre():
    table = ReferencePath.holding([2.0, 0.0, 0.0], 0.0, 4.0)
    adapter = RobotPathAdapter(offset=(-0.9, 0.0, 0.0))
    context = adapter.CreateDefaultContext()
    context.SetTime(1.0)
    adapter.GetInputPort("table_path").FixValue(context, table)
    adapter.GetInputPort("lead_velocity").FixValue(context, [0.0, 0.0, math.pi / 4])
    led = adapter.GetOutputPort("reference_path").Eval(context)
    # 2 s later the table has turned a quarter left: TALOS, 0.9 m behind it, is to its right
    assert led.pose(3.0) == pytest.approx([2.0, -0.9, math.pi / 2], abs=1e-9)
    adapter.GetInputPort("hold").FixValue(context, [1.0])
    held = adapter.GetOutputPort("reference_path").Eval(context)
    assert held.pose(1.0) == pytest.approx([1.1, 0.0, 0.0], abs=1e-9)
    assert held.pose(2.0)[2] == pytest.approx(math.pi / 4, abs=1e-9)


def test_holding_blends_in_from_following_the_path():
    table = ReferencePath.from_samples([0, 4], [[0, 0, 0], [2, 0, 0]])  # 0.5 m/s ahead
    adapter = RobotPathAdapter(offset=(-0.9, 0.0, 0.0))
    context = adapter.CreateDefaultContext()
    context.SetTime(1.0)
    adapter.GetInputPort("table_path").FixValue(context, table)
    reference = adapter.GetOutputPort("reference_path")
    poses = {}
    for hold in (0.0, 0.5, 1.0):
        adapter.GetInputPort("hold").FixValue(context, [hold])
        poses[hold] = reference.Eval(context).pose(3.0)
    assert poses[0.0] == pytest.approx([1.5 - 0.9, 0, 0], abs=1e-9)  # on along the path
    assert poses[1.0] == pytest.approx([0.5 - 0.9, 0, 0], abs=1e-9)  # where it is now
    assert poses[0.5] == pytest.approx([1.0 - 0.9, 0, 0], abs=1e-6)  # half way


def test_the_reference_never_travels_faster_than_the_robot_may_walk():
    table = ReferencePath.from_samples([0, 2], [[0, 0, 0], [2, 0, 0]])  # 1 m/s
    references = {}
    for cap in (math.inf, 0.5):
        adapter = RobotPathAdapter(offset=(-0.9, 0.0, 0.0), max_speed_mps=cap)
        context = adapter.CreateDefaultContext()
        adapter.GetInputPort("table_path").FixValue(context, table)
        references[cap] = adapter.GetOutputPort("reference_path").Eval(context)
    assert references[math.inf].end_time == pytest.approx(2.0)  # the path's own timing
    capped = references[0.5]
    assert capped.end_time == pytest.approx(4.0)  # the same 2 m at 0.5 m/s
    assert capped.pose(2.0) == pytest.approx([1.0 - 0.9, 0, 0], abs=1e-6)
    with pytest.raises(ValueError, match="max_speed_mps"):
        RobotPathAdapter(offset=(-0.9, 0.0, 0.0), max_speed_mps=0.0)


def _heading_now_after(seconds: float, max_ahead: float) -> tuple[float, ReferencePath]:
    """The reference's heading now, a lead turning a table that does not turn at 0.3
    rad/s for `seconds`."""
    from pydrake.systems.analysis import Simulator

    table = ReferencePath.holding([2.0, 0.0, 0.0], 0.0, 10.0)
    builder = DiagramBuilder()
    adapter = builder.AddSystem(RobotPathAdapter(
        offset=(-0.9, 0.0, 0.0), full_lead_turn_rad_s=0.3, max_heading_ahead_rad=max_ahead,
        pivot=(1.0, 0.0), period_s=0.1))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(table)))
    lead = builder.AddSystem(ConstantVectorSource([0.0, 0.0, 0.3]))
    builder.Connect(source.get_output_port(), adapter.GetInputPort("table_path"))
    builder.Connect(lead.get_output_port(), adapter.GetInputPort("lead_velocity"))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(seconds)
    context = adapter.GetMyContextFromRoot(simulator.get_context())
    reference = adapter.GetOutputPort("reference_path").Eval(context)
    return reference.pose(seconds)[2], reference


def test_a_led_turn_the_robot_has_not_made_is_kept_up_to_its_limit():
    assert _heading_now_after(0.45, 0.0)[0] == pytest.approx(0.0, abs=1e-9)  # restarts
    kept, _ = _heading_now_after(0.45, 0.5)
    assert kept == pytest.approx(0.3 * 0.45, abs=1e-6)  # all the lead turn since t = 0
    limited, reference = _heading_now_after(2.0, 0.2)
    assert limited == pytest.approx(0.2, abs=1e-9)
    # turned about the human's grip, 1 m ahead of the centre: it stays where it was
    robot = reference.pose(2.0)
    grip = robot[:2] + 1.9 * np.array([math.cos(robot[2]), math.sin(robot[2])])
    assert grip == pytest.approx([3.0, 0.0], abs=1e-9)
    # the limit shrinks with the lead's turn rate; turning back (or stopping) keeps none
    adapter = RobotPathAdapter(offset=(-0.9, 0.0, 0.0), full_lead_turn_rad_s=0.3,
                               max_heading_ahead_rad=0.2)  # 0.1 at half the full rate
    table = ReferencePath.holding([2.0, 0.0, 0.0], 0.0, 10.0)
    last = ReferencePath.holding([1.1, 0.0, 0.2], 0.0, 10.0)
    for omega, now in ((0.3, 0.2), (0.15, 0.1), (0.0, 0.0), (-0.3, 0.0)):
        path = adapter.robot_path(table, 1.0, None, np.array([0.0, 0.0, omega]), 0.0, last)
        assert path.pose(1.0)[2] == pytest.approx(now, abs=1e-9)
    with pytest.raises(ValueError, match="max_heading_ahead_rad"):
        RobotPathAdapter(offset=(-0.9, 0.0, 0.0), max_heading_ahead_rad=-0.1)
