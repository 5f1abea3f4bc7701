"""The phases of the table-handling task, when each ends and what each asks for.

Pure functions of plain numbers; `systems.HandlingSupervisor` holds the phase in its
discrete state and evaluates them. Heights are of the grasp spots (the carriers' holds
on the legs just under the top), metres above the floor; times in seconds.

    reach     hands from half-sitting down to the holds, the CoM lowered by `crouch_m`
    grasp     the grips close (stiffness ramped from 0 to 1), once both hands are
              within `grasp_tolerance_m` of their holds
    lift      both partners raise the table to `carry_height_m`, the CoM back up
    carry     the human leads along the replayed carriage (its clock starts here)
              (carry or settle: a leg carrying `leg_load_n` on the floor, as when the
              human lets go of its end, goes to stop: TALOS sets its own end down)
    settle    the replay is over: TALOS stops following the prediction (over
              `settle_blend_s`), then follows only the pull it feels, until the human has
              brought the table to rest at its goal
    stop      TALOS closes its feet
    set_down  both partners lower the table, the grips softening (`set_down_grip`) so it
              settles, until all four legs carry `leg_load_n`
    release   the grips open (stiffness ramped from 1 to 0)
    stand     hands back up to half-sitting
    aborted   a gate was not met in time: grips open, TALOS stands (the task failed)
"""

import dataclasses
import enum

from drake_carry.errors import require_nonnegative
from drake_carry.geometry import clamp


class Phase(enum.IntEnum):
    REACH = 0
    GRASP = 1
    LIFT = 2
    CARRY = 3
    SETTLE = 4
    STOP = 5
    SET_DOWN = 6
    RELEASE = 7
    STAND = 8
    ABORTED = 9

    @property
    def label(self) -> str:
        return self.name.lower()


@dataclasses.dataclass
class HandlingSchedule:
    """How long each phase takes, its gates, and the heights (the scenario's `handling:`)."""

    reach_s: float = 1.5
    grasp_tolerance_m: float = 0.01   # each hand from its hold before the grips close
    gate_timeout_s: float = 1.0       # a gate still unmet this long after its phase: aborted
    grip_s: float = 0.4
    lift_s: float = 1.5
    carry_height_m: float = 0.90      # the paper's z_ref
    arrive_m: float = 0.10            # the table has arrived when this close to its goal
    arrive_rad: float = 0.10          # and this slow (or the scenario's settle_s after the
    arrive_speed_mps: float = 0.05    # replay's end)
    settle_blend_s: float = 1.0       # from following the prediction to the pull only
    crouch_m: float = 0.12            # the CoM lowered to reach the table on the floor
    set_down_s: float = 1.5
    press_m: float = 0.01             # the set-down aims this far under the legs' floor height
    set_down_grip: float = 0.2        # the grips soften to this while the table settles
    leg_load_n: float = 5.0           # each leg's floor force that ends the set-down
    release_s: float = 0.4
    stand_s: float = 1.0

    def validate(self) -> "HandlingSchedule":
        """Raise ValueError naming the first setting out of its range; returns self."""
        require_nonnegative(self, "handling", positive=(
            "reach_s", "grip_s", "lift_s", "settle_blend_s", "set_down_s", "release_s"))
        if self.set_down_grip > 1:
            raise ValueError(f"handling.set_down_grip must be in [0, 1], got "
                             f"{self.set_down_grip}")
        return self

    def lift_start_s(self) -> float:
        """When the lift starts if every gate is met on time."""
        return self.reach_s + self.grip_s

    def carry_start_s(self) -> float:
        """When the carry starts if every gate is met on time."""
        return self.lift_start_s() + self.lift_s


@dataclasses.dataclass(frozen=True)
class Signals:
    """What the phase gates look at, at one instant."""

    elapsed_s: float                  # time in the current phase
    hold_errors_m: tuple[float, ...]  # each hand from its hold
    leg_forces_n: tuple[float, ...]   # each leg's floor force
    replay_over: bool                 # the replayed carriage has ended
    settled: bool                     # the table has arrived (or the settling time is over)
    walking: bool                     # the walking pattern generator is still stepping
    grounded: bool = False            # a leg carries leg_load_n on the floor


def next_phase(phase: Phase, s: Signals, schedule: HandlingSchedule) -> Phase:
    """The phase after `phase` given the signals (`phase` itself if it goes on)."""
    h = schedule
    if phase == Phase.REACH and s.elapsed_s >= h.reach_s:
        if max(s.hold_errors_m) <= h.grasp_tolerance_m:
            return Phase.GRASP
        return Phase.ABORTED if s.elapsed_s >= h.reach_s + h.gate_timeout_s else phase
    timed = {Phase.GRASP: (h.grip_s, Phase.LIFT), Phase.LIFT: (h.lift_s, Phase.CARRY),
             Phase.RELEASE: (h.release_s, Phase.STAND)}
    if phase in timed:
        duration, after = timed[phase]
        return after if s.elapsed_s >= duration else phase
    if phase in (Phase.CARRY, Phase.SETTLE) and s.grounded:
        return Phase.STOP
    if phase == Phase.CARRY:
        return Phase.SETTLE if s.replay_over else phase
    if phase == Phase.SETTLE:
        return Phase.STOP if s.settled else phase
    if phase == Phase.STOP:
        return Phase.SET_DOWN if not s.walking else phase
    if phase == Phase.SET_DOWN and s.elapsed_s >= h.set_down_s:
        if min(s.leg_forces_n) >= h.leg_load_n:
            return Phase.RELEASE
        return Phase.ABORTED if s.elapsed_s >= h.set_down_s + h.gate_timeout_s else phase
    return phase


def smooth_step(x: float) -> float:
    """0 -> 1 with zero slope at both ends (3x^2 - 2x^3), clipped outside [0, 1]."""
    x = clamp(float(x), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


@dataclasses.dataclass(frozen=True)
class Setpoints:
    """What a phase asks of both partners at one instant."""

    grip: float            # 0 open .. 1 closed
    hold_height_m: float   # of the grasp spots
    crouch_m: float        # how far the CoM is lowered
    hold_path: float = 0.0  # 0 follow the predicted path .. 1 only the pull felt


def setpoints(phase: Phase, elapsed_s: float, schedule: HandlingSchedule,
              start_height_m: float, floor_height_m: float) -> Setpoints:
    """The setpoints `elapsed_s` into `phase`: `start_height_m` is the hands' half-sitting
    height, `floor_height_m` the grasp spots' height with the table standing on the floor;
    heights and the crouch move by `smooth_step`s."""
    h = schedule
    carry = h.carry_height_m
    pressed = floor_height_m - h.press_m

    def ramp(a: float, b: float, duration: float) -> float:
        return a + (b - a) * smooth_step(elapsed_s / duration)

    if phase == Phase.REACH:
        return Setpoints(0.0, ramp(start_height_m, floor_height_m, h.reach_s),
                         ramp(0.0, h.crouch_m, h.reach_s))
    if phase == Phase.GRASP:
        return Setpoints(ramp(0.0, 1.0, h.grip_s), floor_height_m, h.crouch_m)
    if phase == Phase.LIFT:
        return Setpoints(1.0, ramp(floor_height_m, carry, h.lift_s),
                         ramp(h.crouch_m, 0.0, h.lift_s))
    if phase == Phase.CARRY:
        return Setpoints(1.0, carry, 0.0)
    if phase == Phase.SETTLE:
        return Setpoints(1.0, carry, 0.0, ramp(0.0, 1.0, h.settle_blend_s))
    if phase == Phase.STOP:
        return Setpoints(1.0, carry, 0.0, 1.0)
    if phase == Phase.SET_DOWN:  # the grips soften over its second half
        soften = smooth_step(2.0 * elapsed_s / h.set_down_s - 1.0)
        return Setpoints(1.0 - (1.0 - h.set_down_grip) * soften,
                         ramp(carry, pressed, h.set_down_s), ramp(0.0, h.crouch_m, h.set_down_s),
                         1.0)
    if phase == Phase.RELEASE:
        return Setpoints(ramp(h.set_down_grip, 0.0, h.release_s), pressed, h.crouch_m, 1.0)
    if phase == Phase.STAND:
        return Setpoints(0.0, ramp(pressed, start_height_m, h.stand_s),
                         ramp(h.crouch_m, 0.0, h.stand_s), 1.0)
    return Setpoints(0.0, start_height_m, 0.0, 1.0)  # aborted
