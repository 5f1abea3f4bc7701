"""The compliant grasp law: a spring-damper between a hand frame and its hold on the
table, scaled by how firmly the hand grips.

Pure functions of plain numpy arrays (world frame, SI units); `systems.GraspSprings`
evaluates the plant's poses and velocities and applies what they return.
"""

import numpy as np
from numba import njit

from drake_carry.geometry import rotation_error
from drake_carry.robot.table import GraspCompliance


def grasp_wrench(p_A: np.ndarray, v_A: np.ndarray, w_A: np.ndarray, R_WA: np.ndarray,
                 p_C: np.ndarray, v_C: np.ndarray, w_C: np.ndarray, R_WC: np.ndarray,
                 compliance: GraspCompliance, grip: float) -> np.ndarray:
    """[torque (3), force (3)] (N m, N; world) on the hand frame A from its hold C on the
    table, from the frames' origins' positions `p` (m) and velocities `v` (m/s), their
    bodies' angular velocities `w` (rad/s) and orientations `R` (3x3):

        f = grip (k (p_C - p_A) + d (v_C - v_A)),
        tau = grip (k_r rotation_error(R_WA, R_WC) + d_r (w_C - w_A)),

    (`geometry.rotation_error`), `grip` in [0, 1] (0: open hand, 1: a linear bushing of
    `compliance`'s gains). The table feels the opposite wrench at the same point."""
    c = compliance
    return _bushing_wrench(p_A, v_A, w_A, R_WA, p_C, v_C, w_C, R_WC, c.force_stiffness_n_per_m,
                           c.force_damping_n_s_per_m, c.torque_stiffness_n_m_per_rad,
                           c.torque_damping_n_m_s_per_rad, grip)


@njit(cache=True)
def _bushing_wrench(p_A: np.ndarray, v_A: np.ndarray, w_A: np.ndarray, R_WA: np.ndarray,
                    p_C: np.ndarray, v_C: np.ndarray, w_C: np.ndarray, R_WC: np.ndarray,
                    k: float, d: float, k_r: float, d_r: float, grip: float) -> np.ndarray:
    """`grasp_wrench`'s arithmetic, compiled: [torque; force] with the gains as numbers."""
    e = rotation_error(R_WA, R_WC)
    wrench = np.empty(6)
    for i in range(3):
        wrench[i] = grip * (k_r * e[i] + d_r * (w_C[i] - w_A[i]))
        wrench[3 + i] = grip * (k * (p_C[i] - p_A[i]) + d * (v_C[i] - v_A[i]))
    return wrench
