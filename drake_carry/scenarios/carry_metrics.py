"""What a carry run did, from its logs: the task's phases, how the table was lifted,
carried, set down and released, who carried and led it, and the walking metrics (the
DESIGN's `carry` keys)."""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from drake_carry.geometry import wrap_angle
from drake_carry.handling.faults import Fault
from drake_carry.handling.phases import Phase
from drake_carry.robot.table import leg_feet
from drake_carry.scenarios import walk_metrics
from drake_carry.scenarios.fault_metrics import (
    com_error,
    fault_report,
    hand_horizontal_force,
    handling_safety,
)
from drake_carry.scenarios.runner import RunResult
from drake_carry.scenarios.wiring import LOG_PERIOD, Simulation
from drake_carry.study.data import MeanTrajectory

AT_LIMIT = 0.98  # a hand's horizontal force this close to its limit is "at the limit"
ARRIVED_M = 0.2  # the table this close to its goal has arrived (time_to_goal_s: from the
# carry's start, through the settle that follows the replay)
TRAVEL_SAMPLE_S = 0.1  # the table's travel measured between its poses this far apart


def phases(phase_log: np.ndarray, t: np.ndarray) -> list[dict]:
    """The phases in order: [{name, start_s, end_s}] from the logged phase numbers."""
    numbers = np.round(phase_log).astype(int)
    changes = np.flatnonzero(np.diff(numbers)) + 1
    starts = np.concatenate([[0], changes])
    ends = np.concatenate([changes, [len(t) - 1]])
    return [{"name": Phase(int(numbers[a])).label, "start_s": float(t[a]), "end_s": float(t[b])}
            for a, b in zip(starts, ends)]


def table_up(table_state: np.ndarray) -> np.ndarray:
    """(3, n) the vertical in the table's frame, from its logged state (13, n: qw qx qy qz
    x y z, velocities): R's third row, R(q) per sample. asin of its x (y) component is
    how far the table's x (y) axis rises (rad): its pitch (roll)."""
    w, x, y, z = table_state[:4] / np.linalg.norm(table_state[:4], axis=0)
    return np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])


def table_geometry(table_state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """From the table's logged state (13, n): the tilt (n: rad, its z axis from the
    vertical) and the lowest leg bottom's height (n: m)."""
    up = table_up(table_state)
    bottoms = leg_feet()
    tilt = np.arccos(np.clip(up[2], -1.0, 1.0))
    lowest = table_state[6] + np.min(bottoms @ up, axis=0)
    return tilt, lowest


def carried_speed(table_xy: np.ndarray, carrying: np.ndarray, period_s: float) -> float:
    """The table's mean speed over the carry phase (m/s): its displacement from the
    phase's first to its last sample of `table_xy` (2, n) over the phase's duration
    (`carrying` (n) samples of `period_s`); 0 without a carry phase."""
    carried = table_xy[:, carrying]
    if carried.shape[1] == 0:
        return 0.0
    return float(np.linalg.norm(carried[:, -1] - carried[:, 0]) / (carried.shape[1] * period_s))


def travelled(table_xy: np.ndarray, carrying: np.ndarray, period_s: float) -> float:
    """The length of the table's path over the carry phase (m): the sum of |dp| between
    its (x, y) poses `table_xy` (2, n) every TRAVEL_SAMPLE_S, and the last carried one
    (`carrying` (n) samples of `period_s`; the steps' sway at the 1 kHz log would add
    millimetres of back and forth)."""
    carried = table_xy[:, carrying]
    if carried.shape[1] < 2:
        return 0.0
    every = max(1, round(TRAVEL_SAMPLE_S / period_s))
    picked = np.unique(np.append(np.arange(0, carried.shape[1], every), carried.shape[1] - 1))
    return float(np.linalg.norm(np.diff(carried[:, picked], axis=1), axis=0).sum())


def carry_metrics(sim: Simulation, result: RunResult, replayed: MeanTrajectory,
                  force_limit_n: float, faults: Sequence[Fault] = ()) -> dict:
    """The task, table, effort and walking metrics of a carry run (see the module), and
    what its `faults` did (`fault_metrics`; their `active` flags logged as
    `fault_active`)."""
    r, t = result.signals, result.t
    kin = walk_metrics.kinematics(result.state)
    phase = np.round(r["phase"][0]).astype(int)
    carrying = phase == Phase.CARRY
    reached = set(phase.tolist())
    tilt, lowest = table_geometry(r["table_state"])
    table, target = r["table_pose"], r["table_target"]
    human_forces = r["human_forces"].reshape(2, 3, -1)
    human_hands = r["human_hands"].reshape(2, 3, -1)
    robot_holds = r["robot_holds"].reshape(2, 3, -1)
    on_hands = r["hand_wrench"].reshape(2, 6, -1)[:, 3:].sum(axis=0)  # (xyz, n), both
    goal = replayed.table[-1]
    set_down = bool(Phase.RELEASE in reached)
    released = bool(Phase.STAND in reached)
    carry = carrying
    human_horizontal = np.linalg.norm(human_forces[:, :2].sum(axis=0), axis=0)
    per_hand = np.linalg.norm(human_forces[:, :2], axis=1)  # (2, n)
    hand_velocity = np.gradient(human_hands, LOG_PERIOD, axis=2)
    power = np.abs(np.sum(human_forces * hand_velocity, axis=1)).sum(axis=0)
    heights = np.concatenate([human_hands[:, 2], robot_holds[:, 2]])  # (4, n)
    lag = np.linalg.norm(table[:2] - target[:2], axis=0)
    led = carrying | (phase == Phase.SETTLE)  # the human leads the table until it stops
    near_goal = np.flatnonzero(led & (np.linalg.norm(table[:2] - goal[:2, None], axis=0)
                                      <= ARRIVED_M))
    carry_start = float(t[carrying][0]) if carry.any() else math.nan
    work = float(power[carry].sum() * LOG_PERIOD)
    travel = travelled(table[:2], carrying, LOG_PERIOD)
    return {
        "trajectory": replayed.name,
        **walk_metrics.walking_metrics(sim, result, kin),
        "phases": phases(r["phase"][0], t),
        "lifted": bool(carry.any() and lowest[carry].min() > 0.0),
        "released": released,
        "table_height_mean_m": _mean(heights.mean(axis=0), carry),
        "table_clearance_min_m": float(lowest[carry].min()) if carry.any() else None,
        "table_tilt_max_rad": float(tilt[carry].max()) if carry.any() else None,
        "set_down_error_m": (float(np.linalg.norm(table[:2, -1] - goal[:2])) if set_down
                             else None),
        "set_down_error_rad": (abs(float(wrap_angle(table[2, -1] - goal[2]))) if set_down
                               else None),
        "table_goal_error_m": float(np.linalg.norm(table[:2, -1] - goal[:2])),
        "table_goal_error_rad": abs(float(wrap_angle(table[2, -1] - goal[2]))),
        "hand_vertical_force_mean_n": _mean(-on_hands[2], carry),
        "hand_horizontal_force_mean_n": _mean(hand_horizontal_force(r["hand_wrench"]), carry),
        "human_vertical_force_mean_n": _mean(human_forces[:, 2].sum(axis=0), carry),
        "human_force_mean_n": _mean(human_horizontal, carry),
        "human_force_p95_n": (float(np.percentile(human_horizontal[carry], 95)) if carry.any()
                              else None),
        "human_work_j": work,
        "human_work_per_m_j": work / travel if travel > 0 else None,
        "table_travel_m": travel,
        "human_force_limit_fraction": (
            float(np.mean(per_hand[:, carry] >= AT_LIMIT * force_limit_n))
            if carry.any() and math.isfinite(force_limit_n) else 0.0),
        "human_hands_height_mean_m": _mean(human_hands[:, 2].mean(axis=0), carry),
        "table_lag_rmse_m": (float(np.sqrt(np.mean(lag[carry] ** 2))) if carry.any()
                             else None),
        "table_speed_mean_mps": carried_speed(table[:2], carrying, LOG_PERIOD),
        "replay_speed_mean_mps": float(np.linalg.norm(replayed.table[-1, :2]
                                                      - replayed.table[0, :2])
                                       / replayed.duration_s),
        "time_to_goal_s": (float(t[near_goal[0]] - carry_start) if len(near_goal) else None),
        "predictor_failures": (int(r["predictor_status"][1, -1]) if "predictor_status" in r
                               else 0),
        **handling_safety(result.state, r["table_state"], robot_holds, r["hand_wrench"],
                          phase >= Phase.CARRY),
        "logs_finite": bool(np.isfinite(result.state).all()
                            and all(np.isfinite(log).all() for log in r.values())),
        **fault_report(faults, t, r.get("fault_active"), phase,
                       com_error(kin.com, r["com_reference"])),
    }


def _mean(values: np.ndarray, mask: np.ndarray) -> float | None:
    return float(np.mean(values[mask])) if mask.any() else None
