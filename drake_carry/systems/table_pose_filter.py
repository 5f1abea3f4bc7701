"""`TablePoseFilter`: TALOS's estimate of the table's pose now from a late, noisy
motion-capture stream (`handling.pose_filter`)."""

import numpy as np
from pydrake.systems.framework import BasicVector, Context, DiscreteValues, LeafSystem

from drake_carry.geometry import wrap_angle
from drake_carry.handling.pose_filter import PoseFilterSettings, PoseStreamFilter


class TablePoseFilter(LeafSystem):
    """Inputs `measured_pose` (3: x, y in m, theta in rad) and `streaming` (1: > 0.5
    while the measurement is the stream); output `table_pose` (3): while streaming, the
    filter's estimate now; otherwise `measured_pose` itself.

    Discrete state: the filter's state (6, `PoseStreamFilter`) and the time its last
    sample arrived (1, s), updated every period half a period after the stream's samples
    (which arrive at multiples of the period), so each update reads a new sample. While
    not streaming, each update re-starts the filter from the measured pose, its rate
    the difference of the last two, so the stream is filtered from its first sample."""

    def __init__(self, settings: PoseFilterSettings) -> None:
        super().__init__()
        self.filter = PoseStreamFilter(settings)
        self.period_s = settings.period_s
        self._measured = self.DeclareVectorInputPort("measured_pose", 3)
        self._streaming = self.DeclareVectorInputPort("streaming", 1)
        self._state = self.DeclareDiscreteState(6)
        self._arrival = self.DeclareDiscreteState(1)
        self.DeclareInitializationDiscreteUpdateEvent(self._start)
        self.DeclarePeriodicDiscreteUpdateEvent(self.period_s, 0.5 * self.period_s,
                                                self._update)
        self.DeclareVectorOutputPort("table_pose", 3, self._calc)

    def _start(self, context: Context, state: DiscreteValues) -> None:
        pose = self._measured.Eval(context)
        state.get_mutable_vector(self._state).SetFromVector(PoseStreamFilter.at_rest(pose))
        state.get_mutable_vector(self._arrival).SetFromVector([context.get_time()])

    def _update(self, context: Context, state: DiscreteValues) -> None:
        sample = self._measured.Eval(context)
        previous = context.get_discrete_state(self._state).value()
        if self._streaming.Eval(context)[0] > 0.5:
            new = self.filter.update(previous, sample)
        else:
            # `sample` is the pose now; the state holds the pose `back` earlier (when a
            # stream's sample arriving now would have measured), so `estimate` is `sample`
            back = self.filter.settings.delay_s + 0.5 * self.period_s
            rate = sample - self.filter.estimate(previous, 0.5 * self.period_s)
            rate[2] = wrap_angle(rate[2])
            rate = rate / self.period_s
            new = np.concatenate([sample - back * rate, rate])
        state.get_mutable_vector(self._state).SetFromVector(new)
        state.get_mutable_vector(self._arrival).SetFromVector(
            [context.get_time() - 0.5 * self.period_s])

    def _calc(self, context: Context, output: BasicVector) -> None:
        if self._streaming.Eval(context)[0] <= 0.5:
            output.SetFromVector(self._measured.Eval(context))
            return
        since = context.get_time() - context.get_discrete_state(self._arrival).value()[0]
        output.SetFromVector(self.filter.estimate(
            context.get_discrete_state(self._state).value(), since))
