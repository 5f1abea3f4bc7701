"""`PredictedPathReference`: the predictor's output as a path the walking side reads."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_carry.systems.table_predictor import empty_path
from drake_carry.walking.reference_paths import ReferencePath

HOLD_S = 1.0  # a one-pose prediction (warming up) is held this long


class PredictedPathReference(LeafSystem):
    """Input `predicted_path` (a `PredictedPath`); output `table_path`, the
    `ReferencePath` through the same poses at the same times."""

    def __init__(self, n_points: int) -> None:
        super().__init__()
        model = ReferencePath.holding(np.zeros(3), duration_s=HOLD_S)
        self._predicted = self.DeclareAbstractInputPort(
            "predicted_path", AbstractValue.Make(empty_path(n_points)))
        self.DeclareAbstractOutputPort("table_path", lambda: AbstractValue.Make(model),
                                       self._calc)

    def _calc(self, context, output: AbstractValue) -> None:
        path = self._predicted.Eval(context)
        if len(path.t) < 2:
            output.set_value(ReferencePath.holding(path.poses[0], path.t[0], HOLD_S))
        else:
            output.set_value(ReferencePath.from_samples(path.t, path.poses))
