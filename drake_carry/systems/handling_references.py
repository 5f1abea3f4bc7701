"""`HandlingReferences`: the controller's CoM and hand references while handling the table.

The hands are placed in TALOS's walking frame, which moves with the walking pattern
generator's references (origin under the CoM reference, heading the mean of the two
feet's yaws), so TALOS carries the table in front of itself as it walks; they turn about
their midpoint with the table's heading in that frame (up to `max_turn_rad`), as a
person's arms let a partner turn the table before their feet follow. Their height and
the CoM's are what `HandlingSupervisor` asks for.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from drake_carry.geometry import clamp, mean_heading, wrap_angle
from drake_carry.handling.hands import hand_poses

FOOT_YAW = 3  # index of the yaw in a foot reference [x y z yaw, rates, accelerations]


class HandlingReferences(LeafSystem):
    """Inputs `com_reference` (9: p, v, a), `left_foot_reference`, `right_foot_reference`
    (12 each: the generator's), `hold_height` (1: m), `crouch` (1: m) and `table_pose`
    (3). Outputs
    `com_reference` (9: the input's, its height lowered by `crouch`), `hand_poses` (14:
    [x y z qw qx qy qz] of each hand frame, world) and `hand_velocities` (12: [w; v] of
    each, world: the CoM reference's horizontal velocity), the controller's inputs.

    `hands_in_robot[k]` is hand k's pose in the walking frame when the table's heading is
    `table_yaw_in_robot` in it; its height is replaced by `hold_height`. Input
    `table_pose` (3: x, y, theta) turns the hands by the table's heading change in the
    walking frame, clipped to +-`max_turn_rad`. The hands' references move with the CoM
    reference horizontally.
    """

    def __init__(self, hands_in_robot: list[RigidTransform], table_yaw_in_robot: float = 0.0,
                 max_turn_rad: float = 0.5) -> None:
        super().__init__()
        hands = [RigidTransform(X) for X in hands_in_robot]
        # Per hand: its (x, y) in the walking frame and its orientation's quaternion [w x y z].
        self._hands_xy = np.array([X.translation()[:2] for X in hands])
        self._hands_wxyz = np.array([X.rotation().ToQuaternion().wxyz() for X in hands])
        self._table_yaw, self._max_turn = float(table_yaw_in_robot), float(max_turn_rad)
        self._middle = np.mean([X.translation()[:2] for X in hands], axis=0)
        self._com = self.DeclareVectorInputPort("com_reference", 9)
        self._feet = [self.DeclareVectorInputPort(f"{side}_foot_reference", 12)
                      for side in ("left", "right")]
        self._height = self.DeclareVectorInputPort("hold_height", 1)
        self._crouch = self.DeclareVectorInputPort("crouch", 1)
        self._table = self.DeclareVectorInputPort("table_pose", 3)
        # Each output depends only on the inputs it reads (not on the table's pose, which
        # changes with every plant step, for the CoM and the velocities).
        com = self._com.ticket()
        self.DeclareVectorOutputPort("com_reference", 9, self._calc_com,
                                     {com, self._crouch.ticket()})
        self.DeclareVectorOutputPort("hand_poses", 7 * len(hands), self._calc_hands,
                                     {self.all_input_ports_ticket()})
        self.DeclareVectorOutputPort("hand_velocities", 6 * len(hands),
                                     self._calc_hand_velocities, {com})

    def walking_frame(self, context: Context) -> tuple[float, float, float]:
        """The walking frame (x, y, yaw; m, m, rad): on the floor under the CoM reference,
        facing the feet's mean heading."""
        yaw_left, yaw_right = (port.Eval(context)[FOOT_YAW] for port in self._feet)
        x, y = self._com.Eval(context)[:2]
        return x, y, mean_heading(yaw_left, yaw_right)

    def _calc_com(self, context: Context, output: BasicVector) -> None:
        com = np.array(self._com.Eval(context))
        com[2] -= self._crouch.Eval(context)[0]
        output.SetFromVector(com)

    def _hands_turn(self, context: Context, frame_yaw: float) -> float:
        """The hands' turn about their midpoint (rad, walking frame): the table's heading
        change in the walking frame, clipped to +-max_turn_rad."""
        change = wrap_angle(self._table.Eval(context)[2] - frame_yaw - self._table_yaw)
        return clamp(float(change), -self._max_turn, self._max_turn)

    def _calc_hands(self, context: Context, output: BasicVector) -> None:
        x, y, yaw = self.walking_frame(context)
        turn = self._hands_turn(context, yaw) if self._max_turn > 0 else 0.0
        output.SetFromVector(hand_poses(x, y, yaw, turn, self._height.Eval(context)[0],
                                        self._hands_xy, self._hands_wxyz, self._middle))

    def _calc_hand_velocities(self, context: Context, output: BasicVector) -> None:
        v = self._com.Eval(context)[3:5]
        output.SetFromVector([0.0, 0.0, 0.0, v[0], v[1], 0.0] * len(self._hands_xy))
