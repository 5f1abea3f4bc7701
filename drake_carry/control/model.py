"""The controller's view of the robot: floating-base dynamics terms at one state.

The terms come from Pinocchio's compiled algorithms (CRBA, RNEA, joint Jacobians) on
TALOS's URDF (`robot.pinocchio_talos`, which also holds the map between the plant's
coordinates and Pinocchio's), mapped into the plant's coordinates: about 30 us a tick for
M, h, the CoM and six frames, where MultibodyPlant's queries from Python take about
250 us. Construction checks M, h and the CoM against the plant's at a random state.

With v_p = T v and vdot_p = T vdot + a_b (`robot.pinocchio_talos`):
  M = T' M_p T,   h = T' RNEA_p(q, v_p, a_b) + D v,
  J_F = S J_F,p T,   Jdot_F v = S a_F,p(q, v_p, a_b)   (frame origin, world-aligned).
"""

from typing import NamedTuple

import numpy as np
import pinocchio
from numba import njit
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame

from drake_carry.robot.pinocchio_talos import (
    WORLD_ALIGNED,
    PinocchioTalos,
    apply_T,
    plant_frame_terms,
)
from drake_carry.robot.talos import TalosModelConfig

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
        self._talos = talos = PinocchioTalos(plant, config=config)
        self._pin, self._data = talos.model, talos.data
        self.joint_q, self.joint_v = talos.joint_q, talos.joint_v
        self._pin_v, self._damping = talos.pin_v, talos.damping
        self.effort_limits = np.array(
            [plant.get_joint_actuator(i).effort_limit() for i in plant.GetJointActuatorIndices()]
        )
        self.mass = pinocchio.computeTotalMass(self._pin)
        self._frame_rows: dict[str, int] = {}  # by name: the frame's row in the buffers
        self._frame_ids: list[int] = []  # by row: Pinocchio's index of the frame
        self._allocate_frames(0)
        # R_WB, and M and h: rewritten by `update`.
        self._R = talos.R
        self.M, self.h = np.zeros((self.nv, self.nv)), np.zeros(self.nv)
        self._check_against_plant()
        self.update(plant.GetPositions(plant.CreateDefaultContext()), np.zeros(self.nv))

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the state and recompute the mass matrix, `h`, the CoM and the kinematics of
        every frame asked for so far."""
        self.q, self.v = q, v
        model, data = self._pin, self._data
        talos = self._talos
        talos.set_state(q, v)
        q_p, v_p, a_b = talos.q_p, talos.v_p, talos.a_b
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
        index = self._talos.frame_id(name)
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
        self._talos.frame_poses_and_jacobians(self._frame_ids, poses, jacobians)
        for i, index in enumerate(self._frame_ids):
            accelerations[i] = pinocchio.getFrameClassicalAcceleration(
                model, data, index, WORLD_ALIGNED).vector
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
def plant_dynamics(M_upper: np.ndarray, h_p: np.ndarray, v: np.ndarray, R: np.ndarray,
                   pin_v: np.ndarray, damping: np.ndarray, M: np.ndarray, h: np.ndarray) -> None:
    """Into M and h: T' M_p T and T' h_p + D v, M_p symmetric from its upper triangle
    (CRBA's)."""
    n = len(v)
    M_p = np.empty((n, n))
    for i in range(n):
        for j in range(i, n):
            M_p[i, j] = M_p[j, i] = M_upper[i, j]
    MT = apply_T(M_p, R, pin_v)  # M_p T, then T' (M_p T) row by row
    for i in range(6, n):
        M[i, :] = MT[pin_v[i], :]
        h[i] = h_p[pin_v[i]] + damping[i] * v[i]
    for a in range(3):
        for j in range(n):
            M[a, j] = R[a, 0] * MT[3, j] + R[a, 1] * MT[4, j] + R[a, 2] * MT[5, j]
            M[3 + a, j] = R[a, 0] * MT[0, j] + R[a, 1] * MT[1, j] + R[a, 2] * MT[2, j]
        h[a] = R[a, 0] * h_p[3] + R[a, 1] * h_p[4] + R[a, 2] * h_p[5]
        h[3 + a] = R[a, 0] * h_p[0] + R[a, 1] * h_p[1] + R[a, 2] * h_p[2]
