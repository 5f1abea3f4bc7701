import types

import pytest
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_carry.scenarios import callback_timing
from drake_carry.scenarios.callback_timing import timed_callbacks


class Clock:
    """A perf_counter that moves only when a test system works."""

    def __init__(self):
        self.now = 0.0

    def perf_counter(self) -> float:
        return self.now


class Upstream(LeafSystem):
    def __init__(self, clock: Clock):
        super().__init__()
        self.clock = clock
        self.DeclareVectorOutputPort("y", 1, self._calc)

    def _calc(self, context, output):
        self.clock.now += 10.0
        output.SetFromVector([1.0])


class Downstream(LeafSystem):
    def __init__(self, clock: Clock):
        super().__init__()
        self.clock = clock
        self.DeclareVectorInputPort("u", 1)
        self.DeclareVectorOutputPort("y", 1, self._calc)

    def _calc(self, context, output):
        self.clock.now += 2.0
        value = self.get_input_port().Eval(context)  # pulls Upstream's calc
        self.clock.now += 3.0
        output.SetFromVector(2 * value)


def _diagram(clock: Clock):
    builder = DiagramBuilder()
    up, down = builder.AddSystem(Upstream(clock)), builder.AddSystem(Downstream(clock))
    builder.Connect(up.get_output_port(), down.get_input_port())
    return builder.Build(), down


def test_each_system_is_charged_its_own_time_only(monkeypatch):
    clock = Clock()
    monkeypatch.setattr(callback_timing, "time", types.SimpleNamespace(
        perf_counter=clock.perf_counter))
    with timed_callbacks() as times:
        diagram, down = _diagram(clock)
    context = diagram.CreateDefaultContext()
    assert down.get_output_port().Eval(down.GetMyContextFromRoot(context))[0] == 2.0
    assert times.seconds == pytest.approx({"Upstream": 10.0, "Downstream": 5.0})
    assert times.calls == {"Upstream": 1, "Downstream": 1}
    assert times.total_s == pytest.approx(clock.now)


def test_outside_the_switch_nothing_is_wrapped():
    originals = {name: getattr(LeafSystem, name) for name in callback_timing.DECLARERS}
    with timed_callbacks() as times:
        pass
    assert {name: getattr(LeafSystem, name) for name in callback_timing.DECLARERS} == originals
    diagram, down = _diagram(Clock())
    down.get_output_port().Eval(down.GetMyContextFromRoot(diagram.CreateDefaultContext()))
    assert times.seconds == {}
