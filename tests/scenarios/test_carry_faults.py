"""Each fault's short form (`handling.faults`): on a short carry, the fault happens, is
reported, and TALOS stays up, with no NaN in any log. `benchmarks/bench_faults.py` runs
the full matrix."""

import dataclasses

import numpy as np
import pytest

from drake_carry.scenarios.carry import CarryScenario, build_carry_diagram, carry_report
from drake_carry.scenarios.runner import run

GOAL = [2.0, 0.0, 0.0]  # the table's centre from x = 0.81 m to 2 m, no turn


def _faulty_carry(study_data, faults: list[str], settle_s: float = 3.0):
    scenario = dataclasses.replace(CarryScenario(), goal=GOAL, faults=faults,
                                   settle_s=settle_s).validate()
    sim, replayed, place = build_carry_diagram(scenario, study_data)
    result = run(sim, sim.duration_s)
    report = carry_report(scenario, sim, result, replayed, place)
    for name, log in result.signals.items():
        assert np.all(np.isfinite(log)), f"NaN or inf in the {name} log"
    assert np.all(np.isfinite(result.state)) and report["logs_finite"]
    assert not report["fell"], report["phases"]
    assert [f["fault"] for f in report["faults"]] == faults
    for entry in report["faults"]:
        assert entry["onset_time_s"] is not None and entry["active_s"] > 0, entry
    return report, result


def _travel(report: dict) -> float:
    return float(np.linalg.norm(np.subtract(report["table_goal"][:2], report["table_start"][:2])))


@pytest.mark.slow
def test_shoves_pushes_and_a_qp_failure_while_carrying(study_data):
    report, _ = _faulty_carry(study_data, ["shove-table@0.5", "push-robot@1.5",
                                           "qp-failure@2.5"])
    assert report["qp_failures"] >= 20  # 20 ms of ticks failed
    assert report["released"] and report["set_down_error_m"] <= 0.2


@pytest.mark.slow
def test_a_noisy_late_pose_a_heavier_table_and_a_failing_predictor(study_data):
    report, _ = _faulty_carry(study_data, ["noisy-pose@0", "heavier@0",
                                           "predictor-failure@1"])
    assert report["predictor_failures"] >= 50  # 1 s of 56 Hz updates
    assert report["released"] and report["set_down_error_m"] <= 0.2


@pytest.mark.slow
def test_a_lighter_table_and_a_partner_who_stops(study_data):
    report, _ = _faulty_carry(study_data, ["lighter@0", "stop@1"])
    assert report["released"]
    assert report["table_goal_error_m"] > 0.3 * _travel(report)  # it stopped short


@pytest.mark.slow
def test_a_partner_who_turns_back(study_data):
    # At 2 s: with the load-aware walking plan the table has gone only 0.13 m by 1.5 s.
    report, result = _faulty_carry(study_data, ["reverse@2"])
    table = result.signals["table_pose"]
    start = np.array(report["table_start"][:2])
    moved = np.linalg.norm(table[:2] - start[:, None], axis=0)
    assert moved.max() > 0.15 and moved[-1] < 0.5 * moved.max()  # out and back
    assert report["released"]


@pytest.mark.slow
def test_when_the_partner_lets_go_talos_sets_its_end_down_and_lets_go(study_data):
    """The human's end falls to the floor: TALOS stops there and lowers its own end."""
    report, _ = _faulty_carry(study_data, ["let-go@1"])
    reaction = report["faults"][0]["phases_after"]
    assert reaction == ["carry", "stop", "set_down", "release", "stand"], reaction
    assert report["released"] and report["table_toward_robot_speed_max_mps"] < 1.0


@pytest.mark.slow
def test_a_partner_holding_on_with_one_hand_still_carries_to_the_end(study_data):
    """Its other hand holds its end up: the carriage goes on, the table rolls."""
    report, _ = _faulty_carry(study_data, ["let-go-one-hand@1"])
    assert report["released"] and not report["table_dropped"]
    assert report["table_toward_robot_speed_max_mps"] < 1.0
