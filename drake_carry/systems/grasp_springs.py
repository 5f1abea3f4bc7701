"""`GraspSprings`: TALOS's hands holding the table, with a grip that closes and opens.

Each hand holds its spot on the table through a spring-damper (`robot.grasp`: a linear
bushing's law, as the compliance of the grip and of a wrist force-torque sensor) whose
gains are scaled by the `grip` input, so a grasp is switched on by ramping its
stiffness up from zero, never by moving a body. The same wrenches are the wrist
sensors' readings.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, Context, LeafSystem, ValueProducer

from drake_carry.geometry import clamp
from drake_carry.robot.grasp import GRASP_ROW_SIZE, grasp_rows
from drake_carry.robot.table import GraspCompliance, HandAttachment


class GraspSprings(LeafSystem):
    """Inputs `plant_state` (the plant's whole state: the hands' and the table's motion
    come from its kinematics, in a Context of the plant's own, 23 us a tick where the
    body-pose and body-velocity lists cost 62) and `grip` (1: 0 open to 1 closed, e.g.
    `HandlingSupervisor`'s). Outputs `applied_force` (for the plant's
    applied spatial force input: each hand's wrench on its body and the opposite on
    the table, at the hand frame's origin), `hand_wrench` (6 per hand: [torque, force]
    on each hand from the table, world, as the controller's `hand_wrench` input),
    `hold_error` (1 per hand: m, from the hand frame to its hold, whatever the grip) and
    `hold_positions` (3 per hand: the holds on the table, world)."""

    def __init__(self, plant: MultibodyPlant, table: BodyIndex, hands: list[HandAttachment],
                 compliance: GraspCompliance = GraspCompliance()) -> None:
        super().__init__()
        self._table, self._hands, self._compliance = table, hands, compliance.validate()
        self._plant, self._kinematics = plant, plant.CreateDefaultContext()
        self._bodies = [plant.get_body(hand.hand) for hand in hands] + [plant.get_body(table)]
        n = len(hands)
        # Per hand: the hand frame's origin and orientation on its body, its hold's on the table.
        self._p_BH = np.array([hand.X_BH.translation() for hand in hands])
        self._R_BH = np.array([hand.X_BH.rotation().matrix() for hand in hands])
        self._p_TH = np.array([hand.X_TH.translation() for hand in hands])
        self._R_TH = np.array([hand.X_TH.rotation().matrix() for hand in hands])
        self._state = self.DeclareVectorInputPort(
            "plant_state", plant.num_positions() + plant.num_velocities())
        self._grip = self.DeclareVectorInputPort("grip", 1)
        # Per hand: [torque, force, p_A, p_C, |p_C - p_A|, p_A in the table's frame]
        # (`robot.grasp.grasp_rows`), once per input change.
        self._grasps = self.DeclareCacheEntry(
            "grasp wrenches", ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros((n, GRASP_ROW_SIZE))),
                calc=self._calc_grasps),
            {self.all_input_ports_ticket()})
        self.DeclareAbstractOutputPort(
            "applied_force", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_applied)
        self.DeclareVectorOutputPort("hand_wrench", 6 * n,
                                     lambda c, o: self._output(c, o, slice(0, 6)))
        self.DeclareVectorOutputPort("hold_error", n, lambda c, o: self._output(c, o, 12))
        self.DeclareVectorOutputPort("hold_positions", 3 * n,
                                     lambda c, o: self._output(c, o, slice(9, 12)))

    def _calc_grasps(self, context: Context, value: AbstractValue) -> None:
        plant, kinematics = self._plant, self._kinematics
        plant.SetPositionsAndVelocities(kinematics, self._state.Eval(context))
        poses = np.array([plant.EvalBodyPoseInWorld(kinematics, body).GetAsMatrix4()
                          for body in self._bodies])  # the hands', then the table's
        velocities = np.array([plant.EvalBodySpatialVelocityInWorld(kinematics, body)
                               .get_coeffs() for body in self._bodies])
        value.set_value(grasp_rows(poses, velocities, self._p_BH, self._R_BH, self._p_TH,
                                   self._R_TH, self._compliance,
                                   clamp(self._grip.Eval(context)[0], 0.0, 1.0)))

    def _output(self, context: Context, output: BasicVector, columns) -> None:
        output.SetFromVector(np.ravel(self._grasps.Eval(context)[:, columns]))

    def _calc_applied(self, context: Context, output: AbstractValue) -> None:
        applied = []
        for hand, p_BH, row in zip(self._hands, self._p_BH, self._grasps.Eval(context)):
            # At the hand frame's origin: on the hand, and the table's point there.
            for body, sign, p_Bq in ((hand.hand, 1.0, p_BH), (self._table, -1.0, row[13:16])):
                force = ExternallyAppliedSpatialForce()
                force.body_index = body
                force.p_BoBq_B = p_Bq
                force.F_Bq_W = SpatialForce(sign * row[:3], sign * row[3:6])
                applied.append(force)
        output.set_value(applied)
