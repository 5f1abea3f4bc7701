"""Wall time spent in each LeafSystem's Python callbacks: a switch that costs nothing off.

Inside `timed_callbacks()`, every LeafSystem constructed has each callback it declares
(outputs, updates, publishes) wrapped to add its wall time (`time.perf_counter`) to its
class's total. The time is exclusive: a callback that evaluates another system's output
(an input port pulling an upstream calc) is charged without the nested callback's time.
What is left of a run's wall time is the C++ side: the plant's step, Drake's own
systems (loggers, multiplexers) and the framework's dispatch. Outside the switch,
nothing is wrapped.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import time
from typing import Callable, Iterator

from pydrake.systems.framework import LeafSystem

DECLARERS = (
    "DeclareVectorOutputPort", "DeclareAbstractOutputPort",
    "DeclarePeriodicDiscreteUpdateEvent", "DeclarePeriodicUnrestrictedUpdateEvent",
    "DeclareInitializationDiscreteUpdateEvent", "DeclareInitializationUnrestrictedUpdateEvent",
    "DeclarePeriodicPublishEvent", "DeclarePerStepPublishEvent", "DeclareForcedPublishEvent",
)


@dataclasses.dataclass
class CallbackTimes:
    """Exclusive wall time (s) and calls of the callbacks, by LeafSystem class name."""

    seconds: dict[str, float] = dataclasses.field(default_factory=dict)
    calls: dict[str, int] = dataclasses.field(default_factory=dict)
    _nested: list[float] = dataclasses.field(default_factory=list)  # children's time, per level

    def timed(self, name: str, callback: Callable) -> Callable:
        """`callback` wrapped to charge its exclusive wall time to `name`."""
        @functools.wraps(callback)
        def call(*args, **kwargs):
            began = time.perf_counter()
            self._nested.append(0.0)
            try:
                return callback(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - began
                children = self._nested.pop()
                self.seconds[name] = self.seconds.get(name, 0.0) + elapsed - children
                self.calls[name] = self.calls.get(name, 0) + 1
                if self._nested:
                    self._nested[-1] += elapsed
        return call

    @property
    def total_s(self) -> float:
        return sum(self.seconds.values())


@contextlib.contextmanager
def timed_callbacks() -> Iterator[CallbackTimes]:
    """LeafSystems constructed inside have their declared callbacks timed into the
    yielded `CallbackTimes` (for as long as they live); the declarers are restored on
    exit."""
    times = CallbackTimes()
    originals = {name: getattr(LeafSystem, name) for name in DECLARERS}

    def wrapping(declare: Callable) -> Callable:
        def declare_timed(system, *args, **kwargs):
            name = type(system).__name__
            args = [times.timed(name, a) if callable(a) else a for a in args]
            kwargs = {k: times.timed(name, v) if callable(v) else v for k, v in kwargs.items()}
            return declare(system, *args, **kwargs)
        return declare_timed

    try:
        for name, declare in originals.items():
            setattr(LeafSystem, name, wrapping(declare))
        yield times
    finally:
        for name, declare in originals.items():
            setattr(LeafSystem, name, declare)
