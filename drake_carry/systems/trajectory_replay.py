"""`TrajectoryReplay`: a measured trajectory played back on its real time axis."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem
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
        for entity in ENTITIES:
            poses = np.asarray(getattr(trajectory, entity), dtype=float)
            curve = PiecewisePolynomial.FirstOrderHold(trajectory.t, poses.T)
            self.DeclareVectorOutputPort(f"{entity}_pose", 3,
                                         lambda context, output, c=curve: self._calc(c, context,
                                                                                     output))

    def _calc(self, curve: PiecewisePolynomial, context: Context, output: BasicVector) -> None:
        t = (self._clock.Eval(context)[0] if self._clock.HasValue(context)
             else context.get_time())
        t = min(max(t, self._start), self._end)
        output.SetFromVector(curve.value(t).ravel())
