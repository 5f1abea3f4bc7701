from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_carry.systems.snapshot_recorder import SnapshotRecorder


class Clock(LeafSystem):
    """An abstract output: a list holding the time."""

    def __init__(self):
        super().__init__()
        self.DeclareAbstractOutputPort("now", lambda: AbstractValue.Make([0.0]),
                                       lambda c, o: o.set_value([c.get_time()]))


def test_it_keeps_a_copy_of_its_input_every_period():
    builder = DiagramBuilder()
    clock = builder.AddSystem(Clock())
    recorder = builder.AddSystem(SnapshotRecorder(AbstractValue.Make([0.0]), 0.25))
    builder.Connect(clock.get_output_port(), recorder.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(1.0)
    snapshots = recorder.snapshots(simulator.get_context())
    assert [t for t, _ in snapshots] == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert all(value == [t] for t, value in snapshots)
    assert snapshots[0][1] is not snapshots[1][1]  # copies, not one shared object


def test_its_log_is_in_the_context_but_not_in_the_state():
    """No update copies the log (the cost of a run does not grow with its length); a
    clone of the Context keeps it, a fresh Context has none."""
    builder = DiagramBuilder()
    clock = builder.AddSystem(Clock())
    recorder = builder.AddSystem(SnapshotRecorder(AbstractValue.Make([0.0]), 0.25))
    builder.Connect(clock.get_output_port(), recorder.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.5)
    context = simulator.get_context()
    own = recorder.GetMyContextFromRoot(context)
    assert own.num_abstract_states() == 0 and own.num_discrete_state_groups() == 0
    clone = context.Clone()
    simulator.AdvanceTo(1.0)
    assert [t for t, _ in recorder.snapshots(clone)] == [0.0, 0.25, 0.5]
    assert len(recorder.snapshots(context)) == 5
    assert recorder.snapshots(diagram.CreateDefaultContext()) == []
