import math

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_carry.errors import BadInput
from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.walking import ReferencePath, path_from_csv, standard_path
from drake_carry.walking.reference_paths import retime_at_speed


def test_standard_paths_have_their_length_and_speed():
    cases = (("straight", 3.0, (3, 0, 0)), ("turn", math.pi / 2, (1, 1, math.pi / 2)),
             ("sideways", 1.5, (0, 1.5, 0)), ("backward", 1.5, (-1.5, 0, 0)))
    for name, length, end in cases:
        path = standard_path(name, 0.25, start_time=1.0)
        assert path.length() == pytest.approx(length, rel=1e-3)
        assert path.end_time - path.start_time == pytest.approx(length / 0.25)
        assert path.pose(100.0) == pytest.approx(end, abs=1e-9)
        assert path.velocity(100.0) == pytest.approx(np.zeros(3))


def test_standard_paths_take_a_length_and_an_origin():
    turn = standard_path("turn", 0.5, length=math.pi, origin=(1.0, -2.0))
    assert turn.length() == pytest.approx(math.pi, rel=1e-3)
    assert turn.pose(0.0) == pytest.approx([1.0, -2.0, 0.0])
    assert turn.pose(100.0) == pytest.approx([1.0, 0.0, math.pi], abs=1e-9)
    with pytest.raises(BadInput, match="length"):
        standard_path("straight", 0.5, length=0.0)


@pytest.mark.parametrize("name,speed", [("zigzag", 0.2), ("straight", 0.0), ("straight", math.nan)])
def test_bad_standard_path_arguments(name, speed):
    with pytest.raises(BadInput):
        standard_path(name, speed)


def test_csv_paths_are_validated(tmp_path):
    good = tmp_path / "good.csv"
    good.write_text("t,x,y,theta\n0,0,0,0\n1,0.5,0,0\n2,1,0.2,0.3\n")
    assert path_from_csv(good).pose(2.0) == pytest.approx([1, 0.2, 0.3])
    for text in ("t,x,y\n0,0,0\n1,1,1\n", "t,x,y,theta\n0,0,0,0\n0,1,0,0\n",
                 "t,x,y,theta\n0,0,0,0\n1,nan,0,0\n", "t,x,y,theta\n0,a,0,0\n1,1,0,0\n"):
        bad = tmp_path / "bad.csv"
        bad.write_text(text)
        with pytest.raises(BadInput):
            path_from_csv(bad)


def test_retiming_travels_the_same_poses_at_the_given_speed():
    path = ReferencePath.from_samples([0, 10], [[0, 0, 0], [2, 0, 0]])
    fast = retime_at_speed(path, 0.5, start_time=3.0)
    assert fast.end_time == pytest.approx(7.0)
    assert fast.pose(5.0) == pytest.approx([1.0, 0, 0], abs=1e-6)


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


def test_turned_toward_travel_limits_and_scales_the_turn():
    from drake_carry.walking.reference_paths import turned_toward_travel

    t = np.linspace(0, 2, 21)
    sideways = np.column_stack([0 * t, 0.5 * t, 0 * t])  # 0.5 m/s to the left, facing +x
    assert turned_toward_travel(t, sideways, 1.0)[:, 2] == pytest.approx(1.0)
    assert turned_toward_travel(t, sideways, 2.0)[:, 2] == pytest.approx(math.pi / 2)
    backward = np.column_stack([-0.5 * t, 0.02 * t, 0 * t])  # nearly straight back: keep facing
    assert np.abs(turned_toward_travel(t, backward, 1.0)[:, 2]).max() < 0.05
    slow = np.column_stack([0 * t, 0.05 * t, 0 * t])  # 0.05 m/s: a quarter of the full turn
    assert turned_toward_travel(t, slow, 1.0)[:, 2] == pytest.approx(0.25)
    assert turned_toward_travel(t, sideways, 0.0) == pytest.approx(sideways)


def test_a_lead_velocity_moves_the_path_ahead_by_the_time_from_now():
    table = ReferencePath.from_samples([0, 4], [[0, 0, 0], [2, 0, 0]])
    adapter = RobotPathAdapter(offset=(-0.9, 0.0, 0.0))
    context = adapter.CreateDefaultContext()
    context.SetTime(1.0)
    adapter.GetInputPort("table_path").FixValue(context, table)
    plain = adapter.GetOutputPort("reference_path").Eval(context)
    assert plain.pose(3.0) == pytest.approx([0.6, 0, 0], abs=1e-9)
    adapter.GetInputPort("lead_velocity").FixValue(context, [0.1, -0.2])
    led = adapter.GetOutputPort("reference_path").Eval(context)
    assert led.pose(1.0) == pytest.approx(plain.pose(1.0), abs=1e-9)  # now: unchanged
    assert led.pose(3.0) == pytest.approx([0.6 + 0.2, -0.4, 0], abs=1e-9)  # 2 s ahead
