import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, VectorLogSink

from drake_carry.handling.faults import FaultSizes, pose_noise
from drake_carry.study.data import MeanTrajectory
from drake_carry.systems.degraded_pose_sensor import DegradedPoseSensor
from drake_carry.systems.trajectory_replay import TrajectoryReplay

SIZES = FaultSizes()


def _ramp() -> MeanTrajectory:
    """The table moving along x at 1 m/s for 1 s."""
    t = np.linspace(0.0, 1.0, 11)
    poses = np.column_stack([t, np.zeros_like(t), np.zeros_like(t)])
    return MeanTrajectory(name="ramp", leader="all", orientation_group="ramp", n_trials=0,
                          table=poses, subject1=poses, subject2=poses, duration_s=1.0)


def _run(degraded: float):
    builder = DiagramBuilder()
    truth = builder.AddSystem(TrajectoryReplay(_ramp()))
    sensor = builder.AddSystem(DegradedPoseSensor(SIZES))
    flag = builder.AddSystem(ConstantVectorSource([degraded]))
    builder.Connect(truth.GetOutputPort("table_pose"), sensor.GetInputPort("table_pose"))
    builder.Connect(flag.get_output_port(), sensor.GetInputPort("degraded"))
    log = builder.AddSystem(VectorLogSink(3, 1e-3))
    builder.Connect(sensor.GetOutputPort("measured_pose"), log.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.5)
    data = log.FindLog(simulator.get_context())
    return data.sample_times(), data.data()


def test_the_ports():
    sensor = DegradedPoseSensor(SIZES)
    assert sensor.GetInputPort("table_pose").size() == 3
    assert sensor.GetInputPort("degraded").size() == 1
    assert sensor.GetOutputPort("measured_pose").size() == 3
    assert sensor.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == pytest.approx(0.01)


def test_not_degraded_it_is_the_true_pose():
    t, poses = _run(0.0)
    np.testing.assert_allclose(poses[0], t, atol=1e-12)


def test_degraded_it_is_a_late_noisy_stream():
    t, poses = _run(1.0)
    at = np.searchsorted(t, 0.255)  # the stream's value from its sample at 0.25 s
    index = 25
    truth = np.array([0.25 - SIZES.pose_delay_s, 0.0, 0.0])  # 30 ms late
    np.testing.assert_allclose(poses[:, at], truth + pose_noise(index, SIZES), atol=1e-9)
    late = poses[0] - t  # on average 30 ms behind, plus the 100 Hz hold
    assert np.mean(late[t > 0.1]) == pytest.approx(-SIZES.pose_delay_s - 0.0045, abs=0.002)
    assert np.std(poses[1]) == pytest.approx(SIZES.pose_noise_m, rel=0.3)
