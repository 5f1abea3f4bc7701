"""`SnapshotRecorder`: a sink keeping a copy of an abstract input every period."""

from __future__ import annotations

import copy

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import Context, LeafSystem

from drake_carry.systems.context_log import ContextLog


class SnapshotRecorder(LeafSystem):
    """Input `value` (abstract, of `model`'s type, e.g. a predicted path or a footstep
    plan); every `period` s (from `offset`) it appends (time, a copy of the value) to its
    Context's log (`ContextLog`), read back with `snapshots(root_context)`."""

    def __init__(self, model: AbstractValue, period: float, offset: float = 0.0) -> None:
        super().__init__()
        self.DeclareAbstractInputPort("value", model)
        self._snapshots = ContextLog(self, "the snapshots so far")
        self.DeclarePeriodicPublishEvent(period, offset, self._record)

    def _record(self, context: Context) -> None:
        value = copy.deepcopy(self.get_input_port(0).Eval(context))
        self._snapshots.append(context, (context.get_time(), value))

    def snapshots(self, root_context: Context) -> list[tuple[float, object]]:
        """Every (time, value) so far, oldest first, in the Diagram's `root_context`."""
        context = self.GetMyContextFromRoot(root_context)
        return self._snapshots.records(context)
