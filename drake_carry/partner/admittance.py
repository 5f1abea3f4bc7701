"""The robot's admittance law: the table's lead twist a steady wrench on the hands asks for.

Pure functions of plain numpy arrays; `systems.ForceAdmittance` sums the hand wrenches
about a pivot (`wrench_about`), smooths them and calls `lead_twist_target`. The pivot is
the partner's grip: the partner's pull acts through it and its couple (how the two
hands' forces differ) is the torque about it, so that torque says how the partner turns
the table, whatever it pulls. About the table's centre, a pull at the far end would read
as a turn: a partner pushing the table toward a TALOS walking backward then buckles it
(d2_p7_jaune_1, TALOS at subject 2's end: set down 0.55 rad off its heading, against
0.06 rad about the grip).
"""

import dataclasses

import numpy as np


# Field types stay real types (no `from __future__ import annotations`): the scenario
# YAML files are loaded into `AdmittanceGains` by pydrake's typed YAML loader.
@dataclasses.dataclass
class AdmittanceGains:
    """How readily TALOS yields: 1 / damping (m/s per N) of force beyond the dead band.

    A torque tau about the pivot is felt as the force tau / turn_radius_m at that
    radius: the table turns at the lead speed that force asks for divided by the radius,
    at most `max_turn_rate_rad_s`."""

    damping_n_s_per_m: float = 80.0
    dead_band_n: float = 5.0
    max_speed_mps: float = 0.25
    time_constant_s: float = 0.3
    period_s: float = 0.01
    turn_radius_m: float = 0.5
    max_turn_rate_rad_s: float = 0.3
    # The torque is averaged over this window: one gait cycle (two of the carry's 0.5 s
    # steps), over which the table's sway at every step cancels.
    turn_window_s: float = 1.0
    # The lead twist moves TALOS's reference from this long before now (s): its pose now
    # already lead * lead_ahead_s ahead of the table, a compliance lead_ahead_s / damping
    # (m/N) beside the damping (0: the lead only adds speed from now on).
    lead_ahead_s: float = 0.0

    def validate(self) -> "AdmittanceGains":
        """Raise ValueError naming the first gain out of its range; returns self."""
        for name in ("damping_n_s_per_m", "max_speed_mps", "time_constant_s", "period_s",
                     "turn_radius_m", "turn_window_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"admittance.{name} must be > 0, got {getattr(self, name)}")
        for name in ("dead_band_n", "max_turn_rate_rad_s", "lead_ahead_s"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"admittance.{name} must be >= 0, got {getattr(self, name)}")
        return self


def lead_velocity_target(force_xy: np.ndarray, gains: AdmittanceGains) -> np.ndarray:
    """The lead velocity (m/s, world xy) a steady horizontal force `force_xy` (N) asks
    for: zero within the dead band, else min((|F| - dead_band) / damping, max_speed)
    along F / |F|."""
    magnitude = float(np.linalg.norm(force_xy))
    if magnitude <= gains.dead_band_n:
        return np.zeros(2)
    speed = min((magnitude - gains.dead_band_n) / gains.damping_n_s_per_m, gains.max_speed_mps)
    return speed * force_xy / magnitude


def lead_twist_target(force_xy: np.ndarray, torque_z: float, pivot_xy: np.ndarray,
                      gains: AdmittanceGains) -> np.ndarray:
    """The table's lead twist (vx, vy in m/s, world, of its centre; omega in rad/s) that
    a steady wrench on the hands asks for, the table turning about the point `pivot_xy`
    (m, world, from the table's centre): the pivot moves at the force's
    `lead_velocity_target` v_p; the torque `torque_z` (N m, about the pivot) is the
    force tau / r at the radius r = `turn_radius_m`, and omega = lead speed(|tau| / r) / r,
    signed as tau, at most `max_turn_rate_rad_s`; the centre moves at
    v_p + omega z x (centre - pivot)."""
    r = gains.turn_radius_m
    rim_speed = lead_velocity_target(np.array([torque_z / r, 0.0]), gains)[0]
    omega = float(np.clip(rim_speed / r, -gains.max_turn_rate_rad_s, gains.max_turn_rate_rad_s))
    v_pivot = lead_velocity_target(force_xy, gains)
    return np.array([v_pivot[0] + omega * pivot_xy[1], v_pivot[1] - omega * pivot_xy[0], omega])


def wrench_about(centre_xy: np.ndarray, positions: np.ndarray,
                 wrenches: np.ndarray) -> tuple[np.ndarray, float]:
    """The horizontal force (N, world xy) and the vertical torque (N m) about `centre_xy`
    of wrenches (n, 6: [torque, force], world) applied at `positions` (n, 3):
    F = sum f_i, tau_z = sum (tau_i,z + ((p_i - c) x f_i)_z)."""
    r = positions[:, :2] - centre_xy
    f = wrenches[:, 3:5]
    torque = wrenches[:, 2] + r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]
    return f.sum(axis=0), float(torque.sum())
