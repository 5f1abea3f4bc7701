"""The metrics of a simulated walk: falls, distance, speeds, CoM tracking and landing
errors against its logged references (`walking_metrics`, shared by walk, follow, carry).

They read only the walking references' port signals, so they hold for any pattern
generator that drives the whole-body controller.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_carry.robot.talos import build_control_plant, load_model_config
from drake_carry.scenarios.runner import RunResult
from drake_carry.scenarios.wiring import LOG_PERIOD, Simulation


@dataclasses.dataclass
class Kinematics:
    """Simulated CoM (n, 3) and sole centres (2, n, 3) in world at the logged samples."""

    com: np.ndarray
    soles: np.ndarray


def kinematics(state: np.ndarray) -> Kinematics:
    """CoM and sole positions of each logged TALOS state column (nq + nv, n)."""
    model = load_model_config()
    plant = build_control_plant(model)
    context = plant.CreateDefaultContext()
    frames = [plant.GetFrameByName(f) for f in (model.left_sole_frame, model.right_sole_frame)]
    nq, n = plant.num_positions(), state.shape[1]
    com, soles = np.zeros((n, 3)), np.zeros((2, n, 3))
    for k in range(n):
        plant.SetPositions(context, state[:nq, k])
        com[k] = plant.CalcCenterOfMassPositionInWorld(context)
        for i, frame in enumerate(frames):
            soles[i, k] = frame.CalcPoseInWorld(context).translation()
    return Kinematics(com, soles)


@dataclasses.dataclass(frozen=True)
class Landing:
    """A planned touchdown: foot (0 left, 1 right), sample index, planned sole centre xy."""

    foot: int
    index: int
    xy: np.ndarray


def landings(signals: dict[str, np.ndarray]) -> list[Landing]:
    """Touchdowns where `contact_phase` switches a foot from 0 to 1, in time order."""
    phase = signals["contact_phase"] > 0.5
    feet = (signals["left_foot_reference"], signals["right_foot_reference"])
    found = [
        Landing(foot, int(k), feet[foot][:2, k])
        for foot in range(2)
        for k in np.flatnonzero(~phase[foot, :-1] & phase[foot, 1:]) + 1
    ]
    return sorted(found, key=lambda landing: landing.index)


def com_rmse(com: np.ndarray, signals: dict[str, np.ndarray]) -> float:
    """Root-mean-square 3D distance between the simulated and the reference CoM."""
    return float(np.sqrt(np.mean(np.sum((com - signals["com_reference"][:3].T) ** 2, axis=1))))


def landing_errors(soles: np.ndarray, steps: list[Landing], settle: int) -> np.ndarray:
    """Horizontal distance of each sole, `settle` samples after touchdown, from its planned spot."""
    last = soles.shape[1] - 1
    return np.array([np.linalg.norm(soles[s.foot, min(s.index + settle, last), :2] - s.xy)
                     for s in steps])


def travelled_distance(soles: np.ndarray, steps: list[Landing], settle: int) -> float:
    """Path length of the simulated feet midpoint, sampled at the start and after each touchdown."""
    last = soles.shape[1] - 1
    indices = [0, *(min(s.index + settle, last) for s in steps), last]
    midpoints = soles[:, indices, :2].mean(axis=0)
    return float(np.sum(np.linalg.norm(np.diff(midpoints, axis=0), axis=1)))


def stepping_time(signals: dict[str, np.ndarray], period: float) -> float:
    """Seconds from the first lift-off to the last touchdown (0 if no foot ever lifts)."""
    airborne = np.flatnonzero((signals["contact_phase"] < 0.5).any(axis=0))
    return float((airborne[-1] + 1 - airborne[0]) * period) if len(airborne) else 0.0


def sustained_speed(com: np.ndarray, period: float, window_s: float = 2.0) -> float:
    """The highest mean horizontal CoM speed over any `window_s` of the walk (m/s)."""
    w = int(round(window_s / period))
    if len(com) <= w:
        return 0.0
    return float(np.linalg.norm(com[w:, :2] - com[:-w, :2], axis=1).max() / window_s)


def walking_metrics(sim: Simulation, result: RunResult, kin: Kinematics) -> dict:
    """Fall, distance, speeds, CoM tracking, landing error and timings of a simulated walk."""
    steps = landings(result.signals)
    settle = int(sim.double_support_s / 2 / LOG_PERIOD)
    landing = landing_errors(kin.soles, steps, settle)
    distance = travelled_distance(kin.soles, steps, settle)
    stepping = stepping_time(result.signals, LOG_PERIOD)
    return {
        "fell": result.fell,
        "distance_m": distance,
        "mean_speed_mps": distance / stepping if stepping > 0 else 0.0,
        "sustained_speed_mps": sustained_speed(kin.com, LOG_PERIOD),
        "com_tracking_rmse_m": com_rmse(kin.com, result.signals),
        "foot_landing_error_max_m": float(landing.max()) if len(landing) else 0.0,
        "qp_failures": result.qp_failures,
        "qp_relaxed_ticks": result.qp_relaxed_ticks,
        "realtime_factor": result.realtime_factor,
        "nmpc_ms_median": (float(np.median(result.nmpc_cpu_s) * 1e3) if result.nmpc_cpu_s
                           else None),  # None for the stand-in walker
        "wbc_ms_median": result.wbc_ms_median,
        "steps": len(steps),
        "duration_s": result.duration_s,
    }
