import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.walking import ReferencePath, load_walking_config, plan_walk, standard_path

VECTOR_OUTPUTS = {"com_reference": 9, "left_foot_reference": 12, "right_foot_reference": 12,
                  "contact_phase": 2, "zmp_reference": 2, "status": 2}


def _diagram(config, reference, n_steps=6, com_measured=None):
    builder = DiagramBuilder()
    wpg = builder.AddSystem(WalkingPatternGenerator(config, n_steps))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(reference)))
    builder.Connect(source.get_output_port(), wpg.GetInputPort("reference_path"))
    if com_measured is not None:
        measured = builder.AddSystem(ConstantVectorSource(com_measured))
        builder.Connect(measured.get_output_port(), wpg.GetInputPort("com_state_measured"))
    return builder.Build(), wpg


def test_ports_names_sizes_and_update_period():
    config = load_walking_config("fast")
    wpg = WalkingPatternGenerator(config)
    assert wpg.num_input_ports() == 2
    assert wpg.GetInputPort("com_state_measured").size() == 6
    wpg.GetInputPort("reference_path")  # abstract
    for name, size in VECTOR_OUTPUTS.items():
        assert wpg.GetOutputPort(name).size() == size
    wpg.GetOutputPort("footsteps")


def test_the_nmpc_runs_once_per_period():
    config = load_walking_config("fast")
    reference = standard_path("straight", 0.3, config.initial_double_support_s)
    diagram, wpg = _diagram(config, reference)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.75)
    assert len(wpg.planner.solve_times) == 8  # t = 0, 0.1, ..., 0.7
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    assert context.get_abstract_state(0).get_value().t_update == pytest.approx(0.7)


def test_simulated_outputs_match_the_offline_plan():
    config = load_walking_config("fast")
    reference = standard_path("straight", 0.3, config.initial_double_support_s)
    diagram, wpg = _diagram(config, reference)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(2.5)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    offline = plan_walk(reference, config, duration=2.5, n_steps=6)
    com = wpg.GetOutputPort("com_reference").Eval(context)
    assert com == pytest.approx(offline.com[-1].reshape(-1), abs=1e-9)
    left = wpg.GetOutputPort("left_foot_reference").Eval(context)
    assert left == pytest.approx(offline.feet["left"][-1].reshape(-1), abs=1e-9)
    contact = wpg.GetOutputPort("contact_phase").Eval(context)
    assert list(contact) == [offline.contact["left"][-1], offline.contact["right"][-1]]
    assert list(wpg.GetOutputPort("status").Eval(context)) == [1.0, 0.0]
    footsteps = wpg.GetOutputPort("footsteps").Eval(context)
    assert len(footsteps) >= 4 and footsteps[0].side in ("left", "right")
    for name in VECTOR_OUTPUTS:
        assert np.all(np.isfinite(wpg.GetOutputPort(name).Eval(context)))


def test_measured_com_feeds_back_into_the_plan():
    config = load_walking_config("fast")
    reference = standard_path("straight", 0.3, config.initial_double_support_s)
    measured = np.array([0.02, 0.0, 0.87, 0.0, 0.0, 0.0])
    diagram, wpg = _diagram(config, reference, com_measured=measured)
    simulator = Simulator(diagram)
    simulator.Initialize()
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    assert wpg.GetOutputPort("com_reference").Eval(context)[0] == pytest.approx(0.02)


def test_stops_at_the_path_end_when_asked():
    config = load_walking_config("fast")
    start = config.initial_double_support_s
    reference = ReferencePath.from_samples([start, start + 1.0], [[0, 0, 0], [0.3, 0, 0]])
    builder = DiagramBuilder()
    wpg = builder.AddSystem(WalkingPatternGenerator(config, stop_at_path_end=True))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(reference)))
    builder.Connect(source.get_output_port(), wpg.GetInputPort("reference_path"))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(2.0)
    assert not wpg.finished(wpg.GetMyContextFromRoot(simulator.get_context()))
    simulator.AdvanceTo(8.0)
    context = wpg.GetMyContextFromRoot(simulator.get_context())
    assert context.get_abstract_state(0).get_value().n_steps is not None
    assert wpg.finished(context) and 8.0 >= wpg.planner.end_time() > start + 1.0
    assert list(wpg.GetOutputPort("contact_phase").Eval(context)) == [1.0, 1.0]
    com = wpg.GetOutputPort("com_reference").Eval(context)
    assert np.hypot(com[0] - 0.3, com[1]) < 0.05 and np.abs(com[3:]).max() < 0.05
