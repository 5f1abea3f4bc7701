"""Benchmark: TALOS's filter of a late, noisy table-pose stream against the stream itself.

    .venv/bin/python benchmarks/bench_pose_filter.py [--trajectory NAME] [--robot-side N]

Carries the table once, clean (default: `d2_p7_jaune_1`, TALOS at subject 2's end), and
plays the table's logged pose through the `noisy-pose` fault's `DegradedPoseSensor`
(100 Hz, 30 ms late, 5 mm and 0.01 rad of noise) and `TablePoseFilter`s of several
white accelerations (the shipped `pose_filter:` among them). Prints the RMS distance of
the stream and of each filter's estimate from the pose now, per axis, over the carry and
settle phases (the baseline is the stream, in the same run).
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, VectorLogSink

from drake_carry.handling.faults import FaultSizes
from drake_carry.handling.phases import Phase
from drake_carry.handling.pose_filter import PoseFilterSettings
from drake_carry.report.page import markdown_table
from drake_carry.scenarios.carry import CarryScenario, run_carry
from drake_carry.scenarios.settings import load_scenario
from drake_carry.study.data import Dataset, MeanTrajectory
from drake_carry.systems.degraded_pose_sensor import DegradedPoseSensor
from drake_carry.systems.table_pose_filter import TablePoseFilter
from drake_carry.systems.trajectory_replay import TrajectoryReplay

ACCELERATIONS = (0.5, 1.0, 2.0, 4.0, 8.0)  # m/s^2 and rad/s^2, tried for both


def _played(t: np.ndarray, poses: np.ndarray, settings: PoseFilterSettings) -> np.ndarray:
    """The stream of the logged `poses` (3 x n at times `t`) and its filter's estimate
    (each 3 x n, logged every 1 ms)."""
    builder = DiagramBuilder()
    truth = builder.AddSystem(TrajectoryReplay(MeanTrajectory(
        name="logged", leader="all", orientation_group="logged", n_trials=0, table=poses.T,
        subject1=poses.T, subject2=poses.T, duration_s=float(t[-1] - t[0]))))
    sensor = builder.AddSystem(DegradedPoseSensor(FaultSizes()))
    estimate = builder.AddSystem(TablePoseFilter(settings))
    on = builder.AddSystem(ConstantVectorSource([1.0]))
    builder.Connect(truth.GetOutputPort("table_pose"), sensor.GetInputPort("table_pose"))
    builder.Connect(on.get_output_port(), sensor.GetInputPort("degraded"))
    builder.Connect(sensor.GetOutputPort("measured_pose"), estimate.GetInputPort("measured_pose"))
    builder.Connect(on.get_output_port(), estimate.GetInputPort("streaming"))
    logs = []
    for port in (sensor.GetOutputPort("measured_pose"), estimate.GetOutputPort("table_pose")):
        logs.append(builder.AddSystem(VectorLogSink(3, 1e-3)))
        builder.Connect(port, logs[-1].get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(float(t[-1] - t[0]))
    return np.stack([log.FindLog(simulator.get_context()).data()[:, :len(t)] for log in logs])


def _rms(error: np.ndarray, mask: np.ndarray) -> list[float]:
    error = error.copy()
    error[2] = np.angle(np.exp(1j * error[2]))
    return list(1e3 * np.sqrt(np.mean(error[:, mask] ** 2, axis=1)))  # mm, mrad


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trajectory", default="d2_p7_jaune_1")
    parser.add_argument("--robot-side", type=int, default=2)
    args = parser.parse_args(argv)
    scenario = dataclasses.replace(load_scenario(CarryScenario, "carry"),
                                   trajectory=args.trajectory, robot_side=args.robot_side)
    _, result = run_carry(scenario.validate(), Dataset())
    t, truth = result.t, result.signals["table_pose"]
    truth = np.vstack([truth[:2], np.unwrap(truth[2])])
    phase = result.signals["phase"][0]
    carried = np.isin(phase, [Phase.CARRY.value, Phase.SETTLE.value])
    shipped = scenario.pose_filter
    tried = [dataclasses.replace(shipped, accel_mps2=a, angular_accel_rad_s2=a)
             for a in ACCELERATIONS]
    lines = []
    for settings in [*tried, shipped]:
        stream, estimate = _played(t, truth, settings)
        if not lines:
            lines.append(["the stream", "", "", *_rms(stream - truth, carried)])
        lines.append(["filter (shipped)" if settings is shipped else "filter",
                      settings.accel_mps2, settings.angular_accel_rad_s2,
                      *_rms(estimate - truth, carried)])
    print(markdown_table(["pose read", "accel (m/s^2)", "angular accel (rad/s^2)",
                          "x RMS (mm)", "y RMS (mm)", "heading RMS (mrad)"], lines))


if __name__ == "__main__":
    main()
