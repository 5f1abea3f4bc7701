"""The controller's view of the robot: floating-base dynamics terms at one state."""

from typing import NamedTuple

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, MultibodyForces

_WRT = JacobianWrtVariable.kV
_ORIGIN = np.zeros(3)


class FrameKinematics(NamedTuple):
    """A frame's pose in world, its spatial Jacobian and bias acceleration (rows [w; v])."""

    R: np.ndarray  # (3, 3) R_WF
    p: np.ndarray  # (3,) p_WF, m
    J: np.ndarray  # (6, nv)
    bias: np.ndarray  # (6,) Jdot v


class RobotModel:
    """Dynamics of a finalized robot-only plant, recomputed by `update(q, v)`.

    The equation of motion is `M vdot + h = B u + sum J_i^T F_i`, where `h` gathers
    Coriolis, gravity and joint damping (Drake applies URDF joint damping; its bias
    term includes neither gravity nor damping).
    """

    def __init__(self, plant: MultibodyPlant):
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        self.world = plant.world_frame()
        self.nq, self.nv = plant.num_positions(), plant.num_velocities()
        B = plant.MakeActuationMatrix()
        if not (np.isin(B, (0.0, 1.0)).all() and (B.sum(axis=0) == 1).all()
                and (B.sum(axis=1) <= 1).all()):
            raise ValueError("the controller needs each actuator to drive one joint with gain 1")
        # u[j] drives v[actuator_rows[j]]: B^T y is y[actuator_rows], with no product.
        self.actuator_rows = B.argmax(axis=0)
        self.unactuated = np.flatnonzero(~B.any(axis=1))
        joint_q, joint_v = [], []
        for i in plant.GetJointIndices():
            joint = plant.get_joint(i)
            if joint.num_velocities() == 1:
                joint_q.append(joint.position_start())
                joint_v.append(joint.velocity_start())
        # Position and velocity indices of the one-dof joints (all but the floating base).
        self.joint_q, self.joint_v = np.array(joint_q), np.array(joint_v)
        self.effort_limits = np.array(
            [plant.get_joint_actuator(i).effort_limit() for i in plant.GetJointActuatorIndices()]
        )
        self.q = plant.GetPositions(self.context)
        self.v = np.zeros(self.nv)
        self.M = np.eye(self.nv)
        self.h = np.zeros(self.nv)
        self._frames: dict[Frame, FrameKinematics] = {}  # at the current state
        self._force_elements = MultibodyForces(plant)
        self._zero_vdot = np.zeros(self.nv)

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the state and recompute the mass matrix and the generalized forces `h`."""
        self.q, self.v = q, v
        self._frames.clear()
        self.plant.SetPositionsAndVelocities(self.context, np.concatenate([q, v]))
        self.M = self.plant.CalcMassMatrix(self.context)
        # h = C v - tau_g + D v: the inverse dynamics at vdot = 0 against the force elements
        # (gravity, joint damping), 20 us where the bias, gravity and damping apart cost 34.
        self.plant.CalcForceElementsContribution(self.context, self._force_elements)
        self.h = self.plant.CalcInverseDynamics(self.context, self._zero_vdot,
                                                self._force_elements)

    def frame_pose(self, frame: Frame):
        """X_WF at the current state, as a `RigidTransform`."""
        return frame.CalcPoseInWorld(self.context)

    def frame_kinematics(self, frame: Frame) -> FrameKinematics:
        """F's pose, its spatial Jacobian (6, nv) rows [w; v] of F's origin in world and its
        bias Jdot v, computed once per `update` (do not modify them)."""
        cached = self._frames.get(frame)
        if cached is None:
            X = frame.CalcPoseInWorld(self.context).GetAsMatrix4()
            J = self.plant.CalcJacobianSpatialVelocity(
                self.context, _WRT, frame, _ORIGIN, self.world, self.world
            )
            bias = self.plant.CalcBiasSpatialAcceleration(
                self.context, _WRT, frame, _ORIGIN, self.world, self.world
            ).get_coeffs()
            cached = self._frames[frame] = FrameKinematics(X[:3, :3], X[:3, 3], J, bias)
        return cached

    def com(self) -> tuple[np.ndarray, np.ndarray]:
        """CoM position and velocity in world."""
        p = self.plant.CalcCenterOfMassPositionInWorld(self.context)
        v = self.plant.CalcCenterOfMassTranslationalVelocityInWorld(self.context)
        return p, v
