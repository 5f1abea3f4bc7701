"""Whether the whole-body controller may solve in a process of its own, on a core of its own.

`DRAKE_CARRY_CONTROLLER_PROCESS` decides, for every simulation this process builds:
`off` (or unset: the Python API's default) solves the QP in this process; `on` in a
second process (`systems.controller_process`), beside the simulation; `auto` (the
command line's default) in a second process when this process may use at least two
cores. A sweep's pool workers set it `off`: their cores are taken by the other workers.
"""

from __future__ import annotations

import os

from drake_carry.errors import BadInput

CONTROLLER_PROCESS_VARIABLE = "DRAKE_CARRY_CONTROLLER_PROCESS"
CHOICES = ("off", "on", "auto")


def cores_available() -> int:
    """The CPU cores this process may run on (its affinity where the OS has one)."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def controller_in_own_process() -> bool:
    """The variable's choice for the next simulation built (BadInput on another value)."""
    choice = os.environ.get(CONTROLLER_PROCESS_VARIABLE, "off").strip().lower()
    if choice not in CHOICES:
        raise BadInput(f"{CONTROLLER_PROCESS_VARIABLE}={choice!r}: expected one of "
                       f"{', '.join(CHOICES)}")
    return choice == "on" or (choice == "auto" and cores_available() >= 2)
