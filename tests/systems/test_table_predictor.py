"""TablePredictor, TablePoseSensor, TrajectoryReplay and PredictionRecorder systems."""

from dataclasses import replace

import numpy as np
import pytest
from pydrake.systems.framework import PortDataType

from drake_carry.systems.table_predictor import PredictorStatus, TablePredictor
from drake_carry.table_model.prediction import PredictedPath, PredictionSettings
from tests.conftest import ARC_STEP_S, arc_pose

SETTINGS = PredictionSettings(n0=10, n_oc=30, step=ARC_STEP_S)


@pytest.fixture(scope="module")
def predictor() -> TablePredictor:
    return TablePredictor(SETTINGS)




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


def test_an_injected_failure_keeps_the_last_prediction_without_solving(predictor):
    context = predictor.CreateDefaultContext()
    inject = predictor.GetInputPort("inject_failure")
    assert inject.size() == 1
    inject.FixValue(context, [0.0])
    for k in range(SETTINGS.n0 + 3):
        step(predictor, context, arc_pose(k))
    good_path, _, _ = outputs(predictor, context)
    inject.FixValue(context, [1.0])
    for k in range(SETTINGS.n0 + 3, SETTINGS.n0 + 6):
        step(predictor, context, arc_pose(k))
        path, _, status = outputs(predictor, context)
        assert status[0] == PredictorStatus.FAILED and status[2] == 0.0  # no solve
        np.testing.assert_array_equal(path.poses, good_path.poses)
    assert status[1] == 3
    inject.FixValue(context, [0.0])
    step(predictor, context, arc_pose(SETTINGS.n0 + 6))
    assert outputs(predictor, context)[2][0] == PredictorStatus.OK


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










def test_the_predictor_holds_its_initial_pose_before_any_update():
    predictor = TablePredictor(PredictionSettings(n0=5, n_oc=10), initial_pose=(1.0, 2.0, 3.0))
    context = predictor.CreateDefaultContext()
    path = predictor.GetOutputPort("predicted_path").Eval(context)
    assert np.all(path.poses == [1.0, 2.0, 3.0]) and len(path.poses) == 6
