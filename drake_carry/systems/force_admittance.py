"""`ForceAdmittance`: TALOS yields to the wrench its partner puts through the table.

The wrench the table exerts on TALOS's hands, summed about the partner's grip (the
pivot), becomes the table's lead twist (`partner.admittance.lead_twist_target`): the
horizontal force the pivot's velocity, the vertical torque a turn rate about it, each
beyond a dead band and saturated. The wrench is smoothed first: it swings with every
step by more than its mean (+-20 N m about a 10 N m turn), and a dead band and a limit
applied before the smoothing would all but cancel that mean. The force by a first-order
lag; the torque by its mean over a gait cycle (`turn_window_s`): about the partner's
grip, 1.1 m away, the table's sideways sway at TALOS's hands is a torque of +-40 N m,
which a lag would pass on as a turn to the left and to the right at every step.
Added to the predicted table path (`RobotPathAdapter`'s `lead_velocity` input), it
makes the robot walk and turn where it is led instead of resisting until the table's
motion shows in the prediction: the pull is felt at once, the motion only through the
predictor's window. A partner turning the table twists its end; the torque is what
tells TALOS to step the other way.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Context, DiscreteValues, LeafSystem

from drake_carry.partner.admittance import AdmittanceGains, lead_twist_target, wrench_about
from drake_carry.partner.human import grip_goal


class ForceAdmittance(LeafSystem):
    """Inputs `hand_wrench` (6 per hand: [torque, force], world, the force on the hands),
    `hand_positions` (3 per hand: m, world, where those wrenches act) and `table_pose`
    (3: x, y, theta); output `lead_velocity` (3: the table's vx, vy in m/s and omega in
    rad/s, world) from the smoothed wrench, updated every `period_s`. `pivot` (m): the
    table-frame (x, y) point the table turns about, e.g. the middle of the partner's
    hands."""

    def __init__(self, n_hands: int = 2, gains: AdmittanceGains = AdmittanceGains(),
                 pivot: tuple[float, float] = (0.0, 0.0)) -> None:
        super().__init__()
        self._pivot = np.asarray(pivot, dtype=float)
        self.gains = gains.validate()
        self._n_hands = n_hands
        self._blend = min(1.0, gains.period_s / gains.time_constant_s)  # per update
        self._window = max(1, round(gains.turn_window_s / gains.period_s))  # torque samples
        self._wrench = self.DeclareVectorInputPort("hand_wrench", 6 * n_hands)
        self._positions = self.DeclareVectorInputPort("hand_positions", 3 * n_hands)
        self._table = self.DeclareVectorInputPort("table_pose", 3)
        # The smoothed force (2, N) and the torques (N m) of the last window, a ring buffer;
        # and the lead they ask for, computed once per update.
        self._memory = self.DeclareDiscreteState(2 + self._window)
        self._lead = self.DeclareDiscreteState(3)
        self.DeclarePeriodicDiscreteUpdateEvent(gains.period_s, 0.0, self._update)
        self.DeclareStateOutputPort("lead_velocity", self._lead)
        self.DeclareVectorOutputPort(
            "smoothed_force", 2,
            lambda c, o: o.SetFromVector(c.get_discrete_state(self._memory).value()[:2]),
            {self.discrete_state_ticket(self._memory)})

    def _update(self, context: Context, state: DiscreteValues) -> None:
        table = self._table.Eval(context)
        pivot_W = grip_goal(table, self._pivot)
        force, torque = wrench_about(
            pivot_W, np.reshape(self._positions.Eval(context), (self._n_hands, 3)),
            np.reshape(self._wrench.Eval(context), (self._n_hands, 6)))
        x = context.get_discrete_state(self._memory).get_value().copy()
        x[:2] += self._blend * (force - x[:2])
        x[2 + round(context.get_time() / self.gains.period_s) % self._window] = torque
        state.get_mutable_vector(self._memory).SetFromVector(x)
        state.get_mutable_vector(self._lead).SetFromVector(lead_twist_target(
            x[:2], float(np.mean(x[2:])), pivot_W - table[:2], self.gains))
