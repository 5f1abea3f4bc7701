"""Planar geometry and the physical constants shared by every layer."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity

GRAVITY = 9.81  # m/s^2, downward along the world z axis


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Angles mapped to [-pi, pi) (rad)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def yaw_of(rotation) -> float:
    """The yaw (rad) of a rotation: the heading of its x axis in the world's xy plane,
    atan2(R[1, 0], R[0, 0]); `rotation` is a 3x3 matrix or a Drake `RotationMatrix`."""
    R = rotation.matrix() if hasattr(rotation, "matrix") else np.asarray(rotation)
    return float(np.arctan2(R[1, 0], R[0, 0]))


def cross3(a, b) -> np.ndarray:
    """a x b of two 3-vectors, in plain arithmetic (numpy's `cross` costs about 15 us a
    call on 3-vectors, this about 1 us; the same floating-point operations)."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def point_motion(X_WB: RigidTransform, V_WB: SpatialVelocity, p_BQ: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity (world, m and m/s) of the point Q fixed at `p_BQ` on body B:
    p_WQ = p_WB + R_WB p_BQ, v_WQ = v_WB + w_WB x (R_WB p_BQ)."""
    p_BQ_W = X_WB.rotation().matrix() @ p_BQ
    return X_WB.translation() + p_BQ_W, V_WB.translational() + cross3(V_WB.rotational(), p_BQ_W)
