"""The controller's view of the robot: floating-base dynamics terms at one state.

The terms come from Pinocchio's compiled algorithms (CRBA, RNEA, joint Jacobians) on the
URDF text the plant parsed, mapped into the plant's coordinates: about 30 us a tick for
M, h, the CoM and six frames, where MultibodyPlant's queries from Python take about
250 us. Construction checks M, h and the CoM against the plant's at a random state.

Coordinates. The plant's floating base has q = [qw qx qy qz, x y z], v = [w_WB; v_WB] (world);
Pinocchio's free flyer q = [x y z, qx qy qz qw], v = [v_B; w_B] = [R' v_WB; R' w_WB] (base
frame, R = R_WB). So v_p = T v, T = [[0, R'], [R', 0]] on the base and a permutation P on the
joints, and vdot_p = T vdot + a_b with a_b = [v_B x w_B; 0] (since d/dt R' = -[w_B]x R'):
  M = T' M_p T,   h = T' RNEA_p(q, v_p, a_b) + D v,
  J_F = S J_F,p T,   Jdot_F v = S a_F,p(q, v_p, a_b)   (frame origin, world-aligned),
with S swapping Pinocchio's [linear; angular] rows into Drake's [angular; linear].
"""

from typing import NamedTuple

import numpy as np
import pinocchio
from numba import njit
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame

from drake_carry.geometry import quaternion_matrix
from drake_carry.robot.talos import TalosModelConfig, talos_urdf

_WORLD_ALIGNED = pinocchio.ReferenceFrame.LOCAL_WORLD_ALIGNED
_CHECK_TOLERANCE = 1e-9  # relative, of the check against the plant at construction


class FrameKinematics(NamedTuple):
    """A frame's pose in world, its spatial Jacobian and bias acceleration (rows [w; v])."""

    R: np.ndarray  # (3, 3) R_WF
    p: np.ndarray  # (3,) p_WF, m
    J: np.ndarray  # (6, nv)
    bias: np.ndarray  # (6,) Jdot v


class RobotModel:
    """Dynamics of a finalized robot-only plant, recomputed by `update(q, v)`.

    The equation of motion is `M vdot + h = B u + sum J_i^T F_i`, where `h` gathers
    Coriolis, gravity and joint damping, and M includes the rotors' reflected inertia,
    as the plant's do. `config` names the URDF the plant was built from (`add_talos`).
    `M`, `h` and the frames' kinematics are buffers that every `update` rewrites.
    """

    def __init__(self, plant: MultibodyPlant, config: TalosModelConfig | None = None):
        self.plant = plant
        self.nq, self.nv = plant.num_positions(), plant.num_velocities()
        B = plant.MakeActuationMatrix()
        if not (np.isin(B, (0.0, 1.0)).all() and (B.sum(axis=0) == 1).all()
                and (B.sum(axis=1) <= 1).all()):
            raise ValueError("the controller needs each actuator to drive one joint with gain 1")
        # u[j] drives v[actuator_rows[j]]: B^T y is y[actuator_rows], with no product.
        self.actuator_rows = B.argmax(axis=0)
        self.unactuated = np.flatnonzero(~B.any(axis=1))
        self._pin = pinocchio.buildModelFromXML(talos_urdf(config), pinocchio.JointModelFreeFlyer())
        self._data = self._pin.createData()
        joints = [plant.get_joint(i) for i in plant.GetJointIndices()]
        joints = [joint for joint in joints if joint.num_velocities() == 1]
        # Position and velocity indices of the one-dof joints (all but the floating base).
        self.joint_q = np.array([joint.position_start() for joint in joints])
        self.joint_v = np.array([joint.velocity_start() for joint in joints])
        # The Pinocchio index of each joint coordinate (-1 on the floating base's).
        self._pin_q, self._pin_v = np.full(self.nq, -1), np.full(self.nv, -1)
        self._damping = np.zeros(self.nv)
        for joint in joints:
            index = self._pin.getJointId(joint.name())
            if index == self._pin.njoints:
                raise ValueError(f"the plant's joint {joint.name()!r} is not in the controller's "
                                 f"URDF: was the plant built from another one?")
            pin_joint = self._pin.joints[index]
            self._pin_q[joint.position_start()] = pin_joint.idx_q
            self._pin_v[joint.velocity_start()] = pin_joint.idx_v
            self._damping[joint.velocity_start()] = joint.default_damping()
        for i in plant.GetJointActuatorIndices():
            actuator = plant.get_joint_actuator(i)
            self._pin.armature[self._pin_v[actuator.joint().velocity_start()]] = (
                actuator.default_rotor_inertia() * actuator.default_gear_ratio() ** 2)
        self.effort_limits = np.array(
            [plant.get_joint_actuator(i).effort_limit() for i in plant.GetJointActuatorIndices()]
        )
        self.mass = pinocchio.computeTotalMass(self._pin)
        self._frame_rows: dict[str, int] = {}  # by name: the frame's row in the buffers
        self._frame_ids: list[int] = []  # by row: Pinocchio's index of the frame
        self._allocate_frames(0)
        # The state in Pinocchio's coordinates, R_WB, and M and h: rewritten by `update`.
        self._q_p, self._v_p, self._a_b = np.zeros(self.nq), np.zeros(self.nv), np.zeros(self.nv)
        self._R = np.eye(3)
        self.M, self.h = np.zeros((self.nv, self.nv)), np.zeros(self.nv)
        self._check_against_plant()
        self.update(plant.GetPositions(plant.CreateDefaultContext()), np.zeros(self.nv))

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the state and recompute the mass matrix, `h`, the CoM and the kinematics of
        every frame asked for so far."""
        self.q, self.v = q, v
        model, data = self._pin, self._data
        q_p, v_p, a_b = self._q_p, self._v_p, self._a_b
        pinocchio_state(q, v, self._pin_q, self._pin_v, q_p, v_p, a_b, self._R)
        pinocchio.crba(model, data, q_p)
        h_p = pinocchio.rnea(model, data, q_p, v_p, a_b)
        pinocchio.computeJointJacobians(model, data, q_p)
        plant_dynamics(data.M, h_p, v, self._R, self._pin_v, self._damping, self.M, self.h)
        # Forward kinematics at (q_p, v_p, a_b) too, for the frames' bias accelerations.
        self._com = pinocchio.centerOfMass(model, data, q_p, v_p, a_b, False).copy()
        self._com_velocity = data.vcom[0].copy()
        if self._frame_ids:
            self._update_frames()

    def frame_kinematics(self, frame: Frame) -> FrameKinematics:
        """F's pose, its spatial Jacobian (6, nv) rows [w; v] of F's origin in world and its
        bias Jdot v at the current state: views of buffers that every `update` rewrites
        (copy them to keep them; do not modify them)."""
        row = self.frame_row(frame)  # first: it may rebuild `_frames`
        return self._frames[row]

    def frame_row(self, frame: Frame) -> int:
        """F's index in `frame_buffers()`, fixed from the first time it is asked for (its
        kinematics are computed from then on, by every `update`)."""
        row = self._frame_rows.get(frame.name())
        if row is None:
            row = self._add_frame(frame.name())
        return row

    def frame_buffers(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """R (k, 3, 3), p (k, 3), J (k, 6, nv) and Jdot v (k, 6) of the k frames asked for
        so far, at the current state (rewritten by `update`; do not modify them)."""
        return self._plant_frames

    def _add_frame(self, name: str) -> int:
        """Compute the kinematics of the frame `name` from now on, with the frames before
        it; its row in the buffers."""
        index = self._pin.getFrameId(name)
        if index == len(self._pin.frames):
            raise KeyError(f"the controller's model has no frame named {name!r}")
        self._frame_rows[name] = row = len(self._frame_ids)
        self._frame_ids.append(index)
        self._allocate_frames(len(self._frame_ids))
        self._update_frames()
        return row

    def _allocate_frames(self, k: int) -> None:
        """Buffers for k frames: per frame, Pinocchio's pose (4, 4), Jacobian (6, nv) and
        acceleration (6) in, and the plant's R (3, 3), p (3), J (6, nv) and bias (6) out
        (`_frames` holds views of those), rewritten by `update`."""
        nv = self.nv
        self._pin_frames = (np.zeros((k, 4, 4)), np.zeros((k, 6, nv)), np.zeros((k, 6)))
        self._plant_frames = (np.zeros((k, 3, 3)), np.zeros((k, 3)), np.zeros((k, 6, nv)),
                              np.zeros((k, 6)))
        self._frames = [FrameKinematics(*(array[i] for array in self._plant_frames))
                        for i in range(k)]

    def _update_frames(self) -> None:
        model, data = self._pin, self._data
        poses, jacobians, accelerations = self._pin_frames
        for i, index in enumerate(self._frame_ids):
            poses[i] = pinocchio.updateFramePlacement(model, data, index).homogeneous
            jacobians[i] = pinocchio.getFrameJacobian(model, data, index, _WORLD_ALIGNED)
            accelerations[i] = pinocchio.getFrameClassicalAcceleration(
                model, data, index, _WORLD_ALIGNED).vector
        plant_frame_terms(poses, jacobians, accelerations, self._R, self._pin_v,
                          *self._plant_frames)

    def frame_pose(self, frame: Frame) -> RigidTransform:
        """X_WF at the current state."""
        R, p, _, _ = self.frame_kinematics(frame)
        return RigidTransform(RotationMatrix(R), p)

    def com(self) -> tuple[np.ndarray, np.ndarray]:
        """CoM position and velocity in world."""
        return self._com, self._com_velocity

    def _check_against_plant(self) -> None:
        """Raise if M, h or the CoM differ from the plant's at a random state."""
        plant, context = self.plant, self.plant.CreateDefaultContext()
        rng = np.random.default_rng(0)
        q, v = plant.GetPositions(context), rng.standard_normal(self.nv)
        q[self.joint_q] += 0.1 * rng.standard_normal(len(self.joint_q))
        self.update(q, v)
        plant.SetPositionsAndVelocities(context, np.concatenate([q, v]))
        forces = plant.CalcBiasTerm(context) - plant.CalcGravityGeneralizedForces(context)
        terms = {
            "mass matrix": (self.M, plant.CalcMassMatrix(context)),
            "generalized forces h": (self.h, forces + self._damping * v),
            "CoM": (self._com, plant.CalcCenterOfMassPositionInWorld(context)),
        }
        for name, (mine, plants) in terms.items():
            if not np.abs(mine - plants).max() <= _CHECK_TOLERANCE * np.abs(plants).max():
                raise ValueError(f"the controller's Pinocchio model and the plant disagree on "
                                 f"the {name}: was the plant built from another URDF or "
                                 f"with another floating base?")


@njit(cache=True)
def pinocchio_state(q: np.ndarray, v: np.ndarray, pin_q: np.ndarray, pin_v: np.ndarray,
                    q_p: np.ndarray, v_p: np.ndarray, a_b: np.ndarray, R: np.ndarray) -> None:
    """Into q_p, v_p, a_b and R = R_WB: Pinocchio's state and the base's acceleration
    term from the plant's state (see the module's docstring); the quaternion is
    normalised, as the plant does."""
    R[:] = quaternion_matrix(q[:4])
    norm = np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    q_p[:3] = q[4:7]
    q_p[3], q_p[4], q_p[5], q_p[6] = q[1] / norm, q[2] / norm, q[3] / norm, q[0] / norm
    for j in range(7, len(q)):
        q_p[pin_q[j]] = q[j]
    for j in range(6, len(v)):
        v_p[pin_v[j]] = v[j]
    for a in range(3):  # v_B = R' v_WB, w_B = R' w_WB
        v_p[a] = R[0, a] * v[3] + R[1, a] * v[4] + R[2, a] * v[5]
        v_p[3 + a] = R[0, a] * v[0] + R[1, a] * v[1] + R[2, a] * v[2]
    a_b[0] = v_p[1] * v_p[5] - v_p[2] * v_p[4]  # v_B x w_B
    a_b[1] = v_p[2] * v_p[3] - v_p[0] * v_p[5]
    a_b[2] = v_p[0] * v_p[4] - v_p[1] * v_p[3]


@njit(cache=True)
def _apply_T(X: np.ndarray, R: np.ndarray, pin_v: np.ndarray) -> np.ndarray:
    """X T (rows kept): the columns of X (m, nv) over Pinocchio's velocities, over the plant's."""
    out = np.empty(X.shape)
    for i in range(X.shape[0]):
        for j in range(6, X.shape[1]):
            out[i, j] = X[i, pin_v[j]]
        for a in range(3):  # [w | v] columns: X[:, 3:6] R' and X[:, 0:3] R'
            out[i, a] = X[i, 3] * R[a, 0] + X[i, 4] * R[a, 1] + X[i, 5] * R[a, 2]
            out[i, 3 + a] = X[i, 0] * R[a, 0] + X[i, 1] * R[a, 1] + X[i, 2] * R[a, 2]
    return out


@njit(cache=True)
def plant_dynamics(M_upper: np.ndarray, h_p: np.ndarray, v: np.ndarray, R: np.ndarray,
                   pin_v: np.ndarray, damping: np.ndarray, M: np.ndarray, h: np.ndarray) -> None:
    """Into M and h: T' M_p T and T' h_p + D v, M_p symmetric from its upper triangle
    (CRBA's)."""
    n = len(v)
    M_p = np.empty((n, n))
    for i in range(n):
        for j in range(i, n):
            M_p[i, j] = M_p[j, i] = M_upper[i, j]
    MT = _apply_T(M_p, R, pin_v)  # M_p T, then T' (M_p T) row by row
    for i in range(6, n):
        M[i, :] = MT[pin_v[i], :]
        h[i] = h_p[pin_v[i]] + damping[i] * v[i]
    for a in range(3):
        for j in range(n):
            M[a, j] = R[a, 0] * MT[3, j] + R[a, 1] * MT[4, j] + R[a, 2] * MT[5, j]
            M[3 + a, j] = R[a, 0] * MT[0, j] + R[a, 1] * MT[1, j] + R[a, 2] * MT[2, j]
        h[a] = R[a, 0] * h_p[3] + R[a, 1] * h_p[4] + R[a, 2] * h_p[5]
        h[3 + a] = R[a, 0] * h_p[0] + R[a, 1] * h_p[1] + R[a, 2] * h_p[2]


@njit(cache=True)
def plant_frame_terms(poses: np.ndarray, jacobians: np.ndarray, accelerations: np.ndarray,
                      R_WB: np.ndarray, pin_v: np.ndarray, R: np.ndarray, p: np.ndarray,
                      J: np.ndarray, bias: np.ndarray) -> None:
    """Into R, p, J, bias (one per frame): the frames' (R, p) from their poses (4, 4) and
    (J, Jdot v) = (S J_p T, S a_p) from Pinocchio's (rows [v; w] -> [w; v])."""
    for k in range(len(poses)):
        R[k] = poses[k, :3, :3]
        p[k] = poses[k, :3, 3]
        J_T = _apply_T(jacobians[k], R_WB, pin_v)
        J[k, :3], J[k, 3:] = J_T[3:], J_T[:3]
        bias[k, :3], bias[k, 3:] = accelerations[k, 3:], accelerations[k, :3]
