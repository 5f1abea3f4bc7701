"""`ContextLog`: a list that a recorder appends to, kept in its Context but not in its State.

It is a cache entry that nothing invalidates, the way Drake's `VectorLogSink` keeps its
log: publish events append to it, a Context's clone copies it, and no state update
touches it. Kept as abstract state instead, a log would be deep-copied at every
unrestricted update anywhere in the Diagram (Drake's Simulator copies the whole state
before each), which makes a run's cost grow with its length.
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import Context, LeafSystem, ValueProducer


def _keep(context: Context, value: AbstractValue) -> None:
    """The entry's value is only ever appended to: computing it changes nothing."""


class ContextLog:
    """A list of records in each Context of `system`, declared as its cache entry
    `description`."""

    def __init__(self, system: LeafSystem, description: str) -> None:
        self._entry = system.DeclareCacheEntry(
            description, ValueProducer(allocate=lambda: AbstractValue.Make([]), calc=_keep),
            {system.nothing_ticket()})

    def append(self, context: Context, record: object) -> None:
        """Add `record` to the log of the system's `context` (from a publish event)."""
        self._entry.get_mutable_cache_entry_value(context).GetMutableValueOrThrow().append(record)

    def records(self, context: Context) -> list:
        """A copy of the list of the system's `context`, oldest first."""
        return list(self._entry.Eval(context))
