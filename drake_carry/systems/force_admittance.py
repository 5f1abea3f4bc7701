"""`ForceAdmittance`: TALOS yields to the force its partner puts through the table.

The horizontal force the table exerts on TALOS's hands (summed over both) becomes a
lead velocity: `F / damping` beyond a dead band, saturated, and smoothed by a first-order
lag. Added to the predicted path (`RobotPathAdapter`'s `lead_velocity` input), it makes
the robot walk where it is pulled instead of resisting until the table's motion shows in
the prediction: the pull is felt at once, the motion only through the predictor's window.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Context, DiscreteValues, LeafSystem

from drake_carry.partner.admittance import AdmittanceGains, lead_velocity_target


class ForceAdmittance(LeafSystem):
    """Input `hand_wrench` (6 per hand: [torque, force], world, force on the hands);
    output `lead_velocity` (2: m/s, world x y), updated every `period_s`."""

    def __init__(self, n_hands: int = 2, gains: AdmittanceGains = AdmittanceGains()) -> None:
        super().__init__()
        self.gains = gains.validate()
        self._n_hands = n_hands
        self._blend = min(1.0, gains.period_s / gains.time_constant_s)  # per update
        self._wrench = self.DeclareVectorInputPort("hand_wrench", 6 * n_hands)
        self._state = self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(gains.period_s, 0.0, self._update)
        self.DeclareStateOutputPort("lead_velocity", self._state)

    def _update(self, context: Context, state: DiscreteValues) -> None:
        wrench = np.reshape(self._wrench.Eval(context), (self._n_hands, 6))
        target = lead_velocity_target(wrench[:, 3:5].sum(axis=0), self.gains)
        lead = context.get_discrete_state(self._state).get_value()
        state.get_mutable_vector(self._state).SetFromVector(lead + self._blend * (target - lead))
