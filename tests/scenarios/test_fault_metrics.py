import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RollPitchYaw, RotationMatrix

from drake_carry.handling.faults import parse_fault
from drake_carry.handling.phases import Phase
from drake_carry.robot.table import LEG_LENGTH_M, TABLE_TOP_THICKNESS_M
from drake_carry.scenarios.fault_metrics import (
    fault_entries,
    fault_report,
    faults_summary,
    floor_speed_max,
    leg_feet,
    recovery_s,
    rotations,
    toward_robot_speed_max,
)
from drake_carry.scenarios.wiring import LOG_PERIOD

FOOT_BELOW_TOP_M = TABLE_TOP_THICKNESS_M + LEG_LENGTH_M


def _state(quaternions, positions, w, v):
    return np.vstack([quaternions, positions, w, v])


def test_rotations_match_drake():
    rng = np.random.default_rng(3)
    angles = rng.uniform(-3, 3, size=(5, 3))
    matrices = [RotationMatrix(RollPitchYaw(a)) for a in angles]
    quaternions = np.array([m.ToQuaternion().wxyz() for m in matrices]).T
    np.testing.assert_allclose(rotations(quaternions), [m.matrix() for m in matrices],
                               atol=1e-12)


def test_the_feet_fall_with_the_table_and_swing_with_its_pitch():
    """Level, falling at 1 m/s: every foot at z - foot depth, falling at 1 m/s; pitching
    about y at 1 rad/s: the +x feet go down, the -x feet up."""
    level = Quaternion().wxyz()[:, None]
    state = _state(level, [[0.0], [0.0], [1.0]], np.zeros((3, 1)), [[0.0], [0.0], [-1.0]])
    heights, vertical = leg_feet(state)
    np.testing.assert_allclose(heights[:, 0], 1.0 - FOOT_BELOW_TOP_M)
    np.testing.assert_allclose(vertical[:, 0], -1.0)
    state = _state(level, [[0.0], [0.0], [1.0]], [[0.0], [1.0], [0.0]], np.zeros((3, 1)))
    _, vertical = leg_feet(state)
    assert vertical[2, 0] < 0 < vertical[0, 0]  # legs (+,-) and (-,-)


def test_the_floor_speed_counts_only_feet_near_the_floor():
    level = np.tile(Quaternion().wxyz()[:, None], 2)
    high = _state(level, [[0, 0], [0, 0], [1.0, 1.0]], np.zeros((3, 2)), [[0, 0], [0, 0],
                                                                         [-3.0, -3.0]])
    assert floor_speed_max(high) == 0.0
    low = high.copy()
    low[6] = FOOT_BELOW_TOP_M + 0.02
    assert floor_speed_max(low) == pytest.approx(3.0)


def test_the_speed_toward_the_robot_is_how_fast_the_gap_closes():
    t = np.arange(0, 1, LOG_PERIOD)
    holds = np.zeros((2, 3, len(t)))
    holds[:, 0] = 1.0 - 0.5 * t  # TALOS's end comes 0.5 m/s toward a pelvis at the origin
    base = np.zeros((2, len(t)))
    assert toward_robot_speed_max(holds, base, t > 0.1) == pytest.approx(0.5)
    assert toward_robot_speed_max(holds[..., ::-1], base, t > 0.1) == pytest.approx(0.0)


def test_recovery_is_when_the_force_is_back_in_its_range_for_long_enough():
    t = np.arange(0, 6, LOG_PERIOD)
    force = 10 + np.sin(7 * t)  # 9..11 N before the fault
    force[(t >= 2) & (t < 3.2)] = 60.0
    carrying = np.ones(len(t), bool)
    onset, end = np.searchsorted(t, [2.0, 2.2])
    assert recovery_s(force, t, carrying, onset, end) == pytest.approx(1.2, abs=0.1)
    force[t >= 2] = 60.0  # never back
    assert recovery_s(force, t, carrying, onset, end) is None
    assert recovery_s(force, t, np.zeros(len(t), bool), onset, end) is None


def test_a_fault_entry_says_when_it_acted_and_what_followed():
    t = np.arange(0, 4, LOG_PERIOD)
    phase = np.full(len(t), float(Phase.CARRY))
    phase[t >= 3] = Phase.STOP
    active = np.vstack([(t >= 2).astype(float), np.zeros(len(t))])
    entries = fault_entries([parse_fault("let-go@1"), parse_fault("stop@9")], t, active,
                            phase, np.full(len(t), 10.0))
    assert entries[0]["fault"] == "let-go@1" and entries[0]["onset_time_s"] == 2.0
    assert entries[0]["phases_after"] == ["carry", "stop"]
    assert entries[0]["active_s"] == pytest.approx(2.0)
    assert entries[1]["onset_time_s"] is None and entries[1]["phases_after"] == []


def test_the_summary_is_the_longest_recovery_and_what_followed_the_first_onset():
    entries = [{"onset_time_s": 5.0, "recovery_s": 2.0, "phases_after": ["settle", "stop"]},
               {"onset_time_s": 4.0, "recovery_s": 1.0, "phases_after": ["carry", "settle"]},
               {"onset_time_s": None, "recovery_s": None, "phases_after": []}]
    assert faults_summary(entries) == {"recovery_s": 2.0, "fault_reaction": "carry > settle"}
    entries[0]["recovery_s"] = None  # one never recovered
    assert faults_summary(entries)["recovery_s"] is None
    assert faults_summary([]) == {"recovery_s": None, "fault_reaction": None}


def test_a_fault_acting_to_the_end_recovers_from_its_onset():
    t = np.arange(0, 4, LOG_PERIOD)
    error = np.full(len(t), 0.01)
    error[(t >= 2) & (t < 2.5)] = 0.05  # the CoM off its reference for 0.5 s
    phase = np.full(len(t), float(Phase.CARRY))
    [entry] = fault_entries([parse_fault("stop@1")], t, (t >= 2).astype(float)[None], phase,
                            error)
    assert entry["recovery_s"] == pytest.approx(0.5, abs=0.01)
    assert fault_report([], t, None, phase, error) == {
        "faults": [], "recovery_s": None, "fault_reaction": None}
