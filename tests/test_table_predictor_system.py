"""TablePredictor, TablePoseSensor, TrajectoryReplay and PredictionRecorder systems."""

from dataclasses import replace

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import PortDataType

from drake_carry.scenarios.prediction_assessment import record_predictions
from drake_carry.study.data import MeanTrajectory
from drake_carry.systems.table_pose_sensor import TablePoseSensor
from drake_carry.systems.table_predictor import PredictorStatus, TablePredictor
from drake_carry.systems.trajectory_replay import TrajectoryReplay
from drake_carry.table_model.prediction import PredictedPath, PredictionSettings
from drake_carry.table_model.weights import PAPER_WEIGHTS

SETTINGS = PredictionSettings(n0=10, n_oc=30, step=0.02)


@pytest.fixture(scope="module")
def predictor() -> TablePredictor:
    return TablePredictor(SETTINGS)


def arc_pose(k: int) -> np.ndarray:
    """A table turning at 0.5 rad/s while moving at 0.6 m/s, sampled every step."""
    t = k * SETTINGS.step
    return np.array([np.sin(0.5 * t) * 1.2, (1 - np.cos(0.5 * t)) * 1.2, 0.5 * t])


def step(system: TablePredictor, context, pose) -> None:
    """One periodic update with `pose` on the input."""
    system.get_input_port(0).FixValue(context, np.asarray(pose, dtype=float))
    context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context))
    context.SetTime(context.get_time() + system.period)


def outputs(system: TablePredictor, context) -> tuple[PredictedPath, np.ndarray, np.ndarray]:
    return (system.GetOutputPort("predicted_path").Eval(context),
            system.GetOutputPort("predicted_final_pose").Eval(context),
            system.GetOutputPort("status").Eval(context))


def test_ports_and_period(predictor):
    table_pose = predictor.GetInputPort("table_pose")
    assert table_pose.get_data_type() == PortDataType.kVectorValued and table_pose.size() == 3
    path_port = predictor.GetOutputPort("predicted_path")
    assert path_port.get_data_type() == PortDataType.kAbstractValued
    assert predictor.GetOutputPort("predicted_final_pose").size() == 3
    assert predictor.GetOutputPort("status").size() == 3
    event = predictor.GetUniquePeriodicDiscreteUpdateAttribute()
    assert event.period_sec() == SETTINGS.step and event.offset_sec() == 0.0
    path = path_port.Eval(predictor.CreateDefaultContext())
    assert isinstance(path, PredictedPath) and path.poses.shape == (21, 3)


def test_warms_up_then_predicts(predictor):
    context = predictor.CreateDefaultContext()
    for k in range(SETTINGS.n0 - 1):
        step(predictor, context, arc_pose(k))
        path, final, status = outputs(predictor, context)
        assert status[0] == PredictorStatus.WARMING_UP
        np.testing.assert_allclose(final, arc_pose(k))  # holds the latest pose
    step(predictor, context, arc_pose(SETTINGS.n0 - 1))
    path, final, status = outputs(predictor, context)
    assert status[0] == PredictorStatus.OK and status[1] == 0 and status[2] > 0
    assert path.poses.shape == (21, 3)
    assert path.t[0] == pytest.approx((SETTINGS.n0 - 1) * SETTINGS.step)
    np.testing.assert_allclose(final, path.poses[-1])
    # the future of the arc, within a few cm after 0.4 s
    truth = np.array([arc_pose(SETTINGS.n0 - 1 + j) for j in range(21)])
    assert np.linalg.norm(path.poses[:, :2] - truth[:, :2], axis=1).max() < 0.03


def test_a_failed_solve_keeps_the_last_prediction(predictor):
    context = predictor.CreateDefaultContext()
    for k in range(SETTINGS.n0 + 3):
        step(predictor, context, arc_pose(k))
    good_path, good_final, _ = outputs(predictor, context)
    step(predictor, context, [np.nan, 0.0, 0.0])
    path, final, status = outputs(predictor, context)
    assert status[0] == PredictorStatus.FAILED and status[1] == 1
    np.testing.assert_array_equal(path.poses, good_path.poses)
    np.testing.assert_array_equal(final, good_final)
    assert np.all(np.isfinite(path.poses)) and np.all(np.isfinite(final))
    for k in range(SETTINGS.n0 + 4, 2 * SETTINGS.n0 + 5):  # the NaN leaves the window
        step(predictor, context, arc_pose(k))
    _, _, status = outputs(predictor, context)
    assert status[0] == PredictorStatus.OK and status[1] == SETTINGS.n0


def test_an_iteration_limit_keeps_the_last_prediction():
    """With one step allowed, a sudden half-radian heading jump is not solved in one."""
    system = TablePredictor(replace(SETTINGS, update_iterations=1))
    context = system.CreateDefaultContext()
    for k in range(SETTINGS.n0 + 3):
        step(system, context, arc_pose(k))
    good_path, _, _ = outputs(system, context)
    step(system, context, arc_pose(SETTINGS.n0 + 3) + [0.0, 0.0, 0.5])
    path, _, status = outputs(system, context)
    assert status[0] == PredictorStatus.FAILED and status[1] == 1
    np.testing.assert_array_equal(path.poses, good_path.poses)
    np.testing.assert_array_equal(path.t, good_path.t)


def test_nan_while_warming_up_never_reaches_the_outputs(predictor):
    context = predictor.CreateDefaultContext()
    step(predictor, context, arc_pose(0))
    step(predictor, context, [np.nan, np.nan, np.nan])
    path, final, status = outputs(predictor, context)
    assert status[0] == PredictorStatus.WARMING_UP
    assert np.all(np.isfinite(path.poses)) and np.all(np.isfinite(final))


def test_pose_sensor_reads_a_free_box():
    plant = MultibodyPlant(0.0)
    plant.AddRigidBody("table", SpatialInertia.SolidBoxWithMass(20.7, 1.22, 0.8, 0.05))
    plant.Finalize()
    sensor = TablePoseSensor(plant, "table")
    context = plant.CreateDefaultContext()
    X_WB = RigidTransform(RollPitchYaw(0.0, 0.0, 2.5), [1.0, -2.0, 0.75])
    plant.SetFreeBodyPose(context, plant.GetBodyByName("table"), X_WB)
    sensor_context = sensor.CreateDefaultContext()
    sensor.GetInputPort("body_poses").FixValue(
        sensor_context, AbstractValue.Make(plant.get_body_poses_output_port().Eval(context)))
    np.testing.assert_allclose(sensor.GetOutputPort("table_pose").Eval(sensor_context),
                               [1.0, -2.0, 2.5], atol=1e-12)


def synthetic_trajectory(n: int = 120, duration: float = 2.38) -> MeanTrajectory:
    poses = np.array([arc_pose(k) for k in range(n)])
    return MeanTrajectory(name="d1_p4_gris_1", leader="all", orientation_group="0",
                          n_trials=1, table=poses, subject1=poses + [0, 0.9, 0],
                          subject2=poses - [0, 0.9, 0], duration_s=duration)


def test_replay_plays_samples_on_the_real_time_axis():
    trajectory = synthetic_trajectory()
    replay = TrajectoryReplay(trajectory)
    context = replay.CreateDefaultContext()
    for k in (0, 7, 119):
        context.SetTime(trajectory.t[k])
        np.testing.assert_allclose(replay.GetOutputPort("table_pose").Eval(context),
                                   trajectory.table[k], atol=1e-12)
        np.testing.assert_allclose(replay.GetOutputPort("subject2_pose").Eval(context),
                                   trajectory.subject2[k], atol=1e-12)
    context.SetTime(10.0)  # held after the end
    np.testing.assert_allclose(replay.GetOutputPort("table_pose").Eval(context),
                               trajectory.table[-1])


def test_the_replay_diagram_records_one_prediction_per_sample():
    trajectory = synthetic_trajectory()
    settings = PredictionSettings(n0=10, n_oc=30, step=trajectory.dt)
    records = record_predictions(trajectory, settings, PAPER_WEIGHTS)
    ok = [r for r in records if r.status[0] == PredictorStatus.OK]
    assert len(records) == 119 and len(ok) == 119 - 9
    for j, record in enumerate(ok[:5]):  # the prediction made at sample 9 + j
        assert record.path.t[0] == pytest.approx(trajectory.t[9 + j])
        np.testing.assert_allclose(record.path.poses[0, :2], trajectory.table[9 + j, :2],
                                   atol=5e-3)
