"""Footsteps and sole geometry: rectangles, support polygons, reachability offsets."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.spatial import ConvexHull


@dataclasses.dataclass(frozen=True)
class Footstep:
    """A sole-centre pose on the ground (world frame) and when the foot lands there
    (-inf for the initial feet). `at_reach_limit` flags a step the reachability box
    clipped (the reference asked for more)."""

    side: str
    x: float
    y: float
    yaw: float
    touchdown_s: float
    at_reach_limit: bool = False

    @property
    def position(self) -> np.ndarray:
        return np.array([self.x, self.y])


def rotation(yaw: float) -> np.ndarray:
    """2D rotation matrix."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def sole_corners(step: Footstep, length: float, width: float) -> np.ndarray:
    """The 4 corners (4, 2) of a sole rectangle, counter-clockwise."""
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2, width / 2]
    return step.position + local @ rotation(step.yaw).T


def support_polygon(steps: list[Footstep], length: float, width: float) -> np.ndarray:
    """Counter-clockwise vertices of the convex hull of the soles in contact."""
    points = np.vstack([sole_corners(s, length, width) for s in steps])
    if len(steps) == 1:
        return points
    return points[ConvexHull(points).vertices]


def polygon_margin(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Signed distance of points (m, 2) to the edges of a CCW convex polygon: positive
    inside (the distance to the nearest edge line), negative outside."""
    edges = np.roll(vertices, -1, axis=0) - vertices
    inward = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
    inward /= np.linalg.norm(inward, axis=1, keepdims=True)
    distances = np.einsum("mvk,vk->mv", points[:, None, :] - vertices[None], inward)
    return distances.min(axis=1)


def step_offset(support: Footstep, step: Footstep) -> tuple[float, float]:
    """(forward, outward) position of `step` in the `support` sole frame; outward is
    the lateral distance towards `step`'s own side (positive when the feet are apart)."""
    c, s = math.cos(support.yaw), math.sin(support.yaw)
    dx, dy = step.x - support.x, step.y - support.y
    sign = 1.0 if step.side == "left" else -1.0
    return c * dx + s * dy, sign * (c * dy - s * dx)
