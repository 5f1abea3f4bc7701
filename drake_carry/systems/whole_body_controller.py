"""WholeBodyController: the whole-body QP as a 1 kHz discrete Drake system."""

import time

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from drake_carry.control.config import ControllerConfig, load_controller_config
from drake_carry.control.controller import References
from drake_carry.control.controller import WholeBodyController as Core
from drake_carry.robot.talos import TalosModelConfig, load_model_config
from drake_carry.systems.controller_process import ControllerProcess

# [solve ok (1/0), failure count, tick time s (dynamics, tasks and QP), count of the ticks
# solved without the joints' position-limit bounds (`control.qp`)]
STATUS_SIZE = 4
# The packed inputs after the state: the CoM (9), the feet (12 each), the contact phase
# (2) and which optional inputs are connected (4); then the optional inputs.
_REFERENCE_SIZES = (9, 12, 12, 2, 4)
# The optional inputs, in their packed order: (port, `References` field, size; None: nq).
_OPTIONAL = (("posture_reference", "posture", None), ("hand_wrench", "hand_wrench", 12),
             ("hand_poses", "hand_poses", 14), ("hand_velocities", "hand_velocities", 12))
_NONE, _SOLVE, _INJECTED = 0.0, 1.0, 2.0  # what a stored request asks


def _optional_sizes(nq: int) -> list[int]:
    return [nq if size is None else size for _, _, size in _OPTIONAL]


def solve_packed(core: Core, packed: np.ndarray) -> np.ndarray:
    """One tick of `core` from its inputs packed by `WholeBodyController.packed_inputs`:
    [ok (1/0), relaxed (1/0), the solve's wall time (s), the torques (nu)]."""
    nq, nv = core.model.nq, core.model.nv
    q, v = packed[:nq], packed[nq:nq + nv]
    references_end = nq + nv + sum(_REFERENCE_SIZES)
    com, left, right, contact, present = np.split(
        packed[nq + nv:references_end], np.cumsum(_REFERENCE_SIZES[:-1]))
    optional = np.split(packed[references_end:], np.cumsum(_optional_sizes(nq)[:-1]))
    references = References(
        com=com, left_foot=left, right_foot=right,
        contact=(bool(contact[0] > 0.5), bool(contact[1] > 0.5)),
        **{field: value if on else None
           for (_, field, _), value, on in zip(_OPTIONAL, optional, present)})
    start = time.perf_counter()  # the tick: the core's dynamics, tasks and QP only
    solution = core.step(q, v, references)
    tick = time.perf_counter() - start
    if not solution.ok:
        return np.concatenate([[0.0, 0.0, tick], np.zeros(len(core.model.actuator_rows))])
    return np.concatenate([[1.0, float(solution.relaxed), tick], solution.torques])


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

    Each update stores its inputs (`packed_inputs`) in the discrete state, and the outputs
    are the QP's answer to them (`solve_packed`, one cache entry), so the torques are
    solved when the plant's next step asks for them. `in_process=False` solves them in a
    second process (`ControllerProcess`, over `robot.talos.build_control_plant(model)`,
    which `plant` must be): the update sends the inputs, and this process runs every other
    system of the tick meanwhile. The torques are the same; until that process is ready,
    this one solves.
    """

    def __init__(
        self,
        plant: MultibodyPlant,
        model: TalosModelConfig | None = None,
        config: ControllerConfig | None = None,
        period: float = 1e-3,
        in_process: bool = True,
    ):
        super().__init__()
        model, config = model or load_model_config(), config or load_controller_config()
        self.core = Core(plant, model, config)
        self.nq, self.nv, self.nu = (plant.num_positions(), plant.num_velocities(),
                                     plant.num_actuators())
        self.plant_state = self.DeclareVectorInputPort("plant_state", self.nq + self.nv)
        self.com_reference = self.DeclareVectorInputPort("com_reference", 9)
        self.left_foot_reference = self.DeclareVectorInputPort("left_foot_reference", 12)
        self.right_foot_reference = self.DeclareVectorInputPort("right_foot_reference", 12)
        self.contact_phase = self.DeclareVectorInputPort("contact_phase", 2)
        self._optional = [self.DeclareVectorInputPort(name, size) for (name, _, _), size in
                          zip(_OPTIONAL, _optional_sizes(self.nq))]
        self.inject_failure = self.DeclareVectorInputPort("inject_failure", 1)
        n_inputs = (self.nq + self.nv + sum(_REFERENCE_SIZES)
                    + sum(port.size() for port in self._optional))
        # [what the request is (`_NONE`, `_SOLVE`, `_INJECTED`), its packed inputs]; the
        # torques kept for a failed answer; [failures, relaxed ticks] before this answer.
        self._request = self.DeclareDiscreteState(1 + n_inputs)
        self._held = self.DeclareDiscreteState(self.nu)
        self._counts = self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._update)
        self._answer = self.DeclareCacheEntry(
            "answer", ValueProducer(allocate=lambda: AbstractValue.Make(np.zeros(3 + self.nu)),
                                    calc=self._calc_answer),
            {self.xd_ticket()})
        self.DeclareVectorOutputPort("actuation", self.nu, self._calc_actuation,
                                     {self._answer.ticket(), self.xd_ticket()})
        self.DeclareVectorOutputPort("status", STATUS_SIZE, self._calc_status,
                                     {self._answer.ticket(), self.xd_ticket()})
        self.process = (None if in_process else
                        ControllerProcess(model, config, n_inputs, 3 + self.nu))

    def packed_inputs(self, context) -> np.ndarray:
        """[q, v, com (9), left and right foot (12 each), contact (2), which optional
        inputs are connected (4: posture, hand wrench, hand poses, hand velocities), their
        values (zeros where not)]: what `solve_packed` reads."""
        present = [port.HasValue(context) for port in self._optional]
        return np.concatenate(
            [self.plant_state.Eval(context), self.com_reference.Eval(context),
             self.left_foot_reference.Eval(context), self.right_foot_reference.Eval(context),
             self.contact_phase.Eval(context), np.array(present, dtype=float)]
            + [port.Eval(context) if on else np.zeros(port.size())
               for port, on in zip(self._optional, present)])

    def _update(self, context, discrete_state) -> None:
        """The answer to the last request folded into the counts and the kept torques;
        this tick's inputs stored as the next request (and sent to the solver process)."""
        kind = context.get_discrete_state(self._request).GetAtIndex(0)
        answer = self._answer.Eval(context)
        failures, relaxed = context.get_discrete_state(self._counts).get_value()
        failed = kind != _NONE and answer[0] < 0.5
        discrete_state.get_mutable_vector(self._counts).SetFromVector(
            [failures + failed, relaxed + answer[1]])
        if answer[0] > 0.5:
            discrete_state.get_mutable_vector(self._held).SetFromVector(answer[3:])
        request = discrete_state.get_mutable_vector(self._request)
        if self.inject_failure.HasValue(context) and self.inject_failure.Eval(context)[0] > 0.5:
            request.SetAtIndex(0, _INJECTED)
            return
        packed = self.packed_inputs(context)  # upstream systems run
        request.SetFromVector(np.concatenate([[_SOLVE], packed]))
        if self.process is not None and self.process.ready:
            self.process.ask(packed)

    def _calc_answer(self, context, value: AbstractValue) -> None:
        # A copy: the core keeps its last inputs, which must not outlive the context.
        request = context.get_discrete_state(self._request).get_value().copy()
        if request[0] != _SOLVE:
            value.set_value(np.zeros(3 + self.nu))
        elif self.process is not None and self.process.ready:
            value.set_value(self.process.solve(request[1:]))
        else:
            value.set_value(solve_packed(self.core, request[1:]))

    def _calc_actuation(self, context, output: BasicVector) -> None:
        answer = self._answer.Eval(context)
        output.SetFromVector(answer[3:] if answer[0] > 0.5
                             else context.get_discrete_state(self._held).get_value())

    def _calc_status(self, context, output: BasicVector) -> None:
        answer = self._answer.Eval(context)
        kind = context.get_discrete_state(self._request).GetAtIndex(0)
        failures, relaxed = context.get_discrete_state(self._counts).get_value()
        output.SetFromVector([answer[0], failures + (kind != _NONE and answer[0] < 0.5),
                              answer[2], relaxed + answer[1]])
