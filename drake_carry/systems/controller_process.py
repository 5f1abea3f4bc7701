"""`ControllerProcess`: the whole-body QP solved in a second process, beside the simulation.

`WholeBodyController`'s update at t stores its inputs (the plant's state after its step
at t, the references) and its torques are the QP's answer to them, needed only when the
plant's step at t + 1 ms evaluates them. In between, this process runs the tick's other
systems: the grasp's and the human's forces, the other updates, the loggers. So the
update sends the inputs here and the torques are collected when asked for. The same
core solves the same QP from the same inputs: the torques are bit for bit those of the
in-process solve.

The two processes share one array (`multiprocessing.shared_memory`: [stop, ready,
inputs, answer]) and two semaphores, `asked` and `answered`, whose release and acquire
also order the array's writes and reads between the processes. Each side waits for the
other's semaphore spinning on it for `SPIN_S` (a tick is due within a millisecond), then
blocking; so an idle solver process sleeps, and it stops when asked, when its parent is
gone (checked every `PARENT_POLL_S` it waits), or when the object that started it is
collected (or at exit). Measured on this machine's two virtual cores (2026-12-24, three
runs each, alternated): the default carry at real-time factors 0.75-1.19 (median 0.96)
spinning, against 0.59-0.74 (0.59) in one process; napping through half of the last
wait before spinning, 0.80-0.98 (0.82); blocking at once costs each tick two wake-ups
of the other core, and the stand then ran at 0.8 times its speed in one process.

Spawned, the process imports the main module again, as every `multiprocessing` child
does: a script that builds a simulation with it runs under `if __name__ == "__main__":`.
A child that stops before it is ready (such a script's, for one) is said with a
`RuntimeWarning`, and the simulation's process solves the QP itself.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import time
import warnings
import weakref
from multiprocessing import shared_memory

import numpy as np

from drake_carry.control.config import ControllerConfig

PARENT_POLL_S = 1.0       # how often a waiting solver process checks that its parent lives
SPIN_S = 0.005            # how long a wait spins before it blocks
ANSWER_POLL_S = 0.5       # how often a tick waiting for its answer checks that process
ANSWER_TIMEOUT_S = 120.0  # the longest a tick waits for its answer (a solve takes 0.2 ms)
_STOP, _READY, _HEADER = 0, 1, 2


class _Shared:
    """The array both processes share, with its views, and the two semaphores."""

    def __init__(self, memory: shared_memory.SharedMemory, n_inputs: int, n_answer: int,
                 asked, answered) -> None:
        self.memory, self.asked, self.answered = memory, asked, answered
        self.array = np.ndarray(_HEADER + n_inputs + n_answer, dtype=float, buffer=memory.buf)
        self.inputs = self.array[_HEADER:_HEADER + n_inputs]
        self.answer = self.array[_HEADER + n_inputs:]

    def release(self) -> None:
        """Drop the views, then the mapping (`SharedMemory.close` refuses while any lives)."""
        del self.array, self.inputs, self.answer
        self.memory.close()


class ControllerProcess:
    """A spawned process holding its own `control.controller.WholeBodyController` (built
    from `model` and `config`, over `robot.talos.build_control_plant(model)`), answering
    one tick's `inputs` (a flat vector of `n_inputs`) with `n_answer` numbers
    (`systems.whole_body_controller.solve_packed`), one request at a time."""

    def __init__(self, model, config: ControllerConfig, n_inputs: int, n_answer: int) -> None:
        context = multiprocessing.get_context("spawn")
        asked, answered = context.Semaphore(0), context.Semaphore(0)
        memory = shared_memory.SharedMemory(create=True, size=8 * (_HEADER + n_inputs + n_answer))
        self._shared = _Shared(memory, n_inputs, n_answer, asked, answered)
        self._shared.array[:] = 0.0
        self._ready = False
        self._asked = self._collected = 0  # requests sent, answers collected
        self._last = np.zeros(n_answer)  # the last answer
        self._process = context.Process(
            target=_serve, daemon=True, name="drake_carry controller",
            args=(memory.name, n_inputs, n_answer, asked, answered, model, config,
                  os.getpid()))
        self._process.start()
        self._finalizer = weakref.finalize(self, _shut_down, self._process, self._shared)

    @property
    def ready(self) -> bool:
        """Whether the process has built its controller and takes requests (never again
        once closed: its owner then solves in its own process). A process that stopped
        before it was ready is closed, with a `RuntimeWarning` saying so."""
        if not self._ready and self._finalizer.alive:
            self._ready = bool(self._shared.array[_READY])
            if not self._ready and not self._process.is_alive():
                warnings.warn(
                    f"the controller's process stopped before it was ready (exit code "
                    f"{self._process.exitcode}): the QP is solved in this process, more "
                    f"slowly (a script that builds a simulation runs under "
                    f"`if __name__ == \"__main__\":`)", RuntimeWarning, stacklevel=2)
                self.close()
        return self._ready

    def ask(self, inputs: np.ndarray) -> None:
        """Send one tick's inputs (the answer comes with `answer()`). An unanswered
        request is waited for first: the process reads the inputs until it answers."""
        if self._collected != self._asked:
            self.answer()
        self._shared.inputs[:] = inputs
        self._asked += 1
        self._shared.asked.release()

    def solve(self, inputs: np.ndarray) -> np.ndarray:
        """The answer to `inputs`: the last request's if it asked the same (2 us to
        compare), else asked now."""
        if self._asked == 0 or not np.array_equal(self._shared.inputs, inputs, equal_nan=True):
            self.ask(inputs)
        elif self._collected == self._asked:
            return self._last.copy()
        return self.answer()

    def answer(self) -> np.ndarray:
        """The last request's answer (a copy), once the process has given it; RuntimeError
        if the process stopped or took longer than `ANSWER_TIMEOUT_S`. It spins for
        `SPIN_S` (an answer is due within a tick), then blocks."""
        answered, began = self._shared.answered, time.perf_counter()
        while not answered.acquire(block=False):
            if time.perf_counter() - began < SPIN_S:
                continue
            if answered.acquire(timeout=ANSWER_POLL_S):
                break
            if not self._process.is_alive():
                raise RuntimeError(f"the controller's process stopped (exit code "
                                   f"{self._process.exitcode})")
            if time.perf_counter() - began > ANSWER_TIMEOUT_S:
                raise RuntimeError(f"the controller's process gave no answer in "
                                   f"{ANSWER_TIMEOUT_S:g} s")
        self._collected, self._last = self._asked, self._shared.answer.copy()
        return self._last.copy()

    def wait_until_ready(self, timeout_s: float = 60.0) -> None:
        """Block until `ready` (RuntimeError if the process stops or takes `timeout_s`)."""
        began = time.perf_counter()
        while not self.ready:
            if not self._process.is_alive() or time.perf_counter() - began > timeout_s:
                raise RuntimeError("the controller's process did not start "
                                   f"(exit code {self._process.exitcode})")
            time.sleep(0.01)

    @property
    def requests(self) -> int:
        """How many requests it was sent."""
        return self._asked

    @property
    def pid(self) -> int | None:
        return self._process.pid

    @property
    def alive(self) -> bool:
        return self._process.is_alive()

    def close(self) -> None:
        """Stop the process and free the shared array (also done once this object is
        collected, or at exit)."""
        self._ready = False
        self._finalizer()


def _shut_down(process, shared: _Shared) -> None:
    shared.array[_STOP] = 1.0
    shared.asked.release()  # wakes it: it reads the stop
    process.join(timeout=2.0)
    if process.is_alive():
        process.terminate()
        process.join()
    shared.release()
    shared.memory.unlink()


def _serve(name: str, n_inputs: int, n_answer: int, asked, answered, model, config,
           parent: int) -> None:
    """The solver process: build the controller, then answer each request. Ctrl-C is its
    parent's to handle: the parent stops it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from drake_carry.control.controller import WholeBodyController
    from drake_carry.robot.talos import build_control_plant
    from drake_carry.systems.whole_body_controller import solve_packed

    core = WholeBodyController(build_control_plant(model), model, config)
    shared = _Shared(shared_memory.SharedMemory(name=name), n_inputs, n_answer, asked,
                     answered)
    shared.array[_READY] = 1.0
    try:
        while True:
            waiting_since = time.perf_counter()
            while not asked.acquire(block=False):
                if time.perf_counter() - waiting_since < SPIN_S:
                    continue
                if asked.acquire(timeout=PARENT_POLL_S):
                    break
                if os.getppid() != parent:
                    return
            if shared.array[_STOP]:
                return
            shared.answer[:] = solve_packed(core, shared.inputs.copy())
            answered.release()
    finally:
        shared.release()
