"""The controller's view of the robot: floating-base dynamics terms at one state."""

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable

_WRT = JacobianWrtVariable.kV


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
        self.damping = np.zeros(self.nv)
        joint_q, joint_v = [], []
        for i in plant.GetJointIndices():
            joint = plant.get_joint(i)
            start, size = joint.velocity_start(), joint.num_velocities()
            self.damping[start : start + size] = joint.default_damping_vector()
            if size == 1:
                joint_q.append(joint.position_start())
                joint_v.append(start)
        # Position and velocity indices of the one-dof joints (all but the floating base).
        self.joint_q, self.joint_v = np.array(joint_q), np.array(joint_v)
        self.effort_limits = np.array(
            [plant.get_joint_actuator(i).effort_limit() for i in plant.GetJointActuatorIndices()]
        )
        self.q = plant.GetPositions(self.context)
        self.v = np.zeros(self.nv)
        self.M = np.eye(self.nv)
        self.h = np.zeros(self.nv)
        self._poses, self._jacobians = {}, {}  # by frame (object), at the current state

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the state and recompute the mass matrix and the generalized forces `h`."""
        self.q, self.v = q, v
        self._poses.clear()
        self._jacobians.clear()
        self.plant.SetPositionsAndVelocities(self.context, np.concatenate([q, v]))
        self.M = self.plant.CalcMassMatrix(self.context)
        self.h = (
            self.plant.CalcBiasTerm(self.context)
            - self.plant.CalcGravityGeneralizedForces(self.context)
            + self.damping * v
        )

    def frame_pose(self, frame: Frame):
        """X_WF at the current state (computed once per `update`)."""
        pose = self._poses.get(frame)
        if pose is None:
            pose = self._poses[frame] = frame.CalcPoseInWorld(self.context)
        return pose

    def frame_jacobian(self, frame: Frame) -> tuple[np.ndarray, np.ndarray]:
        """Spatial Jacobian (6, nv) rows [w; v] of F's origin in world, and its bias Jdot v
        (computed once per `update`; do not modify them)."""
        cached = self._jacobians.get(frame)
        if cached is None:
            J = self.plant.CalcJacobianSpatialVelocity(
                self.context, _WRT, frame, np.zeros(3), self.world, self.world
            )
            bias = self.plant.CalcBiasSpatialAcceleration(
                self.context, _WRT, frame, np.zeros(3), self.world, self.world
            )
            cached = self._jacobians[frame] = (
                J, np.concatenate([bias.rotational(), bias.translational()]))
        return cached

    def com(self) -> tuple[np.ndarray, np.ndarray]:
        """CoM position and velocity in world."""
        p = self.plant.CalcCenterOfMassPositionInWorld(self.context)
        v = self.plant.CalcCenterOfMassTranslationalVelocityInWorld(self.context)
        return p, v
