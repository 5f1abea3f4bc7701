"""`WristForceSensor`: the force the table exerts on each of TALOS's hands.

TALOS's hands hold the table through compliant grasps (`robots.add_compliant_grasps`:
one linear bushing per hand, as the compliance of a wrist force-torque sensor and the
grip). The sensor measures the bushing's translational spring-damper force from the
hand and table motion, as a wrist sensor measures its own deflection.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from drake_carry.geometry import point_motion
from drake_carry.robot.table import GraspCompliance, HandAttachment


class WristForceSensor(LeafSystem):
    """Inputs `body_poses`, `body_spatial_velocities` (the plant's); output
    `hand_wrench` (12: [torque, force] on the left then right hand, world, as the
    controller's `hand_wrench` input), the torque left at zero."""

    def __init__(self, table: BodyIndex, hands: list[HandAttachment],
                 compliance: GraspCompliance = GraspCompliance()) -> None:
        super().__init__()
        self._table, self._hands, self._compliance = table, hands, compliance
        self._poses = self.DeclareAbstractInputPort("body_poses",
                                                    AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self.DeclareVectorOutputPort("hand_wrench", 6 * len(hands), self._calc)

    def forces(self, context: Context) -> np.ndarray:
        """(hands, 3): the force (world) on each hand from the table."""
        poses, velocities = self._poses.Eval(context), self._velocities.Eval(context)
        k = self._compliance.force_stiffness_n_per_m
        c = self._compliance.force_damping_n_s_per_m
        forces = []
        for hand in self._hands:
            p_H, v_H = point_motion(poses[hand.hand], velocities[hand.hand],
                                    hand.X_BH.translation())
            p_A, v_A = point_motion(poses[self._table], velocities[self._table],
                                    hand.X_TH.translation())
            forces.append(k * (p_A - p_H) + c * (v_A - v_H))
        return np.array(forces)

    def _calc(self, context: Context, output: BasicVector) -> None:
        wrench = np.zeros((len(self._hands), 6))
        wrench[:, 3:] = self.forces(context)
        output.SetFromVector(wrench.ravel())
