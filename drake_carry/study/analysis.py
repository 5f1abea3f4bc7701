"""Analysis of the human-human study on its mean trajectories (paper Sec. II-A).

Only means are in the shared dataset: every statistic here is over mean paths, and
the per-trial figures of the paper (its Mann-Whitney and Kruskal tests) are reported
as unavailable, with the reason, rather than invented.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from drake_carry.errors import BadInput
from drake_carry.geometry import wrap_angle
from drake_carry.study.data import LEADERS, Dataset
from drake_carry.study.distances import path_distances

MOVING_FRACTION = 0.1  # of the peak speed: slower samples have no direction of travel
PER_TRIAL_NOTE = ("per-trial statistics (the paper's Mann-Whitney and Kruskal tests, "
                  "distances of trials to their mean) need the individual trials, "
                  "which this data folder does not hold: only means are analysed")


@dataclass(frozen=True)
class Symmetry:
    """Forward path against the time-reversed return path of one goal."""

    goal: str
    d_xy: float
    d_theta: float


def forward_return_symmetry(data: Dataset) -> list[Symmetry]:
    """For every goal with both paths, the distances forward vs reversed return."""
    names = set(data.names())
    result = []
    for forward_name in sorted(n for n in names if n.endswith("_1")):
        return_name = forward_name[:-1] + "2"
        if return_name not in names:
            continue
        forward = data.trajectory(forward_name).table
        backward = data.trajectory(return_name).table[::-1]
        distances = path_distances(forward, backward)
        result.append(Symmetry(forward_name[:-2], distances.d_xy, distances.d_theta))
    return result


def travel_heading_offset(poses: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Angle (rad, in [-pi, pi)) between the heading and the direction of travel, and the
    mask of samples moving fast enough for a direction to exist."""
    velocity = np.gradient(poses[:, :2], t, axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    moving = speed > MOVING_FRACTION * speed.max()
    travel = np.arctan2(velocity[:, 1], velocity[:, 0])
    return wrap_angle(travel - poses[:, 2]), moving


def holonomy(data: Dataset) -> pd.DataFrame:
    """Per trajectory: how far the table's heading is from its direction of travel.

    `oblique_fraction` counts moving samples more than 30 degrees off; `max_offset_*`
    is the largest |offset| and where it happens (normalised time, position).
    """
    rows = []
    for trajectory in data.trajectories():
        offset, moving = travel_heading_offset(trajectory.table, trajectory.t)
        # A heading and its opposite carry the table alike: fold to [0, pi/2].
        folded = np.abs(offset[moving])
        folded = np.minimum(folded, np.pi - folded)
        index = np.flatnonzero(moving)[int(np.argmax(folded))]
        rows.append({
            "trajectory": trajectory.name,
            "mean_offset_rad": float(folded.mean()),
            "max_offset_rad": float(folded.max()),
            "oblique_fraction": float(np.mean(folded > np.radians(30.0))),
            "max_offset_at_percent": 100.0 * index / (len(trajectory.table) - 1),
            "max_offset_x_m": float(trajectory.table[index, 0]),
            "max_offset_y_m": float(trajectory.table[index, 1]),
        })
    return pd.DataFrame(rows)


def leader_differences(data: Dataset) -> pd.DataFrame:
    """Distances between the mean table paths of trials led by subject 1, 2 or both.

    Compared within the representative orientation group of each trajectory, so that
    the groups differ only by who led.
    """
    rows = []
    leaders = [value for value in LEADERS.values() if value != "all"]
    for name in data.names():
        representative = data.trajectory(name)
        paths = {}
        for leader in leaders:
            try:
                paths[leader] = data.trajectory(
                    name, leader, representative.orientation_group).table
            except BadInput:
                continue
        for i, first in enumerate(leaders):
            for second in leaders[i + 1:]:
                if first in paths and second in paths:
                    distances = path_distances(paths[first], paths[second])
                    rows.append({"trajectory": name, "leaders": f"{first} vs {second}",
                                 "d_xy": distances.d_xy, "d_theta": distances.d_theta})
    return pd.DataFrame(rows, columns=["trajectory", "leaders", "d_xy", "d_theta"])


def durations_table(data: Dataset) -> pd.DataFrame:
    """Durations (s) and mean speeds (m/s) per trajectory and leader: mean, std, min, max."""
    table = data.durations
    if table.empty:
        raise BadInput(f"{data.label} data: no time_and_vel_*.json files")
    table = table[table.trajectory.isin(data.names())]
    grouped = table.groupby(["trajectory", "leader"])[["duration_s", "speed_mps"]]
    summary = grouped.agg(["count", "mean", "std", "min", "max"])
    summary.columns = [f"{column}_{statistic}" for column, statistic in summary.columns]
    return summary.reset_index()
