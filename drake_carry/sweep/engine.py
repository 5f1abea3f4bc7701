"""Where runs execute: in this process, a local pool of spawned processes, or a Dask cluster.

An engine maps a function over a list of plain-data specs (numbers, strings, dataclasses of
arrays: never Drake objects, so each worker builds its own Diagram) and returns the
results in spec order, whatever order they complete in; `on_result(index, result)` sees
each result as it arrives. The function must be importable by name (a module-level
function, or a `functools.partial` of one) so that other processes can run it.

- `SerialEngine`: in this process, one spec after another (tests, debugging).
- `PoolEngine`: `workers` processes of this machine (`spawn` context). A worker that dies
  (killed, out of memory) breaks the pool: the pool is replaced and the specs not yet
  finished are run again, at most `MAX_RESTARTS` times per `map`.
- `DaskEngine`: an existing `dask.distributed` scheduler; its workers must have this
  package installed. The scheduler reruns the tasks of a worker that dies.

The package limits BLAS to one thread at import (see `drake_carry/__init__.py`), so every
worker computes the same floats as this process: the backends give identical results.
Engines are context managers (the pool or the connection is closed on exit) and `map` may
be called from several threads at once.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Callable, Sequence

from drake_carry.cores import CONTROLLER_PROCESS_VARIABLE
from drake_carry.errors import BadInput

SCHEDULER_VARIABLE = "DRAKE_CARRY_SCHEDULER"
MAX_RESTARTS = 3  # pool replacements per `map` before giving up
CONNECT_TIMEOUT_S = 10.0
ORPHAN_POLL_S = 1.0  # how often a pool worker checks that its parent is still there
BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

Callback = Callable[[int, Any], None] | None


def default_workers() -> int:
    """The cores of this machine."""
    return os.cpu_count() or 1


class Engine:
    """Maps a function over specs; `workers` is how many run at once."""

    workers: int = 1

    def map(self, function: Callable, specs: Sequence, on_result: Callback = None) -> list:
        """`[function(spec) for spec in specs]`, computed by the engine."""
        raise NotImplementedError

    def close(self) -> None:
        """Release the engine's processes or connection."""

    def __enter__(self) -> "Engine":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()


class SerialEngine(Engine):
    """Runs every spec in this process, in order."""

    def map(self, function: Callable, specs: Sequence, on_result: Callback = None) -> list:
        results = []
        for index, spec in enumerate(specs):
            results.append(function(spec))
            if on_result is not None:
                on_result(index, results[-1])
        return results


def _start_worker(parent: int) -> None:
    """A pool worker leaves Ctrl-C to the parent, which stops the run cleanly, and exits
    once the parent process `parent` is gone (killed, e.g. by SIGTERM, it could not shut
    its pool down): no worker goes on computing for nobody. It solves its controller in
    its own process: the other cores are the other workers'."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ[CONTROLLER_PROCESS_VARIABLE] = "off"
    threading.Thread(target=_exit_when_orphaned, args=(parent,), daemon=True).start()


def _exit_when_orphaned(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(ORPHAN_POLL_S)
    os._exit(1)


class PoolEngine(Engine):
    """`workers` spawned processes of this machine, started at the first `map` of more
    than one spec (a single spec runs in this process)."""

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise ValueError("at least one worker is needed")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None
        self._lock = threading.Lock()

    def _current(self) -> ProcessPoolExecutor:
        with self._lock:
            if self._pool is None:
                for variable in BLAS_THREAD_VARIABLES:  # inherited by the spawned workers
                    os.environ.setdefault(variable, "1")
                self._pool = ProcessPoolExecutor(
                    self.workers, mp_context=multiprocessing.get_context("spawn"),
                    initializer=_start_worker, initargs=(os.getpid(),))
            return self._pool

    def _replace(self, broken: ProcessPoolExecutor) -> None:
        """Drop a broken pool (once, whichever thread saw it break first)."""
        with self._lock:
            if self._pool is broken:
                broken.shutdown(wait=False, cancel_futures=True)
                self._pool = None

    def map(self, function: Callable, specs: Sequence, on_result: Callback = None) -> list:
        specs = list(specs)
        if len(specs) <= 1:
            return SerialEngine().map(function, specs, on_result)
        results: list = [None] * len(specs)
        pending = set(range(len(specs)))
        for _ in range(MAX_RESTARTS + 1):
            pool = self._current()
            futures = {}
            try:
                for index in sorted(pending):
                    futures[pool.submit(function, specs[index])] = index
            except BrokenProcessPool:
                pass  # the futures already submitted fail too; all are redone below
            for future in as_completed(futures):
                index = futures[future]
                try:
                    results[index] = future.result()
                except BrokenProcessPool:
                    continue
                pending.discard(index)
                if on_result is not None:
                    on_result(index, results[index])
            if not pending:
                return results
            self._replace(pool)
        raise RuntimeError(f"the local pool's workers died {MAX_RESTARTS + 1} times; "
                           f"{len(pending)} runs not done")

    def close(self) -> None:
        with self._lock:
            if self._pool is not None:
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = None


class DaskEngine(Engine):
    """The workers of the `dask.distributed` scheduler at `address` (tcp://HOST:PORT)."""

    def __init__(self, address: str) -> None:
        try:
            from distributed import Client
        except ImportError:
            raise BadInput(f"--scheduler {address}: dask.distributed is not installed "
                           "(pip install 'drake_carry[cluster]')") from None
        try:
            self.client = Client(address, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as error:
            raise BadInput(f"--scheduler {address}: cannot connect ({error})") from None
        self.workers = sum(w["nthreads"] for w in
                           self.client.scheduler_info()["workers"].values()) or 1

    def map(self, function: Callable, specs: Sequence, on_result: Callback = None) -> list:
        from distributed import as_completed as dask_completed

        futures = [self.client.submit(function, spec, pure=False) for spec in specs]
        index = {future.key: i for i, future in enumerate(futures)}
        results: list = [None] * len(futures)
        for future in dask_completed(futures):
            i = index[future.key]
            results[i] = future.result()
            if on_result is not None:
                on_result(i, results[i])
        return results

    def close(self) -> None:
        self.client.close()


def engine_for(workers: int | None = None, scheduler: str | None = None) -> Engine:
    """The engine the command line asks for: the Dask scheduler `scheduler` (else
    `$DRAKE_CARRY_SCHEDULER`) if given, else `workers` local processes (default: every
    core), in this process for one worker."""
    address = scheduler or os.environ.get(SCHEDULER_VARIABLE)
    if address:
        return DaskEngine(address)
    count = default_workers() if workers is None else workers
    if count < 1:
        raise BadInput(f"--workers must be at least 1, got {count}")
    return SerialEngine() if count == 1 else PoolEngine(count)
