"""`HandlingSupervisor`: the table-handling task's phase, and what it asks of everyone.

A LeafSystem rather than a fixed schedule because two phases end on what the plant
does, not on the clock: the grips close only once both hands are at their holds, and
the set-down ends only once all four legs carry load on the floor. The phase logic is
`handling.phases`; the phases before the carry take `HandlingSchedule.carry_start_s()`
when their gates are met on time, which is when the walking pattern generator's first
step is due (its gait is a fixed timeline).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import (
    Context,
    DiscreteValues,
    EventStatus,
    LeafSystem,
    ValueProducer,
)

from drake_carry.geometry import wrap_angle
from drake_carry.handling.phases import (
    HandlingSchedule,
    Phase,
    Signals,
    next_phase,
    setpoints,
)

UPDATE_PERIOD_S = 0.01
OUTPUTS = ("phase", "grip", "hold_height", "crouch", "replay_time", "hold_path",
           "stop_walking", "carry_time")
NOT_YET = -1.0  # the carry's start time before it has started, its duration before it ends


class HandlingSupervisor(LeafSystem):
    """Inputs `hold_error` (`n_hands`: m, e.g. `GraspSprings`'), `leg_forces` (4: N, each
    leg's floor force), `walking` (1: the generator's) and `table_pose` (3: x, y, theta).
    Outputs (1 each): `phase`
    (a `Phase` number), `grip` (0..1), `hold_height` (m, the grasp spots' target),
    `crouch` (m, the CoM lowered by), `replay_time` (s since the carry started, 0 before,
    held where the carry phase ended: at the replay's end, or earlier if a leg touched
    the floor),
    `hold_path` (0 .. 1: from following the predicted path to the felt pull only, over
    the `settle` phase's first `settle_blend_s`), `stop_walking` (1 from the `stop`
    phase on) and `carry_time` (s since the carry phase started, going on after it; -1
    before).

    Discrete state [phase, the time it started, the table's last x, y, when the carry
    started (-1: not yet), how long it lasted (-1: not over)], updated every 10 ms. The
    carry lasts the replayed carriage's `replay_s`; the settling after it lasts until
    the table is within `schedule.arrive_m` and `arrive_rad` of `goal` (x, y, theta) and
    slower than `arrive_speed_mps`, or for `settle_s` at most (a leg on the floor while
    carried ends either at once: `handling.phases`);
    `finished(context)` is true once the stand (or an abort) has lasted `schedule.stand_s`,
    and the update that finds it so ends the simulation (`EventStatus.ReachedTermination`).
    """

    def __init__(self, schedule: HandlingSchedule, n_hands: int, replay_s: float,
                 settle_s: float, goal, start_height_m: float, floor_height_m: float) -> None:
        super().__init__()
        self.schedule = schedule.validate()
        self._replay_s, self._settle_s = float(replay_s), float(settle_s)
        self._goal = np.asarray(goal, dtype=float)
        self._heights = (float(start_height_m), float(floor_height_m))
        self._hold_error = self.DeclareVectorInputPort("hold_error", n_hands)
        self._leg_forces = self.DeclareVectorInputPort("leg_forces", 4)
        self._walking = self.DeclareVectorInputPort("walking", 1)
        self._table = self.DeclareVectorInputPort("table_pose", 3)
        # [phase, the time it started, the table's x, y at the last update, the carry's
        # start, the carry's duration]
        self._state = self.DeclareDiscreteState(
            np.array([float(Phase.REACH), 0.0, 0.0, 0.0, NOT_YET, NOT_YET]))
        self.DeclarePeriodicDiscreteUpdateEvent(UPDATE_PERIOD_S, 0.0, self._update)
        # All the outputs at once (`OUTPUTS`' order), once per time or state change.
        self._outputs = self.DeclareCacheEntry(
            "outputs", ValueProducer(allocate=lambda: AbstractValue.Make(np.zeros(len(OUTPUTS))),
                                     calc=self._calc_outputs),
            {self.xd_ticket(), self.time_ticket()})
        for k, name in enumerate(OUTPUTS):
            self.DeclareVectorOutputPort(
                name, 1, lambda c, o, k=k: o.SetAtIndex(0, self._outputs.Eval(c)[k]),
                {self._outputs.ticket()})

    def phase(self, context: Context) -> tuple[Phase, float]:
        """The phase and how long it has lasted (s), in this system's `context`."""
        phase, start = context.get_discrete_state(self._state).get_value()[:2]
        return Phase(int(phase)), context.get_time() - start

    def finished(self, context: Context) -> bool:
        """Whether the task is over (this system's `context`)."""
        return self._over(*self.phase(context))

    def _over(self, phase: Phase, elapsed: float) -> bool:
        """Standing (or aborted) for `stand_s` (to 1 ns: the updates' times are sums)."""
        return phase in (Phase.STAND, Phase.ABORTED) and elapsed >= self.schedule.stand_s - 1e-9

    @staticmethod
    def _carry_clock(phase: Phase, elapsed: float, carry_lasted: float) -> float:
        """Seconds since the carry started (0 before it), `elapsed` into `phase`; after
        it, the `carry_lasted` s it took: the replay's end, or where a leg touching the
        floor stopped it (the human then holds there instead of pulling toward the end)."""
        if phase < Phase.CARRY or phase == Phase.ABORTED:
            return 0.0
        return elapsed if phase == Phase.CARRY else carry_lasted

    def _settled(self, context: Context, elapsed: float) -> bool:
        """The table has arrived (near its goal and slow), or the settling time is over."""
        table = self._table.Eval(context)
        last = context.get_discrete_state(self._state).get_value()[2:4]
        h = self.schedule
        arrived = (np.linalg.norm(table[:2] - self._goal[:2]) <= h.arrive_m
                   and abs(wrap_angle(table[2] - self._goal[2])) <= h.arrive_rad
                   and np.linalg.norm(table[:2] - last) <= h.arrive_speed_mps * UPDATE_PERIOD_S)
        return arrived or elapsed >= self._settle_s

    def _update(self, context: Context, state: DiscreteValues) -> EventStatus:
        """The next phase from the inputs; the simulation's end once the task is over (so
        that no per-step monitor need ask)."""
        phase, elapsed = self.phase(context)
        value = np.array(context.get_discrete_state(self._state).get_value())
        t = context.get_time()
        legs = self._leg_forces.Eval(context)
        signals = Signals(
            elapsed_s=elapsed,
            hold_errors_m=tuple(self._hold_error.Eval(context)),
            leg_forces_n=tuple(legs),
            replay_over=phase == Phase.CARRY and elapsed >= self._replay_s,
            settled=phase == Phase.SETTLE and self._settled(context, elapsed),
            walking=bool(self._walking.Eval(context)[0] > 0.5),
            grounded=max(legs) >= self.schedule.leg_load_n)
        after = next_phase(phase, signals, self.schedule)
        if after != phase:
            value[:2] = float(after), t
            if after == Phase.CARRY:
                value[4] = t
            if phase == Phase.CARRY:
                value[5] = min(elapsed, self._replay_s)
        value[2:4] = self._table.Eval(context)[:2]
        state.get_mutable_vector(self._state).SetFromVector(value)
        if self._over(Phase(int(value[0])), t - value[1]):
            return EventStatus.ReachedTermination(self, "the table is handled: TALOS stands")
        return EventStatus.Succeeded()

    def _calc_outputs(self, context: Context, value: AbstractValue) -> None:
        phase, elapsed = self.phase(context)
        point = setpoints(phase, elapsed, self.schedule, *self._heights)
        carry_start, carry_lasted = context.get_discrete_state(self._state).get_value()[4:6]
        carry_time = context.get_time() - carry_start if carry_start >= 0 else NOT_YET
        value.set_value(np.array([float(phase), point.grip, point.hold_height_m, point.crouch_m,
                                  self._carry_clock(phase, elapsed, carry_lasted),
                                  point.hold_path,
                                  float(Phase.STOP <= phase), carry_time]))
