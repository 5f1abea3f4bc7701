"""The compliant grasp law: a spring-damper between a hand frame and its hold on the
table, scaled by how firmly the hand grips, and the generalized force it applies.

Pure functions of plain numpy arrays (world frame, SI units); `systems.GraspSprings`
evaluates TALOS's hands' kinematics (`robot.pinocchio_talos`) and the table's state and
applies what they return.
"""

import math

import numpy as np
from numba import njit

from drake_carry.geometry import (
    add_wrench_at_origin,
    point_motion,
    quaternion_matrix,
    rotation_error,
)
from drake_carry.robot.pinocchio_talos import plant_frame_jacobians
from drake_carry.robot.table import GraspCompliance

GRASP_ROW_SIZE = 16  # the columns of grasp_forces' rows


def grasp_forces(hand_poses: np.ndarray, hand_jacobians: np.ndarray, R_WB: np.ndarray,
                 pin_v: np.ndarray, v: np.ndarray, table_state: np.ndarray,
                 p_BH: np.ndarray, R_BH: np.ndarray, p_TH: np.ndarray, R_TH: np.ndarray,
                 compliance: GraspCompliance, grip: float, robot_v: np.ndarray,
                 table_v: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Every hand's grasp of the table at once, in one compiled call.

    From Pinocchio's poses (n, 4, 4) and world-aligned Jacobians (n, 6, nv_r) of the n
    hands' bodies (TALOS's base at R_WB, `pin_v` its velocity map, v its velocities in
    the plant's coordinates: `PinocchioTalos`) and the table's 13-vector state, with
    hand j's frame A at (`p_BH[j]`, `R_BH[j]`) on its body and its hold C at (`p_TH[j]`,
    `R_TH[j]`) on the table: rows (n, 16) of [torque (3), force (3)] (N m, N; world) on A
    from C, p_A and p_C (m, world), |p_C - p_A|, and p_A in the table's frame, where

        f = grip (k (p_C - p_A) + d (v_C - v_A)),
        tau = grip (k_r rotation_error(R_WA, R_WC) + d_r (w_C - w_A)),

    with the frames' origins' velocities v and their bodies' angular velocities w
    (`geometry.rotation_error`), `grip` in [0, 1] (0: open hand, 1: a linear bushing of
    `compliance`'s gains). The table feels the opposite wrench at the same point. Into
    `tau` (the plant's nv): the generalized force of those wrenches, J_B^T W_B on TALOS's
    velocities `robot_v` (W shifted to each hand body's origin) and the table's on its
    free body's velocities `table_v` ([w; v], world)."""
    c = compliance
    return _grasp_forces(hand_poses, hand_jacobians, R_WB, pin_v, v, table_state, p_BH, R_BH,
                         p_TH, R_TH, c.force_stiffness_n_per_m, c.force_damping_n_s_per_m,
                         c.torque_stiffness_n_m_per_rad, c.torque_damping_n_m_s_per_rad,
                         grip, robot_v, table_v, tau)


@njit(cache=True)
def _grasp_forces(hand_poses: np.ndarray, hand_jacobians: np.ndarray, R_WB: np.ndarray,
                  pin_v: np.ndarray, v: np.ndarray, table_state: np.ndarray,
                  p_BH: np.ndarray, R_BH: np.ndarray, p_TH: np.ndarray, R_TH: np.ndarray,
                  k: float, d: float, k_r: float, d_r: float, grip: float,
                  robot_v: np.ndarray, table_v: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """`grasp_forces`' arithmetic, with the gains as numbers."""
    n, nv = len(hand_poses), len(v)
    R, p, J = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 6, nv))
    plant_frame_jacobians(hand_poses, hand_jacobians, R_WB, pin_v, R, p, J)
    X_WB, V_WB = np.zeros((n + 1, 4, 4)), np.zeros((n + 1, 6))
    for j in range(n):
        X_WB[j, :3, :3], X_WB[j, :3, 3] = R[j], p[j]
        for i in range(6):
            total = 0.0
            for m in range(nv):
                total += J[j, i, m] * v[m]
            V_WB[j, i] = total
    X_WB[n, :3, :3], X_WB[n, :3, 3] = quaternion_matrix(table_state[:4]), table_state[4:7]
    V_WB[n] = table_state[7:13]
    rows = _grasp_rows(X_WB, V_WB, p_BH, R_BH, p_TH, R_TH, k, d, k_r, d_r, grip)
    tau[:] = 0.0
    on_body, on_table = np.empty(6), np.zeros(6)
    for j in range(n):
        on_body[:] = 0.0
        add_wrench_at_origin(rows[j, :3], rows[j, 3:6], rows[j, 6:9], p[j], 1.0, on_body)
        add_wrench_at_origin(rows[j, :3], rows[j, 3:6], rows[j, 6:9], table_state[4:7], -1.0,
                             on_table)
        for m in range(nv):
            total = 0.0
            for i in range(6):
                total += J[j, i, m] * on_body[i]
            tau[robot_v[m]] += total
    for i in range(6):
        tau[table_v[i]] += on_table[i]
    return rows


@njit(cache=True)
def _bushing_wrench(p_A: np.ndarray, v_A: np.ndarray, w_A: np.ndarray, R_WA: np.ndarray,
                    p_C: np.ndarray, v_C: np.ndarray, w_C: np.ndarray, R_WC: np.ndarray,
                    k: float, d: float, k_r: float, d_r: float, grip: float) -> np.ndarray:
    """One hand's [torque; force] (`grasp_rows`' law) with the gains as numbers."""
    e = rotation_error(R_WA, R_WC)
    wrench = np.empty(6)
    for i in range(3):
        wrench[i] = grip * (k_r * e[i] + d_r * (w_C[i] - w_A[i]))
        wrench[3 + i] = grip * (k * (p_C[i] - p_A[i]) + d * (v_C[i] - v_A[i]))
    return wrench


@njit(cache=True)
def _grasp_rows(X_WB: np.ndarray, V_WB: np.ndarray, p_BH: np.ndarray, R_BH: np.ndarray,
                p_TH: np.ndarray, R_TH: np.ndarray, k: float, d: float, k_r: float,
                d_r: float, grip: float) -> np.ndarray:
    """The rows of `grasp_forces` from the bodies' poses X_WB (n + 1, 4, 4) and spatial
    velocities V_WB (n + 1, 6: [w; v] at the origin, world), the n hands' then the
    table's."""
    n = len(p_BH)
    rows = np.empty((n, GRASP_ROW_SIZE))
    R_WT, p_WT, w_WT, v_WT = X_WB[n, :3, :3], X_WB[n, :3, 3], V_WB[n, :3], V_WB[n, 3:]
    for j in range(n):
        R_WB, w_WB = X_WB[j, :3, :3], V_WB[j, :3]
        p_A, v_A = point_motion(R_WB, X_WB[j, :3, 3], w_WB, V_WB[j, 3:], p_BH[j])
        p_C, v_C = point_motion(R_WT, p_WT, w_WT, v_WT, p_TH[j])
        rows[j, :6] = _bushing_wrench(p_A, v_A, w_WB, _product(R_WB, R_BH[j]), p_C, v_C, w_WT,
                                      _product(R_WT, R_TH[j]), k, d, k_r, d_r, grip)
        rows[j, 6:9], rows[j, 9:12] = p_A, p_C
        gap = p_C - p_A
        rows[j, 12] = math.sqrt(gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2])
        for i in range(3):  # R_WT^T (p_A - p_WT)
            rows[j, 13 + i] = (R_WT[0, i] * (p_A[0] - p_WT[0]) + R_WT[1, i] * (p_A[1] - p_WT[1])
                               + R_WT[2, i] * (p_A[2] - p_WT[2]))
    return rows


@njit(cache=True)
def _product(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A B of two 3x3 matrices, in loops (strided views welcome)."""
    out = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]
    return out
