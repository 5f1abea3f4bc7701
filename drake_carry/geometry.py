"""Planar geometry and the physical constants shared by every layer."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

GRAVITY = 9.81  # m/s^2, downward along the world z axis
# A body's motion in world as plain arrays: R_WB (3x3), p_WB (m), w_WB (rad/s), v_WB (m/s).
BodyMotion = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def clamp(x: float, low: float, high: float) -> float:
    """x limited to [low, high] (NaN stays NaN), in plain arithmetic: numpy's `clip`
    costs 5 us a call on a number."""
    return min(max(x, low), high)


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Angles mapped to [-pi, pi) (rad)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def yaw_of(rotation) -> float:
    """The yaw (rad) of a rotation: the heading of its x axis in the world's xy plane,
    atan2(R[1, 0], R[0, 0]); `rotation` is a 3x3 matrix or a Drake `RotationMatrix`."""
    R = rotation.matrix() if hasattr(rotation, "matrix") else np.asarray(rotation)
    return float(np.arctan2(R[1, 0], R[0, 0]))


@njit(cache=True)
def mean_heading(a: float, b: float) -> float:
    """The heading (rad) halfway between headings `a` and `b`, across +-pi:
    atan2(sin a + sin b, cos a + cos b)."""
    return math.atan2(math.sin(a) + math.sin(b), math.cos(a) + math.cos(b))


@njit(cache=True)
def rotation_error(R_WA: np.ndarray, R_WC: np.ndarray) -> np.ndarray:
    """The rotation vector (rad, world) turning frame A onto frame C, angle * axis of
    R = R_WC R_WA^T (3x3 arrays): with s = (R32 - R23, R13 - R31, R21 - R12) = 2 sin(angle)
    axis, angle = atan2(|s| / 2, (trace R - 1) / 2). Within 0.14 rad of a half turn,
    where s no longer gives the axis, the angle-axis of R's quaternion (as Drake computes
    it). Compiled (numba): about 1 us a call, where numpy's products cost 12 us."""
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = R_WC[i, 0] * R_WA[j, 0] + R_WC[i, 1] * R_WA[j, 1] + R_WC[i, 2] * R_WA[j, 2]
    cos = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    s = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if cos < -0.99:
        return _half_turn_rotation_vector(R)
    norm = math.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
    if norm < 1e-12:  # no rotation: angle * axis = s / 2 to first order
        return 0.5 * s
    return (math.atan2(0.5 * norm, cos) / norm) * s


@njit(cache=True)
def _half_turn_rotation_vector(R: np.ndarray) -> np.ndarray:
    """angle * axis of a rotation matrix through its unit quaternion (w, v), taken from the
    largest of 1 + trace and the diagonal (Shepperd), with w >= 0: angle = 2 atan2(|v|, w)."""
    trace = R[0, 0] + R[1, 1] + R[2, 2]
    k = 0
    for i in range(1, 3):
        if R[i, i] > R[k, k]:
            k = i
    if trace >= R[k, k]:
        w = 0.5 * math.sqrt(1.0 + trace)
        v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (4.0 * w)
    else:
        i, j = (k + 1) % 3, (k + 2) % 3
        v = np.empty(3)
        v[k] = 0.5 * math.sqrt(1.0 + R[k, k] - R[i, i] - R[j, j])
        v[i] = (R[i, k] + R[k, i]) / (4.0 * v[k])
        v[j] = (R[j, k] + R[k, j]) / (4.0 * v[k])
        w = (R[j, i] - R[i, j]) / (4.0 * v[k])
    if w < 0.0:
        w, v = -w, -v
    norm = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return (2.0 * math.atan2(norm, w) / norm) * v


@njit(cache=True)
def point_motion(R_WB: np.ndarray, p_WB: np.ndarray, w_WB: np.ndarray, v_WB: np.ndarray,
                 p_BQ: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity (world, m and m/s) of the point Q fixed at `p_BQ` on body B
    moving as (R_WB, p_WB, w_WB, v_WB) (float arrays, a `BodyMotion`):
    p_WQ = p_WB + R_WB p_BQ, v_WQ = v_WB + w_WB x (R_WB p_BQ). Compiled, in loops."""
    r = np.empty(3)
    for i in range(3):
        r[i] = R_WB[i, 0] * p_BQ[0] + R_WB[i, 1] * p_BQ[1] + R_WB[i, 2] * p_BQ[2]
    w = w_WB
    v = np.array([w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                  w[0] * r[1] - w[1] * r[0]])
    return p_WB + r, v_WB + v


@njit(cache=True)
def quaternion_matrix(quaternion: np.ndarray) -> np.ndarray:
    """The rotation matrix of a quaternion [w x y z], not necessarily of unit norm: with
    s = 2 / |q|^2, R = I + s (w [q_v]x + [q_v]x^2), Drake's formula (equal to an ulp or
    two to the matrix of the normalised quaternion). Compiled."""
    w, x, y, z = quaternion[0], quaternion[1], quaternion[2], quaternion[3]
    s = 2.0 / (w * w + x * x + y * y + z * z)
    sx, sy, sz = s * x, s * y, s * z
    swx, swy, swz = sx * w, sy * w, sz * w
    sxx, sxy, sxz = sx * x, sy * x, sz * x
    syy, syz, szz = sy * y, sz * y, sz * z
    return np.array([[1.0 - syy - szz, sxy - swz, sxz + swy],
                     [sxy + swz, 1.0 - sxx - szz, syz - swx],
                     [sxz - swy, syz + swx, 1.0 - sxx - syy]])


@njit(cache=True)
def free_body_motion(state: np.ndarray) -> BodyMotion:
    """R_WB (3x3), p_WB (m), w_WB (rad/s) and v_WB (m/s), world, of a free body from its
    13-vector state in a MultibodyPlant, [qw qx qy qz, p, w, v] (e.g. the plant's state
    output port for the body's model instance: 3 us, where the body-pose list costs 31).
    R is Drake's matrix of the quaternion (`quaternion_matrix`). Compiled."""
    R = quaternion_matrix(state[:4])
    return R, state[4:7], state[7:10], state[10:13]


@njit(cache=True)
def add_wrench_at_origin(torque: np.ndarray, force: np.ndarray, p_WQ: np.ndarray,
                         p_WBo: np.ndarray, scale: float, out: np.ndarray) -> None:
    """out += scale [tau + (p_WQ - p_WBo) x f; f]: the wrench (N m, N; world) applied at the
    point Q, shifted to the body origin Bo, as the generalized force on a free body's
    velocities [w_WB; v_WB] (world), or as what a Jacobian J_Bo (rows [w; v]) turns into
    J_Bo^T W. Compiled, in loops."""
    r0, r1, r2 = p_WQ[0] - p_WBo[0], p_WQ[1] - p_WBo[1], p_WQ[2] - p_WBo[2]
    out[0] += scale * (torque[0] + r1 * force[2] - r2 * force[1])
    out[1] += scale * (torque[1] + r2 * force[0] - r0 * force[2])
    out[2] += scale * (torque[2] + r0 * force[1] - r1 * force[0])
    for i in range(3):
        out[3 + i] += scale * force[i]


@njit(cache=True)
def forces_on_free_body(forces: np.ndarray, points: np.ndarray, p_WBo: np.ndarray,
                        velocity_start: int, nv: int) -> np.ndarray:
    """The plant's generalized force (nv) of the forces f_k (N, world) applied at the
    points p_k (m, world) on a free body whose origin is at p_WBo and whose velocities
    [w_WB; v_WB] start at `velocity_start`: sum_k [(p_k - p_WBo) x f_k; f_k] there, zero
    elsewhere (`add_wrench_at_origin`)."""
    out, wrench, no_torque = np.zeros(nv), np.zeros(6), np.zeros(3)
    for k in range(len(forces)):
        add_wrench_at_origin(no_torque, forces[k], points[k], p_WBo, 1.0, wrench)
    out[velocity_start:velocity_start + 6] = wrench
    return out


@njit(cache=True)
def free_body_planar_pose(state: np.ndarray) -> np.ndarray:
    """(x, y, theta) of a free body from its 13-vector state (`free_body_motion`): its
    origin's x, y (m, world) and the yaw of its x axis (rad, `yaw_of`). Compiled."""
    R = quaternion_matrix(state[:4])
    return np.array([state[4], state[5], math.atan2(R[1, 0], R[0, 0])])
