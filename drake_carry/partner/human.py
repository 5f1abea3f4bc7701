"""The simulated human's force law: a spring-damper holding the far end of the table.

Pure functions of plain numpy arrays (world frame, SI units); `systems.HumanPartner`
evaluates the plant's ports and applies what they return at the grip point.
"""

import dataclasses

import numpy as np

from drake_carry.geometry import wrap_angle


# Field types stay real types (no `from __future__ import annotations`): scenario YAML
# files are loaded into `PartnerGains` by pydrake's typed YAML loader.
@dataclasses.dataclass
class PartnerGains:
    """The simulated human: how stiffly and how hard it leads, and the load it carries."""

    stiffness_n_per_m: float = 150.0   # horizontal pull toward its target grip point
    damping_n_s_per_m: float = 60.0
    max_force_n: float = 40.0          # horizontal force limit (a person pulls gently)
    height_stiffness_n_per_m: float = 2000.0
    height_damping_n_s_per_m: float = 200.0
    load_share: float = 0.5            # of the table's weight
    yaw_stiffness_n_m_per_rad: float = 100.0  # two hands also turn the table
    yaw_damping_n_m_s_per_rad: float = 30.0
    max_torque_n_m: float = 30.0


def grip_goal(target: np.ndarray, p_TG: np.ndarray) -> np.ndarray:
    """Where (x, y, m, world) the grip `p_TG` (m, table frame) is when the table is at
    `target` = (x, y, theta) (m, m, rad): [x, y] + R(theta) p_TG[:2]."""
    x, y, theta = target
    c, s = np.cos(theta), np.sin(theta)
    return np.array([x + c * p_TG[0] - s * p_TG[1],
                     y + s * p_TG[0] + c * p_TG[1]])


def grip_force(position: np.ndarray, velocity: np.ndarray, target: np.ndarray,
               p_TG: np.ndarray, height: float, weight: float,
               gains: PartnerGains) -> np.ndarray:
    """The force (N, world, 3) the human applies at the grip, from the grip's `position`
    (m) and `velocity` (m/s), both world 3-vectors, and the table `target` (x, y, theta).

    Horizontally a spring-damper toward `grip_goal(target, p_TG)`, saturated in norm:
    f_xy = k (goal - p_xy) - d v_xy, scaled down to `max_force_n` if longer.
    Vertically `load_share` of `weight` (N) plus a spring-damper holding the grip at
    `height` (m): f_z = share * weight + k_z (height - p_z) - d_z v_z.
    """
    goal = grip_goal(target, p_TG)
    g = gains
    horizontal = (g.stiffness_n_per_m * (goal - position[:2])
                  - g.damping_n_s_per_m * velocity[:2])
    norm = np.linalg.norm(horizontal)
    if norm > g.max_force_n:
        horizontal *= g.max_force_n / norm
    vertical = (g.load_share * weight
                + g.height_stiffness_n_per_m * (height - position[2])
                - g.height_damping_n_s_per_m * velocity[2])
    return np.array([*horizontal, vertical])


def yaw_torque(yaw: float, yaw_rate: float, target_yaw: float, gains: PartnerGains) -> float:
    """The torque (N m, about the world z axis) turning the table from `yaw` (rad),
    turning at `yaw_rate` (rad/s), toward `target_yaw` (rad):
    clip(k wrap(target_yaw - yaw) - d yaw_rate, +-max_torque_n_m)."""
    error = wrap_angle(target_yaw - yaw)
    g = gains
    torque = g.yaw_stiffness_n_m_per_rad * error - g.yaw_damping_n_m_s_per_rad * yaw_rate
    return float(np.clip(torque, -g.max_torque_n_m, g.max_torque_n_m))
