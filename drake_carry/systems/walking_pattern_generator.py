"""`WalkingPatternGenerator`: the NMPC walking pattern generator as a Drake LeafSystem.

A thin adapter around `drake_carry.walking.WalkingPlanner` (the same core as the
offline `plan_walk`). Every `period_s` (and at initialisation) an unrestricted update
runs one NMPC iteration on the `reference_path` input; outputs sample the
interpolated plan at the context time. All outputs are in the world frame; feet are
the sole centres (z = 0 in contact), the CoM height is `config.com_height_m` (after the
first `initial_double_support_s`, over which it comes down by `com_lowering_m`).

Input `com_state_measured` (6: p_xyz, v_xyz) is optional: when connected, its
horizontal position and velocity replace the planned ones at each NMPC update
(feedback; the plan can then jump by the measured error). Unconnected, the generator
runs open loop on its own LIPM state.

Everything that persists lives in the Context, so that a Diagram simulated twice from
fresh contexts gives bit-identical outputs: abstract state 0 is the `PlanState` (the
NMPC's warm start included), changed only by the update events; abstract state 1 is
the `NmpcTimes` record of the iterations (wall-clock and CPU seconds: the only values
that differ between runs, read by no output). Outputs are functions of the Context
alone: one cache entry samples the plan at the context time, the ports copy from it.
The planner the system holds is a QP workspace, re-set by each update from the Context.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem, ValueProducer

from drake_carry.walking import ReferencePath, WalkingConfig
from drake_carry.walking.planner import (
    SAMPLE_COM,
    SAMPLE_CONTACT,
    SAMPLE_FEET,
    SAMPLE_SIZE,
    SAMPLE_ZMP,
    PlanState,
    PlanView,
    WalkingPlanner,
)

_NO_PLAN = np.zeros(SAMPLE_SIZE)  # the outputs before the first update: both feet down
_NO_PLAN[SAMPLE_CONTACT] = 1.0


@dataclasses.dataclass(frozen=True)
class NmpcTimes:
    """Wall-clock and CPU seconds of each NMPC iteration of one simulation, in order."""

    wall_s: tuple[float, ...] = ()
    cpu_s: tuple[float, ...] = ()

    def __len__(self) -> int:
        return len(self.wall_s)

    def appended(self, wall_s: float, cpu_s: float) -> "NmpcTimes":
        return NmpcTimes(self.wall_s + (wall_s,), self.cpu_s + (cpu_s,))


class WalkingPatternGenerator(LeafSystem):
    """NMPC walking pattern generator (Naveau et al., RA-L 2017) with ports
    `reference_path`, `com_state_measured` -> `com_reference` (9), `left_foot_reference`,
    `right_foot_reference` (12), `contact_phase` (2), `zmp_reference` (2), `footsteps`
    (list of Footstep), `status` (2: last_solve_ok, qp_failure_count), `walking` (1: 1
    until the walk is over, then 0).

    Input `stop_walking` (1) is optional: above 0.5 at an update, the step after the
    current one becomes the last (it closes the feet) and the robot then stands.
    Input `zmp_shift` (2, m, world) is optional: a known load's move of the ZMP (e.g.
    `HandLoadModel`'s, `walking.load`), read at each update; the plan keeps the LIPM's
    ZMP plus it inside the feet, so the CoM leans against the load.

    `n_steps=None` keeps stepping (in place once the reference stops); an integer
    makes that many steps and then stands in double support. `stop_at_path_end` stops
    for good (feet closed, standing) once the reference has ended and the robot is
    centred on its end, as `plan_walk` does.
    """

    def __init__(self, config: WalkingConfig, n_steps: int | None = None,
                 stop_at_path_end: bool = False):
        super().__init__()
        # The QP workspace: each update sets its state from the Context, nothing is kept.
        self._planner = WalkingPlanner(config, n_steps)
        self._config = self._planner.config
        self._stop_at_path_end = stop_at_path_end
        model_path = ReferencePath.holding(np.zeros(3))
        self._reference = self.DeclareAbstractInputPort(
            "reference_path", AbstractValue.Make(model_path))
        self._com_measured = self.DeclareVectorInputPort("com_state_measured", 6)
        self._stop = self.DeclareVectorInputPort("stop_walking", 1)
        self._zmp_shift = self.DeclareVectorInputPort("zmp_shift", 2)
        self._state = self.DeclareAbstractState(
            AbstractValue.Make(PlanState(self._config.horizon, n_steps)))
        self._times = self.DeclareAbstractState(AbstractValue.Make(NmpcTimes()))
        self.DeclareInitializationUnrestrictedUpdateEvent(self._update)
        self.DeclarePeriodicUnrestrictedUpdateEvent(config.period_s, 0.0, self._update)
        plan = {self.abstract_state_ticket(self._state)}
        self._sample_cache = self.DeclareCacheEntry(
            "the plan at the context time (`PlanView.sample_vector`; standing still, at "
            "zero, before the first update)",
            ValueProducer(allocate=lambda: AbstractValue.Make(_NO_PLAN), calc=self._calc_sample),
            {self.time_ticket(), *plan})
        sample = {self._sample_cache.ticket()}
        for name, part in (("com_reference", SAMPLE_COM), ("left_foot_reference", SAMPLE_FEET[0]),
                           ("right_foot_reference", SAMPLE_FEET[1]),
                           ("contact_phase", SAMPLE_CONTACT), ("zmp_reference", SAMPLE_ZMP)):
            self.DeclareVectorOutputPort(
                name, part.stop - part.start,
                lambda c, out, part=part: out.SetFromVector(self._sample_cache.Eval(c)[part]),
                sample)
        self.DeclareAbstractOutputPort("footsteps", lambda: AbstractValue.Make([]),
                                       self._calc_footsteps, plan)
        self.DeclareVectorOutputPort("status", 2, self._calc_status, plan)
        self.DeclareVectorOutputPort("walking", 1, self._calc_walking,
                                     {self.time_ticket(), *plan})

    def plan_state(self, context) -> PlanState:
        """The plan of this system's `context` (do not modify it)."""
        return context.get_abstract_state(self._state).get_value()

    def nmpc_times(self, context) -> NmpcTimes:
        """The NMPC iterations' timings of the simulation that reached `context`."""
        return context.get_abstract_state(self._times).get_value()

    def finished(self, context) -> bool:
        """Whether the walk is over at the context time (`WalkingPlanner.end_time`)."""
        end = PlanView(self._config, self.plan_state(context)).end_time()
        return end is not None and context.get_time() >= end

    def _update(self, context, state) -> EventStatus:
        current = self.plan_state(context)
        if current.t_update == context.get_time():  # initialisation and periodic at t0
            return EventStatus.DidNothing()
        planner = self._planner
        planner.state = copy.deepcopy(current)  # the Context's value stays as it was
        reference = self._reference.Eval(context)
        measured = None
        if self._com_measured.HasValue(context):
            value = self._com_measured.Eval(context)
            measured = np.array([value[0:2], value[3:5]])
        shift = self._zmp_shift.Eval(context) if self._zmp_shift.HasValue(context) else None
        result = planner.advance(context.get_time(), reference, measured, shift)
        if self._stop_at_path_end:
            planner.stop_when_arrived(context.get_time(), reference)
        if (planner.state.n_steps is None and self._stop.HasValue(context)
                and self._stop.Eval(context)[0] > 0.5):
            planner.stop(context.get_time())
        state.get_mutable_abstract_state(self._state).set_value(planner.state)
        times = self.nmpc_times(context).appended(result.solve_time_s, result.cpu_time_s)
        state.get_mutable_abstract_state(self._times).set_value(times)
        return EventStatus.Succeeded()

    def _calc_sample(self, context, value: AbstractValue) -> None:
        plan_state = self.plan_state(context)
        value.set_value(_NO_PLAN if plan_state.t_update is None
                        else PlanView(self._config, plan_state).sample_vector(context.get_time()))

    def _calc_footsteps(self, context, output: AbstractValue) -> None:
        output.set_value(PlanView(self._config, self.plan_state(context)).footsteps())

    def _calc_walking(self, context, output: BasicVector) -> None:
        output.SetFromVector([0.0 if self.finished(context) else 1.0])

    def _calc_status(self, context, output: BasicVector) -> None:
        plan_state = self.plan_state(context)
        output.SetFromVector([float(plan_state.last_ok), float(plan_state.failures)])
