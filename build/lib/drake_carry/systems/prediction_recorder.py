"""`PredictionRecorder`: a sink logging every prediction and status of a TablePredictor."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import Context, LeafSystem

from drake_carry.systems.table_predictor import STATUS_SIZE, empty_path
from drake_carry.table_model.prediction import PredictedPath


@dataclass(frozen=True)
class PredictionRecord:
    """What the predictor showed at time `t`: its path and status (code, failures, ms)."""

    t: float
    path: PredictedPath
    status: np.ndarray


class PredictionRecorder(LeafSystem):
    """Inputs `predicted_path` (abstract) and `status`; logs them every `period`.

    The offset (half a period by default) makes it read each update of a predictor with
    the same period after that update. Like `VectorLogSink`'s per-system log, the
    records are kept on the system (`records`); `clear()` empties them.
    """

    def __init__(self, period: float, offset: float | None = None) -> None:
        super().__init__()
        self.records: list[PredictionRecord] = []
        self.DeclareAbstractInputPort("predicted_path", AbstractValue.Make(empty_path()))
        self.DeclareVectorInputPort("status", STATUS_SIZE)
        self.DeclarePeriodicPublishEvent(period, 0.5 * period if offset is None else offset,
                                         self._record)

    def _record(self, context: Context) -> None:
        self.records.append(PredictionRecord(
            t=context.get_time(), path=self.get_input_port(0).Eval(context),
            status=np.array(self.get_input_port(1).Eval(context))))

    def clear(self) -> None:
        self.records.clear()
