"""`GraspSprings`: TALOS's hands holding the table, with a grip that closes and opens.

Each hand holds its spot on the table through a spring-damper (`robot.grasp`: a linear
bushing's law, as the compliance of the grip and of a wrist force-torque sensor) whose
gains are scaled by the `grip` input, so a grasp is switched on by ramping its
stiffness up from zero, never by moving a body. The same wrenches are the wrist
sensors' readings.
"""

from __future__ import annotations

import numpy as np
import pinocchio
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex, ModelInstanceIndex
from pydrake.systems.framework import BasicVector, Context, LeafSystem, ValueProducer

from drake_carry.geometry import clamp
from drake_carry.robot.grasp import GRASP_ROW_SIZE, grasp_forces
from drake_carry.robot.pinocchio_talos import PinocchioTalos
from drake_carry.robot.table import GraspCompliance, HandAttachment
from drake_carry.robot.talos import TalosModelConfig


class GraspSprings(LeafSystem):
    """Inputs `robot_state` (TALOS's state in the plant: its model instance's state output
    port; the hands' motion comes from Pinocchio's kinematics of it, `PinocchioTalos`:
    the whole grasp takes 26 us alone, where the plant's kinematics from Python took 40),
    `table_state` (13:
    the table's free-body state, its model instance's state output port) and `grip` (1: 0
    open to 1 closed, e.g. `HandlingSupervisor`'s). Outputs `generalized_force` (the
    plant's nv, for its applied generalized force input: each hand's wrench on its body
    and the opposite on the table, at the hand frame's origin, as J^T W), `hand_wrench` (6
    per hand: [torque, force] on each hand from the table, world, as the controller's
    `hand_wrench` input), `hold_error` (1 per hand: m, from the hand frame to its hold,
    whatever the grip) and `hold_positions` (3 per hand: the holds on the table, world).
    `config` names the URDF TALOS was added from (`add_talos`)."""

    def __init__(self, plant: MultibodyPlant, robot: ModelInstanceIndex, table: BodyIndex,
                 hands: list[HandAttachment], compliance: GraspCompliance = GraspCompliance(),
                 config: TalosModelConfig | None = None) -> None:
        super().__init__()
        self._compliance = compliance.validate()
        self._talos = talos = PinocchioTalos(plant, robot, config)
        self._frames = [talos.frame_id(plant.get_body(hand.hand).name()) for hand in hands]
        n, nv = len(hands), plant.num_velocities()
        self._nv = nv
        # Per hand: the hand frame's origin and orientation on its body, its hold's on the table.
        self._p_BH = np.array([hand.X_BH.translation() for hand in hands])
        self._R_BH = np.array([hand.X_BH.rotation().matrix() for hand in hands])
        self._p_TH = np.array([hand.X_TH.translation() for hand in hands])
        self._R_TH = np.array([hand.X_TH.rotation().matrix() for hand in hands])
        # Where TALOS's and the table's velocities sit in the plant's.
        everything = np.arange(nv, dtype=float)
        self._robot_v = plant.GetVelocitiesFromArray(robot, everything).astype(int)
        body = plant.get_body(table)
        self._table_v = body.floating_velocities_start_in_v() + np.arange(6)
        # Pinocchio's poses and Jacobians of the hands' bodies, rewritten by every calc.
        self._poses, self._jacobians = np.zeros((n, 4, 4)), np.zeros((n, 6, talos.nv))
        self._robot = self.DeclareVectorInputPort("robot_state", talos.nq + talos.nv)
        self._table = self.DeclareVectorInputPort("table_state", 13)
        self._grip = self.DeclareVectorInputPort("grip", 1)
        # Per hand: [torque, force, p_A, p_C, |p_C - p_A|, p_A in the table's frame]
        # (`robot.grasp.grasp_forces`), and the generalized force, once per input change.
        self._grasps = self.DeclareCacheEntry(
            "grasp wrenches", ValueProducer(
                allocate=lambda: AbstractValue.Make((np.zeros((n, GRASP_ROW_SIZE)),
                                                     np.zeros(nv))),
                calc=self._calc_grasps),
            {self.all_input_ports_ticket()})
        self.DeclareVectorOutputPort("generalized_force", nv, self._calc_generalized_force)
        self.DeclareVectorOutputPort("hand_wrench", 6 * n,
                                     lambda c, o: self._output(c, o, slice(0, 6)))
        self.DeclareVectorOutputPort("hold_error", n, lambda c, o: self._output(c, o, 12))
        self.DeclareVectorOutputPort("hold_positions", 3 * n,
                                     lambda c, o: self._output(c, o, slice(9, 12)))

    def _calc_grasps(self, context: Context, value: AbstractValue) -> None:
        talos, poses, jacobians = self._talos, self._poses, self._jacobians
        state = self._robot.Eval(context)
        v = state[talos.nq:]
        talos.set_state(state[:talos.nq], v)
        pinocchio.computeJointJacobians(talos.model, talos.data, talos.q_p)
        talos.frame_poses_and_jacobians(self._frames, poses, jacobians)
        tau = np.empty(self._nv)
        rows = grasp_forces(poses, jacobians, talos.R, talos.pin_v, v, self._table.Eval(context),
                            self._p_BH, self._R_BH, self._p_TH, self._R_TH, self._compliance,
                            clamp(self._grip.Eval(context)[0], 0.0, 1.0), self._robot_v,
                            self._table_v, tau)
        value.set_value((rows, tau))

    def _output(self, context: Context, output: BasicVector, columns) -> None:
        output.SetFromVector(np.ravel(self._grasps.Eval(context)[0][:, columns]))

    def _calc_generalized_force(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._grasps.Eval(context)[1])
