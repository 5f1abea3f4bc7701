"""`CenterOfMassSensor`: TALOS's centre of mass, position and velocity, from its state.

What closes the walking pattern generator's loop (its `com_state_measured` input): each
NMPC update then starts from where TALOS's CoM is and how fast it goes, not from where
the plan said it would be. At the humans' pace the two differ: the table's load and the
partner's pull push TALOS's CoM off the plan, and an open-loop plan keeps stepping for a
CoM that is not there.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context, LeafSystem


class CenterOfMassSensor(LeafSystem):
    """Input `robot_state` (q, v of `plant`, a finalized plant of the robot alone, e.g.
    `build_control_plant`); output `com_state` (6: the CoM's position p_WCm in m and its
    velocity v_WCm in m/s, world frame), computed when read."""

    def __init__(self, plant: MultibodyPlant) -> None:
        super().__init__()
        self._plant = plant
        self._workspace = plant.CreateDefaultContext()  # fully set at every read
        self._state = self.DeclareVectorInputPort(
            "robot_state", plant.num_positions() + plant.num_velocities())
        self.DeclareVectorOutputPort("com_state", 6, self._calc,
                                     {self._state.ticket()})

    def _calc(self, context: Context, output) -> None:
        self._plant.SetPositionsAndVelocities(self._workspace, self._state.Eval(context))
        output.SetFromVector(np.concatenate([
            self._plant.CalcCenterOfMassPositionInWorld(self._workspace),
            self._plant.CalcCenterOfMassTranslationalVelocityInWorld(self._workspace)]))
