"""`FaultInjector`: the faults of a carry (`handling.faults`) as signals for the systems
they act on."""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import Context, LeafSystem, ValueProducer

from drake_carry.handling.faults import Effects, Fault, FaultSizes, active, effects


class FaultInjector(LeafSystem):
    """Inputs `carry_time` (1: s since the carry phase started, < 0 before it) and
    `replay_time` (1: s, the human's nominal clock on its carriage). Outputs
    `replay_time` (1: the clock the human follows, stopped or reversed), `human_holding`
    (2: each human hand 1 holding, 0 let go), `applied_force` (the shove on body `table`
    at its origin and the push on body `pelvis` at its origin, world frame, N),
    `pose_degraded`, `predictor_failure`, `qp_failure` (1 each: 1 while that fault acts)
    and `active` (one per fault in `faults`' order: 1 while it acts)."""

    def __init__(self, faults: list[Fault], sizes: FaultSizes, table: BodyIndex,
                 pelvis: BodyIndex, table_mass_kg: float) -> None:
        super().__init__()
        if not faults:
            raise ValueError("FaultInjector needs at least one fault")
        self.faults, self.sizes = list(faults), sizes.validate()
        self._bodies, self._mass = (table, pelvis), float(table_mass_kg)
        self._carry_time = self.DeclareVectorInputPort("carry_time", 1)
        self._replay_time = self.DeclareVectorInputPort("replay_time", 1)
        self._effects = self.DeclareCacheEntry(
            "effects", ValueProducer(allocate=lambda: AbstractValue.Make(self._at(math.nan, 0.0)),
                                     calc=self._calc_effects),
            {self.all_input_ports_ticket()})
        ticket = {self._effects.ticket()}
        self.DeclareVectorOutputPort(
            "replay_time", 1, lambda c, o: o.SetAtIndex(0, self._now(c).human_clock_s), ticket)
        self.DeclareVectorOutputPort(
            "human_holding", 2, lambda c, o: o.SetFromVector(self._now(c).human_holding), ticket)
        self.DeclareAbstractOutputPort(
            "applied_force", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_applied, ticket)
        for name in ("pose_degraded", "predictor_failure", "qp_failure"):  # Effects' flags
            self.DeclareVectorOutputPort(
                name, 1, lambda c, o, f=name: o.SetAtIndex(0, float(getattr(self._now(c), f))),
                ticket)
        self.DeclareVectorOutputPort("active", len(self.faults), self._calc_active,
                                     {self._carry_time.ticket()})

    def _tau(self, context: Context) -> float:
        tau = float(self._carry_time.Eval(context)[0])
        return tau if tau >= 0 else math.nan

    def _at(self, tau: float, clock: float) -> Effects:
        return effects(self.faults, tau, clock, self._mass, self.sizes)

    def _calc_effects(self, context: Context, value: AbstractValue) -> None:
        value.set_value(self._at(self._tau(context), float(self._replay_time.Eval(context)[0])))

    def _now(self, context: Context) -> Effects:
        return self._effects.Eval(context)

    def _calc_applied(self, context: Context, output: AbstractValue) -> None:
        now = self._now(context)
        applied = []
        for body, force in zip(self._bodies, (now.table_force_n, now.pelvis_force_n)):
            push = ExternallyAppliedSpatialForce()
            push.body_index, push.p_BoBq_B = body, np.zeros(3)
            push.F_Bq_W = SpatialForce(np.zeros(3), force)
            applied.append(push)
        output.set_value(applied)

    def _calc_active(self, context: Context, output) -> None:
        tau = self._tau(context)
        output.SetFromVector([float(active(f, tau, self.sizes)) for f in self.faults])
