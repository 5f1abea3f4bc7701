"""`ReplayFuturePath`: the replayed carriage's own future table path (the oracle lead)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_carry.study.data import MeanTrajectory
from drake_carry.walking.reference_paths import ReferencePath


class ReplayFuturePath(LeafSystem):
    """Input `replay_time` (1: s on the trajectory's time axis, 0 until the carry starts,
    e.g. `HandlingSupervisor`'s); output `table_path`: the replayed table's poses from
    that time tau to tau + `horizon_s`, at the simulation times t + (tau_k - tau) they
    will be reached (a `ReferencePath`): a perfect prediction, the upper bound of what
    anticipation can give. While the clock is not running (tau <= 0 or at the replay's
    end) the table's pose there is held for `horizon_s`."""

    def __init__(self, trajectory: MeanTrajectory, horizon_s: float) -> None:
        super().__init__()
        if not horizon_s > 0:
            raise ValueError(f"horizon_s must be > 0, got {horizon_s}")
        self._horizon = float(horizon_s)
        self._t = np.asarray(trajectory.t, dtype=float)
        self._poses = np.array(trajectory.table, dtype=float)
        self._poses[:, 2] = np.unwrap(self._poses[:, 2])
        self._clock = self.DeclareVectorInputPort("replay_time", 1)
        model = ReferencePath.holding(self._poses[0], duration_s=self._horizon)
        self.DeclareAbstractOutputPort("table_path", lambda: AbstractValue.Make(model),
                                       self._calc)

    def future(self, now_s: float, replay_s: float) -> ReferencePath:
        """The path at simulation time `now_s` with the replay's clock at `replay_s`."""
        tau = float(np.clip(replay_s, self._t[0], self._t[-1]))
        if tau <= self._t[0] or tau >= self._t[-1]:
            return ReferencePath.holding(self._poses_at(np.array([tau]))[0], now_s,
                                         self._horizon)
        ahead = self._t[(self._t > tau) & (self._t < tau + self._horizon)]
        taus = np.unique([tau, *ahead, min(tau + self._horizon, self._t[-1])])
        return ReferencePath.from_samples(now_s + taus - tau, self._poses_at(taus))

    def _poses_at(self, taus: np.ndarray) -> np.ndarray:
        """(n, 3) the replayed table's poses at `taus`, linearly interpolated."""
        return np.column_stack([np.interp(taus, self._t, self._poses[:, k]) for k in range(3)])

    def _calc(self, context, output: AbstractValue) -> None:
        output.set_value(self.future(context.get_time(), float(self._clock.Eval(context)[0])))
