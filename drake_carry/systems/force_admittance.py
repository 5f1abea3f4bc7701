"""`ForceAdmittance`: TALOS yields to the force its partner puts through the table.

The horizontal force the table exerts on TALOS's hands (summed over both) becomes a
lead velocity: `F / damping` beyond a dead band, saturated, and smoothed by a first-order
lag. Added to the predicted path (`RobotPathAdapter`'s `lead_velocity` input), it makes
the robot walk where it is pulled instead of resisting until the table's motion shows in
the prediction: the pull is felt at once, the motion only through the predictor's window.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import Context, DiscreteValues, LeafSystem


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
    """The lead velocity (m/s, world) a steady horizontal force (N) asks for."""
    magnitude = float(np.linalg.norm(force_xy))
    if magnitude <= gains.dead_band_n:
        return np.zeros(2)
    speed = min((magnitude - gains.dead_band_n) / gains.damping_n_s_per_m, gains.max_speed_mps)
    return speed * force_xy / magnitude


class ForceAdmittance(LeafSystem):
    """Input `hand_wrench` (6 per hand: [torque, force], world, force on the hands);
    output `lead_velocity` (2: m/s, world x y), updated every `period_s`."""

    def __init__(self, n_hands: int = 2, gains: AdmittanceGains = AdmittanceGains()) -> None:
        super().__init__()
        self.gains = gains.validate()
        self._n_hands = n_hands
        self._blend = min(1.0, gains.period_s / gains.time_constant_s)  # per update
        self._wrench = self.DeclareVectorInputPort("hand_wrench", 6 * n_hands)
        self._state = self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(gains.period_s, 0.0, self._update)
        self.DeclareStateOutputPort("lead_velocity", self._state)

    def _update(self, context: Context, state: DiscreteValues) -> None:
        wrench = np.reshape(self._wrench.Eval(context), (self._n_hands, 6))
        target = lead_velocity_target(wrench[:, 3:5].sum(axis=0), self.gains)
        lead = context.get_discrete_state(self._state).get_value()
        state.get_mutable_vector(self._state).SetFromVector(lead + self._blend * (target - lead))
