"""WholeBodyController: the whole-body QP as a 1 kHz discrete Drake system."""

import time

from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import LeafSystem

from drake_carry.control.config import ControllerConfig, load_controller_config
from drake_carry.control.controller import References
from drake_carry.control.controller import WholeBodyController as Core
from drake_carry.robot.talos import TalosModelConfig, load_model_config

# [solve ok (1/0), failure count, tick time s (dynamics, tasks and QP), count of the ticks
# solved without the joints' position-limit bounds (`control.qp`)]
STATUS_SIZE = 4


class WholeBodyController(LeafSystem):
    """Joint torques from the whole-body QP, updated every `period` seconds.

    Inputs: `plant_state` (q, v of the robot-only `plant`), `com_reference` (9),
    `left_foot_reference`, `right_foot_reference` (12 each, sole centres), `contact_phase`
    (2: left, right in contact); optional `posture_reference` (nq), `hand_wrench` (12:
    [torque, force] on the left then right hand frame, world) and `hand_poses` (14: [x y z
    qw qx qy qz] of each hand frame in world; the hand pose tasks run only when connected)
    with optional `hand_velocities` (12: [w; v] of each hand frame, world).
    Optional input `inject_failure` (1: > 0.5 fails the tick without solving, as a fault).
    Outputs: `actuation` (nu) and `status` [ok, failures, tick_time_s, relaxed]. A failed
    solve keeps the previous torques and counts the failure; `relaxed` counts the ticks
    solved only once the joints' position-limit bounds were dropped.
    """

    def __init__(
        self,
        plant: MultibodyPlant,
        model: TalosModelConfig | None = None,
        config: ControllerConfig | None = None,
        period: float = 1e-3,
    ):
        super().__init__()
        self.core = Core(plant, model or load_model_config(), config or load_controller_config())
        self.nq, self.nv, self.nu = (plant.num_positions(), plant.num_velocities(),
                                     plant.num_actuators())
        self.plant_state = self.DeclareVectorInputPort("plant_state", self.nq + self.nv)
        self.com_reference = self.DeclareVectorInputPort("com_reference", 9)
        self.left_foot_reference = self.DeclareVectorInputPort("left_foot_reference", 12)
        self.right_foot_reference = self.DeclareVectorInputPort("right_foot_reference", 12)
        self.contact_phase = self.DeclareVectorInputPort("contact_phase", 2)
        self.posture_reference = self.DeclareVectorInputPort("posture_reference", self.nq)
        self.hand_wrench = self.DeclareVectorInputPort("hand_wrench", 12)
        self.hand_poses = self.DeclareVectorInputPort("hand_poses", 14)
        self.hand_velocities = self.DeclareVectorInputPort("hand_velocities", 12)
        self.inject_failure = self.DeclareVectorInputPort("inject_failure", 1)
        # Two state groups, so that both outputs are the state itself (no Python call).
        self._torques = self.DeclareDiscreteState(self.nu)
        self._status = self.DeclareDiscreteState(STATUS_SIZE)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._update)
        self.DeclareStateOutputPort("actuation", self._torques)
        self.DeclareStateOutputPort("status", self._status)

    def _references(self, context) -> References:
        optional = [
            p.Eval(context) if p.HasValue(context) else None
            for p in (self.posture_reference, self.hand_wrench, self.hand_poses,
                      self.hand_velocities)
        ]
        contact = self.contact_phase.Eval(context) > 0.5
        return References(
            com=self.com_reference.Eval(context),
            left_foot=self.left_foot_reference.Eval(context),
            right_foot=self.right_foot_reference.Eval(context),
            contact=(bool(contact[0]), bool(contact[1])),
            posture=optional[0],
            hand_wrench=optional[1],
            hand_poses=optional[2],
            hand_velocities=optional[3],
        )

    def _update(self, context, discrete_state) -> None:
        x = self.plant_state.Eval(context)
        previous_torques = context.get_discrete_state(self._torques).get_value()
        _, previous_failures, _, previous_relaxed = context.get_discrete_state(
            self._status).get_value()
        injected = (self.inject_failure.HasValue(context)
                    and self.inject_failure.Eval(context)[0] > 0.5)
        references = None if injected else self._references(context)  # upstream systems run
        start = time.perf_counter()  # the tick: the core's dynamics, tasks and QP only
        solution = None if injected else self.core.step(x[: self.nq], x[self.nq :], references)
        tick = time.perf_counter() - start
        ok = solution is not None and solution.ok
        failures = previous_failures + (0 if ok else 1)
        discrete_state.get_mutable_vector(self._torques).SetFromVector(
            solution.torques if ok else previous_torques)
        relaxed = previous_relaxed + (1 if ok and solution.relaxed else 0)
        discrete_state.get_mutable_vector(self._status).SetFromVector(
            [float(ok), failures, tick, relaxed])
