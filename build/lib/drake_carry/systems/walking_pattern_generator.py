"""`WalkingPatternGenerator`: the NMPC walking pattern generator as a Drake LeafSystem.

A thin adapter around `drake_carry.walking.WalkingPlanner` (the same core as the
offline `plan_walk`). Every `period_s` (and at initialisation) an unrestricted update
runs one NMPC iteration on the `reference_path` input; outputs sample the
interpolated plan at the context time. All outputs are in the world frame; feet are
the sole centres (z = 0 in contact), the CoM height is `config.com_height_m`.

Input `com_state_measured` (6: p_xyz, v_xyz) is optional: when connected, its
horizontal position and velocity replace the planned ones at each NMPC update
(feedback; the plan can then jump by the measured error). Unconnected, the generator
runs open loop on its own LIPM state.
"""

from __future__ import annotations

import copy

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem

from drake_carry.walking import ReferencePath, WalkingConfig
from drake_carry.walking.planner import PlanState, WalkingPlanner, WalkSample

FOOT_SIZE = 12  # x, y, z, yaw, their velocities, their accelerations


class WalkingPatternGenerator(LeafSystem):
    """NMPC walking pattern generator (Naveau et al., RA-L 2017) with ports
    `reference_path`, `com_state_measured` -> `com_reference` (9), `left_foot_reference`,
    `right_foot_reference` (12), `contact_phase` (2), `zmp_reference` (2), `footsteps`
    (list of Footstep), `status` (2: last_solve_ok, qp_failure_count).

    `n_steps=None` keeps stepping (in place once the reference stops); an integer
    makes that many steps and then stands in double support. `stop_at_path_end` stops
    for good (feet closed, standing) once the reference has ended and the robot is
    centred on its end, as `plan_walk` does.
    """

    def __init__(self, config: WalkingConfig, n_steps: int | None = None,
                 stop_at_path_end: bool = False):
        super().__init__()
        self._planner = WalkingPlanner(config, n_steps)
        self._stop_at_path_end = stop_at_path_end
        self._memo: tuple | None = None
        model_path = ReferencePath.from_samples([0.0, 1.0], np.zeros((2, 3)))
        self._reference = self.DeclareAbstractInputPort(
            "reference_path", AbstractValue.Make(model_path))
        self._com_measured = self.DeclareVectorInputPort("com_state_measured", 6)
        self._state = self.DeclareAbstractState(AbstractValue.Make(self._planner.state))
        self.DeclareInitializationUnrestrictedUpdateEvent(self._update)
        self.DeclarePeriodicUnrestrictedUpdateEvent(config.period_s, 0.0, self._update)
        self.DeclareVectorOutputPort("com_reference", 9, self._calc_com)
        self.DeclareVectorOutputPort("left_foot_reference", FOOT_SIZE,
                                     lambda c, out: self._calc_foot(c, out, "left"))
        self.DeclareVectorOutputPort("right_foot_reference", FOOT_SIZE,
                                     lambda c, out: self._calc_foot(c, out, "right"))
        self.DeclareVectorOutputPort("contact_phase", 2, self._calc_contact)
        self.DeclareVectorOutputPort("zmp_reference", 2, self._calc_zmp)
        self.DeclareAbstractOutputPort("footsteps", lambda: AbstractValue.Make([]),
                                       self._calc_footsteps)
        self.DeclareVectorOutputPort("status", 2, self._calc_status)

    @property
    def planner(self) -> WalkingPlanner:
        """The shared core (its `solve_times` log every NMPC iteration of this system)."""
        return self._planner

    def finished(self, context) -> bool:
        """Whether the walk is over at the context time (`WalkingPlanner.end_time`)."""
        self._planner.state = self._plan_state(context)
        end = self._planner.end_time()
        return end is not None and context.get_time() >= end

    def _update(self, context, state) -> EventStatus:
        current = self._plan_state(context)
        if current.t_update == context.get_time():  # initialisation and periodic at t0
            return EventStatus.DidNothing()
        planner = self._planner
        planner.state = copy.deepcopy(current)
        reference = self._reference.Eval(context)
        measured = None
        if self._com_measured.HasValue(context):
            value = self._com_measured.Eval(context)
            measured = np.array([value[0:2], value[3:5]])
        planner.update(context.get_time(), reference, measured)
        if self._stop_at_path_end:
            planner.stop_when_arrived(context.get_time(), reference)
        state.get_mutable_abstract_state(self._state).set_value(planner.state)
        return EventStatus.Succeeded()

    def _plan_state(self, context) -> PlanState:
        return context.get_abstract_state(self._state).get_value()

    def _sample(self, context) -> WalkSample | None:
        """The plan at the context time (memoised per time and state); None before the
        first update."""
        plan_state, t = self._plan_state(context), context.get_time()
        if plan_state.t_update is None:
            return None
        key = (t, id(plan_state), plan_state.t_update)
        if self._memo is None or self._memo[0] != key:
            self._planner.state = plan_state
            self._memo = (key, self._planner.sample(t))
        return self._memo[1]

    def _calc_com(self, context, output: BasicVector) -> None:
        sample = self._sample(context)
        output.SetFromVector(np.zeros(9) if sample is None else sample.com.reshape(-1))

    def _calc_foot(self, context, output: BasicVector, side: str) -> None:
        sample = self._sample(context)
        output.SetFromVector(np.zeros(FOOT_SIZE) if sample is None
                             else sample.feet[side].reshape(-1))

    def _calc_contact(self, context, output: BasicVector) -> None:
        sample = self._sample(context)
        output.SetFromVector(np.ones(2) if sample is None else
                             [float(sample.contact["left"]), float(sample.contact["right"])])

    def _calc_zmp(self, context, output: BasicVector) -> None:
        sample = self._sample(context)
        output.SetFromVector(np.zeros(2) if sample is None else sample.zmp)

    def _calc_footsteps(self, context, output: AbstractValue) -> None:
        self._planner.state = self._plan_state(context)
        output.set_value(self._planner.footsteps())

    def _calc_status(self, context, output: BasicVector) -> None:
        plan_state = self._plan_state(context)
        output.SetFromVector([float(plan_state.last_ok), float(plan_state.failures)])
