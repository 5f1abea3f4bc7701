"""`HumanPartner`: a spring-damper human holding its end of the table with two hands."""


import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import (
    BasicVector,
    Context,
    DiscreteValues,
    LeafSystem,
    ValueProducer,
)

from drake_carry.geometry import GRAVITY, clamp, forces_on_free_body
from drake_carry.partner.human import PartnerGains, hand_goals, hands_on_table

HELD_PERIOD_S = 0.01  # the held loads' update period
HELD_FADE_S = 0.2     # their time constant of fading while the grip is not closed


class HumanPartner(LeafSystem):
    """Inputs `table_state` (13: the table's free-body state, the plant's state output
    port for its model instance, see `geometry.free_body_motion`), `table_target` and
    `subject_target` (x, y, theta each: the replayed table and the replayed subject the
    human plays), `hold_height` (1: m, z_ref) and `grip` (1: 0 open .. 1 holding).
    Optional input `hands_holding` (n: each hand 1 holding, 0 let go; a fault's, e.g.
    `FaultInjector`'s), unconnected all 1.
    Outputs `generalized_force` (the plant's nv, for its applied generalized force input:
    each hand's force at its hold `holds[k]` on the table body), `hand_forces` (3 per hand,
    N, world) and `hand_positions` (3 per hand, m, world). Each hand's force is
    `grip * holding_k * partner.human.hand_forces`, carrying `load_share` of the weight of `mass`
    (kg) split evenly over the hands."""

    def __init__(self, plant: MultibodyPlant, table_body: str, holds: np.ndarray,
                 mass: float, gains: PartnerGains = PartnerGains()) -> None:
        super().__init__()
        # Where the table's free-body velocities sit in the plant's.
        self._table_v = plant.GetBodyByName(table_body).floating_velocities_start_in_v()
        self._nv = plant.num_velocities()
        self._holds = np.asarray(holds, dtype=float).reshape(-1, 3)
        self.gains = gains.validate()
        n = len(self._holds)
        self._weight_share = gains.load_share * mass * GRAVITY / n
        self._table = self.DeclareVectorInputPort("table_state", 13)
        self._table_target = self.DeclareVectorInputPort("table_target", 3)
        self._subject_target = self.DeclareVectorInputPort("subject_target", 3)
        self._height = self.DeclareVectorInputPort("hold_height", 1)
        self._grip = self.DeclareVectorInputPort("grip", 1)
        self._holding = self.DeclareVectorInputPort("hands_holding", n)
        # What each hand holds up beyond its share (N): K_i times its height error
        # integrated while the grip is closed (at most the table's weight per hand),
        # fading while it is not.
        self._held = self.DeclareDiscreteState(n)
        self._held_limit = mass * GRAVITY / n
        if gains.height_integral_n_per_m_s > 0:
            self.DeclarePeriodicDiscreteUpdateEvent(HELD_PERIOD_S, 0.0, self._update_held)
        # Per hand [force (3), position (3)], computed once per input or state change.
        self._hands = self.DeclareCacheEntry(
            "hand forces and positions", ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros((n, 6))), calc=self._calc_hands),
            {self.all_input_ports_ticket(), self.xd_ticket()})
        self.DeclareVectorOutputPort("generalized_force", self._nv,
                                     self._calc_generalized_force)
        self.DeclareVectorOutputPort("hand_forces", 3 * n,
                                     lambda c, o: self._output(c, o, slice(0, 3)))
        self.DeclareVectorOutputPort("hand_positions", 3 * n,
                                     lambda c, o: self._output(c, o, slice(3, 6)))

    def _update_held(self, context: Context, state: DiscreteValues) -> None:
        held = state.get_mutable_vector(self._held)
        if self._grip.Eval(context)[0] < 1.0:  # letting go or not holding yet: it fades
            held.SetFromVector(held.value() * (1.0 - HELD_PERIOD_S / HELD_FADE_S))
            return
        error = self._height.Eval(context)[0] - self._hands.Eval(context)[:, 5]
        held.SetFromVector(np.clip(
            held.value() + HELD_PERIOD_S * self.gains.height_integral_n_per_m_s * error,
            -self._held_limit, self._held_limit))

    def _calc_hands(self, context: Context, value: AbstractValue) -> None:
        goals = hand_goals(self._table_target.Eval(context), self._subject_target.Eval(context),
                           self._holds, self.gains)
        grip = clamp(float(self._grip.Eval(context)[0]), 0.0, 1.0)
        if self._holding.HasValue(context):  # a hand let go holds nothing
            grip = grip * np.clip(self._holding.Eval(context), 0.0, 1.0)[:, None]
        held = self._weight_share + context.get_discrete_state(self._held).value()
        rows = hands_on_table(self._table.Eval(context), self._holds, goals,
                              self._height.Eval(context)[0], held, self.gains)
        rows[:, :3] *= grip
        value.set_value(rows)

    def _output(self, context: Context, output: BasicVector, columns: slice) -> None:
        output.SetFromVector(np.ravel(self._hands.Eval(context)[:, columns]))

    def _calc_generalized_force(self, context: Context, output: BasicVector) -> None:
        rows = self._hands.Eval(context)
        output.SetFromVector(forces_on_free_body(rows[:, :3], rows[:, 3:6],
                                                 self._table.Eval(context)[4:7],
                                                 self._table_v, self._nv))
