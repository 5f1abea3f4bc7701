"""Tracking metrics of a simulated walk against its plan (CoM, footsteps, distance)."""

import dataclasses

import numpy as np

from drake_carry.robots import build_control_plant, load_model_config
from drake_carry.systems.fixed_footstep_walker import WalkPlan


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


def com_rmse(t: np.ndarray, com: np.ndarray, plan: WalkPlan) -> float:
    """Root-mean-square 3D distance between the simulated and the planned CoM."""
    reference = plan.com[[plan.index(ti) for ti in t], :3]
    return float(np.sqrt(np.mean(np.sum((com - reference) ** 2, axis=1))))


def settled_indices(t: np.ndarray, plan: WalkPlan, settle_s: float) -> list[int]:
    """Sample index `settle_s` after each planned landing."""
    return [int(np.searchsorted(t, land + settle_s)) for land in plan.landing_times]


def landing_errors(t: np.ndarray, soles: np.ndarray, plan: WalkPlan, settle_s: float) -> np.ndarray:
    """Horizontal distance of each landed sole from its planned footstep."""
    errors = [
        np.linalg.norm(soles[step.foot, min(k, soles.shape[1] - 1), :2] - step.xy)
        for step, k in zip(plan.steps, settled_indices(t, plan, settle_s))
    ]
    return np.array(errors)


def travelled_distance(t: np.ndarray, soles: np.ndarray, plan: WalkPlan, settle_s: float) -> float:
    """Path length of the simulated feet midpoint, sampled at the start and after each landing."""
    indices = [0, *settled_indices(t, plan, settle_s), soles.shape[1] - 1]
    midpoints = soles[:, np.minimum(indices, soles.shape[1] - 1), :2].mean(axis=0)
    return float(np.sum(np.linalg.norm(np.diff(midpoints, axis=0), axis=1)))
