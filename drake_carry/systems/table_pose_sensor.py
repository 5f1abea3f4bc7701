"""`TablePoseSensor`: the planar pose (x, y, theta) of one body of a MultibodyPlant."""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from drake_carry.geometry import yaw_of


class TablePoseSensor(LeafSystem):
    """Input `body_poses` (the plant's body poses port); output `table_pose`:
    x, y of the body origin in the world and theta, the yaw of the body's x axis."""

    def __init__(self, plant: MultibodyPlant, body_name: str) -> None:
        super().__init__()
        self._body_index = int(plant.GetBodyByName(body_name).index())
        self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self.DeclareVectorOutputPort("table_pose", 3, self._calc_pose)

    def _calc_pose(self, context: Context, output: BasicVector) -> None:
        X_WB = self.get_input_port(0).Eval(context)[self._body_index]
        position = X_WB.translation()
        output.SetFromVector([position[0], position[1], yaw_of(X_WB.rotation())])
