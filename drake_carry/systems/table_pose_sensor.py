"""`TablePoseSensor`: the planar pose (x, y, theta) of a free body of a MultibodyPlant."""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, Context, LeafSystem

from drake_carry.geometry import free_body_planar_pose


class TablePoseSensor(LeafSystem):
    """Input `table_state` (13: the free body's state, [quaternion, position, angular
    velocity, velocity], e.g. the plant's state output port for the table's model
    instance); output `table_pose`: x, y of the body origin in the world and theta,
    the yaw of the body's x axis (`geometry.free_body_planar_pose`)."""

    def __init__(self) -> None:
        super().__init__()
        self._state = self.DeclareVectorInputPort("table_state", 13)
        self.DeclareVectorOutputPort("table_pose", 3, self._calc_pose)

    def _calc_pose(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(free_body_planar_pose(self._state.Eval(context)))
