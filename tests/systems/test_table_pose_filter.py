import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, VectorLogSink

from drake_carry.handling.faults import FaultSizes
from drake_carry.handling.pose_filter import PoseFilterSettings
from drake_carry.study.data import MeanTrajectory
from drake_carry.systems.degraded_pose_sensor import DegradedPoseSensor
from drake_carry.systems.table_pose_filter import TablePoseFilter
from drake_carry.systems.trajectory_replay import TrajectoryReplay

SETTINGS = PoseFilterSettings()


def _ramp() -> MeanTrajectory:
    """The table moving along x at 0.5 m/s and turning at 0.2 rad/s for 2 s."""
    t = np.linspace(0.0, 2.0, 21)
    poses = np.column_stack([0.5 * t, np.zeros_like(t), 0.2 * t])
    return MeanTrajectory(name="ramp", leader="all", orientation_group="ramp", n_trials=0,
                          table=poses, subject1=poses, subject2=poses, duration_s=2.0)


def _run(streaming: float):
    """The true pose, the late noisy stream of it and the filter's estimate, at 1 kHz."""
    builder = DiagramBuilder()
    truth = builder.AddSystem(TrajectoryReplay(_ramp()))
    sensor = builder.AddSystem(DegradedPoseSensor(FaultSizes()))
    estimate = builder.AddSystem(TablePoseFilter(SETTINGS))
    flag = builder.AddSystem(ConstantVectorSource([streaming]))
    builder.Connect(truth.GetOutputPort("table_pose"), sensor.GetInputPort("table_pose"))
    builder.Connect(flag.get_output_port(), sensor.GetInputPort("degraded"))
    builder.Connect(sensor.GetOutputPort("measured_pose"),
                    estimate.GetInputPort("measured_pose"))
    builder.Connect(flag.get_output_port(), estimate.GetInputPort("streaming"))
    logs = []
    for port in (truth.GetOutputPort("table_pose"), sensor.GetOutputPort("measured_pose"),
                 estimate.GetOutputPort("table_pose")):
        logs.append(builder.AddSystem(VectorLogSink(3, 1e-3)))
        builder.Connect(port, logs[-1].get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(1.8)
    context = simulator.get_context()
    return [log.FindLog(context).data() for log in logs]


def test_the_ports():
    system = TablePoseFilter(SETTINGS)
    assert system.GetInputPort("measured_pose").size() == 3
    assert system.GetInputPort("streaming").size() == 1
    assert system.GetOutputPort("table_pose").size() == 3
    assert system.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == pytest.approx(0.01)


def test_not_streaming_it_is_the_measured_pose():
    truth, measured, estimate = _run(0.0)
    np.testing.assert_allclose(estimate, measured, atol=1e-12)


def test_streaming_it_estimates_the_pose_now_better_than_the_stream():
    truth, measured, estimate = _run(1.0)
    late = slice(500, None)  # after the filter has converged
    stream_error = np.sqrt(np.mean((measured - truth)[:, late] ** 2, axis=1))
    filter_error = np.sqrt(np.mean((estimate - truth)[:, late] ** 2, axis=1))
    assert stream_error[0] > 0.015  # 30 ms and the 100 Hz hold behind, at 0.5 m/s
    assert np.all(filter_error < 0.65 * stream_error), (filter_error, stream_error)
    assert np.all(np.isfinite(estimate))
