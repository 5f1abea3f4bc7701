"""`HandLoadModel`: the wrench the table puts on TALOS's hands, its weight from what the
floor carries and the partner's pull smoothed (the controller's feed-forward; the raw
wrist forces, shaken by every step, made the walk unstable when fed back)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from drake_carry.geometry import GRAVITY
from drake_carry.walking.load import hand_load_wrench, zmp_shift

_NO_PULL = np.zeros(2)


class HandLoadModel(LeafSystem):
    """Inputs `leg_forces` (4: N, the table's legs on the floor), `grip` (1: 0..1) and
    optional `pull` (2: N, world, the horizontal force on TALOS's hands, smoothed: e.g.
    `ForceAdmittance`'s). Output `hand_wrench` (6 per hand: [torque, force] on each
    hand, world): TALOS's end carries half of the weight the floor does not, and the
    hands share the pull (`walking.load.hand_load_wrench`), for a table of `mass` (kg)
    held at both ends (its centre of mass between them). Without the pull the controller
    would see it only as a disturbance: a partner leading at 40 N made TALOS fall on
    d2_p7_jaune_2.

    Given `robot_mass` (kg), inputs `hand_positions` (3 per hand: m, world, where each
    hand's wrench acts) and `com_reference` (9: the CoM's position first, e.g. the
    walking pattern generator's) and output `zmp_shift` (2: m, world): how far that
    load moves TALOS's ZMP (`walking.load.zmp_shift`), for the walking pattern
    generator to plan with."""

    def __init__(self, mass: float, n_hands: int = 2, robot_mass: float | None = None) -> None:
        super().__init__()
        self._weight, self._n = mass * GRAVITY, n_hands
        self._legs = self.DeclareVectorInputPort("leg_forces", 4)
        self._grip = self.DeclareVectorInputPort("grip", 1)
        self._pull = self.DeclareVectorInputPort("pull", 2)
        self._wrench = self.DeclareVectorOutputPort("hand_wrench", 6 * n_hands, self._calc)
        if robot_mass is not None:
            if not robot_mass > 0:
                raise ValueError(f"robot_mass must be > 0 kg, got {robot_mass}")
            self._robot_mass = float(robot_mass)
            self._hands = self.DeclareVectorInputPort("hand_positions", 3 * n_hands)
            self._com = self.DeclareVectorInputPort("com_reference", 9)
            self.DeclareVectorOutputPort("zmp_shift", 2, self._calc_zmp_shift)

    def _calc_zmp_shift(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(zmp_shift(self._wrench.Eval(context), self._hands.Eval(context),
                                       self._com.Eval(context)[:2], self._robot_mass))

    def _calc(self, context: Context, output: BasicVector) -> None:
        pull = self._pull.Eval(context) if self._pull.HasValue(context) else _NO_PULL
        output.SetFromVector(hand_load_wrench(self._legs.Eval(context),
                                              self._grip.Eval(context)[0], pull, self._weight,
                                              self._n))
