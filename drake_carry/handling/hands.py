"""Where TALOS's hands hold the table: their poses in its walking frame, turned with the
table (`systems.HandlingReferences`' arithmetic)."""

import math

import numpy as np
from numba import njit


@njit(cache=True)
def hand_poses(x: float, y: float, yaw: float, turn: float, height: float,
               hands_xy: np.ndarray, hands_wxyz: np.ndarray, middle: np.ndarray) -> np.ndarray:
    """[x y z qw qx qy qz] of each hand (world), at X_WF Rz(turn about the midpoint m) X_FH
    in the plane of the walking frame F = (x, y, yaw): all the turns are about the
    vertical, so p_W = [x, y] + Rz(yaw) (m + Rz(turn) (p_FH - m)) and q_WH = q_z(yaw +
    turn) q_FH (w >= 0); the height is `height`. Compiled."""
    c, s = math.cos(yaw), math.sin(yaw)
    c_turn, s_turn = math.cos(turn), math.sin(turn)
    c_half, s_half = math.cos(0.5 * (yaw + turn)), math.sin(0.5 * (yaw + turn))
    m_x, m_y = middle[0], middle[1]
    poses = np.empty(7 * len(hands_xy))
    for k in range(len(hands_xy)):
        d_x, d_y = hands_xy[k, 0] - m_x, hands_xy[k, 1] - m_y
        f_x, f_y = m_x + c_turn * d_x - s_turn * d_y, m_y + s_turn * d_x + c_turn * d_y
        w, q_x, q_y, q_z = hands_wxyz[k]
        q = np.array([c_half * w - s_half * q_z, c_half * q_x - s_half * q_y,
                      c_half * q_y + s_half * q_x, c_half * q_z + s_half * w])
        sign = 1.0 if q[0] >= 0 else -1.0
        poses[7 * k], poses[7 * k + 1] = x + c * f_x - s * f_y, y + s * f_x + c * f_y
        poses[7 * k + 2] = height
        for i in range(4):
            poses[7 * k + 3 + i] = sign * q[i]
    return poses
