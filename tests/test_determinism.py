"""A Diagram built once and simulated twice from fresh contexts gives bit-identical
outputs: every LeafSystem keeps what changes in its Context (CONTRIBUTING.md, "State
lives in the Context"). A value kept on the system instead (a warm start, a memo, a
reference set once) carries the first simulation into the second and shows here.

Wall-clock measurements differ between any two runs by nature and are left out: the
controller's tick time and the predictor's solve time (the third entry of their
`status`), the NMPC's `nmpc_times`.
"""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantValueSource,
    ConstantVectorSource,
    TrajectorySource,
    VectorLogSink,
)
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.partner.admittance import AdmittanceGains
from drake_carry.robot.talos import build_control_plant, load_model_config
from drake_carry.scenarios import runner
from drake_carry.systems.force_admittance import ForceAdmittance
from drake_carry.systems.table_predictor import TablePredictor
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.systems.whole_body_controller import WholeBodyController
from drake_carry.table_model.prediction import PredictionSettings
from drake_carry.walking import load_walking_config, standard_path

WPG_VECTOR_OUTPUTS = ("com_reference", "left_foot_reference", "right_foot_reference",
                      "contact_phase", "zmp_reference", "status")
TIMING_ROW = 2  # of the controller's and the predictor's `status`: a wall-clock time


def _assert_identical(first, second, where=""):
    """Bit-identical nested lists / dicts / arrays."""
    if isinstance(first, dict):
        assert first.keys() == second.keys(), where
        for key in first:
            _assert_identical(first[key], second[key], f"{where}/{key}")
    elif isinstance(first, (list, tuple)):
        assert len(first) == len(second), where
        for k, (a, b) in enumerate(zip(first, second)):
            _assert_identical(a, b, f"{where}[{k}]")
    else:
        np.testing.assert_array_equal(first, second, err_msg=where)


def _logged(builder: DiagramBuilder, port, period: float = 1e-3) -> VectorLogSink:
    log = builder.AddSystem(VectorLogSink(port.size(), period))
    builder.Connect(port, log.get_input_port())
    return log


# -- each system in a small Diagram ------------------------------------------------------


def _wpg_diagram():
    config = load_walking_config("fast")
    reference = standard_path("straight", 0.3, config.initial_double_support_s)
    builder = DiagramBuilder()
    wpg = builder.AddSystem(WalkingPatternGenerator(config, 6))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(reference)))
    builder.Connect(source.get_output_port(), wpg.GetInputPort("reference_path"))
    return builder.Build(), wpg


def _wpg_run(diagram, wpg, duration: float) -> list:
    """Every output, and the plan in the Context, every 0.05 s (mid-period and at the
    NMPC updates)."""
    simulator = Simulator(diagram)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    samples = []
    for t in np.round(np.arange(0.0, duration + 1e-9, 0.05), 2):
        simulator.AdvanceTo(t)
        plan = context.get_abstract_state(0).get_value()
        samples.append({
            **{name: np.array(wpg.GetOutputPort(name).Eval(context))
               for name in WPG_VECTOR_OUTPUTS},
            "footsteps": np.array([(f.x, f.y, f.yaw, f.touchdown_s)
                                   for f in wpg.GetOutputPort("footsteps").Eval(context)]),
            "jerk": plan.jerk.copy(), "com_state": plan.com_state.copy(),
            "t_update": np.array(plan.t_update),
        })
    return samples


def test_walking_pattern_generator_simulated_twice_gives_the_same_plan():
    diagram, wpg = _wpg_diagram()
    first = _wpg_run(diagram, wpg, 3.0)
    second = _wpg_run(diagram, wpg, 3.0)  # once kept the first run's last warm start
    _assert_identical(first, second)


def test_walking_pattern_generator_keeps_its_nmpc_timings_per_context():
    diagram, wpg = _wpg_diagram()
    counts = []
    for duration in (1.05, 0.55):
        simulator = Simulator(diagram)
        simulator.AdvanceTo(duration)
        counts.append(len(wpg.nmpc_times(wpg.GetMyContextFromRoot(simulator.get_context()))))
    assert counts == [11, 6]  # each simulation's own iterations, none of the other's


def _predictor_diagram():
    t = np.linspace(0.0, 3.0, 31)
    poses = np.vstack([0.5 * t, 0.02 * t**2, 0.2 * t])  # examples/predict_table.py's table
    builder = DiagramBuilder()
    source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(t, poses)))
    settings = PredictionSettings(n0=50, n_oc=150, step=0.02)
    predictor = builder.AddSystem(TablePredictor(settings))
    builder.Connect(source.get_output_port(), predictor.GetInputPort("table_pose"))
    logs = {name: _logged(builder, predictor.GetOutputPort(name), settings.step)
            for name in ("predicted_final_pose", "status")}
    return builder.Build(), predictor, logs


def test_table_predictor_simulated_twice_gives_the_same_predictions():
    diagram, predictor, logs = _predictor_diagram()
    runs = []
    for _ in range(2):
        simulator = Simulator(diagram)
        simulator.AdvanceTo(1.5)  # 1 s of warm-up, then 25 predictions
        root = simulator.get_context()
        context = predictor.GetMyContextFromRoot(root)
        path = predictor.GetOutputPort("predicted_path").Eval(context)
        status = logs["status"].FindLog(root).data()
        assert status[0, -1] == 1 and status[1, -1] == 0  # OK, no failure
        runs.append({"final_pose": logs["predicted_final_pose"].FindLog(root).data().copy(),
                     "status": np.delete(status, TIMING_ROW, axis=0),
                     "path_t": path.t, "path_poses": path.poses})
    _assert_identical(runs[0], runs[1])


def test_force_admittance_simulated_twice_gives_the_same_lead():
    gains = AdmittanceGains(damping_n_s_per_m=50.0, dead_band_n=5.0, max_speed_mps=0.4,
                            time_constant_s=0.2, period_s=0.01)
    builder = DiagramBuilder()
    admittance = builder.AddSystem(ForceAdmittance(2, gains))
    wrench = builder.AddSystem(ConstantVectorSource(  # 12 N forward on the hands, 3 N left
        np.array([0, 0, 0, 6, 1.5, -50, 0, 0, 0, 6, 1.5, -50], dtype=float)))
    builder.Connect(wrench.get_output_port(), admittance.GetInputPort("hand_wrench"))
    for name, value in (("hand_positions", [-0.6, 0.3, 0.9, -0.6, -0.3, 0.9]),
                        ("table_pose", [0.0, 0.0, 0.0])):
        source = builder.AddSystem(ConstantVectorSource(np.array(value)))
        builder.Connect(source.get_output_port(), admittance.GetInputPort(name))
    log = _logged(builder, admittance.GetOutputPort("lead_velocity"), gains.period_s)
    diagram = builder.Build()
    runs = []
    for _ in range(2):
        simulator = Simulator(diagram)
        simulator.AdvanceTo(1.0)
        runs.append(log.FindLog(simulator.get_context()).data().copy())
    assert runs[0][0, -1] > 0.1  # it does lead
    _assert_identical(runs[0], runs[1])


def test_whole_body_controller_simulated_twice_gives_the_same_walk():
    from drake_carry.scenarios.walk import WalkScenario, build_walk_diagram

    sim = build_walk_diagram(WalkScenario(path="straight", speed_mps=0.3, distance_m=0.5))
    runs = []
    for _ in range(2):
        simulator = Simulator(sim.diagram)
        simulator.AdvanceTo(0.3)
        root = simulator.get_context()
        runs.append({
            "state": sim.state_log.FindLog(root).data().copy(),
            "status": np.delete(sim.status_log.FindLog(root).data(), TIMING_ROW, axis=0),
            "actuation": sim.controller.GetOutputPort("actuation").Eval(
                sim.controller.GetMyContextFromRoot(root)).copy(),
            **{name: log.FindLog(root).data().copy()
               for name, log in sim.signal_logs.items()},
        })
    assert runs[0]["status"][1, -1] == 0  # no failed QP
    _assert_identical(runs[0], runs[1])


def test_whole_body_controller_context_without_posture_ignores_another_contexts():
    model = load_model_config()
    plant = build_control_plant(model)
    default_q = plant.GetPositions(plant.CreateDefaultContext())

    def standing_torques(controller, posture=None):
        context = controller.CreateDefaultContext()
        references = controller.core.standing_references()
        for name, value in (
                ("plant_state", np.concatenate([default_q, np.zeros(plant.num_velocities())])),
                ("com_reference", references.com), ("contact_phase", np.ones(2)),
                ("left_foot_reference", references.left_foot),
                ("right_foot_reference", references.right_foot)):
            controller.GetInputPort(name).FixValue(context, value)
        if posture is not None:
            controller.GetInputPort("posture_reference").FixValue(context, posture)
        Simulator(controller, context).Initialize()
        return controller.GetOutputPort("actuation").Eval(context).copy()

    controller = WholeBodyController(build_control_plant(model), model)
    alone = standing_torques(controller)
    bent = default_q.copy()
    bent[7:] += 0.2
    standing_torques(controller, bent)  # another context, with a posture reference
    np.testing.assert_array_equal(standing_torques(controller), alone)


# -- the scenarios -------------------------------------------------------------------------


def _walk():
    from drake_carry.scenarios.walk import WalkScenario, build_walk_diagram
    return build_walk_diagram(WalkScenario(path="straight", speed_mps=0.4, distance_m=2.0))


def _follow():
    from drake_carry.scenarios.follow import FollowScenario, build_follow_diagram
    from drake_carry.study.data import Dataset
    return build_follow_diagram(FollowScenario(), Dataset())[0]


def _carry():
    from drake_carry.scenarios.carry import CarryScenario, build_carry_diagram
    from drake_carry.study.data import Dataset
    return build_carry_diagram(CarryScenario(), Dataset())[0]


def _reproducible(result: runner.RunResult) -> dict:
    references = dict(result.signals)
    if "predictor_status" in references:
        references["predictor_status"] = np.delete(references["predictor_status"],
                                                   TIMING_ROW, axis=0)
    return {"t": result.t, "state": result.state, "references": references,
            "status": np.delete(result.status, TIMING_ROW, axis=0),
            "duration": np.array(result.duration_s)}


@pytest.mark.slow
@pytest.mark.parametrize("build", [_walk, pytest.param(_follow, marks=pytest.mark.long),
                                   pytest.param(_carry, marks=pytest.mark.long)],
                         ids=["walk", "follow", "carry"])
def test_scenario_run_twice_gives_the_same_logs(build):
    sim = build()
    # 3 s: long enough for the walk's second run to differ when the NMPC kept its warm
    # start on the system instead of in the Context.
    first = _reproducible(runner.run(sim, 3.0))
    second = _reproducible(runner.run(sim, 3.0))
    assert first["references"].keys() >= {"com_reference", "contact_phase"}
    _assert_identical(first, second)
