"""PelvisPush: a constant horizontal force on one body during a time window."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import LeafSystem


class PelvisPush(LeafSystem):
    """Output `spatial_forces`: `force_W` (N, world) at the body origin for t in
    [start, start + duration)."""

    def __init__(self, body_index: BodyIndex, force_W: np.ndarray, start: float, duration: float):
        super().__init__()
        self.body_index, self.force_W = body_index, np.asarray(force_W, float)
        self.start, self.stop = start, start + duration
        self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc
        )

    def _calc(self, context, output) -> None:
        push = ExternallyAppliedSpatialForce()
        push.body_index = self.body_index
        push.p_BoBq_B = np.zeros(3)
        active = self.start <= context.get_time() < self.stop
        push.F_Bq_W = SpatialForce(np.zeros(3), self.force_W if active else np.zeros(3))
        output.set_value([push])
