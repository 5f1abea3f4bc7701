import dataclasses

import pytest

from drake_carry.handling.phases import (
    HandlingSchedule,
    Phase,
    Signals,
    next_phase,
    setpoints,
    smooth_step,
)

SCHEDULE = HandlingSchedule()
START, FLOOR = 0.78, 0.71
CALM = Signals(elapsed_s=0.0, hold_errors_m=(0.0, 0.0), leg_forces_n=(50.0,) * 4,
               replay_over=False, settled=False, walking=True)


def _after(phase: Phase, **changes) -> Phase:
    return next_phase(phase, dataclasses.replace(CALM, **changes), SCHEDULE)


def test_the_grips_close_only_once_both_hands_are_at_their_holds():
    assert _after(Phase.REACH, elapsed_s=SCHEDULE.reach_s - 0.01) == Phase.REACH
    assert _after(Phase.REACH, elapsed_s=SCHEDULE.reach_s) == Phase.GRASP
    off = (0.0, SCHEDULE.grasp_tolerance_m + 0.001)
    assert _after(Phase.REACH, elapsed_s=SCHEDULE.reach_s, hold_errors_m=off) == Phase.REACH
    late = SCHEDULE.reach_s + SCHEDULE.gate_timeout_s
    assert _after(Phase.REACH, elapsed_s=late, hold_errors_m=off) == Phase.ABORTED


def test_a_table_on_the_floor_while_carried_is_set_down():
    for phase in (Phase.CARRY, Phase.SETTLE):
        assert _after(phase, grounded=True) == Phase.STOP
    assert _after(Phase.LIFT, grounded=True) == Phase.LIFT  # not carried yet
    assert _after(Phase.CARRY) == Phase.CARRY


def test_the_timed_phases_follow_each_other():
    assert _after(Phase.GRASP, elapsed_s=SCHEDULE.grip_s - 0.01) == Phase.GRASP
    assert _after(Phase.GRASP, elapsed_s=SCHEDULE.grip_s) == Phase.LIFT
    assert _after(Phase.LIFT, elapsed_s=SCHEDULE.lift_s) == Phase.CARRY
    assert _after(Phase.RELEASE, elapsed_s=SCHEDULE.release_s) == Phase.STAND


def test_the_carry_settles_after_the_replay_and_the_set_down_waits_for_the_walk():
    assert _after(Phase.CARRY, elapsed_s=100.0) == Phase.CARRY
    assert _after(Phase.CARRY, replay_over=True) == Phase.SETTLE
    assert _after(Phase.SETTLE, elapsed_s=100.0) == Phase.SETTLE
    assert _after(Phase.SETTLE, settled=True) == Phase.STOP
    assert _after(Phase.STOP, elapsed_s=5.0) == Phase.STOP
    assert _after(Phase.STOP, walking=False) == Phase.SET_DOWN


def test_the_set_down_ends_when_all_four_legs_carry_load():
    done = SCHEDULE.set_down_s
    assert _after(Phase.SET_DOWN, elapsed_s=done) == Phase.RELEASE
    three = (50.0, 50.0, 50.0, SCHEDULE.leg_load_n - 1.0)
    assert _after(Phase.SET_DOWN, elapsed_s=done, leg_forces_n=three) == Phase.SET_DOWN
    assert _after(Phase.SET_DOWN, elapsed_s=done + SCHEDULE.gate_timeout_s,
                  leg_forces_n=three) == Phase.ABORTED
    assert _after(Phase.SET_DOWN, elapsed_s=done - 0.01) == Phase.SET_DOWN


@pytest.mark.parametrize("phase", [Phase.STAND, Phase.ABORTED])
def test_the_end_phases_last(phase):
    assert _after(phase, elapsed_s=1e3, walking=False) == phase


def test_the_setpoints_are_continuous_across_every_phase_change():
    sequence = [(Phase.REACH, SCHEDULE.reach_s), (Phase.GRASP, SCHEDULE.grip_s),
                (Phase.LIFT, SCHEDULE.lift_s), (Phase.CARRY, 3.0), (Phase.SETTLE, 1.0),
                (Phase.STOP, 1.0),
                (Phase.SET_DOWN, SCHEDULE.set_down_s), (Phase.RELEASE, SCHEDULE.release_s),
                (Phase.STAND, SCHEDULE.stand_s)]
    for (phase, duration), (after, _) in zip(sequence, sequence[1:]):
        end = setpoints(phase, duration, SCHEDULE, START, FLOOR)
        start = setpoints(after, 0.0, SCHEDULE, START, FLOOR)
        assert dataclasses.astuple(end) == pytest.approx(dataclasses.astuple(start)), after


def test_what_each_phase_asks_for():
    reach = setpoints(Phase.REACH, 0.0, SCHEDULE, START, FLOOR)
    assert (reach.grip, reach.hold_height_m, reach.crouch_m) == (0.0, START, 0.0)
    grasp = setpoints(Phase.GRASP, SCHEDULE.grip_s / 2, SCHEDULE, START, FLOOR)
    assert grasp.grip == pytest.approx(0.5) and grasp.hold_height_m == FLOOR
    carry = setpoints(Phase.CARRY, 2.0, SCHEDULE, START, FLOOR)
    assert (carry.grip, carry.hold_height_m, carry.crouch_m) == (1.0, SCHEDULE.carry_height_m,
                                                                 0.0)
    assert carry.hold_path == 0.0  # TALOS follows the prediction, then the pull only
    settling = setpoints(Phase.SETTLE, SCHEDULE.settle_blend_s / 2, SCHEDULE, START, FLOOR)
    assert settling.hold_path == pytest.approx(0.5)
    down = setpoints(Phase.SET_DOWN, SCHEDULE.set_down_s, SCHEDULE, START, FLOOR)
    assert down.hold_height_m == pytest.approx(FLOOR - SCHEDULE.press_m)
    stood = setpoints(Phase.STAND, SCHEDULE.stand_s, SCHEDULE, START, FLOOR)
    assert (stood.grip, stood.hold_height_m, stood.crouch_m) == (0.0, START, 0.0)


def test_the_smooth_step_starts_and_ends_flat():
    assert [smooth_step(x) for x in (-1.0, 0.0, 0.5, 1.0, 2.0)] == [0.0, 0.0, 0.5, 1.0, 1.0]
    assert smooth_step(0.01) < 0.001 and smooth_step(0.99) > 0.999


@pytest.mark.parametrize("field, value", [("reach_s", 0.0), ("lift_s", -1.0),
                                          ("carry_height_m", float("nan"))])
def test_a_bad_schedule_is_named(field, value):
    with pytest.raises(ValueError, match=f"handling.{field}"):
        HandlingSchedule(**{field: value}).validate()
