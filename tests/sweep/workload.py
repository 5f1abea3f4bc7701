"""Cheap run functions for the engine's tests, importable by worker processes."""

import os
import signal
import time
from pathlib import Path

from drake_carry.sweep.rows import RunSpec


def square(x: float) -> float:
    return x * x


def slow_square(x: float) -> float:
    time.sleep(0.5)
    return x * x


def square_killing_once(task: tuple[float, str]) -> float:
    """x^2; the first call (no marker file yet) kills its own worker process instead."""
    x, marker = task
    try:
        Path(marker).open("x").close()
    except FileExistsError:
        return x * x
    os.kill(os.getpid(), signal.SIGKILL)


def counted(spec: RunSpec) -> dict:
    """A report of the spec's `x`, leaving one marker file per call in `folder`; raises for
    a negative `x`, stops the sweep (as Ctrl-C would) at `x == stop`."""
    x, folder = spec.overrides["x"], Path(spec.overrides["folder"])
    if x == spec.overrides.get("stop"):
        raise KeyboardInterrupt
    (folder / f"call_{x}_{time.monotonic_ns()}").touch()
    if x < 0:
        raise ValueError(f"negative x {x}\nsecond line")
    return {"square": x * x, "nested": {"half": x / 2}, "fell": x > 2}


def pid_then_sleep(task: tuple[str, float]) -> None:
    """Leaves this worker's pid as a file in the folder `task[0]`, then sleeps `task[1]` s."""
    folder, seconds = task
    (Path(folder) / f"pid_{os.getpid()}").touch()
    time.sleep(seconds)
