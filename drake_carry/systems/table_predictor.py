"""`TablePredictor`: the receding-horizon table path predictor as a Drake LeafSystem.

Every T_OC a periodic discrete update pushes the measured table pose into a window
of the last N0 poses and, once N0 are in, runs one `PathPredictor` update
warm-started from the previous solution. All that persists between updates is
discrete state: the window, the counters, the last good path and the solution used
for the next warm start. A failed solve keeps the last good path, counts the failure
and shows it on the `status` port; no output ever holds NaN.
"""

from __future__ import annotations

import enum

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, Context, DiscreteValues, LeafSystem

from drake_carry.table_model.prediction import PathPredictor, PredictedPath, PredictionSettings
from drake_carry.table_model.weights import PAPER_WEIGHTS, CostWeights

STATUS_SIZE = 3  # code, failures so far, duration of the last update's solve (ms)


class PredictorStatus(enum.IntEnum):
    """The `status` port's first entry."""

    WARMING_UP = 0   # fewer than N0 poses received: the path holds the latest pose
    OK = 1           # the last update produced the path shown
    FAILED = 2       # the last solve failed: the path is the last good one


def empty_path(n_points: int = 1) -> PredictedPath:
    """A path at rest at the origin (the model value of the abstract port)."""
    return PredictedPath(t=np.zeros(n_points), poses=np.zeros((n_points, 3)))


class TablePredictor(LeafSystem):
    """Input `table_pose` (x, y, theta); outputs `predicted_path` (`PredictedPath`, N_OC - N0
    + 1 poses from the last measurement on), `predicted_final_pose` (3) and `status`
    (`PredictorStatus`, failure count, solve ms). Updates every `settings.step` s.
    Optional input `inject_failure` (1: > 0.5 makes each update fail without solving, as
    a fault; unconnected, none)."""

    def __init__(self, settings: PredictionSettings = PredictionSettings(),
                 weights: CostWeights = PAPER_WEIGHTS,
                 initial_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        """`initial_pose`: what `predicted_path` holds before the first update."""
        super().__init__()
        self.settings = settings
        self.predictor = PathPredictor(settings, weights)
        self.n_points = settings.n_future + 1
        self.DeclareVectorInputPort("table_pose", 3)
        self._inject_failure = self.DeclareVectorInputPort("inject_failure", 1)
        self._window = self.DeclareDiscreteState(3 * settings.n0)
        # received poses, warm start valid, path start time; and the status (STATUS_SIZE),
        # which Drake serves without calling Python
        self._counters = self.DeclareDiscreteState(3)
        self._status = self.DeclareDiscreteState(STATUS_SIZE)
        self._path = self.DeclareDiscreteState(np.tile(np.asarray(initial_pose, float),
                                                       self.n_points))
        self._solution = self.DeclareDiscreteState(self.predictor.layout.size)
        self.DeclarePeriodicDiscreteUpdateEvent(settings.step, 0.0, self._update)
        self.DeclareAbstractOutputPort("predicted_path",
                                       lambda: AbstractValue.Make(empty_path(self.n_points)),
                                       self._calc_path)
        self.DeclareVectorOutputPort("predicted_final_pose", 3, self._calc_final_pose)
        self.DeclareStateOutputPort("status", self._status)

    @property
    def period(self) -> float:
        return self.settings.step

    def _update(self, context: Context, state: DiscreteValues) -> None:
        pose = self.get_input_port(0).Eval(context)
        n0 = self.settings.n0
        window = np.concatenate([context.get_discrete_state(self._window).value()[3:], pose])
        received, warm, path_start = context.get_discrete_state(self._counters).value()
        failures = context.get_discrete_state(self._status).value()[1]
        received = min(received + 1, n0)
        t = context.get_time()
        state.get_mutable_vector(self._window).SetFromVector(window)
        status, solve_ms = PredictorStatus.WARMING_UP, 0.0
        if received < n0:
            if np.isfinite(pose).all():
                state.get_mutable_vector(self._path).SetFromVector(np.tile(pose, self.n_points))
                path_start = t
        else:
            previous = context.get_discrete_state(self._solution).value() if warm else None
            update = None if self._failure_injected(context) else self.predictor.update(
                window.reshape(n0, 3), t, previous)
            solve_ms = 0.0 if update is None else 1e3 * update.solve_time_s
            if update is not None and update.success:
                status, warm, path_start = PredictorStatus.OK, 1.0, t
                state.get_mutable_vector(self._path).SetFromVector(update.path.poses.ravel())
                state.get_mutable_vector(self._solution).SetFromVector(update.z)
            else:
                status, warm, failures = PredictorStatus.FAILED, 0.0, failures + 1
        state.get_mutable_vector(self._counters).SetFromVector([received, warm, path_start])
        state.get_mutable_vector(self._status).SetFromVector([float(status), failures, solve_ms])

    def _failure_injected(self, context: Context) -> bool:
        port = self._inject_failure
        return port.HasValue(context) and port.Eval(context)[0] > 0.5

    def _stored_path(self, context: Context) -> PredictedPath:
        poses = context.get_discrete_state(self._path).value().reshape(self.n_points, 3)
        start = context.get_discrete_state(self._counters).value()[2]
        return PredictedPath(t=start + self.settings.step * np.arange(self.n_points),
                             poses=poses.copy())

    def _calc_path(self, context: Context, output: AbstractValue) -> None:
        output.set_value(self._stored_path(context))

    def _calc_final_pose(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._path).value()[-3:])
