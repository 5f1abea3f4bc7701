"""`HumanPartner`: a spring-damper human holding the far end of the table."""


import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.systems.framework import BasicVector, Context, LeafSystem, ValueProducer

from drake_carry.geometry import GRAVITY, wrap_angle, yaw_of
from drake_carry.systems.body_points import point_motion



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


class HumanPartner(LeafSystem):
    """Inputs `body_poses`, `body_spatial_velocities` (the plant's) and `table_target`
    (x, y, theta: where the human wants the table, e.g. a replayed path). Output
    `applied_force` (for the plant's applied spatial force input) at the grip point
    `p_TG` on the table body: horizontally a saturated spring-damper pulling the grip
    toward its place on the target table pose, vertically `load_share` of the weight
    plus a spring-damper holding the grip at `height`, and a saturated yaw torque toward
    the target's heading; `force` (3, world) and
    `grip_position` (3, world)."""

    def __init__(self, plant: MultibodyPlant, table_body: str, p_TG, height: float,
                 mass: float, gains: PartnerGains = PartnerGains()) -> None:
        super().__init__()
        self._body = plant.GetBodyByName(table_body).index()
        self._p_TG = np.asarray(p_TG, dtype=float)
        self._height, self._weight, self.gains = height, mass * GRAVITY, gains
        self._poses = self.DeclareAbstractInputPort("body_poses",
                                                    AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self._target = self.DeclareVectorInputPort("table_target", 3)
        # The force and torque, computed once per input change for both outputs.
        self._wrench = self.DeclareCacheEntry(
            "force and yaw torque", ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros(4)), calc=self._calc_wrench),
            {self.all_input_ports_ticket()})
        self.DeclareAbstractOutputPort(
            "applied_force", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_applied)
        self.DeclareVectorOutputPort("force", 3, self._calc_force)
        self.DeclareVectorOutputPort("grip_position", 3, self._calc_grip)

    def _grip(self, context: Context) -> tuple[np.ndarray, np.ndarray]:
        """Position and velocity (world) of the grip point."""
        return point_motion(self._poses.Eval(context)[self._body],
                            self._velocities.Eval(context)[self._body], self._p_TG)

    def force(self, context: Context) -> np.ndarray:
        """The force (world) the human applies at the grip point."""
        position, velocity = self._grip(context)
        x, y, theta = self._target.Eval(context)
        c, s = np.cos(theta), np.sin(theta)
        goal = np.array([x + c * self._p_TG[0] - s * self._p_TG[1],
                         y + s * self._p_TG[0] + c * self._p_TG[1]])
        g = self.gains
        horizontal = (g.stiffness_n_per_m * (goal - position[:2])
                      - g.damping_n_s_per_m * velocity[:2])
        norm = np.linalg.norm(horizontal)
        if norm > g.max_force_n:
            horizontal *= g.max_force_n / norm
        vertical = (g.load_share * self._weight
                    + g.height_stiffness_n_per_m * (self._height - position[2])
                    - g.height_damping_n_s_per_m * velocity[2])
        return np.array([*horizontal, vertical])

    def torque(self, context: Context) -> float:
        """The yaw torque (N m, about the world z axis) turning the table to the target's
        heading, saturated."""
        X_WT = self._poses.Eval(context)[self._body]
        omega = self._velocities.Eval(context)[self._body].rotational()[2]
        error = wrap_angle(self._target.Eval(context)[2] - yaw_of(X_WT.rotation()))
        g = self.gains
        torque = g.yaw_stiffness_n_m_per_rad * error - g.yaw_damping_n_m_s_per_rad * omega
        return float(np.clip(torque, -g.max_torque_n_m, g.max_torque_n_m))

    def _calc_wrench(self, context: Context, value: AbstractValue) -> None:
        value.set_value(np.append(self.force(context), self.torque(context)))

    def _calc_applied(self, context: Context, output: AbstractValue) -> None:
        wrench = self._wrench.Eval(context)
        applied = ExternallyAppliedSpatialForce()
        applied.body_index = self._body
        applied.p_BoBq_B = self._p_TG
        applied.F_Bq_W = SpatialForce([0.0, 0.0, wrench[3]], wrench[:3])
        output.set_value([applied])

    def _calc_force(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._wrench.Eval(context)[:3])

    def _calc_grip(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._grip(context)[0])
