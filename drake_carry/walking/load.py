"""Where a known external load moves the ZMP: the NMPC plans the LIPM's ZMP, and the
load on the hands (a table's weight held ahead of the CoM, a partner's pull at hand
height) moves the real one by as much again.

With wrenches (tau_i, f_i) applied at points r_i, the moment balance of a point-mass
robot (mass m) about its ZMP p, for the LIPM's motion, gives p = p_LIPM + d with

    d = (M_y, -M_x) / (m g - F_z),   M = sum_i tau_i + (r_i - c_0) x f_i,

c_0 the CoM's ground projection and F_z the loads' total vertical force (a weight
held is F_z < 0). E.g. 100 N held 0.4 m ahead of a 95 kg robot's CoM: d = 39 mm
forward; 40 N pulling it forward at 0.9 m: 35 mm more.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from drake_carry.geometry import GRAVITY


@njit(cache=True)
def hand_load_wrench(leg_forces: np.ndarray, grip: float, pull_xy: np.ndarray, weight_n: float,
                     n_hands: int) -> np.ndarray:
    """(6 n_hands,): [torque, force] (N m, N; world) on each of TALOS's hands from a table
    of weight `weight_n` held at both ends (its centre of mass between them), whose legs
    put `leg_forces` (N) on the floor, gripped at `grip` (clipped to [0, 1]), and pulled
    by `pull_xy` (N, world, horizontal, on all the hands):
        f_z = -grip (W - clip(sum legs, 0, W)) / (2 n_hands),  f_xy = pull / n_hands.
    Compiled."""
    on_floor = min(max(leg_forces.sum(), 0.0), weight_n)
    grip = min(max(grip, 0.0), 1.0)
    wrench = np.zeros(6 * n_hands)
    for k in range(n_hands):
        wrench[6 * k + 3], wrench[6 * k + 4] = pull_xy[0] / n_hands, pull_xy[1] / n_hands
        wrench[6 * k + 5] = -grip * (weight_n - on_floor) / (2 * n_hands)
    return wrench


def zmp_shift(wrenches: np.ndarray, points: np.ndarray, com_xy: np.ndarray,
              mass_kg: float) -> np.ndarray:
    """(2,) m: how far the loads move the ZMP (world x, y). `wrenches` (n, 6): [torque
    (N m), force (N)] of each load, world; `points` (n, 3): where each acts (m, world,
    z above the floor); `com_xy` (2): the CoM's horizontal position (m)."""
    wrenches, points = np.reshape(wrenches, (-1, 6)), np.reshape(points, (-1, 3))
    levers = points - np.array([com_xy[0], com_xy[1], 0.0])
    moment = wrenches[:, :3].sum(axis=0) + np.cross(levers, wrenches[:, 3:]).sum(axis=0)
    support = mass_kg * GRAVITY - wrenches[:, 5].sum()
    if not support > 0:
        raise ValueError(f"the loads lift the robot off its feet: {support:.1f} N left on them")
    return np.array([moment[1], -moment[0]]) / support
