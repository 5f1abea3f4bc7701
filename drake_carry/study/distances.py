"""Distances between table trajectories (the paper's Eq. 1) and the prediction distance.

Paths are (N, 2) or (N, 3) arrays of (x, y[, theta]) samples ordered in time; the two
paths compared need not have the same number of samples: both are resampled to
`n_points` first.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from drake_carry.geometry import wrap_angle

N_POINTS = 500


def resample_by_time(samples: np.ndarray, n_points: int = N_POINTS) -> np.ndarray:
    """Linear resampling of evenly timed samples to `n_points` over normalised time."""
    samples = np.asarray(samples, dtype=float)
    if len(samples) == n_points:  # already there (interpolating at the knots is exact)
        return samples
    s_old = np.linspace(0.0, 1.0, len(samples))
    s_new = np.linspace(0.0, 1.0, n_points)
    if samples.ndim == 1:
        return np.interp(s_new, s_old, samples)
    return np.column_stack([np.interp(s_new, s_old, col) for col in samples.T])


def resample_by_length(xy: np.ndarray, n_points: int = N_POINTS) -> np.ndarray:
    """Points evenly spaced along the path: an interpolating chord-length cubic spline."""
    xy = np.asarray(xy, dtype=float)[:, :2]
    chords = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    keep = np.concatenate([[True], chords > 1e-12])
    points = xy[keep]
    if len(points) < 2:  # a path that never moves
        return np.repeat(xy[:1], n_points, axis=0)
    u = np.concatenate([[0.0], np.cumsum(chords[keep[1:]])])
    u /= u[-1]
    bc = "natural" if len(points) > 2 else "not-a-knot"
    spline = CubicSpline(u, points, axis=0, bc_type=bc)
    # Even in chord parameter, then re-even along the spline's own arc length.
    dense_u = np.linspace(0.0, 1.0, 10 * n_points)
    dense = spline(dense_u)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    targets = np.linspace(0.0, arc[-1], n_points)
    return spline(np.interp(targets, arc, dense_u))


def d_xy(path_a: np.ndarray, path_b: np.ndarray, n_points: int = N_POINTS) -> float:
    """Mean point-wise distance (m) of both paths resampled evenly along their length."""
    a = resample_by_length(path_a, n_points)
    b = resample_by_length(path_b, n_points)
    return float(np.mean(np.linalg.norm(a - b, axis=1)))


def d_xy_time(path_a: np.ndarray, path_b: np.ndarray, n_points: int = N_POINTS) -> float:
    """Mean point-wise distance (m) of both paths resampled by normalised time."""
    a = resample_by_time(np.asarray(path_a)[:, :2], n_points)
    b = resample_by_time(np.asarray(path_b)[:, :2], n_points)
    return _mean_gap(a, b)


def d_theta(theta_a: np.ndarray, theta_b: np.ndarray, n_points: int = N_POINTS) -> float:
    """Mean absolute angle difference (rad) by normalised time; 2*pi jumps cost nothing."""
    a = resample_by_time(np.unwrap(np.asarray(theta_a, dtype=float)), n_points)
    b = resample_by_time(np.unwrap(np.asarray(theta_b, dtype=float)), n_points)
    return _mean_angle_gap(a, b)


def _mean_gap(xy_a: np.ndarray, xy_b: np.ndarray) -> float:
    return float(np.mean(np.linalg.norm(xy_a - xy_b, axis=1)))


def _mean_angle_gap(theta_a: np.ndarray, theta_b: np.ndarray) -> float:
    return float(np.mean(np.abs(wrap_angle(theta_a - theta_b))))


@dataclass(frozen=True)
class TimedSamples:
    """A pose trajectory resampled once by normalised time, (x, y) and unwrapped theta at
    `N_POINTS`, to be scored against many others without resampling it again: for two
    (N, 3) trajectories a and b, `of(a).d_theta(of(b)) == d_theta(a[:, 2], b[:, 2])`, and
    likewise for d_xy_time."""

    xy: np.ndarray
    theta: np.ndarray

    @classmethod
    def of(cls, poses: np.ndarray) -> "TimedSamples":
        poses = np.asarray(poses, dtype=float)
        return cls(resample_by_time(poses[:, :2]), resample_by_time(np.unwrap(poses[:, 2])))

    def d_xy_time(self, other: "TimedSamples") -> float:
        return _mean_gap(self.xy, other.xy)

    def d_theta(self, other: "TimedSamples") -> float:
        return _mean_angle_gap(self.theta, other.theta)


def d_pred(predicted: np.ndarray) -> float:
    """Distance (m) between the first and last point of a predicted path."""
    predicted = np.asarray(predicted, dtype=float)
    return float(np.linalg.norm(predicted[-1, :2] - predicted[0, :2]))


@dataclass(frozen=True)
class PathDistances:
    """The three distances between two (N, 3) pose trajectories."""

    d_xy: float
    d_theta: float
    d_xy_time: float


def path_distances(poses_a: np.ndarray, poses_b: np.ndarray, n_points: int = N_POINTS
                   ) -> PathDistances:
    """d_xy (along the path), d_theta (by time) and d_xy_time between pose trajectories."""
    return PathDistances(
        d_xy=d_xy(poses_a, poses_b, n_points),
        d_theta=d_theta(poses_a[:, 2], poses_b[:, 2], n_points),
        d_xy_time=d_xy_time(poses_a, poses_b, n_points),
    )


def travel_overlap(predicted: np.ndarray, measured: np.ndarray) -> tuple[int, int]:
    """Lengths of the predicted and measured paths over the stretch both cover.

    As the authors' assessment does: along the main axis of the prediction's travel (x
    or y, whichever it moves more on), the path that goes farther is cut where it first
    passes the other's end. Both paths start at the same instant.
    """
    predicted, measured = np.asarray(predicted), np.asarray(measured)
    axis = int(np.argmax(np.abs(predicted[-1, :2] - predicted[0, :2])))
    sign = 1.0 if predicted[-1, axis] >= predicted[0, axis] else -1.0
    along_predicted = sign * predicted[:, axis]
    along_measured = sign * measured[:, axis]
    if along_measured[-1] >= along_predicted[-1]:  # the measured path goes farther
        passed = np.flatnonzero(along_measured >= along_predicted[-1])
        return len(predicted), int(passed[0]) + 1
    passed = np.flatnonzero(along_predicted >= along_measured[-1])
    return int(passed[0]) + 1, len(measured)
