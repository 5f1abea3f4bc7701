"""`HeldPosePath`: the measured table pose as a path that stays there (the reactive lead)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_carry.walking.reference_paths import ReferencePath


class HeldPosePath(LeafSystem):
    """Input `table_pose` (3: x, y in m, theta in rad); output `table_path`: that pose
    held from now for `duration_s` (a `ReferencePath`). A robot walking it goes only
    where a lead twist added to it takes it (`RobotPathAdapter`'s `lead_velocity`): the
    usual admittance follower, with no prediction of the table's motion."""

    def __init__(self, duration_s: float) -> None:
        super().__init__()
        if not duration_s > 0:
            raise ValueError(f"duration_s must be > 0, got {duration_s}")
        self._duration = float(duration_s)
        self._pose = self.DeclareVectorInputPort("table_pose", 3)
        model = ReferencePath.holding(np.zeros(3), duration_s=self._duration)
        self.DeclareAbstractOutputPort("table_path", lambda: AbstractValue.Make(model),
                                       self._calc)

    def _calc(self, context, output: AbstractValue) -> None:
        output.set_value(ReferencePath.holding(self._pose.Eval(context), context.get_time(),
                                               self._duration))
