"""`ControllerProcess`: the whole-body QP solved in a second process, beside the simulation.

The controller's torques are its discrete state, so the plant's step at t_k uses the
torques solved from the state at t_(k-1), and the QP for the state at t_k is needed
only once that step is done. The two are independent: `WholeBodyController` sends the
tick's inputs to this process as soon as they are known (a publish event at t_k, after
the step that reached them) and collects the torques in its update at t_k, while this
process simulates the plant and runs every other system. The same core solves the same
QP from the same inputs, so the torques are bit for bit those of the in-process solve.

The two processes share one array (`multiprocessing.shared_memory`): a request number,
the inputs, an answer number and the answer. Each side spins on the other's number, read
and written under a shared lock (whose acquire and release order the array's reads and
writes between the processes). A solver process idle for `IDLE_SPIN_S` sleeps between
polls (`IDLE_POLL_S`), and it stops when asked, when its parent is gone, or when the
object that started it is collected (or at exit).

Spawned, the process imports the main module again, as every `multiprocessing` child
does: a script that builds a simulation with it runs under `if __name__ == "__main__":`.
"""

from __future__ import annotations

import multiprocessing
import os
import time
import weakref
from multiprocessing import shared_memory

import numpy as np

from drake_carry.control.config import ControllerConfig

IDLE_SPIN_S = 0.01      # a solver process polls without sleeping this long after a request,
IDLE_POLL_S = (5e-4, 0.02)  # then sleeps the first between polls, the second after 1 s idle
PARENT_POLL_S = 1.0     # how often an idle solver process checks that its parent lives
ANSWER_TIMEOUT_S = 120.0  # the longest a tick waits for its answer (the start included)
LOCK_TIMEOUT_S = 2.0      # the longest the shared lock is waited for
_REQUEST, _ANSWER, _STOP, _READY, _HEADER = 0, 1, 2, 3, 4


class _Shared:
    """The array both processes share: [request number, answer number, stop, ready,
    inputs, answer], each number read and written under `lock`."""

    def __init__(self, memory: shared_memory.SharedMemory, n_inputs: int, n_answer: int,
                 lock) -> None:
        self.memory, self.lock = memory, lock
        self.array = np.ndarray(_HEADER + n_inputs + n_answer, dtype=float, buffer=memory.buf)
        self.inputs = self.array[_HEADER:_HEADER + n_inputs]
        self.answer = self.array[_HEADER + n_inputs:]

    def acquire(self) -> None:
        """The lock, or RuntimeError after `LOCK_TIMEOUT_S` (held by a process that died)."""
        if not self.lock.acquire(timeout=LOCK_TIMEOUT_S):
            raise RuntimeError("the controller's process stopped (holding the shared lock)")

    def read(self, index: int) -> float:
        self.acquire()
        try:
            return float(self.array[index])
        finally:
            self.lock.release()

    def write(self, index: int, value: float) -> None:
        self.acquire()
        try:
            self.array[index] = value
        finally:
            self.lock.release()

    def release(self) -> None:
        """Drop the views, then the mapping (`SharedMemory.close` refuses while any lives)."""
        del self.array, self.inputs, self.answer
        self.memory.close()


class ControllerProcess:
    """A spawned process holding its own `control.controller.WholeBodyController` (built
    from `model` and `config`, over `robot.talos.build_control_plant(model)`), answering
    one tick's `inputs` (a flat vector of `n_inputs`) with `n_answer` numbers
    (`systems.whole_body_controller.solve_packed`)."""

    def __init__(self, model, config: ControllerConfig, n_inputs: int, n_answer: int) -> None:
        context = multiprocessing.get_context("spawn")
        lock = context.Lock()
        memory = shared_memory.SharedMemory(create=True, size=8 * (_HEADER + n_inputs + n_answer))
        self._shared = _Shared(memory, n_inputs, n_answer, lock)
        self._shared.array[:] = 0.0
        self._ready = False
        self._asked = self._collected = 0  # the last request's number, the last answer's
        self._last = np.zeros(n_answer)  # the last answer
        self._process = context.Process(
            target=_serve, daemon=True, name="drake_carry controller",
            args=(memory.name, n_inputs, n_answer, lock, model, config, os.getpid()))
        self._process.start()
        self._finalizer = weakref.finalize(self, _shut_down, self._process, self._shared)

    @property
    def ready(self) -> bool:
        """Whether the process has built its controller and takes requests."""
        if not self._ready:
            self._ready = bool(self._shared.read(_READY))
        return self._ready

    def ask(self, inputs: np.ndarray) -> None:
        """Send one tick's inputs (the answer comes with `answer()`). An unanswered
        request is waited for first: the process reads the inputs until it answers."""
        if self._collected != self._asked:
            self.answer()
        self._shared.inputs[:] = inputs
        self._asked += 1
        self._shared.write(_REQUEST, self._asked)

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
        if the process stopped or took longer than `ANSWER_TIMEOUT_S`."""
        shared, began, spins = self._shared, time.perf_counter(), 0
        while True:
            shared.acquire()
            try:
                if shared.array[_ANSWER] == self._asked:
                    self._collected, self._last = self._asked, shared.answer.copy()
                    return self._last.copy()
            finally:
                shared.lock.release()
            spins += 1
            if spins % 10000 == 0:
                if not self._process.is_alive():
                    raise RuntimeError(f"the controller's process stopped (exit code "
                                       f"{self._process.exitcode})")
                if time.perf_counter() - began > ANSWER_TIMEOUT_S:
                    raise RuntimeError(f"the controller's process gave no answer in "
                                       f"{ANSWER_TIMEOUT_S:g} s")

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
        self._finalizer()


def _shut_down(process, shared: _Shared) -> None:
    if shared.lock.acquire(timeout=LOCK_TIMEOUT_S):  # else it died holding it
        shared.array[_STOP] = 1.0
        shared.lock.release()
    process.join(timeout=2.0)
    if process.is_alive():
        process.terminate()
        process.join()
    shared.release()
    shared.memory.unlink()


def _serve(name: str, n_inputs: int, n_answer: int, lock, model, config,
           parent: int) -> None:
    """The solver process: build the controller, then answer each new request."""
    from drake_carry.control.controller import WholeBodyController
    from drake_carry.robot.talos import build_control_plant
    from drake_carry.systems.whole_body_controller import solve_packed

    core = WholeBodyController(build_control_plant(model), model, config)
    shared = _Shared(shared_memory.SharedMemory(name=name), n_inputs, n_answer, lock)
    shared.write(_READY, 1.0)
    answered, last, checked = 0.0, time.perf_counter(), time.perf_counter()
    try:
        while True:
            if not lock.acquire(timeout=LOCK_TIMEOUT_S):  # its parent died holding it
                return
            request, stop = shared.array[_REQUEST], shared.array[_STOP]
            lock.release()
            if stop:
                return
            if request != answered:
                shared.answer[:] = solve_packed(core, shared.inputs.copy())
                answered, last = request, time.perf_counter()
                try:
                    shared.write(_ANSWER, answered)
                except RuntimeError:  # its parent died holding the lock
                    return
                continue
            now = time.perf_counter()
            if now - last > IDLE_SPIN_S:
                time.sleep(IDLE_POLL_S[now - last > 1.0])
                if now - checked > PARENT_POLL_S:
                    checked = now
                    if os.getppid() != parent:
                        return
    finally:
        shared.release()
