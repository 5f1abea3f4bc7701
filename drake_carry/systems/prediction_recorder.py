"""`PredictionRecorder`: a sink logging every prediction and status of a TablePredictor."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import Context, LeafSystem

from drake_carry.systems.context_log import ContextLog
from drake_carry.systems.table_predictor import STATUS_SIZE, empty_path
from drake_carry.table_model.prediction import PredictedPath


@dataclass(frozen=True)
class PredictionRecord:
    """What the predictor showed at time `t`: its path and status (code, failures, ms)."""

    t: float
    path: PredictedPath
    status: np.ndarray


class PredictionRecorder(LeafSystem):
    """Inputs `predicted_path` (abstract) and `status`; records them every `period` into
    its Context's log of `PredictionRecord` (`ContextLog`), read back with `records(context)`.

    The offset (half a period by default) makes it read each update of a predictor with
    the same period after that update.
    """

    def __init__(self, period: float, offset: float | None = None) -> None:
        super().__init__()
        self.DeclareAbstractInputPort("predicted_path", AbstractValue.Make(empty_path()))
        self.DeclareVectorInputPort("status", STATUS_SIZE)
        self._records = ContextLog(self, "the records so far")
        self.DeclarePeriodicPublishEvent(
            period, 0.5 * period if offset is None else offset, self._record)

    def _record(self, context: Context) -> None:
        self._records.append(context, PredictionRecord(
            t=context.get_time(), path=self.get_input_port(0).Eval(context),
            status=np.array(self.get_input_port(1).Eval(context))))

    def records(self, root_context: Context) -> list[PredictionRecord]:
        """Every record so far, oldest first, in the Diagram's context `root_context`."""
        context = self.GetMyContextFromRoot(root_context)
        return self._records.records(context)
