"""`HumanPartner`: a spring-damper human holding the far end of the table."""


import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.systems.framework import BasicVector, Context, LeafSystem, ValueProducer

from drake_carry.geometry import GRAVITY, point_motion, yaw_of
from drake_carry.partner.human import PartnerGains, grip_force, yaw_torque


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
        """The force (world) the human applies at the grip point: `partner.human.grip_force`."""
        position, velocity = self._grip(context)
        return grip_force(position, velocity, self._target.Eval(context), self._p_TG,
                          self._height, self._weight, self.gains)

    def torque(self, context: Context) -> float:
        """The yaw torque (N m, about the world z axis) turning the table to the target's
        heading, saturated: `partner.human.yaw_torque`."""
        X_WT = self._poses.Eval(context)[self._body]
        omega = self._velocities.Eval(context)[self._body].rotational()[2]
        return yaw_torque(yaw_of(X_WT.rotation()), omega, self._target.Eval(context)[2],
                          self.gains)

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
