"""The robot's admittance law: the lead velocity a steady horizontal hand force asks for.

Pure functions of plain numpy arrays; `systems.ForceAdmittance` sums the hand forces,
calls `lead_velocity_target` and smooths the result by a first-order lag.
"""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass
class AdmittanceGains:
    """How readily TALOS yields: 1 / damping (m/s per N) of force beyond the dead band."""

    damping_n_s_per_m: float = 80.0
    dead_band_n: float = 5.0
    max_speed_mps: float = 0.4
    time_constant_s: float = 0.3
    period_s: float = 0.01

    def validate(self) -> "AdmittanceGains":
        for name in ("damping_n_s_per_m", "max_speed_mps", "time_constant_s", "period_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"admittance {name} must be positive, got "
                                 f"{getattr(self, name)}")
        if not self.dead_band_n >= 0:
            raise ValueError(f"admittance dead_band_n must be >= 0, got {self.dead_band_n}")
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
