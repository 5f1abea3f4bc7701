"""`TrajectoryReplay`: a measured trajectory played back on its real time axis."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import Context, LeafSystem, ValueProducer
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.study.data import MeanTrajectory

ENTITIES = ("table", "subject1", "subject2")


class TrajectoryReplay(LeafSystem):
    """Outputs `table_pose`, `subject1_pose`, `subject2_pose` (x, y, theta each),
    linearly interpolated between samples and held before the first and after the last.
    Optional input `replay_time` (1: s on the trajectory's time axis, e.g. a task
    supervisor's clock); unconnected, the context time."""

    def __init__(self, trajectory: MeanTrajectory) -> None:
        super().__init__()
        self.trajectory = trajectory
        self._start, self._end = float(trajectory.t[0]), float(trajectory.t[-1])
        self._clock = self.DeclareVectorInputPort("replay_time", 1)
        # Every entity's pose (3 each, `ENTITIES`' order) in one curve, evaluated once per
        # clock (or time) change.
        poses = np.hstack([np.asarray(getattr(trajectory, entity), dtype=float)
                           for entity in ENTITIES])
        self._curve = PiecewisePolynomial.FirstOrderHold(trajectory.t, poses.T)
        self._poses = self.DeclareCacheEntry(
            "the poses at the replay's time", ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros(3 * len(ENTITIES))),
                calc=self._calc_poses), {self.time_ticket(), self._clock.ticket()})
        for k, entity in enumerate(ENTITIES):
            self.DeclareVectorOutputPort(
                f"{entity}_pose", 3,
                lambda context, output, k=k: output.SetFromVector(
                    self._poses.Eval(context)[3 * k:3 * k + 3]), {self._poses.ticket()})

    def _calc_poses(self, context: Context, value: AbstractValue) -> None:
        t = (self._clock.Eval(context)[0] if self._clock.HasValue(context)
             else context.get_time())
        value.set_value(self._curve.value(min(max(t, self._start), self._end)).ravel())
