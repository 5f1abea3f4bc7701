"""What the faults of a carry did, and how safely the table was handled, from the run's
logs: each fault's onset and the phases TALOS went through after it, its recovery (of
TALOS's balance: its CoM tracking), the table's fastest approach to the floor and to
TALOS, the peak force in TALOS's hands."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from drake_carry.handling.faults import Fault
from drake_carry.handling.phases import Phase
from drake_carry.robot.table import leg_feet as table_leg_feet
from drake_carry.scenarios.wiring import LOG_PERIOD

NEAR_FLOOR_M = 0.05   # a leg's foot this close to the floor is landing on it
DROP_SPEED_MPS = 1.0  # the table faster than this into the floor or TALOS: dropped
RECOVERED_FOR_S = 0.5  # the CoM error back in its pre-fault range this long: recovered
BASE_XY = slice(4, 6)  # the pelvis x, y in TALOS's q


def rotations(quaternions: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of (4, n) quaternions (w, x, y, z)."""
    w, x, y, z = quaternions / np.linalg.norm(quaternions, axis=0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)


def leg_feet(table_state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """From the table's logged state (13, n: quaternion, position, angular then
    translational velocity, world): each leg foot's height (4, n: m) and vertical
    velocity (4, n: m/s), v + w x (R p) at the feet p (table frame)."""
    offsets = np.einsum("nij,kj->kni", rotations(table_state[:4]), table_leg_feet())  # (4, n, 3)
    heights = table_state[6] + offsets[..., 2]
    w, v = table_state[7:10].T, table_state[10:13].T  # (n, 3)
    vertical = v[:, 2] + np.cross(w, offsets)[..., 2]
    return heights, vertical


def floor_speed_max(table_state: np.ndarray) -> float:
    """The fastest (m/s) any leg's foot moved down within NEAR_FLOOR_M of the floor."""
    heights, vertical = leg_feet(table_state)
    landing = heights <= NEAR_FLOOR_M
    return float(max(0.0, (-vertical[landing]).max())) if landing.any() else 0.0


def toward_robot_speed_max(robot_holds: np.ndarray, base_xy: np.ndarray,
                           after: np.ndarray) -> float:
    """The fastest (m/s) TALOS's end of the table (the mean of its holds, (2, 3, n))
    moved horizontally toward its pelvis (`base_xy`, (2, n)), over the samples `after`."""
    gap = base_xy - robot_holds[:, :2].mean(axis=0)  # from the holds to the pelvis
    closing = -np.gradient(np.linalg.norm(gap, axis=0), LOG_PERIOD)
    return float(max(0.0, closing[after].max())) if after.any() else 0.0


def recovery_s(error: np.ndarray, t: np.ndarray, carrying: np.ndarray, onset: int,
               end: int) -> float | None:
    """Seconds from the sample `onset` until `error` (n, e.g. the CoM's tracking error)
    is back under its 95th percentile over the carry before the onset, from the sample
    `end` on (where the fault stops acting), for RECOVERED_FOR_S; None if it never is (or
    there was no carry before)."""
    before = carrying[:onset]
    if not before.any():
        return None
    calm = error <= np.percentile(error[:onset][before], 95)
    run = round(RECOVERED_FOR_S / LOG_PERIOD)
    counts = np.convolve(calm[end:].astype(int), np.ones(run, int), mode="valid")
    start = np.flatnonzero(counts == run)
    return float(t[end + start[0]] - t[onset]) if len(start) else None


def com_error(com: np.ndarray, com_reference: np.ndarray) -> np.ndarray:
    """(n) the horizontal distance (m) of TALOS's CoM (n, 3) from its reference (9, n:
    position first)."""
    return np.linalg.norm(com[:, :2] - com_reference[:2].T, axis=1)


def hand_horizontal_force(hand_wrench: np.ndarray) -> np.ndarray:
    """(n) the horizontal force (N) of both TALOS hands together, from their logged
    wrenches (12, n: [torque, force] per hand)."""
    return np.linalg.norm(hand_wrench.reshape(2, 6, -1)[:, 3:5].sum(axis=0), axis=0)


def fault_entries(faults: list[Fault], t: np.ndarray, active: np.ndarray, phase: np.ndarray,
                  com_errors: np.ndarray) -> list[dict]:
    """One entry per fault: its onset (simulated s, None if the run ended first), how long
    it acted, the phases from its onset on and its recovery (`recovery_s` of the CoM's
    tracking error `com_errors`, from the fault's end; from its onset if it acts to the
    end of the run)."""
    entries = []
    carrying = phase == Phase.CARRY
    for fault, flags in zip(faults, active):
        on = np.flatnonzero(flags > 0.5)
        entry = {"fault": fault.text, "name": fault.name, "at_s": fault.at_s,
                 "onset_time_s": None, "active_s": 0.0, "phases_after": [],
                 "recovery_s": None}
        if len(on):
            after = phase[on[0]:]
            labels = [Phase(int(p)).label for k, p in enumerate(after)
                      if k == 0 or p != after[k - 1]]
            end = on[-1] if on[-1] < len(t) - 1 else on[0]
            entry.update(onset_time_s=float(t[on[0]]), active_s=len(on) * LOG_PERIOD,
                         phases_after=labels,
                         recovery_s=recovery_s(com_errors, t, carrying, on[0], end))
        entries.append(entry)
    return entries


def faults_summary(entries: list[dict]) -> dict:
    """`recovery_s`, the longest of the faults' recoveries (None if one never recovered,
    or without faults), and `fault_reaction`, the phases from the first onset on (None
    if no fault happened)."""
    happened = sorted((e for e in entries if e["onset_time_s"] is not None),
                      key=lambda e: e["onset_time_s"])
    recoveries = [e["recovery_s"] for e in happened]
    return {"recovery_s": (max(recoveries) if recoveries and None not in recoveries
                           else None),
            "fault_reaction": " > ".join(happened[0]["phases_after"]) if happened else None}


def fault_report(faults: Sequence[Fault], t: np.ndarray, active: np.ndarray | None,
                 phase: np.ndarray, com_errors: np.ndarray) -> dict:
    """The carry JSON's `faults` (`fault_entries`, [] without faults), `recovery_s` and
    `fault_reaction` (`faults_summary`)."""
    entries = fault_entries(list(faults), t, active, phase, com_errors) if faults else []
    return {"faults": entries, **faults_summary(entries)}


def handling_safety(result_state: np.ndarray, table_state: np.ndarray,
                    robot_holds: np.ndarray, hand_wrench: np.ndarray,
                    after_lift: np.ndarray) -> dict:
    """`table_floor_speed_max_mps`, `table_toward_robot_speed_max_mps` (after the lift),
    `table_dropped` (either above DROP_SPEED_MPS) and `peak_hand_force_n` (the largest
    force in either of TALOS's hands, N)."""
    floor = floor_speed_max(table_state[:, after_lift]) if after_lift.any() else 0.0
    toward = toward_robot_speed_max(robot_holds, result_state[BASE_XY], after_lift)
    peak = np.linalg.norm(hand_wrench.reshape(2, 6, -1)[:, 3:], axis=1).max()
    return {"table_floor_speed_max_mps": floor, "table_toward_robot_speed_max_mps": toward,
            "table_dropped": bool(max(floor, toward) > DROP_SPEED_MPS),
            "peak_hand_force_n": float(peak)}
