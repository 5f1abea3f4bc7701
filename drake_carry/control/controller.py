"""The whole-body controller core: tasks, contacts and the QP for TALOS, fed by references."""

import dataclasses
import math

import numpy as np
from numba import njit
from pydrake.multibody.plant import MultibodyPlant

from drake_carry.control.config import ControllerConfig
from drake_carry.control.contacts import FootContact
from drake_carry.control.limits import JointAccelerationLimit
from drake_carry.control.model import RobotModel
from drake_carry.control.qp import QpSolution, WholeBodyQP
from drake_carry.control.tasks import ComTask, FrameTasks, PostureTask
from drake_carry.geometry import mean_heading, quaternion_matrix
from drake_carry.robot.talos import TalosModelConfig

_WAIST, _TORSO, _SWING_FEET, _HANDS = 0, 1, (2, 3), (4, 5)  # rows of the frame tasks
_NO_HANDS, _ZERO12 = np.zeros(0), np.zeros(12)


@njit(cache=True)
def write_frame_references(left_foot: np.ndarray, right_foot: np.ndarray, left_contact: bool,
                           right_contact: bool, hand_poses: np.ndarray,
                           hand_velocities: np.ndarray, rotation: np.ndarray,
                           position: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray,
                           active: np.ndarray) -> None:
    """One tick's references into the frame tasks' rows (`_WAIST`, `_TORSO`, `_SWING_FEET`,
    `_HANDS`) and which tasks are on:
    - the waist and the torso turned to the soles' mean heading (`geometry.mean_heading`);
    - a foot out of contact tracks its [x y z yaw, vx vy vz yaw_rate, ax ay az yaw_acc]
      (12) as R_z(yaw), p, V = [0 0 yaw_rate v], A = [0 0 yaw_acc a];
    - the hands, when `hand_poses` (14: [x y z qw qx qy qz] each) is not empty, their
      poses and velocities [w; v] (12), at zero acceleration."""
    yaw = mean_heading(left_foot[3], right_foot[3])
    active[:] = False
    for i in (_WAIST, _TORSO):
        rotation[i] = z_rotation(yaw)
        position[i], velocity[i], acceleration[i] = 0.0, 0.0, 0.0
        active[i] = True
    for i, foot, in_contact in ((_SWING_FEET[0], left_foot, left_contact),
                                (_SWING_FEET[1], right_foot, right_contact)):
        if not in_contact:
            rotation[i], position[i] = z_rotation(foot[3]), foot[:3]
            velocity[i, :2], velocity[i, 2], velocity[i, 3:] = 0.0, foot[7], foot[4:7]
            acceleration[i, :2], acceleration[i, 2] = 0.0, foot[11]
            acceleration[i, 3:] = foot[8:11]
            active[i] = True
    if len(hand_poses):
        for k in range(2):
            i = _HANDS[k]
            rotation[i] = quaternion_matrix(hand_poses[7 * k + 3 : 7 * k + 7])
            position[i] = hand_poses[7 * k : 7 * k + 3]
            velocity[i], acceleration[i] = hand_velocities[6 * k : 6 * k + 6], 0.0
            active[i] = True


@njit(cache=True)
def z_rotation(yaw: float) -> np.ndarray:
    """R_z(yaw) (3x3): a turn of `yaw` rad about the world's vertical."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@njit(cache=True)
def hand_wrench_terms(J_left: np.ndarray, J_right: np.ndarray,
                      wrench: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hands' wrench [torque, force] (12: left, right; world) as a generalized force
    J_l' w_l + J_r' w_r (nv) and its total force f_l + f_r (3, N)."""
    nv = J_left.shape[1]
    generalized = np.empty(nv)
    for k in range(nv):
        total = 0.0
        for i in range(6):
            total += J_left[i, k] * wrench[i] + J_right[i, k] * wrench[6 + i]
        generalized[k] = total
    return generalized, wrench[3:6] + wrench[9:12]


@dataclasses.dataclass
class References:
    """What the controller tracks at one tick (world frame, sole centres)."""

    com: np.ndarray  # (9,) p, v, a
    left_foot: np.ndarray  # (12,)
    right_foot: np.ndarray  # (12,)
    contact: tuple[bool, bool]  # left, right
    posture: np.ndarray | None = None  # (nq,) full configuration whose joints are tracked
    hand_wrench: np.ndarray | None = None  # (12,) [torque, force] on left then right hand, world
    # (14,) [x y z qw qx qy qz] of the left then right hand frame
    hand_poses: np.ndarray | None = None
    # (12,) [w; v] of the left then right hand frame (world), with `hand_poses`
    hand_velocities: np.ndarray | None = None


class WholeBodyController:
    """Builds the task list and QP once; `step(q, v, references)` solves one tick."""

    def __init__(self, plant: MultibodyPlant, model: TalosModelConfig, config: ControllerConfig):
        self.model = RobotModel(plant, model)
        frame = plant.GetFrameByName
        self.soles = [frame(model.left_sole_frame), frame(model.right_sole_frame)]
        self.hands = [frame(model.left_hand_frame), frame(model.right_hand_frame)]
        self.contacts = [
            FootContact(f, model.sole_corners(), config.friction, config.contact_damping)
            for f in self.soles
        ]
        self.qp = WholeBodyQP(
            self.model,
            self.contacts,
            self.model.effort_limits,
            JointAccelerationLimit(self.model, config.max_joint_acceleration),
            config.min_normal_force,
            config.regularization,
            config.force_regularization,
        )
        self.com = ComTask(config.com, self.model.mass)
        # The frame tasks, rows `_WAIST`, `_TORSO`, `_SWING_FEET`, `_HANDS`: the waist's and
        # the torso's orientation (always on), the swing feet (off in stance) and the hands
        # (on with hand_poses).
        self.frame_tasks = FrameTasks(
            [frame(model.base_body), frame(model.torso_body), *self.soles, *self.hands],
            [config.waist, config.torso, config.swing_foot, config.swing_foot, config.hand,
             config.hand],
            [True, True, False, False, False, False])
        self.default_posture = plant.GetPositions(plant.CreateDefaultContext())
        self.posture = PostureTask(self.model, self.default_posture, config.posture)

    def standing_references(self, contact: tuple[bool, bool] = (True, True),
                            swing_lift_m: float = 0.0) -> References:
        """Holding the default posture: feet where they are (a foot out of contact raised
        by `swing_lift_m`), the CoM at rest, above the left sole in left single support."""
        m = self.model
        m.update(self.default_posture, np.zeros(m.nv))
        feet = []
        for sole, in_contact in zip(self.soles, contact):
            reference = np.zeros(12)
            reference[:3] = m.frame_pose(sole).translation()
            reference[2] += 0.0 if in_contact else swing_lift_m
            feet.append(reference)
        com, _ = m.com()
        if contact == (True, False):
            com = np.array([*feet[0][:2], com[2]])
        return References(np.concatenate([com, np.zeros(6)]), feet[0], feet[1], contact)

    def step(self, q: np.ndarray, v: np.ndarray, ref: References) -> QpSolution:
        """Update the dynamics and the references, then solve the QP (a failure if the state is
        not finite)."""
        m = self.model
        if not math.isfinite(q.sum() + v.sum()):  # any NaN or infinity
            return QpSolution.failure(m.nv, len(self.contacts))
        m.update(q, v)
        self.com.set_reference(ref.com)
        frames = self.frame_tasks
        write_frame_references(
            ref.left_foot, ref.right_foot, ref.contact[0], ref.contact[1],
            _NO_HANDS if ref.hand_poses is None else ref.hand_poses,
            _ZERO12 if ref.hand_velocities is None else ref.hand_velocities,
            frames.rotation, frames.position, frames.velocity, frames.acceleration,
            frames.active)
        self.posture.set_reference(self.default_posture if ref.posture is None else ref.posture)
        external, self.com.external_force = None, np.zeros(3)
        if ref.hand_wrench is not None:
            external, self.com.external_force = hand_wrench_terms(
                *(m.frame_kinematics(f).J for f in self.hands), ref.hand_wrench)
        return self.qp.solve([frames, self.posture, self.com], ref.contact, external)
