"""FixedFootstepWalker: a stand-in walking pattern generator over fixed footsteps.

It plays back a `walking.fixed_footsteps.FixedFootstepPlan` (the CoM from Drake's
`ZmpPlanner` over the footsteps, quintic swing feet). The output ports have the names
and layouts of the real walking pattern generator's, so replacing this system is a
one-line change.
"""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_carry.walking.fixed_footsteps import FixedFootstepPlan


class FixedFootstepWalker(LeafSystem):
    """Outputs `com_reference` (9), `left_foot_reference`, `right_foot_reference` (12),
    `contact_phase` (2)."""

    def __init__(self, plan: FixedFootstepPlan):
        super().__init__()
        self.plan = plan
        self.DeclareVectorOutputPort("com_reference", 9, lambda c, o: self._out(c, o, plan.com))
        self.DeclareVectorOutputPort("left_foot_reference", 12,
                                     lambda c, o: self._out(c, o, plan.feet[0]))
        self.DeclareVectorOutputPort("right_foot_reference", 12,
                                     lambda c, o: self._out(c, o, plan.feet[1]))
        self.DeclareVectorOutputPort("contact_phase", 2, lambda c, o: self._out(c, o, plan.contact))

    def _out(self, context, output: BasicVector, samples: np.ndarray) -> None:
        output.SetFromVector(samples[self.plan.index(context.get_time())])
