"""Reference paths: planar poses (x, y, theta) over time, and the standard test paths."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.errors import BadInput
from drake_carry.geometry import wrap_angle

STANDARD_PATHS = ("straight", "turn", "sideways", "backward")


class ReferencePath:
    """Poses (x, y, theta) in the world frame over time, wrapping a PiecewisePolynomial
    (theta unwrapped). Before its start and after its end the pose is held."""

    def __init__(self, trajectory: PiecewisePolynomial):
        if trajectory.rows() != 3 or trajectory.cols() != 1:
            raise BadInput("a reference path needs 3 rows (x, y, theta)")
        self.trajectory = trajectory
        self._velocity = trajectory.derivative(1)

    @classmethod
    def from_samples(cls, t, poses) -> "ReferencePath":
        """A shape-preserving cubic through poses (n, 3) at strictly increasing times."""
        t, poses = np.asarray(t, dtype=float), np.asarray(poses, dtype=float)
        if poses.ndim != 2 or poses.shape[1] != 3 or len(t) != len(poses) or len(t) < 2:
            raise BadInput("a reference path needs at least 2 samples of (t, x, y, theta)")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(poses))):
            raise BadInput("a reference path has NaN or infinite values")
        if np.any(np.diff(t) <= 0):
            raise BadInput("reference path times must be strictly increasing")
        poses = poses.copy()
        poses[:, 2] = np.unwrap(poses[:, 2])
        if len(t) == 2:
            return cls(PiecewisePolynomial.FirstOrderHold(t, poses.T))
        return cls(PiecewisePolynomial.CubicShapePreserving(t, poses.T, True))

    @classmethod
    def holding(cls, pose, t: float = 0.0, duration_s: float = 1.0) -> "ReferencePath":
        """One pose (x, y, theta) held from time `t` for `duration_s` (then, as any path,
        after its end)."""
        pose = np.asarray(pose, dtype=float).reshape(1, 3)
        return cls.from_samples([t, t + duration_s], np.vstack([pose, pose]))

    @property
    def start_time(self) -> float:
        return self.trajectory.start_time()

    @property
    def end_time(self) -> float:
        return self.trajectory.end_time()

    def pose(self, t: float) -> np.ndarray:
        """(x, y, theta) at time t."""
        t = min(max(t, self.start_time), self.end_time)
        return self.trajectory.value(t)[:, 0]

    def poses(self, times: np.ndarray) -> np.ndarray:
        """(n, 3) poses at several times (held outside the time span)."""
        clipped = np.clip(np.asarray(times, dtype=float), self.start_time, self.end_time)
        return self.trajectory.vector_values(clipped).T

    def velocities(self, times: np.ndarray) -> np.ndarray:
        """(n, 3) velocities at several times (zero outside the time span)."""
        times = np.asarray(times, dtype=float)
        inside = (times >= self.start_time) & (times <= self.end_time)
        clipped = np.clip(times, self.start_time, self.end_time)
        return self._velocity.vector_values(clipped).T * inside[:, None]

    def velocity(self, t: float) -> np.ndarray:
        """(x_dot, y_dot, theta_dot) at time t; zero outside the path's time span."""
        if not self.start_time <= t <= self.end_time:
            return np.zeros(3)
        return self._velocity.value(t)[:, 0]

    def length(self) -> float:
        """Length of the (x, y) path."""
        t = np.linspace(self.start_time, self.end_time, 2001)
        xy = np.array([self.pose(s)[:2] for s in t])
        return float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum())


def planar_transform(poses: np.ndarray, frame_pose) -> np.ndarray:
    """Poses (n, 3) given in a frame whose pose in world is `frame_pose` (x, y, theta),
    expressed in world."""
    x, y, theta = frame_pose
    c, s = math.cos(theta), math.sin(theta)
    poses = np.asarray(poses, dtype=float)
    return np.column_stack([x + c * poses[:, 0] - s * poses[:, 1],
                            y + s * poses[:, 0] + c * poses[:, 1], poses[:, 2] + theta])


def relative_pose(pose, frame_pose) -> np.ndarray:
    """`pose` (x, y, theta) in world, expressed in the frame at `frame_pose`."""
    x, y, theta = frame_pose
    c, s = math.cos(theta), math.sin(theta)
    dx, dy = pose[0] - x, pose[1] - y
    return np.array([c * dx + s * dy, -s * dx + c * dy, pose[2] - theta])


def sampled_path(path: ReferencePath, t_from: float | None = None,
                 step_s: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """(times, poses (n, 3)) of `path` every `step_s` from `t_from` (clipped to its time
    span) to its end, strictly increasing (a sample that rounding puts at the end is
    the end)."""
    t0 = path.start_time if t_from is None else min(max(t_from, path.start_time), path.end_time)
    times = np.arange(t0, path.end_time, step_s)
    times = np.append(times[path.end_time - times > 1e-9], path.end_time)
    return times, path.poses(times)


def led_poses(elapsed: np.ndarray, poses: np.ndarray, lead: np.ndarray,
              full_turn_rate_rad_s: float) -> np.ndarray:
    """Table `poses` (n, 3) `elapsed` (n: s) from now, led by a partner's twist `lead`
    (vx, vy in m/s, omega in rad/s): the twist times the elapsed time added, and the
    poses' own turn from the first scaled by 1 - min(1, |omega| / `full_turn_rate_rad_s`):
    a partner turning the table at the full rate overrides the turn the poses foresaw."""
    led = np.array(poses, dtype=float)
    overridden = (min(1.0, abs(float(lead[2])) / full_turn_rate_rad_s)
                  if full_turn_rate_rad_s > 0 else 0.0)
    led[:, 2] = led[0, 2] + (1.0 - overridden) * (led[:, 2] - led[0, 2])
    return led + np.outer(elapsed, lead)


def turned_about(poses: np.ndarray, pivot, angle: float) -> np.ndarray:
    """Table poses (n, 3) turned by `angle` (rad) about the point `pivot` (x, y, m) of
    the table's own frame: the pivot stays where it is, p = centre + R(heading) pivot,
    and the centre moves to p - R(heading + angle) pivot."""
    px, py = pivot
    return offset_poses(offset_poses(poses, (px, py, angle)), (-px, -py, 0.0))


def offset_poses(poses: np.ndarray, offset) -> np.ndarray:
    """Poses (n, 3) each moved by `offset` = (forward, left, yaw) in its own frame."""
    poses = np.asarray(poses, dtype=float)
    dx, dy, dyaw = offset
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    return poses + np.stack([c * dx - s * dy, s * dx + c * dy, np.full(len(c), dyaw)], 1)


def turned_toward_travel(times: np.ndarray, poses: np.ndarray, limit_rad: float,
                         full_turn_speed: float = 0.2) -> np.ndarray:
    """Poses (n, 3) whose headings turn toward their direction of travel, forward or
    backward whichever is nearer, by at most `limit_rad`, scaled down below
    `full_turn_speed` (m/s): as a person carrying a table turns to walk rather than
    side-step."""
    poses = np.array(poses, dtype=float)
    if limit_rad <= 0 or len(times) < 2:
        return poses
    velocity = np.gradient(poses[:, :2], np.asarray(times, dtype=float), axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    error = np.arctan2(velocity[:, 1], velocity[:, 0]) - poses[:, 2]
    error = wrap_angle(error)
    error -= math.pi * np.round(error / math.pi)  # the nearer of forward/backward (ties: forward)
    poses[:, 2] += np.clip(error, -limit_rad, limit_rad) * np.clip(speed / full_turn_speed, 0, 1)
    return poses


def retime_at_speed(path: ReferencePath | tuple[np.ndarray, np.ndarray], speed: float,
                    start_time: float, turn_radius_m: float = 0.5,
                    step_s: float = 0.05) -> ReferencePath:
    """The same poses travelled at constant `speed` from `start_time`. Progress is the
    arc length of (x, y, turn_radius_m * theta), so turning on the spot also advances."""
    if not (math.isfinite(speed) and speed > 0):
        raise BadInput(f"speed must be a positive number, got {speed}")
    if isinstance(path, ReferencePath):
        times = np.append(np.arange(path.start_time, path.end_time, step_s), path.end_time)
        poses = np.array([path.pose(t) for t in times])
    else:
        poses = np.asarray(path[1], dtype=float)
    increments = np.diff(poses * [1.0, 1.0, turn_radius_m], axis=0)
    progress = np.concatenate([[0.0], np.cumsum(np.linalg.norm(increments, axis=1))])
    moving = np.concatenate([[True], np.diff(progress) > 1e-9])
    if moving.sum() < 2:
        poses = np.vstack([poses[:1], poses[:1]])
        return ReferencePath.from_samples([start_time, start_time + step_s], poses)
    return ReferencePath.from_samples(start_time + progress[moving] / speed, poses[moving])


DEFAULT_LENGTHS_M = {"straight": 3.0, "turn": math.pi / 2, "sideways": 1.5, "backward": 1.5}


def standard_path(name: str, speed: float, start_time: float = 0.0,
                  length: float | None = None, origin=(0.0, 0.0)) -> ReferencePath:
    """A named path travelled at `speed` (m/s) from `start_time`, starting at `origin`
    (x, y) facing +x: `straight` forward, `turn` a left arc of radius 1 m, `sideways` to
    the left, `backward`; `length` (m, along the path) defaults to 3 m straight, a
    90-degree turn and 1.5 m sideways or backward."""
    if not (math.isfinite(speed) and speed > 0):
        raise BadInput(f"--speed must be a positive number, got {speed}")
    if name not in STANDARD_PATHS:
        raise BadInput(f"unknown path {name!r}: use one of {', '.join(STANDARD_PATHS)} "
                       f"or a CSV file of t,x,y,theta")
    length = DEFAULT_LENGTHS_M[name] if length is None else length
    if not (math.isfinite(length) and length > 0):
        raise BadInput(f"path length must be a positive number, got {length}")
    s = np.linspace(0.0, length, max(int(length / 0.02), 2) + 1)
    if name == "turn":
        poses = np.stack([np.sin(s), 1 - np.cos(s), s], axis=1)
    else:
        direction = {"straight": (1, 0), "sideways": (0, 1), "backward": (-1, 0)}[name]
        poses = np.stack([s * direction[0], s * direction[1], 0 * s], axis=1)
    poses[:, :2] += np.asarray(origin, dtype=float)
    return ReferencePath.from_samples(start_time + s / speed, poses)


def path_from_csv(path: str | Path) -> ReferencePath:
    """A path from a CSV file with the columns t, x, y, theta (SI units, radians)."""
    try:
        frame = pd.read_csv(path)
    except (OSError, ValueError) as error:
        raise BadInput(f"cannot read path file {path}: {error}") from error
    missing = {"t", "x", "y", "theta"} - set(frame.columns)
    if missing:
        raise BadInput(f"path file {path}: missing columns {', '.join(sorted(missing))}")
    try:
        values = frame[["t", "x", "y", "theta"]].to_numpy(dtype=float)
    except ValueError as error:
        raise BadInput(f"path file {path}: non-numeric values ({error})") from error
    try:
        return ReferencePath.from_samples(values[:, 0], values[:, 1:])
    except BadInput as error:
        raise BadInput(f"path file {path}: {error}") from error
