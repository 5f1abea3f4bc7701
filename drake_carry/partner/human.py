"""The simulated human's force law: two hands on its end of the table, each a
spring-damper (the paper's Eq. 6, with a weight share and a force limit added).

Pure functions of plain numpy arrays (world frame, SI units); `systems.HumanPartner`
evaluates the plant's ports and applies what they return at the hands' holds.
"""

import dataclasses
import math

import numpy as np
from numba import njit

from drake_carry.geometry import free_body_motion, point_motion

PULL_TARGETS = ("table", "subject")


# Field types stay real types (no `from __future__ import annotations`): scenario YAML
# files are loaded into `PartnerGains` by pydrake's typed YAML loader.
@dataclasses.dataclass
class PartnerGains:
    """The simulated human, per hand: where it pulls, how stiffly and how hard, and the
    load it carries. `diagrams/partners/` holds the presets (`leading`, `paper`)."""

    # "table": each hand toward its hold on the replayed table pose (a couple turns the
    # table); "subject": both toward the replayed subject's measured position (Eq. 6).
    pull_toward: str = "table"
    stiffness_n_per_m: float = 75.0    # horizontal, K
    damping_n_s_per_m: float = 30.0    # horizontal, mu
    # The limits of the hands' common pull, per hand, and of each hand's share of the
    # couple (.inf: none; `inf_allowed` tells `scenarios.settings.check_numbers`).
    max_force_n: float = dataclasses.field(default=20.0, metadata={"inf_allowed": True})
    max_couple_force_n: float = dataclasses.field(default=20.0, metadata={"inf_allowed": True})
    height_stiffness_n_per_m: float = 1000.0  # K_z, toward the hold height z_ref
    height_damping_n_s_per_m: float = 100.0   # mu_z
    # K_i: each hand's height error integrated (`systems.HumanPartner`): a person holds
    # its end at z_ref whatever it weighs, so the table stays level side to side.
    height_integral_n_per_m_s: float = 1000.0
    load_share: float = 0.5            # of the table's weight, both hands together

    def validate(self) -> "PartnerGains":
        """Raise ValueError naming the first bad gain; returns self."""
        if self.pull_toward not in PULL_TARGETS:
            raise ValueError(f"partner.pull_toward must be one of {PULL_TARGETS}, got "
                             f"{self.pull_toward!r}")
        for name in ("stiffness_n_per_m", "damping_n_s_per_m", "height_stiffness_n_per_m",
                     "height_damping_n_s_per_m", "height_integral_n_per_m_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"partner.{name} must be a finite number >= 0, got {value}")
        for name in ("max_force_n", "max_couple_force_n"):
            if not getattr(self, name) >= 0:  # +inf allowed
                raise ValueError(f"partner.{name} must be >= 0 N, got {getattr(self, name)}")
        if not 0 <= self.load_share <= 1:
            raise ValueError(f"partner.load_share must be in [0, 1], got {self.load_share}")
        return self


def grip_goal(target: np.ndarray, p_TG: np.ndarray) -> np.ndarray:
    """Where (x, y, m, world) the point `p_TG` (m, table frame) is when the table is at
    `target` = (x, y, theta) (m, m, rad): [x, y] + R(theta) p_TG[:2]."""
    x, y, theta = target
    c, s = math.cos(theta), math.sin(theta)
    return np.array([x + c * p_TG[0] - s * p_TG[1],
                     y + s * p_TG[0] + c * p_TG[1]])


def hand_forces(positions: np.ndarray, velocities: np.ndarray, goals_xy: np.ndarray,
                height: float, weight_share_n: float | np.ndarray, gains: PartnerGains
                ) -> np.ndarray:
    """The forces (N, world, (hands, 3)) the hands apply at their holds, from the holds'
    `positions` (m) and `velocities` (m/s), (hands, 3) world, toward `goals_xy` (hands,
    2, m) and `height` (m), each hand holding up `weight_share_n` (N, one or per hand).
    Each hand's spring-damper

        h_k = K (goal_k - p_xy,k) - mu v_xy,k

    splits into the hands' common pull h_mean and each hand's share of the couple
    h_k - h_mean, limited apart (a person pulls with the body and turns with the arms):

        f_xy,k = lim(h_mean, max_force_n) + lim(h_k - h_mean, max_couple_force_n),
        f_z,k  = weight_share_n + K_z (height - p_z,k) - mu_z v_z,k,

    where lim scales a force (or the hands' couple shares, by one common factor) down to
    the limit. A pull at its limit so leaves the couple that turns the table whole. With
    `weight_share_n` = 0 and no limits this is the paper's Eq. 6 per hand."""
    g = gains
    positions, velocities = np.atleast_2d(positions), np.atleast_2d(velocities)
    shares = np.asarray(weight_share_n, float)
    if shares.ndim == 0:  # one share for every hand
        shares = np.full(len(positions), float(shares))
    return _hand_forces(positions, velocities, np.atleast_2d(goals_xy), float(height),
                        np.ascontiguousarray(shares), g.stiffness_n_per_m, g.damping_n_s_per_m,
                        g.max_force_n, g.max_couple_force_n, g.height_stiffness_n_per_m,
                        g.height_damping_n_s_per_m)


def hands_on_table(table_state: np.ndarray, holds: np.ndarray, goals_xy: np.ndarray,
                   height: float, weight_share_n: np.ndarray, gains: PartnerGains
                   ) -> np.ndarray:
    """(hands, 6): each hand's force (N, world; `hand_forces`) and its hold's position
    (m, world), the holds `holds` (hands, 3; table frame) on a table whose free-body state
    is `table_state` (13: `geometry.free_body_motion`), in one compiled call."""
    g = gains
    return _hands_on_table(table_state, holds, goals_xy, float(height), weight_share_n,
                           g.stiffness_n_per_m, g.damping_n_s_per_m, g.max_force_n,
                           g.max_couple_force_n, g.height_stiffness_n_per_m,
                           g.height_damping_n_s_per_m)


@njit(cache=True)
def _hands_on_table(table_state: np.ndarray, holds: np.ndarray, goals_xy: np.ndarray,
                    height: float, shares: np.ndarray, K: float, mu: float, max_force: float,
                    max_couple: float, K_z: float, mu_z: float) -> np.ndarray:
    """`hands_on_table`'s arithmetic, with the gains as numbers."""
    R, p, w, v = free_body_motion(table_state)
    n = len(holds)
    positions, velocities = np.empty((n, 3)), np.empty((n, 3))
    for k in range(n):
        positions[k], velocities[k] = point_motion(R, p, w, v, holds[k])
    rows = np.empty((n, 6))
    rows[:, :3] = _hand_forces(positions, velocities, goals_xy, height, shares, K, mu,
                               max_force, max_couple, K_z, mu_z)
    rows[:, 3:] = positions
    return rows


@njit(cache=True)
def _hand_forces(positions: np.ndarray, velocities: np.ndarray, goals_xy: np.ndarray,
                 height: float, shares: np.ndarray, K: float, mu: float, max_force: float,
                 max_couple: float, K_z: float, mu_z: float) -> np.ndarray:
    """`hand_forces`' arithmetic, compiled, with the gains as numbers."""
    n = len(positions)
    h = np.empty((n, 2))
    for k in range(n):
        for i in range(2):
            h[k, i] = K * (goals_xy[k, i] - positions[k, i]) - mu * velocities[k, i]
    pull = np.array([h[:, 0].mean(), h[:, 1].mean()])
    pull_scale = _limit_scale(math.sqrt(pull[0] ** 2 + pull[1] ** 2), max_force)
    largest_couple = 0.0
    for k in range(n):
        largest_couple = max(largest_couple, math.sqrt((h[k, 0] - pull[0]) ** 2
                                                       + (h[k, 1] - pull[1]) ** 2))
    couple_scale = _limit_scale(largest_couple, max_couple)
    forces = np.empty((n, 3))
    for k in range(n):
        for i in range(2):
            forces[k, i] = pull_scale * pull[i] + couple_scale * (h[k, i] - pull[i])
        forces[k, 2] = shares[k] + K_z * (height - positions[k, 2]) - mu_z * velocities[k, 2]
    return forces


@njit(cache=True)
def _limit_scale(largest: float, limit: float) -> float:
    """The factor that scales forces whose largest is `largest` down to `limit` (1 within)."""
    return limit / largest if largest > limit else 1.0


def hand_goals(table_target: np.ndarray, subject_target: np.ndarray, holds: np.ndarray,
               gains: PartnerGains) -> np.ndarray:
    """(hands, 2) where each hand pulls: its hold `holds[k]` (table frame) on the
    `table_target` pose, or the `subject_target` position for every hand (Eq. 6)."""
    if gains.pull_toward == "subject":
        return np.tile(np.asarray(subject_target)[:2], (len(holds), 1))
    return np.array([grip_goal(table_target, hold) for hold in holds])
