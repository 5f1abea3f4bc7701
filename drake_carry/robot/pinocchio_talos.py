"""TALOS as a Pinocchio model over a plant's coordinates: the controller's dynamics and
the grasp's kinematics at 1 kHz, in microseconds where pydrake's queries take tens.

The model is built from the URDF text the plant parsed (`robot.talos.talos_urdf`), with
the plant's rotor inertias (armature = rotor inertia x gear ratio^2) and joint damping.

Coordinates. The plant's floating base has q = [qw qx qy qz, x y z], v = [w_WB; v_WB] (world);
Pinocchio's free flyer q = [x y z, qx qy qz qw], v = [v_B; w_B] = [R' v_WB; R' w_WB] (base
frame, R = R_WB). So v_p = T v, T = [[0, R'], [R', 0]] on the base and a permutation P on the
joints, and vdot_p = T vdot + a_b with a_b = [v_B x w_B; 0] (since d/dt R' = -[w_B]x R').
A frame F's Jacobian is then J_F = S J_F,p T (origin, world-aligned), with S swapping
Pinocchio's [linear; angular] rows into Drake's [angular; linear].
"""

import numpy as np
import pinocchio
from numba import njit
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex

from drake_carry.geometry import quaternion_matrix
from drake_carry.robot.talos import TalosModelConfig, talos_urdf

WORLD_ALIGNED = pinocchio.ReferenceFrame.LOCAL_WORLD_ALIGNED


class PinocchioTalos:
    """Pinocchio's model and data of TALOS, and the map from the coordinates of the
    plant's model instance `robot` (its state output port's q, v; by default the
    plant's only robot) to Pinocchio's. `set_state(q, v)` writes `q_p`, `v_p`, `a_b`
    and `R` (R_WB), which Pinocchio's algorithms then read."""

    def __init__(self, plant: MultibodyPlant, robot: ModelInstanceIndex | None = None,
                 config: TalosModelConfig | None = None):
        self.model = pinocchio.buildModelFromXML(talos_urdf(config),
                                                 pinocchio.JointModelFreeFlyer())
        self.data = self.model.createData()
        indices = plant.GetJointIndices() if robot is None else plant.GetJointIndices(robot)
        joints = [plant.get_joint(i) for i in indices]
        base = [joint for joint in joints if joint.num_velocities() == 6]
        if len(base) != 1:
            raise ValueError("Pinocchio's TALOS needs the robot's one floating base in the plant")
        q0, v0 = base[0].position_start(), base[0].velocity_start()
        self.nq, self.nv = sum(j.num_positions() for j in joints), sum(
            j.num_velocities() for j in joints)
        starts = sorted(j.position_start() for j in joints if j.num_positions())
        if starts[0] != q0 or starts[-1] >= q0 + self.nq:
            raise ValueError("Pinocchio's TALOS needs the robot's coordinates contiguous in "
                             "the plant, its floating base first")
        joints = [joint for joint in joints if joint.num_velocities() == 1]
        # Position and velocity indices (in the robot's q, v) of the one-dof joints.
        self.joint_q = np.array([joint.position_start() - q0 for joint in joints])
        self.joint_v = np.array([joint.velocity_start() - v0 for joint in joints])
        # The Pinocchio index of each coordinate (-1 on the floating base's).
        self.pin_q, self.pin_v = np.full(self.nq, -1), np.full(self.nv, -1)
        self.damping = np.zeros(self.nv)
        for joint, q_index, v_index in zip(joints, self.joint_q, self.joint_v):
            index = self.model.getJointId(joint.name())
            if index == self.model.njoints:
                raise ValueError(f"the plant's joint {joint.name()!r} is not in TALOS's URDF: "
                                 f"was the plant built from another one?")
            pin_joint = self.model.joints[index]
            self.pin_q[q_index], self.pin_v[v_index] = pin_joint.idx_q, pin_joint.idx_v
            self.damping[v_index] = joint.default_damping()
        for i in plant.GetJointActuatorIndices():
            actuator = plant.get_joint_actuator(i)
            if robot is None or actuator.model_instance() == robot:
                joint = actuator.joint()
                self.model.armature[self.pin_v[joint.velocity_start() - v0]] = (
                    actuator.default_rotor_inertia() * actuator.default_gear_ratio() ** 2)
        self.q_p, self.v_p, self.a_b = np.zeros(self.nq), np.zeros(self.nv), np.zeros(self.nv)
        self.R = np.eye(3)

    def set_state(self, q: np.ndarray, v: np.ndarray) -> None:
        """Pinocchio's state from the robot's (`pinocchio_state`)."""
        pinocchio_state(q, v, self.pin_q, self.pin_v, self.q_p, self.v_p, self.a_b, self.R)

    def frame_poses_and_jacobians(self, frames: list[int], poses: np.ndarray,
                                  jacobians: np.ndarray) -> None:
        """Into poses (k, 4, 4) and jacobians (k, 6, nv): Pinocchio's X_WF and world-aligned
        J_F (rows [v; w]) of the frames (`frame_id`s), from the joints' placements and
        Jacobians of the last `computeJointJacobians` (or forward kinematics)."""
        model, data = self.model, self.data
        for i, index in enumerate(frames):
            poses[i] = pinocchio.updateFramePlacement(model, data, index).homogeneous
            jacobians[i] = pinocchio.getFrameJacobian(model, data, index, WORLD_ALIGNED)

    def frame_id(self, name: str) -> int:
        """Pinocchio's index of the frame (a link's, or a fixed joint's) named `name`."""
        index = self.model.getFrameId(name)
        if index == len(self.model.frames):
            raise KeyError(f"TALOS's Pinocchio model has no frame named {name!r}")
        return index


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
def apply_T(X: np.ndarray, R: np.ndarray, pin_v: np.ndarray) -> np.ndarray:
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
def plant_frame_jacobians(poses: np.ndarray, jacobians: np.ndarray, R_WB: np.ndarray,
                          pin_v: np.ndarray, R: np.ndarray, p: np.ndarray,
                          J: np.ndarray) -> None:
    """Into R, p, J (one per frame): the frames' (R, p) from their poses (4, 4) and
    J = S J_p T from Pinocchio's world-aligned Jacobians (rows [v; w] -> [w; v])."""
    for k in range(len(poses)):
        R[k] = poses[k, :3, :3]
        p[k] = poses[k, :3, 3]
        J_T = apply_T(jacobians[k], R_WB, pin_v)
        J[k, :3], J[k, 3:] = J_T[3:], J_T[:3]


@njit(cache=True)
def plant_frame_terms(poses: np.ndarray, jacobians: np.ndarray, accelerations: np.ndarray,
                      R_WB: np.ndarray, pin_v: np.ndarray, R: np.ndarray, p: np.ndarray,
                      J: np.ndarray, bias: np.ndarray) -> None:
    """`plant_frame_jacobians`, and into bias the frames' Jdot v = S a_p from Pinocchio's
    classical accelerations."""
    plant_frame_jacobians(poses, jacobians, R_WB, pin_v, R, p, J)
    for k in range(len(poses)):
        bias[k, :3], bias[k, 3:] = accelerations[k, 3:], accelerations[k, :3]
