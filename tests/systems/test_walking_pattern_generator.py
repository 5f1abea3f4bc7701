import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, PortDataType
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.walking import ReferencePath, load_walking_config, plan_walk, standard_path
from drake_carry.walking.nmpc import NmpcResult
from drake_carry.walking.planner import PlanView

VECTOR_OUTPUTS = {"com_reference": 9, "left_foot_reference": 12, "right_foot_reference": 12,
                  "contact_phase": 2, "zmp_reference": 2, "status": 2, "walking": 1}


def _diagram(config, reference, n_steps=6, com_measured=None, stop_at_path_end=False,
             zmp_shift=None):
    builder = DiagramBuilder()
    wpg = builder.AddSystem(WalkingPatternGenerator(config, n_steps, stop_at_path_end))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(reference)))
    builder.Connect(source.get_output_port(), wpg.GetInputPort("reference_path"))
    if zmp_shift is not None:
        shift = builder.AddSystem(ConstantVectorSource(zmp_shift))
        builder.Connect(shift.get_output_port(), wpg.GetInputPort("zmp_shift"))
    if com_measured is not None:
        measured = builder.AddSystem(ConstantVectorSource(com_measured))
        builder.Connect(measured.get_output_port(), wpg.GetInputPort("com_state_measured"))
    return builder.Build(), wpg


def _straight(config):
    return standard_path("straight", 0.3, config.initial_double_support_s)


def _walked(duration_s: float, **diagram_options):
    """The WPG on the straight path (fast config) simulated for `duration_s`:
    (diagram, simulator, wpg, its context)."""
    config = load_walking_config("fast")
    diagram, wpg = _diagram(config, _straight(config), **diagram_options)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(duration_s)
    return diagram, simulator, wpg, wpg.GetMyContextFromRoot(simulator.get_context())


def test_ports_names_sizes_and_types():
    wpg = WalkingPatternGenerator(load_walking_config("fast"))
    inputs = {wpg.get_input_port(i).get_name(): wpg.get_input_port(i)
              for i in range(wpg.num_input_ports())}
    assert set(inputs) == {"reference_path", "com_state_measured", "stop_walking", "zmp_shift"}
    assert inputs["zmp_shift"].size() == 2
    assert inputs["reference_path"].get_data_type() == PortDataType.kAbstractValued
    assert inputs["com_state_measured"].get_data_type() == PortDataType.kVectorValued
    assert inputs["com_state_measured"].size() == 6
    names = {wpg.get_output_port(i).get_name() for i in range(wpg.num_output_ports())}
    assert names == set(VECTOR_OUTPUTS) | {"footsteps"}
    for name, size in VECTOR_OUTPUTS.items():
        port = wpg.GetOutputPort(name)
        assert port.get_data_type() == PortDataType.kVectorValued and port.size() == size
    assert wpg.GetOutputPort("footsteps").get_data_type() == PortDataType.kAbstractValued
    assert wpg.num_abstract_states() == 2  # the plan and the NMPC timings


def test_before_any_update_the_outputs_stand_still():
    wpg = WalkingPatternGenerator(load_walking_config("fast"))
    context = wpg.CreateDefaultContext()  # no initialisation event has run
    assert list(wpg.GetOutputPort("com_reference").Eval(context)) == [0.0] * 9
    assert list(wpg.GetOutputPort("contact_phase").Eval(context)) == [1.0, 1.0]
    assert list(wpg.GetOutputPort("status").Eval(context)) == [1.0, 0.0]
    assert wpg.GetOutputPort("footsteps").Eval(context) == []
    assert len(wpg.nmpc_times(context)) == 0


def test_the_nmpc_runs_once_per_period():
    _, simulator, wpg, context = _walked(0.75)
    times = wpg.nmpc_times(context)
    assert len(times) == len(times.cpu_s) == 8  # t = 0, 0.1, ..., 0.7
    assert all(t > 0 for t in times.wall_s)
    assert wpg.plan_state(context).t_update == pytest.approx(0.7)
    simulator.AdvanceTo(1.05)
    assert len(wpg.nmpc_times(context)) == 11


def test_the_com_reference_moves_along_the_reference_path():
    config = load_walking_config("fast")
    reference = _straight(config)
    diagram, wpg = _diagram(config, reference, n_steps=None)
    simulator = Simulator(diagram)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    times = np.arange(0.0, 6.01, 0.25)
    com = []
    for t in times:
        simulator.AdvanceTo(t)
        com.append(wpg.GetOutputPort("com_reference").Eval(context).copy())
    com = np.array(com)
    target = reference.poses(times)[:, :2]
    assert np.all(np.diff(com[:, 0]) >= 0.0)  # forward only
    assert np.abs(com[:, 1]).max() < config.foot_separation_m / 2  # swaying between the feet
    assert np.abs(com[:, 0] - target[:, 0]).max() < 0.15  # a step's lag at most
    assert com[-1, 0] > 1.3  # 6 s at 0.3 m/s from 1 s: 1.5 m travelled by the reference
    assert np.all(com[:, 2] == config.com_height_m) and np.all(com[:, 5] == 0.0)


def test_simulated_outputs_match_the_offline_plan():
    config = load_walking_config("fast")
    reference = _straight(config)
    diagram, wpg = _diagram(config, reference)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(2.5)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    offline = plan_walk(reference, config, duration=2.5, n_steps=6)
    com = wpg.GetOutputPort("com_reference").Eval(context)
    assert com == pytest.approx(offline.com[-1].reshape(-1), abs=1e-9)
    for side in ("left", "right"):
        foot = wpg.GetOutputPort(f"{side}_foot_reference").Eval(context)
        assert foot == pytest.approx(offline.feet[side][-1].reshape(-1), abs=1e-9)
    zmp = wpg.GetOutputPort("zmp_reference").Eval(context)
    assert zmp == pytest.approx(offline.zmp[-1], abs=1e-9)
    contact = wpg.GetOutputPort("contact_phase").Eval(context)
    assert list(contact) == [offline.contact["left"][-1], offline.contact["right"][-1]]
    assert list(wpg.GetOutputPort("status").Eval(context)) == [1.0, 0.0]
    footsteps = wpg.GetOutputPort("footsteps").Eval(context)
    assert len(footsteps) == len(offline.footsteps) >= 6  # the initial feet, then planned
    assert [f.side for f in footsteps] == [f.side for f in offline.footsteps]
    # Those landed by now (the offline plan has one more update, at 2.5 s, for the others).
    landed = [(f.x, f.y, f.yaw) for f in footsteps if f.touchdown_s <= 2.5]
    assert len(landed) >= 4
    assert np.array(landed) == pytest.approx(
        np.array([(f.x, f.y, f.yaw) for f in offline.footsteps[:len(landed)]]), abs=1e-9)


def test_the_status_port_counts_failed_qps_and_the_plan_survives_them():
    _, simulator, wpg, context = _walked(1.05, n_steps=None)  # 11 good updates
    status = wpg.GetOutputPort("status")
    assert list(status.Eval(context)) == [1.0, 0.0]
    nmpc = wpg._planner.nmpc
    solve = nmpc.solve
    horizon = load_walking_config("fast").horizon
    nmpc.solve = lambda *args: NmpcResult(False, np.full((horizon, 2), np.nan), 0, [], 0.0, 0.0)
    try:
        simulator.AdvanceTo(1.35)  # updates at 1.1, 1.2, 1.3 fail
    finally:
        nmpc.solve = solve
    assert list(status.Eval(context)) == [0.0, 3.0]
    for name in VECTOR_OUTPUTS:
        assert np.all(np.isfinite(wpg.GetOutputPort(name).Eval(context)))
    simulator.AdvanceTo(1.45)
    assert list(status.Eval(context)) == [1.0, 3.0]  # solving again, the count kept


def test_measured_com_feeds_back_into_the_plan():
    config = load_walking_config("fast")
    reference = _straight(config)
    measured = np.array([0.02, 0.0, 0.87, 0.0, 0.0, 0.0])
    diagram, wpg = _diagram(config, reference, com_measured=measured)
    simulator = Simulator(diagram)
    simulator.Initialize()
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    com = wpg.GetOutputPort("com_reference").Eval(context)
    assert com[0] == pytest.approx(0.02) and com[1] == pytest.approx(0.0)
    open_loop, wpg_open = _diagram(config, reference)
    open_simulator = Simulator(open_loop)
    open_simulator.Initialize()
    open_context = wpg_open.GetMyContextFromRoot(open_simulator.get_context())
    assert wpg_open.GetOutputPort("com_reference").Eval(open_context)[0] == pytest.approx(0.0)


def test_stops_at_the_path_end_when_asked():
    config = load_walking_config("fast")
    start = config.initial_double_support_s
    reference = ReferencePath.from_samples([start, start + 1.0], [[0, 0, 0], [0.3, 0, 0]])
    diagram, wpg = _diagram(config, reference, n_steps=None, stop_at_path_end=True)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(2.0)
    assert not wpg.finished(wpg.GetMyContextFromRoot(simulator.get_context()))
    simulator.AdvanceTo(8.0)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    plan = wpg.plan_state(context)
    assert plan.n_steps is not None
    assert wpg.finished(context) and 8.0 >= PlanView(config, plan).end_time() > start + 1.0
    assert list(wpg.GetOutputPort("contact_phase").Eval(context)) == [1.0, 1.0]
    com = wpg.GetOutputPort("com_reference").Eval(context)
    assert np.hypot(com[0] - 0.3, com[1]) < 0.05 and np.abs(com[3:]).max() < 0.05


def test_it_stands_until_its_first_step_then_stops_when_asked():
    config = load_walking_config("fast")
    config.standing_s = 1.0
    reference = ReferencePath.holding(np.zeros(3), 0.0, 10.0)
    builder = DiagramBuilder()
    wpg = builder.AddSystem(WalkingPatternGenerator(config))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(reference)))
    builder.Connect(source.get_output_port(), wpg.GetInputPort("reference_path"))
    stop = builder.AddSystem(ConstantVectorSource([0.0]))
    builder.Connect(stop.get_output_port(), wpg.GetInputPort("stop_walking"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    stop_context = stop.GetMyContextFromRoot(simulator.get_context())
    contacts, zmp_y = [], []
    for t in np.arange(0.05, 1.0, 0.05):  # standing: both feet down, ZMP between them
        simulator.AdvanceTo(t)
        context = wpg.GetMyContextFromRoot(simulator.get_context())
        contacts.append(list(wpg.GetOutputPort("contact_phase").Eval(context)))
        zmp_y.append(wpg.GetOutputPort("zmp_reference").Eval(context)[1])
    assert contacts == [[1.0, 1.0]] * len(contacts) and np.abs(zmp_y).max() < 0.005
    simulator.AdvanceTo(1.0 + config.initial_double_support_s + 0.1)  # the first step
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    assert list(wpg.GetOutputPort("contact_phase").Eval(context)) != [1.0, 1.0]
    assert wpg.GetOutputPort("walking").Eval(context)[0] == 1.0
    stop.get_mutable_source_value(stop_context).set_value([1.0])
    simulator.AdvanceTo(simulator.get_context().get_time() + 4 * config.step_duration_s)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    assert wpg.GetOutputPort("walking").Eval(context)[0] == 0.0
    assert list(wpg.GetOutputPort("contact_phase").Eval(context)) == [1.0, 1.0]


def test_evaluating_outputs_leaves_the_context_and_the_system_unchanged():
    diagram, simulator, wpg, context = _walked(1.55)
    before = [np.array(wpg.GetOutputPort(n).Eval(context)) for n in VECTOR_OUTPUTS]
    other = Simulator(diagram)  # a second simulation, evaluated in between
    other.AdvanceTo(0.35)
    other_context = wpg.GetMyContextFromRoot(other.get_context())
    for name in [*VECTOR_OUTPUTS, "footsteps"]:
        wpg.GetOutputPort(name).Eval(other_context)
    after = [np.array(wpg.GetOutputPort(n).Eval(context)) for n in VECTOR_OUTPUTS]
    for a, b in zip(before, after):
        np.testing.assert_array_equal(a, b)
    assert len(wpg.nmpc_times(context)) == 16 and len(wpg.nmpc_times(other_context)) == 4


@pytest.mark.parametrize("n_steps, at_s", [(0, 3.0), (6, 2.3)])
def test_a_load_that_moves_the_zmp_forward_leans_the_com_back(n_steps, at_s):
    """With a load whose moment moves the ZMP 4 cm forward, the plan keeps the real ZMP
    (the LIPM's plus the shift) over the feet, standing or walking: its CoM is 4 cm back."""
    config = load_walking_config("fast")
    path = ReferencePath.holding(np.zeros(3)) if n_steps == 0 else _straight(config)
    coms = {}
    for shift in ((0.0, 0.0), (0.04, 0.0)):
        diagram, wpg = _diagram(config, path, n_steps=n_steps, zmp_shift=np.array(shift))
        simulator = Simulator(diagram)
        simulator.AdvanceTo(at_s)
        context = wpg.GetMyContextFromRoot(simulator.get_context())
        coms[shift] = wpg.GetOutputPort("com_reference").Eval(context)[:2]
    lean = coms[(0.04, 0.0)] - coms[(0.0, 0.0)]
    if n_steps == 0:
        assert lean == pytest.approx([-0.04, 0.0], abs=3e-3)
    else:  # walking, the CoM also tracks its path: at least half of it
        assert -0.045 < lean[0] < -0.02 and abs(lean[1]) < 3e-3

