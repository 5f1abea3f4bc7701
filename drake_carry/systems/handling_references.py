"""`HandlingReferences`: the controller's CoM and hand references while handling the table.

The hands are placed in TALOS's walking frame, which moves with the walking pattern
generator's references (origin under the CoM reference, heading the mean of the two
feet's yaws), so TALOS carries the table in front of itself as it walks. Their height
and the CoM's are what `HandlingSupervisor` asks for.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, Context, LeafSystem

FOOT_YAW = 3  # index of the yaw in a foot reference [x y z yaw, rates, accelerations]


class HandlingReferences(LeafSystem):
    """Inputs `com_reference` (9: p, v, a), `left_foot_reference`, `right_foot_reference`
    (12 each: the generator's), `hold_height` (1: m) and `crouch` (1: m). Outputs
    `com_reference` (9: the input's, its height lowered by `crouch`), `hand_poses` (14:
    [x y z qw qx qy qz] of each hand frame, world) and `hand_velocities` (12: [w; v] of
    each, world: the CoM reference's horizontal velocity), the controller's inputs.

    `hands_in_robot[k]` is hand k's pose in the walking frame; its height is replaced by
    `hold_height`. The hands' references move with the CoM reference horizontally.
    """

    def __init__(self, hands_in_robot: list[RigidTransform]) -> None:
        super().__init__()
        self._hands = [RigidTransform(X) for X in hands_in_robot]
        self._com = self.DeclareVectorInputPort("com_reference", 9)
        self._feet = [self.DeclareVectorInputPort(f"{side}_foot_reference", 12)
                      for side in ("left", "right")]
        self._height = self.DeclareVectorInputPort("hold_height", 1)
        self._crouch = self.DeclareVectorInputPort("crouch", 1)
        self.DeclareVectorOutputPort("com_reference", 9, self._calc_com)
        self.DeclareVectorOutputPort("hand_poses", 7 * len(self._hands), self._calc_hands)
        self.DeclareVectorOutputPort("hand_velocities", 6 * len(self._hands),
                                     self._calc_hand_velocities)

    def walking_frame(self, context: Context) -> RigidTransform:
        """The walking frame: on the floor under the CoM reference, facing the feet's mean
        heading."""
        yaws = [port.Eval(context)[FOOT_YAW] for port in self._feet]
        yaw = np.arctan2(np.sin(yaws).sum(), np.cos(yaws).sum())
        x, y = self._com.Eval(context)[:2]
        return RigidTransform(RotationMatrix.MakeZRotation(yaw), [x, y, 0.0])

    def _calc_com(self, context: Context, output: BasicVector) -> None:
        com = np.array(self._com.Eval(context))
        com[2] -= self._crouch.Eval(context)[0]
        output.SetFromVector(com)

    def _calc_hands(self, context: Context, output: BasicVector) -> None:
        X_WF = self.walking_frame(context)
        height = self._height.Eval(context)[0]
        poses = []
        for X_FH in self._hands:
            X_WH = X_WF @ X_FH
            p = X_WH.translation()
            q = X_WH.rotation().ToQuaternion()
            poses.extend([p[0], p[1], height, q.w(), q.x(), q.y(), q.z()])
        output.SetFromVector(poses)

    def _calc_hand_velocities(self, context: Context, output: BasicVector) -> None:
        v = self._com.Eval(context)[3:5]
        output.SetFromVector(np.tile([0.0, 0.0, 0.0, v[0], v[1], 0.0], len(self._hands)))
