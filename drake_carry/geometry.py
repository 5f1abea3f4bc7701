"""Planar geometry and the physical constants shared by every layer."""

from __future__ import annotations

import numpy as np

GRAVITY = 9.81  # m/s^2, downward along the world z axis


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Angles mapped to [-pi, pi) (rad)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def yaw_of(rotation) -> float:
    """The yaw (rad) of a rotation: the heading of its x axis in the world's xy plane,
    atan2(R[1, 0], R[0, 0]); `rotation` is a 3x3 matrix or a Drake `RotationMatrix`."""
    R = rotation.matrix() if hasattr(rotation, "matrix") else np.asarray(rotation)
    return float(np.arctan2(R[1, 0], R[0, 0]))
