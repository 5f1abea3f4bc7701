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
    assert [t for t, _ in snapshots] == [0.0, 0.25, 0.5, 0.75]  # the 1 s event is next
    assert all(value == [t] for t, value in snapshots)
    assert snapshots[0][1] is not snapshots[1][1]  # copies, not one shared object
