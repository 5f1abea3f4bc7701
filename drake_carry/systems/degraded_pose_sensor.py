"""`DegradedPoseSensor`: a table-pose measurement turned into a late, noisy stream, as a
motion-capture system would give it, while a fault asks for it."""

import numpy as np
from pydrake.systems.framework import BasicVector, Context, DiscreteValues, LeafSystem

from drake_carry.handling.faults import FaultSizes, pose_noise


class DegradedPoseSensor(LeafSystem):
    """Inputs `table_pose` (3: x, y, theta, the true pose) and `degraded` (1: > 0.5 while
    the fault acts). Output `measured_pose` (3): the true pose while not degraded; while
    degraded, the pose sampled every 1 / `sizes.pose_rate_hz` s, `sizes.pose_delay_s` late
    (rounded to samples), plus `handling.faults.pose_noise` of the sample's index.

    Discrete state: the last `delay / period + 1` true samples (oldest first) and the
    stream's current value (3), updated every period."""

    def __init__(self, sizes: FaultSizes) -> None:
        super().__init__()
        self.sizes = sizes.validate()
        self.period_s = 1.0 / sizes.pose_rate_hz
        self._delay = int(round(sizes.pose_delay_s / self.period_s))
        self._pose = self.DeclareVectorInputPort("table_pose", 3)
        self._degraded = self.DeclareVectorInputPort("degraded", 1)
        self._samples = self.DeclareDiscreteState(3 * (self._delay + 1))
        self._stream = self.DeclareDiscreteState(3)
        self.DeclareInitializationDiscreteUpdateEvent(self._fill)
        self.DeclarePeriodicDiscreteUpdateEvent(self.period_s, 0.0, self._sample)
        self.DeclareVectorOutputPort("measured_pose", 3, self._calc)

    def _fill(self, context: Context, state: DiscreteValues) -> None:
        pose = self._pose.Eval(context)
        state.get_mutable_vector(self._samples).SetFromVector(np.tile(pose, self._delay + 1))
        state.get_mutable_vector(self._stream).SetFromVector(pose)

    def _sample(self, context: Context, state: DiscreteValues) -> None:
        samples = context.get_discrete_state(self._samples).value().reshape(-1, 3)
        samples = np.vstack([samples[1:], self._pose.Eval(context)])
        index = round(context.get_time() / self.period_s)
        state.get_mutable_vector(self._samples).SetFromVector(samples.ravel())
        state.get_mutable_vector(self._stream).SetFromVector(
            samples[0] + pose_noise(index, self.sizes))

    def _calc(self, context: Context, output: BasicVector) -> None:
        if self._degraded.Eval(context)[0] > 0.5:
            output.SetFromVector(context.get_discrete_state(self._stream).value())
        else:
            output.SetFromVector(self._pose.Eval(context))
